"""The relations that hold an expressed face together: their data, their resolution, their report."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from app.errors import DataError
from app.grammar.actions import load_spans
from app.grammar.expression import ExpressionSpec, express
from app.grammar.face_model import WRINKLE_HELPERS, face_model
from app.grammar.holding import Holding, _floor
from app.grammar.identity import build_identity
from app.grammar.norms import DATA_DIR
from app.grammar.relations import KINDS, RelationError, read_relations

SEEDS = (1, 7, 42)


def rules_only(face) -> np.ndarray:
    """Where the rules (and what follows them) put the points, before any relation acted."""
    n = face.identity.neutral
    return n + face_model().attachments.follow(face.ruleset.displacement(n, face.vector))


def moved_by_relations(face) -> np.ndarray:
    return np.abs(face.points - rules_only(face)).max(axis=1)


# --- the soft bound ----------------------------------------------------------------------------

@pytest.mark.parametrize(("low", "band"), [(0.0, 1.0), (2.5, 0.7), (-1.0, 3.0)])
def test_soft_bound_is_smooth_never_reached_and_leaves_clear_values_alone(low: float, band: float):
    d = np.linspace(low - 20.0, low + 3 * band, 4001)
    out = np.array([_floor(v, low, band) for v in d])
    clear = d >= low + band
    assert (out[clear] == d[clear]).all()  # untouched, to the bit
    assert (out > low).all() and (np.diff(out) >= 0).all()  # never reaches the bound, never reverses
    slope = np.diff(out) / np.diff(d)
    assert np.abs(np.diff(slope)).max() < 1e-2  # no kink: the slope meets 1 at the band's edge
    assert _floor(low - 1e6, low, band) == pytest.approx(low)


def test_a_relation_without_a_band_is_a_plain_bound():
    assert _floor(-3.0, 0.0, 0.0) == 0.0 and _floor(2.0, 0.0, 0.0) == 2.0


# --- the data ----------------------------------------------------------------------------------

def _rows() -> tuple[list[str], list[dict[str, str]]]:
    with open(DATA_DIR / "relations.csv", newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        return list(reader.fieldnames or []), list(reader)


def _read(path):
    curves = face_model().curves
    wrinkles = {p for c in curves.values() if c.kind == "wrinkle" for p in c.points} | WRINKLE_HELPERS
    features = {p for c in curves.values() if c.kind != "wrinkle" for p in c.points}
    return read_relations(path, load_spans(), features, wrinkles - features)


def _write(path, fields, rows) -> None:
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)


def _line(name: str, **match: str) -> int:
    _, rows = _rows()
    return next(i for i, r in enumerate(rows, start=2) if r["relation"] == name and
                all(r[k] == v for k, v in match.items()))


BROKEN = [
    ("unknown-kind", "lip-below-nose", {"kind": "apart"}, "kind must be one of order, between, limit"),
    ("bad-sides", "eye-open", {"sides": "left"}, "sides must be both or centre"),
    ("bad-axis", "eye-open", {"axis": "z"}, "axis must be x or y"),
    ("no-note", "eye-open", {"note": " "}, "a note saying why"),
    ("bad-gap", "eye-open", {"gap": "wide"}, "gap and soft must be numbers"),
    ("negative-soft", "eye-open", {"soft": "-0.1"}, "gap and soft must be numbers (soft >= 0)"),
    ("order-moves-nothing", "lip-below-nose", {"moves": "c"}, "an order relation moves a, b, both"),
    ("limit-without-span", "jaw-opening", {"of": ""}, "a limit relation names only a, moves a, and needs a span"),
    ("between-too-wide", "chin-round", {"gap": "0.45", "soft": "0.1"}, "must stay below half"),
    ("unknown-point", "eye-open", {"b": "pj"}, "unknown point(s) pj"),
    ("unknown-span", "jaw-opening", {"of": "jaw_z"}, "unknown span 'jaw_z'"),
    ("feature-reads-wrinkle", "lip-below-nose", {"a": "pb1_l"}, "may not read wrinkle points"),
    ("feature-reads-wrinkle-helper", "lip-below-nose", {"a": "pisw_l"}, "may not read wrinkle points"),
    ("feature-moves-wrinkle-helper", "brow-apart-from-nose", {"follow": "pisw:1"}, "either wrinkle points or feature"),
    ("moves-both-kinds", "crow-lines-apart", {"moves": "both", "a": "ex"}, "either wrinkle points or feature"),
    ("follow-without-points", "lip-below-nose", {"moves": "follow"}, "moves=follow needs points in 'follow'"),
    ("bad-follow", "chin-below-lips", {"follow": "pg_l:most"}, "follow must list point:weight"),
    ("two-lines", "eye-open", {"a": "ps en", "b": "pi ex"}, "only one of a and b may be a line"),
    ("line-in-a-between", "chin-round", {"a": "go zy"}, "a line (several points in a or b) belongs to"),
    ("line-without-span", "eye-open", {"a": "ps en", "moves": "b"}, "with a span in 'of'"),
    ("line-moving-both", "eye-open", {"a": "ps en", "of": "eye_y"}, "that moves a, b or its followers"),
    ("unknown-line-point", "eye-open", {"a": "ps pj", "moves": "b", "of": "eye_y"}, "unknown point(s) pj"),
]


@pytest.mark.parametrize(("relation", "change", "message"), [b[1:] for b in BROKEN], ids=[b[0] for b in BROKEN])
def test_a_broken_relation_is_reported_with_its_file_and_row(tmp_path, relation: str, change: dict, message: str):
    fields, rows = _rows()
    line = _line(relation)
    rows[line - 2].update(change)
    path = tmp_path / "relations.csv"
    _write(path, fields, rows)
    with pytest.raises(RelationError) as err:
        _read(path)
    assert f"relations.csv row {line}: " in str(err.value) and message in str(err.value)


def test_a_repeated_relation_is_reported(tmp_path):
    fields, rows = _rows()
    rows.append(dict(rows[0]))
    path = tmp_path / "relations.csv"
    _write(path, fields, rows)
    with pytest.raises(RelationError, match=rf"relations.csv row {len(rows) + 1}: repeats the relation of "
                                            r"relations.csv row 2"):
        _read(path)


def test_a_missing_column_stops_the_load(tmp_path):
    fields, rows = _rows()
    path = tmp_path / "relations.csv"
    _write(path, [f for f in fields if f != "gap"], [{k: v for k, v in r.items() if k != "gap"} for r in rows])
    with pytest.raises(DataError, match=r"relations.csv: missing column\(s\) gap"):
        _read(path)


def test_every_shipped_relation_says_why_and_joins_the_grammar():
    relations = face_model().holding.relations
    assert {r.kind for r in relations} == set(KINDS)
    grammar = {r.name: r for r in face_model().grammar.relations}
    for r in relations:
        assert r.note and math.isfinite(r.gap) and r.soft >= 0, r.where
        g = grammar[r.grammar_name]
        assert g.kind == r.kind and g.params["relation"] == r.name and g.params["source"] == r.where
        assert set(g.nodes) == {f"pt:{p}" for p in r.nodes()}


def test_a_bilateral_relation_mirrors_the_x_axis():
    """x is measured outward: the right side's relation has the opposite sign."""
    apart = [r for r in face_model().holding.relations if r.name == "brow-apart-from-nose"]
    assert {(r.b, r.sign) for r in apart} == {("p1_l", 1.0), ("p1_r", -1.0)}


