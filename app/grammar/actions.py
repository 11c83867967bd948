"""Action-unit rules as data: paper Table 3.14 (and the refined rule set) compiled to arrays.

Each rule moves one control point on one axis by a fraction alpha of a span measured on the
neutral face (the envelope of Figure 3.3, Equation 3.2):

    envelope: PE = PN + alpha * I * |span|
    slide:    PE = PN + alpha * (I - 1) * |span|   (wrinkles slide into place as I -> 1)
    offset:   PE = PN + alpha * |span| while I > 0  (a wrinkle's shape in a rule set; it fades in)

A rule set may give an intensity response: the movement shown at intensity I is
f(I) = I + a I (1 - I) of the full movement, with f(0.5) = `at_50` (so a = 4 (at_50 - 0.5));
smooth and increasing for at_50 up to 0.75, f(0) = 0 and f(1) = 1. Without one, f(I) = I
(Equation 3.2 as printed). Wrinkles fade in with f(I) too.

Rule files keep Table 3.14's own convention so each row can be checked against the print:
y points UP and "e" (esquerda) is the subject's left, drawn on the image's right (+x). The
loader converts y once to face space (y down). Spans are absolute values, as Equation 3.2
writes them; with that reading every unit moves the way FACS describes (see the tests).

A rule's unit is a single AU ("12") or a combination ("1+2", "1+4", "1+2+4"). A combination
acts only when all its units act, at the intensity of the weakest, and only the most
specific combination present acts (1+2+4 supersedes 1+2 and 1+4): each is the paper's
correction for muscles that interact.

Reading and checking the files (bilateral rows, a rule set written as changes to another)
is `rule_files`; this module compiles the rules and applies them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path

import numpy as np

from app.grammar.datafile import read_json, read_rows
from app.grammar.emotions import load_action_unit_numbers
from app.grammar.landmarks import landmark_model, point_index
from app.grammar.norms import DATA_DIR
from app.grammar.rule_files import Rule, RuleError, apply_changes, read_changes, read_rules

__all__ = ["Rule", "RuleError", "RuleSet", "RuleSets", "Span", "load_rulesets", "load_spans", "rulesets"]


@dataclass(frozen=True)
class Span:
    name: str
    a: str
    b: str
    axis: str
    description: str


@dataclass(frozen=True)
class RuleSet:
    """A compiled rule set: `displacement(neutral, intensities)` -> (P, 2) offsets in face space."""

    id: str
    version: str
    label: str
    prototypes: dict[str, str]
    rules: tuple[Rule, ...]
    units: tuple[tuple[int, ...], ...]  # distinct rule units in first-appearance order
    _target: np.ndarray
    _axis: np.ndarray
    _coef: np.ndarray  # alpha with y flipped to face space
    _span_a: np.ndarray
    _span_b: np.ndarray
    _span_axis: np.ndarray
    _unit: np.ndarray  # index into `units`
    _flat: np.ndarray  # 2 * target + axis: the coordinate each rule moves
    _slide: np.ndarray  # bool
    _offset: np.ndarray | None  # bool, or None when the set has no offset rule
    response: float = 0.0  # a of f(I) = I + a I (1 - I); 0: linear
    drawing: tuple[str, ...] = ()  # its drawing choices in the grammar (facts "drawing:<name>")

    def shown(self, intensity: float) -> float:
        """The fraction of a unit's full movement shown at this intensity (the response curve)."""
        return intensity + self.response * intensity * (1.0 - intensity)

    def unit_intensities(self, vector: Mapping[int, float]) -> np.ndarray:
        """Each rule unit's intensity as shown: single units read the vector, combinations the weakest
        member (the response curve is increasing, so the weakest before it is the weakest after)."""
        active = frozenset(au for au, v in vector.items() if v > 0.0)
        out = [vector.get(u[0], 0.0) if len(u) == 1 else 0.0 for u in self.units]
        for i in _acting_combinations(self.units, active):
            out[i] = min(vector[au] for au in self.units[i])
        if self.response:
            a = self.response
            out = [v + a * v * (1.0 - v) for v in out]
        return np.array(out)

    def applied_units(self, vector: Mapping[int, float], levels: np.ndarray | None = None) -> list[str]:
        """The rule units that act for this vector, in FACS notation."""
        levels = self.unit_intensities(vector) if levels is None else levels
        return [name for name, v in zip(self._unit_names, levels.tolist()) if v > 0.0]

    @cached_property
    def _unit_names(self) -> tuple[str, ...]:
        return tuple("+".join(map(str, u)) for u in self.units)

    def moved_points(self, vector: Mapping[int, float]) -> np.ndarray:
        """Indices of the points some acting rule moves for this vector."""
        return np.unique(self._target[self.unit_intensities(vector)[self._unit] > 0.0])

    def displacer(self, levels: np.ndarray,
                  points: np.ndarray | None = None) -> Callable[[np.ndarray], np.ndarray]:
        """`displacement` for k fixed unit-intensity rows, as a function of the neutral face giving
        (k, P, 2); with `points` (indices) only those points move, at the cost of their rules alone.
        What depends on the rows alone is computed here, once: an expression reuses it for every
        face it moves, framing for every identity."""
        rows = slice(None) if points is None else np.flatnonzero(np.isin(self._target, points))
        weight = self._weights(levels[:, self._unit[rows]], rows)  # (k, rules)
        # A rule that does not act adds 0 to its coordinate: bincount adds from 0, so leaving it
        # out changes no sum, and an expression's few acting rules are all that is computed.
        k_of, rule_of = np.nonzero(weight)
        acting = rule_of if points is None else rows[rule_of]
        w = weight[k_of, rule_of]
        a = 2 * self._span_a[acting] + self._span_axis[acting]
        b = 2 * self._span_b[acting] + self._span_axis[acting]
        k, size = len(levels), 2 * len(point_index())
        where = self._flat[acting] + size * k_of

        def displace(neutral: np.ndarray) -> np.ndarray:
            flat = neutral.reshape(-1)
            span = np.abs(flat.take(a) - flat.take(b))
            return np.bincount(where, weights=w * span, minlength=k * size).reshape(k, *neutral.shape)

        return displace

    def mover(self, levels: np.ndarray, coords: Sequence[int]) -> Callable[[np.ndarray], list[list[float]]]:
        """The movement of a few flat coordinates (2 * point + axis, distinct) for k fixed
        unit-intensity rows, as a function of the neutral face giving k lists of Python floats, one
        value per coordinate in `coords` order: what framing reads of each prototype.

        A handful of rules move them, so plain floats cost less than the array calls of `displacer`.
        The values are its values: each rule's product is the same, and a coordinate's products are
        added in rule order from 0, as its bincount adds them."""
        size, k = len(coords), len(levels)
        column = {c: i for i, c in enumerate(coords)}
        rows = np.flatnonzero(np.isin(self._flat, list(coords)))
        weight = self._weights(levels[:, self._unit[rows]], rows)  # (k, rules)
        k_of, rule_of = np.nonzero(weight)  # by row, then by rule: the order bincount adds in
        acting = rows[rule_of]
        where = [size * j + column[c] for j, c in zip(k_of.tolist(), self._flat[acting].tolist())]
        a = (2 * self._span_a[acting] + self._span_axis[acting]).tolist()
        b = (2 * self._span_b[acting] + self._span_axis[acting]).tolist()
        terms = tuple(zip(where, weight[k_of, rule_of].tolist(), a, b))
        read = sorted({*a, *b})
        read_at = np.array(read, dtype=np.intp)

        def move(neutral: np.ndarray) -> list[list[float]]:
            at = dict(zip(read, neutral.reshape(-1).take(read_at).tolist()))
            out = [0.0] * (k * size)
            for i, w, ia, ib in terms:
                out[i] += w * abs(at[ia] - at[ib])
            return [out[j * size:(j + 1) * size] for j in range(k)]

        return move

    def _weights(self, level: np.ndarray, rows: np.ndarray | slice) -> np.ndarray:
        """alpha (y flipped) times each rule's factor at its unit's level: envelope I, slide I - 1
        while I > 0, offset 1 while I > 0."""
        # A wrinkle that is absent has no position to slide from: slides act only while I > 0.
        factor = np.where(self._slide[rows], np.where(level > 0.0, level - 1.0, 0.0), level)
        if self._offset is not None:
            factor = np.where(self._offset[rows], level > 0.0, factor)
        return self._coef[rows] * factor

    def displacement(self, neutral: np.ndarray, vector: Mapping[int, float],
                     levels: np.ndarray | None = None) -> np.ndarray:
        level = (self.unit_intensities(vector) if levels is None else levels)[self._unit]
        span = np.abs(neutral[self._span_a, self._span_axis] - neutral[self._span_b, self._span_axis])
        # bincount adds each coordinate's movements in rule order from 0, as np.add.at does (the
        # same floating-point sums, so the same bytes), four times faster.
        weights = self._weights(level, slice(None)) * span
        return np.bincount(self._flat, weights=weights, minlength=neutral.size).reshape(neutral.shape)


