"""Relations that keep an expressed face together: non-overlap and containment between parts.

The grammar's relations keep a sampled face consistent (paper section 3.4); these keep an
expressed face consistent. `data/relations.csv` lists them, each row naming its reason:
the upper lip stays below the nose base, the lips inside the jaw, the chin and the points
beside it move with a dropped jaw, the eyes stay open around their pupils, the brows stay
above the eyes and apart from the nose, furrows do not cross each other. They join the
grammar as horizontal edges (kind `order`, `between`, `limit`), so a relation acts exactly
when the parse graph draws all the points it names.

Kinds, along an axis (y down; x outward for a bilateral row, so the right side mirrors):

    order:   b - a >= gap * S          (the moving point gives way: a, b, or both)
    between: a + m <= p <= b - m, m = gap * (b - a); with a span in `of`, m = gap * S but at
             most (0.5 - soft) * (b - a), so p keeps its margin while the opening allows and
             sits in the middle when it does not (p moves)
    limit:   a's displacement from its neutral place <= gap * S    (a moves back)

S is the neutral distance of the span named in `of` (spans.csv), or of the row's own two
points; `soft` (a fraction of S) is the band in which the bound engages. This module reads
and checks the file (every problem with its row); `holding` resolves the relations on a face.

An order relation's a or b may be a line: several points, space-separated, in their order
along it (a drawn curve's points, or the two ends of a stretch of the head outline). The
line's coordinate is read where the other point lies across the axis, on the straight piece
between the two line points on either side of it, so a point is kept to one side of a line
wherever along it the point lies; beyond the line it is read at the line's point nearest across,
receding at 45 degrees, so the relation lets go of a point that leaves the line behind without a
jump. When the line gives way, those two points move, each in proportion to its share of the
place read, so the line moves there by exactly what the bound asks; its S must come from a span
(`of`). A line should not fold back across the axis: where two of its pieces lie across a point,
the first is read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from app.grammar.datafile import read_rows
from app.grammar.landmarks import landmark_model

COLUMNS = ("relation", "kind", "sides", "a", "b", "moves", "axis", "gap", "soft", "of", "follow", "note")
KINDS = ("order", "between", "limit")
_SIDE_SIGN = {"": 1.0, "_l": 1.0, "_r": -1.0}


class RelationError(ValueError):
    """relations.csv is malformed; the message names the row."""


@dataclass(frozen=True)
class Relation:
    """One side of one row of relations.csv, its points named by side."""

    name: str  # the relation, as reported
    grammar_name: str  # unique among the grammar's relations
    kind: str
    a: str
    b: str
    moves: str  # order: "a", "b", "both" or "follow" (the followers only); between: the point
    axis: int
    sign: float  # +1; -1 for the right side of a bilateral row on x (outward)
    gap: float
    soft: float
    of: tuple[str, str, int] | None  # the span giving S; None: the row's own points
    follow: tuple[tuple[str, float], ...]
    wrinkle: bool  # moves wrinkle points: acts after the attachments
    where: str
    note: str
    line: tuple[str, ...] = ()  # order only: the points of the line that stands for a or b
    line_end: str = ""  # "a" or "b" when that end is a line (its name is then ""), else ""

    def points(self) -> tuple[str, ...]:
        """The expressed points the relation reads: it acts when all of them are drawn."""
        names = [self.a, self.b, self.moves if self.kind == "between" else "", *self.line]
        return tuple(dict.fromkeys(n for n in names if n))

    def moved(self) -> tuple[str, ...]:
        """The points the relation itself moves (its followers aside)."""
        if self.kind == "between":
            return (self.moves,)
        ends = {"a": (self.a,), "b": (self.b,), "both": (self.a, self.b), "follow": ()}[self.moves]
        return self.line if self.moves == self.line_end else ends

    def nodes(self) -> tuple[str, ...]:
        """Its nodes in the grammar: the points it reads, and the span it is measured by (neutral)."""
        return tuple(dict.fromkeys([*self.points(), *(self.of[:2] if self.of else ())]))


def _side(name: str, sfx: str, points: set[str]) -> str:
    return name + sfx if sfx and name + sfx in points else name


def read_relations(path: Path, spans: Mapping[str, object], feature_points: set[str],
                   wrinkle_points: set[str]) -> list[Relation]:
    points = set(landmark_model().names)
    problems: list[str] = []
    out: list[Relation] = []
    for line, row in read_rows(path, COLUMNS):
        out += _expand(row, f"{path.name} row {line}", points, spans, feature_points, wrinkle_points, problems)
    problems = list(dict.fromkeys(problems))  # a bilateral row's problem once, not per side
    seen: dict[str, str] = {}
    for r in out:
        if r.grammar_name in seen and seen[r.grammar_name] != r.where:
            problems.append(f"{r.where}: repeats the relation of {seen[r.grammar_name]}")
        seen.setdefault(r.grammar_name, r.where)
    if problems:
        raise RelationError("invalid relations:\n" + "\n".join(problems))
    return out


def _expand(row: Mapping[str, str], where: str, points: set[str], spans: Mapping[str, object],
            feature_points: set[str], wrinkle_points: set[str], problems: list[str]) -> list[Relation]:
    kind, sides, axis = row["kind"].strip(), row["sides"].strip(), row["axis"].strip()
    name, a, b, moves = row["relation"].strip(), row["a"].strip(), row["b"].strip(), row["moves"].strip()
    found = len(problems)
    if kind not in KINDS:
        problems.append(f"{where}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if sides not in ("both", "centre"):
        problems.append(f"{where}: sides must be both or centre, got {sides!r}")
    if axis not in ("x", "y"):
        problems.append(f"{where}: axis must be x or y, got {axis!r}")
    if not name or not row["note"].strip():
        problems.append(f"{where}: every relation needs a name and a note saying why")
    try:
        gap, soft = float(row["gap"]), float(row["soft"])
        if not (math.isfinite(gap) and math.isfinite(soft) and soft >= 0):
            raise ValueError
    except ValueError:
        problems.append(f"{where}: gap and soft must be numbers (soft >= 0), "
                        f"got {row['gap']!r}, {row['soft']!r}")
        gap = soft = 0.0
    if kind == "order" and moves not in ("a", "b", "both", "follow"):
        problems.append(f"{where}: an order relation moves a, b, both, or only its followers (follow), "
                        f"got {moves!r}")
    if moves == "follow" and not row["follow"].strip():
        problems.append(f"{where}: moves=follow needs points in 'follow'")
    if kind == "limit" and (b or moves != "a" or not row["of"].strip()):
        problems.append(f"{where}: a limit relation names only a, moves a, and needs a span in 'of'")
    if kind == "between" and not (0.0 <= gap + soft < 0.5 or row["of"].strip() and 0.0 <= soft < 0.5):
        problems.append(f"{where}: a between relation's gap + soft (or soft, with a span) "
                        "must stay below half")
    line_end = "a" if len(a.split()) > 1 else "b" if len(b.split()) > 1 else ""
    if len(a.split()) > 1 and len(b.split()) > 1:
        problems.append(f"{where}: only one of a and b may be a line")
    elif line_end and (kind != "order" or moves == "both" or not row["of"].strip()):
        problems.append(f"{where}: a line (several points in a or b) belongs to an order relation "
                        "that moves a, b or its followers, with a span in 'of'")
    if len(problems) > found:
        return []
    follow_items = [item.partition(":") for item in row["follow"].split()]
    out = []
    for sfx in ("_l", "_r") if sides == "both" else ("",):
        line = tuple(_side(p, sfx, points) for p in (a if line_end == "a" else b).split()) if line_end else ()
        sa = _side(a, sfx, points) if line_end != "a" else ""
        sb = _side(b, sfx, points) if b and line_end != "b" else ""
        sm = _side(moves, sfx, points) if kind == "between" else moves
        named = [p for p in (sa, *(line if line_end == "a" else ()), sb, *(line if line_end == "b" else ()),
                             sm if kind == "between" else "") if p]
        unknown = [p for p in named if p not in points]
        of = None
        if row["of"].strip():
            span_name = _side(row["of"].strip(), sfx, set(spans))
            span = spans.get(span_name)
            if span is None:
                problems.append(f"{where}: unknown span {row['of'].strip()!r}")
                continue
            of = (span.a, span.b, "xy".index(span.axis))
        follow = []
        for p, _, w in follow_items:
            try:
                follow.append((_side(p, sfx, points), float(w)))
            except ValueError:
                problems.append(f"{where}: follow must list point:weight, got {p}:{w}")
        unknown += [p for p, _ in follow if p not in points]
        if unknown:
            problems.append(f"{where}: unknown point(s) {', '.join(unknown)}")
            continue
        moved = [sm] if kind == "between" else {"a": [sa], "b": [sb], "both": [sa, sb], "follow": []}[moves]
        if line_end and moves == line_end:
            moved = list(line)
        moved += [p for p, _ in follow]
        wrinkle = any(p in wrinkle_points for p in moved)
        if wrinkle and not all(p in wrinkle_points for p in moved):
            problems.append(f"{where}: a relation moves either wrinkle points or feature points, not both")
            continue
        if not wrinkle and any(p in wrinkle_points for p in named):
            problems.append(f"{where}: a relation that moves feature points may not read wrinkle points")
            continue
        sign = _SIDE_SIGN[sfx] if axis == "x" else 1.0
        grammar_name = f"holds:{name}:{axis}:{':'.join(named)}:{moves if kind != 'between' else 'p'}"
        out.append(Relation(name, grammar_name,
                            kind, sa, sb, sm, "xy".index(axis), sign, gap, soft, of, tuple(follow), wrinkle,
                            where, row["note"].strip(), line, line_end))
    return out