# --- resolution --------------------------------------------------------------------------------

@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rs_id", ["paper", "refined"])
def test_a_neutral_face_needs_no_relation(seed: int, rs_id: str):
    face = express(build_identity(seed), ExpressionSpec("neutral", ruleset=rs_id))
    assert face.relations_acted == {}
    np.testing.assert_array_equal(face.points, face.identity.neutral)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_upper_lip_stops_below_the_nose(seed: int):
    """The paper's AU26 raises the upper lip a mouth height, through the nose base (the report's surprise)."""
    ident = build_identity(seed)
    face = express(ident, ExpressionSpec("surprise", ruleset="paper"))
    raised = rules_only(face)[ident.names.index("ls"), 1]
    sn = ident.point("sn")[1]
    philtrum = ident.point("ls")[1] - sn
    assert raised < sn  # where the rules put it: above the nose base
    assert face.point("ls")[1] > sn + 0.3 * philtrum
    assert face.relations_acted["lip-below-nose"] == pytest.approx(face.point("ls")[1] - raised)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_jaw_opens_only_so_far_and_the_chin_goes_with_the_lip(seed: int):
    ident = build_identity(seed)
    face = express(ident, ExpressionSpec(aus={16: 1.0, 27: 1.0}, ruleset="paper"))
    mouth = ident.point("li")[1] - ident.point("ls")[1]
    drop = face.point("li")[1] - ident.point("li")[1]
    assert drop < 2.2 * mouth  # the paper's rules drop it 3.2 mouth heights
    chin = ident.point("gn")[1] - ident.point("li")[1]
    assert face.point("gn")[1] - face.point("li")[1] > 0.35 * chin
    gn_push = face.point("gn")[1] - ident.point("gn")[1]
    pg_push = face.point("pg_l")[1] - ident.point("pg_l")[1]
    assert gn_push > 5.0 and pg_push == pytest.approx(0.9 * gn_push, rel=0.1)  # beside the chin, with it
    assert {"jaw-opening", "chin-below-lips"} <= set(face.relations_acted)