@lru_cache(maxsize=1024)
def _acting_combinations(units: tuple[tuple[int, ...], ...], active: frozenset[int]) -> tuple[int, ...]:
    """Indices of the combination units present whose units all act, minus the superseded ones."""
    present = [i for i, u in enumerate(units) if len(u) > 1 and active.issuperset(u)]
    return tuple(i for i in present if not any(set(units[i]) < set(units[j]) for j in present))


def load_spans(path: Path = DATA_DIR / "spans.csv") -> dict[str, Span]:
    """Spans by name; a bilateral span (`brow_x`) expands to `brow_x_l` and `brow_x_r`."""
    points = set(landmark_model().names)
    spans: dict[str, Span] = {}

    def point(base: str, sfx: str, line: int) -> str:
        for name in (base + sfx, base):
            if name in points:
                return name
        raise RuleError(f"{path.name} row {line}: unknown point {base!r}")

    for line, row in read_rows(path, ("span", "sides", "a", "b", "axis", "description")):
        for sfx in ("_l", "_r") if row["sides"] == "both" else ("",):
            name = row["span"] + sfx
            spans[name] = Span(name, point(row["a"], sfx, line), point(row["b"], sfx, line),
                               row["axis"], row["description"])
    return spans


def compile_ruleset(meta: Mapping, rules: list[Rule], spans: Mapping[str, Span],
                    path_name: str = "rulesets.json") -> RuleSet:
    idx = point_index()
    units: list[tuple[int, ...]] = []
    for r in rules:
        if r.units not in units:
            units.append(r.units)
    ax = {"x": 0, "y": 1}
    return RuleSet(
        id=meta["id"], version=str(meta["version"]), label=meta["label"], prototypes=dict(meta["prototypes"]),
        rules=tuple(rules), units=tuple(units),
        _target=np.array([idx[r.target] for r in rules], dtype=np.intp),
        _axis=np.array([ax[r.axis] for r in rules], dtype=np.intp),
        _coef=np.array([r.alpha * (-1.0 if r.axis == "y" else 1.0) for r in rules]),
        _span_a=np.array([idx[spans[r.span].a] for r in rules], dtype=np.intp),
        _span_b=np.array([idx[spans[r.span].b] for r in rules], dtype=np.intp),
        _span_axis=np.array([ax[spans[r.span].axis] for r in rules], dtype=np.intp),
        _unit=np.array([units.index(r.units) for r in rules], dtype=np.intp),
        _flat=np.array([2 * idx[r.target] + ax[r.axis] for r in rules], dtype=np.intp),
        _slide=np.array([r.form == "slide" for r in rules], dtype=bool),
        _offset=(np.array([r.form == "offset" for r in rules], dtype=bool)
                 if any(r.form == "offset" for r in rules) else None),
        response=_response(meta, path_name),
        drawing=tuple(meta.get("drawing", ())),
    )