@pytest.mark.parametrize("seed", SEEDS)
def test_pupils_stay_whole_while_the_opening_allows(seed: int):
    """Refined anger tenses the lids (AU7) while the upper lid rises (AU5): the iris moves up to stay whole."""
    ident = build_identity(seed)
    face = express(ident, ExpressionSpec("anger"))
    r = ident.measurements["pupil_radius"]
    for side in ("_l", "_r"):
        upper, lower, centre = (face.point(p + side)[1] for p in ("ps", "pi", "pupil"))
        assert lower - upper > 2 * r
        assert centre - upper >= r * 0.99 and lower - centre >= r * 0.99


@pytest.mark.parametrize("seed", SEEDS)
def test_the_eye_never_shuts(seed: int):
    ident = build_identity(seed)
    face = express(ident, ExpressionSpec(aus={4: 1.0, 6: 1.0, 7: 1.0, 9: 1.0}, ruleset="paper"))
    for side in ("_l", "_r"):
        opening = ident.point("pi" + side)[1] - ident.point("ps" + side)[1]
        assert face.point("pi" + side)[1] - face.point("ps" + side)[1] > 0.35 * opening


def test_a_wrinkle_relation_acts_only_while_its_wrinkles_are_drawn():
    """The glabella lines give way to the nose-root lines only when both show (AU4 and AU9)."""
    ident = build_identity(7)
    only4 = express(ident, ExpressionSpec(aus={4: 1.0}, ruleset="paper"))
    both = express(ident, ExpressionSpec(aus={4: 1.0, 9: 1.0}, ruleset="paper"))
    assert "glabella-above-nose-root" not in only4.relations_acted
    assert both.relations_acted["glabella-above-nose-root"] > 1.0


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize(("spec", "relation"), [
    (ExpressionSpec("surprise", ruleset="paper"), "lip-below-nose"),
    (ExpressionSpec("anger", ruleset="paper"), "pupil-in-opening"),
    (ExpressionSpec(aus={16: 1.0, 27: 1.0}, ruleset="paper"), "chin-below-lips"),
    (ExpressionSpec(aus={27: 1.0}), "chin-round"),
], ids=["lip-below-nose", "pupil-in-opening", "chin-below-lips", "chin-round"])
def test_the_report_names_each_relation_that_acted_and_how_far_it_moved(seed, spec, relation):
    """relations_acted: relation -> its largest movement (mm); every point moved lies within the report's
    largest value (a point moved by several relations, or following one, may add up)."""
    face = express(build_identity(seed), spec)
    assert face.relations_acted[relation] > 0.01
    assert all(v > 0 for v in face.relations_acted.values())
    moved = moved_by_relations(face)
    assert moved.max() > 0
    assert moved.max() <= sum(face.relations_acted.values()) * 1.5 + 1e-9


# --- a line at one end of an order relation ------------------------------------------------------

def _holding(tmp_path, *rows: dict) -> Holding:
    """A Holding of only these rows (relations.csv's columns; unnamed columns empty)."""
    fields, _ = _rows()
    path = tmp_path / "relations.csv"
    _write(path, fields, [{**{f: "" for f in fields}, "note": "a test", **row} for row in rows])
    curves = face_model().curves
    return Holding(_read(path), {p for c in curves.values() for p in c.points})


def _hold(holding: Holding, ident, moves: dict[str, tuple[float, float]]) -> tuple[np.ndarray, dict]:
    delta = np.zeros_like(ident.neutral)
    for name, d in moves.items():
        delta[ident.names.index(name)] = d
    return holding.hold(ident.neutral, delta, list(face_model().curves.values()), lambda d: d)


def _line_at(points: np.ndarray, ident, line: list[str], u: float, axis: int) -> float:
    """The line's coordinate on `axis` where the other coordinate is u (straight pieces)."""
    pts = np.array([points[ident.names.index(n)] for n in line])
    order = np.argsort(pts[:, 1 - axis])
    return float(np.interp(u, pts[order, 1 - axis], pts[order, axis]))


CORNER = {"relation": "corner-above-jaw", "kind": "order", "sides": "both", "a": "ch", "b": "go pg",
          "moves": "a", "axis": "y", "gap": "0.1", "soft": "0.1", "of": "lip_y"}


@pytest.mark.parametrize("seed", SEEDS)
def test_a_point_is_kept_to_its_side_of_a_line_wherever_along_it_it_lies(tmp_path, seed: int):
    """The corner dropped through the jaw's line (go to pg) comes back above it, read at its own x."""
    ident = build_identity(seed)
    holding = _holding(tmp_path, CORNER)
    s = ident.point("li")[1] - ident.point("ls")[1]
    for drop, out in ((2.2, 6.0), (2.6, 0.0), (3.0, -4.0)):
        points, acted = _hold(holding, ident, {"ch_l": (out, drop * s), "ch_r": (-out, drop * s)})
        for side in ("_l", "_r"):
            x, y = points[ident.names.index("ch" + side)]
            jaw = _line_at(points, ident, ["go" + side, "pg" + side], x, 1)
            assert jaw - y > 0.1 * s  # above the line by its bound, never reaching it
        assert acted["corner-above-jaw"] > 0
    points, acted = _hold(holding, ident, {"ch_l": (0.0, 0.2 * s)})
    k = ident.names.index("ch_l")
    assert acted == {} and points[k, 1] == ident.neutral[k, 1] + 0.2 * s  # clear: left exactly as the rules put it