def _response(meta: Mapping, source: str) -> float:
    """a of the response curve f(I) = I + a I (1 - I), from the fraction shown at half intensity."""
    spec = meta.get("intensity_response")
    if spec is None:
        return 0.0
    at_50 = spec.get("at_50") if isinstance(spec, Mapping) else None
    if not isinstance(at_50, int | float) or not 0.5 <= at_50 <= 0.75 or not spec.get("note"):
        raise RuleError(f"{source}: rule set {meta['id']!r}: intensity_response needs at_50 between 0.5 and "
                        f"0.75 (the curve stays increasing) and a note saying why, got {spec!r}")
    return 4.0 * (float(at_50) - 0.5)


@dataclass(frozen=True)
class RuleSets:
    rulesets: dict[str, RuleSet]
    default: str
    spans: dict[str, Span]


def load_rulesets(path: Path = DATA_DIR / "rulesets.json") -> RuleSets:
    """Every rule set of the index: its own rules file, or a base rule set and its changes file."""
    doc = read_json(path)
    spans = load_spans()
    points = landmark_model().names
    known = load_action_unit_numbers()
    rules_of: dict[str, list[Rule]] = {}
    out = {}
    for meta in doc["rulesets"]:
        if "rules" in meta:
            rules = read_rules(path.parent / meta["rules"], points, spans, known)
        elif meta.get("base") in rules_of and "changes" in meta:
            changes = read_changes(path.parent / meta["changes"], points, spans, known)
            rules = apply_changes(rules_of[meta["base"]], meta["base"], changes, meta["id"])
        else:
            raise RuleError(f"{path.name}: rule set {meta.get('id')!r} needs either 'rules' or 'changes' "
                            "to a 'base' rule set defined above it")
        rules_of[meta["id"]] = rules
        out[meta["id"]] = compile_ruleset(meta, rules, spans, path.name)
    if doc["default"] not in out:
        raise RuleError(f"{path.name}: default rule set {doc['default']!r} is not defined")
    return RuleSets(out, doc["default"], spans)


@lru_cache(maxsize=1)
def rulesets() -> RuleSets:
    return load_rulesets()