@pytest.mark.parametrize("seed", SEEDS)
def test_a_line_gives_way_where_it_is_read_its_two_points_by_their_shares(tmp_path, seed: int):
    """The nasolabial line pushed into the nostril wing: the two line points either side of al's height
    move outward, each in proportion to its share of the place read, and the line clears al there."""
    ident = build_identity(seed)
    holding = _holding(tmp_path, {"relation": "line-beside-wing", "kind": "order", "sides": "both", "a": "al",
                                  "b": "pb1 pb2 pb3", "moves": "b", "axis": "x", "gap": "0.3", "soft": "0.1",
                                  "of": "nose_x"})
    s = ident.point("mf_l")[0]
    pushed = {f"pb{k}_l": (-6.0, 0.0) for k in (1, 2, 3)}
    points, acted = _hold(holding, ident, pushed)
    al = ident.point("al_l")
    line = ["pb1_l", "pb2_l", "pb3_l"]
    assert _line_at(points, ident, line, al[1], 0) - al[0] > 0.3 * s
    ys = [ident.point(n)[1] for n in line]
    i = int(np.searchsorted(ys, al[1])) - 1
    t = (al[1] - ys[i]) / (ys[i + 1] - ys[i])
    moved = [points[ident.names.index(n), 0] - (ident.point(n)[0] - 6.0) for n in line]
    assert moved[i] > 0 and moved[i + 1] > 0 and moved[i] * t == pytest.approx(moved[i + 1] * (1 - t))
    assert [m for k, m in enumerate(moved) if k not in (i, i + 1)] == [0.0]
    assert acted["line-beside-wing"] == pytest.approx(max(moved))  # the largest movement it made
    # The right side mirrors: outward is toward negative x.
    mirrored, _ = _hold(holding, ident, {f"pb{k}_r": (6.0, 0.0) for k in (1, 2, 3)})
    al_r = ident.point("al_r")
    assert al_r[0] - _line_at(mirrored, ident, ["pb1_r", "pb2_r", "pb3_r"], al_r[1], 0) > 0.3 * s


def test_at_its_end_a_line_reads_that_point_exactly_and_beyond_it_lets_go(tmp_path):
    """A side line's top right below the root line's end: the line relation is the relation with that end
    point, to the bit. Moved outward past the end, the line recedes at 45 degrees: it lets go gradually."""
    ident = build_identity(7)
    row = {"relation": "side-below-root", "kind": "order", "sides": "centre", "b": "pn1_l", "moves": "b",
           "axis": "y", "gap": "0.07", "soft": "0.05", "of": "root_y", "follow": "pn2_l:1 pn3_l:1"}
    with_line = _holding(tmp_path, {**row, "a": "psn3_b psn2_b psn1_b"})
    with_end = _holding(tmp_path, {**row, "a": "psn1_b"})
    root, start = ident.point("psn1_b"), ident.point("pn1_l")

    def at(dx: float, holding: Holding) -> tuple[np.ndarray, dict]:
        return _hold(holding, ident, {p: (root[0] + dx - start[0], root[1] - start[1]) for p in ("pn1_l", "pn2_l", "pn3_l")})

    a, acted_a = at(0.0, with_line)
    b, acted_b = at(0.0, with_end)
    np.testing.assert_array_equal(a, b)
    assert acted_a == acted_b and acted_a["side-below-root"] > 0
    pushed = [at(dx, with_line)[1].get("side-below-root", 0.0) for dx in np.linspace(0.0, 3.0, 61)]
    assert pushed[0] > 0 and pushed[-1] == 0.0 and (np.diff(pushed) <= 1e-12).all()
    assert np.abs(np.diff(pushed)).max() < 0.1  # gradually


def test_a_point_sliding_along_a_line_is_held_continuously_across_its_vertices(tmp_path):
    """The root line bends at its middle point: a point held below it, slid across, never jumps."""
    ident = build_identity(1)
    holding = _holding(tmp_path, {"relation": "below-root", "kind": "order", "sides": "centre",
                                  "a": "psn3_b psn2_b psn1_b", "b": "pn1_l", "moves": "b", "axis": "y",
                                  "gap": "0.1", "soft": "0.1", "of": "root_y"})
    start, top = ident.point("pn1_l"), ident.point("psn1_b")
    xs = np.linspace(-1.5 * top[0], 1.5 * top[0], 601)
    ys = []
    for x in xs:
        points, _ = _hold(holding, ident, {"pn1_l": (x - start[0], top[1] - start[1])})
        ys.append(points[ident.names.index("pn1_l"), 1])
        if abs(x) <= top[0]:  # along the line (beyond it, it lets go)
            below = _line_at(points, ident, ["psn3_b", "psn2_b", "psn1_b"], x, 1)
            assert ys[-1] - below > 0.1 * (ident.point("se")[1] - ident.point("n")[1])
    steps = np.abs(np.diff(ys))
    assert steps.max() < 4 * np.median(steps) + 1e-6  # the line's slope changes at a vertex; nothing jumps
