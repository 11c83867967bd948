"""Action-unit rules (paper Table 3.14) checked against what each unit looks like (paper Table 2.1).

Face space: mm, origin at the vertex, x to the image's right, y DOWN, so "up" is a negative dy.
The subject's left (`_l`) is drawn on the image's right (x > 0): "outward" is +dx for `_l` and
-dx for `_r`. Rule files keep Table 3.14's own convention (y up); the loader flips y once.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from app.grammar.actions import RuleSet, rulesets
from app.grammar.expression import ruleset
from app.grammar.identity import Identity, build_identity
from app.grammar.landmarks import landmark_model
from tests.conftest import NAW_PROFILES, RULESETS, SEEDS

POPULATIONS = NAW_PROFILES
IDENTITIES = [(seed, pop) for pop in POPULATIONS for seed in SEEDS]
IDENTITY_IDS = [f"{pop.rsplit('-', 1)[1]}-{seed}" for seed, pop in IDENTITIES]
MIN_MOVE = 0.01  # mm: a movement smaller than this does not count as "moves"


@pytest.fixture(scope="module", params=IDENTITIES, ids=IDENTITY_IDS)
def identity(request) -> Identity:
    return build_identity(*request.param)


def all_identities() -> list[Identity]:
    return [build_identity(seed, pop) for seed, pop in IDENTITIES]


def idx(name: str) -> int:
    return landmark_model().names.index(name)


def sides(base: str) -> list[str]:
    names = landmark_model().names
    return [f"{base}_l", f"{base}_r"] if f"{base}_l" in names else [base]


def _sided(name: str, names: tuple[str, ...]) -> bool:
    return name[-2:] in ("_l", "_r") and name[:-2] + {"_l": "_r", "_r": "_l"}[name[-2:]] in names


def mirror_index() -> np.ndarray:
    """For every point, the index of its mirror image (x -> -x) on a neutral face."""
    names = landmark_model().names
    neutral = build_identity(1, POPULATIONS[0]).neutral
    out = np.empty(len(names), dtype=np.intp)
    for i, n in enumerate(names):
        if _sided(n, names):  # p1_l <-> p1_r (sti is the lower stomion, not a side)
            out[i] = names.index(n[:-2] + {"_l": "_r", "_r": "_l"}[n[-2:]])
        elif abs(neutral[i, 0]) < 1e-9:  # on the midline: sn, ls, gn, pt3_c ...
            out[i] = i
        else:  # centre-named points off the midline: the forehead line's pt1_c mirrors pt5_c ...
            target = neutral[i] * (-1.0, 1.0)
            cands = [j for j, m in enumerate(names) if not _sided(m, names)
                     and np.allclose(neutral[j], target, atol=1e-9)]
            assert len(cands) == 1, n
            out[i] = cands[0]
    return out


def rows_displacement(rs: RuleSet, neutral: np.ndarray, unit: tuple[int, ...], level: float) -> np.ndarray:
    """Table 3.14 applied by hand for one rule unit: PE = PN + alpha * f(I) * |span| (y flipped);
    wrinkle slides PE = PN + alpha * (f(I) - 1) * |span| and offsets PE = PN + alpha * |span|, only
    while I > 0. f is the rule set's intensity response: I + a I (1 - I) (the paper's: f(I) = I)."""
    spans = rulesets().spans
    out = np.zeros_like(neutral)
    ax = {"x": 0, "y": 1}
    shown = level + rs.response * level * (1.0 - level)
    for r in rs.rules:
        if r.units != unit:
            continue
        sp = spans[r.span]
        span = abs(neutral[idx(sp.a), ax[sp.axis]] - neutral[idx(sp.b), ax[sp.axis]])
        factor = {"slide": shown - 1.0 if level > 0 else 0.0, "offset": 1.0 if level > 0 else 0.0}.get(r.form, shown)
        out[idx(r.target), ax[r.axis]] += r.alpha * (-1.0 if r.axis == "y" else 1.0) * factor * span
    return out


def units_of(rs_id: str) -> list[tuple[int, ...]]:
    return list(ruleset(rs_id).units)


def unit_id(unit: tuple[int, ...]) -> str:
    return "AU" + "+".join(map(str, unit))


# --- direction of every moved point (Table 2.1) ------------------------------------------------

Check = Callable[[np.ndarray, np.ndarray], str | None]  # (neutral, expressed) -> failure or None


def point_moves(base: str, how: str) -> Check:
    def check(n: np.ndarray, e: np.ndarray) -> str | None:
        bad = []
        for name in sides(base):
            dx, dy = e[idx(name)] - n[idx(name)]
            out = dx if not name.endswith("_r") else -dx
            ok = {"up": dy < -MIN_MOVE, "down": dy > MIN_MOVE, "out": out > MIN_MOVE, "in": out < -MIN_MOVE,
                  "still": abs(dx) < 1e-12 and abs(dy) < 1e-12}[how]
            if not ok:
                bad.append(f"{name} should move {how}, moved ({dx:+.3f}, {dy:+.3f}) mm")
        return "; ".join(bad) or None
    check.__doc__ = f"{base} {how}"
    return check


def distance_changes(what: str, a: str, b: str, axis: int, how: str) -> Check:
    """The distance b - a along one axis (per side for bilateral points) grows or shrinks."""
    def check(n: np.ndarray, e: np.ndarray) -> str | None:
        bad = []
        pairs = zip(sides(a), sides(b)) if len(sides(a)) == len(sides(b)) else [(x, y) for x in sides(a) for y in sides(b)]
        for pa, pb in pairs:
            before = n[idx(pb), axis] - n[idx(pa), axis]
            after = e[idx(pb), axis] - e[idx(pa), axis]
            if not (after > before + MIN_MOVE if how == "grows" else after < before - MIN_MOVE):
                bad.append(f"{what} ({pa}..{pb}) should be {how}: {before:.3f} -> {after:.3f} mm")
        return "; ".join(bad) or None
    return check


EYE_WIDENS = distance_changes("the eye opening", "ps", "pi", 1, "grows")
EYE_NARROWS = distance_changes("the eye opening", "ps", "pi", 1, "shrinks")
MOUTH_WIDENS = distance_changes("the mouth's width", "ch_r", "ch_l", 0, "grows")
LIPS_THIN = distance_changes("the red of the lips", "ls", "li", 1, "shrinks")
LIPS_PART = distance_changes("the gap between the lips", "sts", "sti", 1, "grows")

# unit: (FACS name, checks for both rule sets, extra checks per rule set)
DIRECTIONS: dict[int, tuple[str, list[Check], dict[str, list[Check]]]] = {
    1: ("Inner Brow Raiser", [point_moves("p1", "up"), point_moves("pas1", "up")], {}),
    2: ("Outer Brow Raiser", [point_moves("pas2", "up"), point_moves("p2", "up"), point_moves("ps", "up")], {}),
    4: ("Brow Lowerer", [point_moves("p1", "down"), point_moves("p1", "in"), point_moves("ps", "down"),
                         EYE_NARROWS], {}),
    5: ("Upper Lid Raiser", [point_moves("ps", "up"), EYE_WIDENS], {}),
    6: ("Cheek Raiser", [point_moves("pi", "up"), point_moves("or", "up"), EYE_NARROWS], {}),
    7: ("Lid Tightener", [point_moves("pi", "up"), EYE_NARROWS], {}),
    9: ("Nose Wrinkler", [point_moves("al", "up"), point_moves("ac", "up"), point_moves("ac", "out"),
                          point_moves("ls", "up")],
        {"refined": [point_moves("p1", "down"), EYE_NARROWS]}),
    10: ("Upper Lip Raiser", [point_moves("ls", "up"), point_moves("sts", "up"), point_moves("al", "up")], {}),
    12: ("Lip Corner Puller", [point_moves("ch", "up"), point_moves("ch", "out"), MOUTH_WIDENS], {}),
    15: ("Lip Corner Depressor", [point_moves("ch", "down")], {}),
    16: ("Lower Lip Depressor", [point_moves("li", "down"), point_moves("sti", "down")], {}),
    20: ("Lip Stretcher", [point_moves("ch", "out"), MOUTH_WIDENS, point_moves("ls", "down"),
                           point_moves("li", "up"), LIPS_THIN], {}),
    23: ("Lip Tightener", [point_moves("ls", "down"), point_moves("li", "up"), LIPS_THIN], {}),
    24: ("Lip Pressor", [point_moves("ls", "down"), point_moves("li", "up"), LIPS_THIN], {}),
    25: ("Lips Part", [point_moves("sts", "up"), point_moves("sti", "down"), LIPS_PART], {}),
    26: ("Jaw Drop", [point_moves("li", "down"), point_moves("sti", "down"), LIPS_PART],
         {"refined": [point_moves("gn", "down"), point_moves("pg", "down")],
          "paper": [point_moves("gn", "still")]}),  # Table 3.14 has no chin row
    27: ("Mouth Stretch", [point_moves("li", "down"), point_moves("sti", "down"), LIPS_PART],
         {"refined": [point_moves("gn", "down")]}),
}
REFINED_ONLY = {10, 24}


def direction_cases():
    for rs in RULESETS:
        for au, (name, _, _) in DIRECTIONS.items():
            if rs == "paper" and au in REFINED_ONLY:
                continue
            yield pytest.param(rs, au, id=f"{rs}-AU{au}-{name.lower().replace(' ', '-')}")


def test_every_rule_unit_has_a_direction_check():
    for rs in RULESETS:
        singles = {u[0] for u in units_of(rs) if len(u) == 1}
        assert singles == set(DIRECTIONS) - (REFINED_ONLY if rs == "paper" else set())


@pytest.mark.parametrize(("rs_id", "au"), list(direction_cases()))
def test_unit_moves_points_as_facs_describes(rs_id: str, au: int):
    """Each unit at full intensity moves its points the way Table 2.1 describes, on every face."""
    _, common, extra = DIRECTIONS[au]
    rs = ruleset(rs_id)
    failures = []
    for ident in all_identities():
        neutral = ident.neutral
        expressed = neutral + rs.displacement(neutral, {au: 1.0})
        for check in common + extra.get(rs_id, []):
            problem = check(neutral, expressed)
            if problem:
                failures.append(f"seed {ident.seed} {ident.sex}: {problem}")
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize("rs_id", RULESETS)
def test_mouth_stretch_drops_the_lower_lip_farther_than_jaw_drop(rs_id: str, identity: Identity):
    """AU27 pulls the jaw far down: its lower lip goes lower than AU26's."""
    rs, n = ruleset(rs_id), identity.neutral
    for point in ("li", "sti"):
        d26 = rs.displacement(n, {26: 1.0})[idx(point), 1]
        d27 = rs.displacement(n, {27: 1.0})[idx(point), 1]
        assert d27 > d26 + 1.0


# --- symmetry and locality ---------------------------------------------------------------------

@pytest.mark.parametrize(("rs_id", "unit"), [pytest.param(rs, u, id=f"{rs}-{unit_id(u)}")
                                             for rs in RULESETS for u in units_of(rs)])
@pytest.mark.parametrize("level", [1.0, 0.5])
def test_unit_moves_both_sides_symmetrically(rs_id: str, unit: tuple[int, ...], level: float):
    """Every unit (and combination) moves the subject's left and right as mirror images."""
    rs, mirror = ruleset(rs_id), mirror_index()
    for ident in all_identities():
        d = rs.displacement(ident.neutral, {a: level for a in unit})
        assert np.abs(d).max() > MIN_MOVE
        np.testing.assert_allclose(d[mirror, 0], -d[:, 0], atol=1e-9)
        np.testing.assert_allclose(d[mirror, 1], d[:, 1], atol=1e-9)


PARTS = {
    "brow": {"p1", "p2", "pas1", "pas2", "os"},
    "forehead": {f"pt{k}" for k in range(1, 6)},
    "between the brows": {"pis1", "pis2", "pis3", "pisw"},
    "eye": {"ps", "pi", "or"},
    "crow's feet": {f"po{k}" for k in range(1, 10)},
    "nose": {"al", "ac"},
    "mouth": {"ch", "ls", "li", "sts", "sti", "lsq"},
    "jaw": {"gn", "pg", "go"},
}
ALLOWED_PARTS = {
    (1,): {"brow", "forehead"},
    (2,): {"brow", "forehead", "eye"},  # AU2 stretches the upper lid
    (4,): {"brow", "eye", "between the brows"},  # refined: AU4's vertical furrows
    (1, 2): {"brow", "forehead"},  # refined: with AU2 the forehead lines run full width again
    (1, 4): {"brow"},
    (1, 2, 4): {"brow", "eye"},
    (5,): {"eye"},
    (6,): {"eye", "crow's feet"},
    (7,): {"eye"},
    (9,): {"nose", "mouth", "brow", "eye"},  # Table 2.1: lowers the medial brow, narrows the eye
    (10,): {"mouth", "nose"},
    (12,): {"mouth"},
    (15,): {"mouth"},
    (16,): {"mouth"},
    (20,): {"mouth"},
    (23,): {"mouth"},
    (24,): {"mouth"},
    (25,): {"mouth"},
    (26,): {"mouth", "jaw"},
    (27,): {"mouth", "jaw"},
}


def part_of(point: str) -> str:
    for base in (point, point[:-2]):
        for part, bases in PARTS.items():
            if base in bases:
                return part
    raise AssertionError(f"{point} belongs to no known part")


@pytest.mark.parametrize(("rs_id", "unit"), [pytest.param(rs, u, id=f"{rs}-{unit_id(u)}")
                                             for rs in RULESETS for u in units_of(rs)])
def test_unit_touches_only_its_own_face_parts(rs_id: str, unit: tuple[int, ...]):
    """A unit's rules move only the parts Table 2.1 names for it (AU12 moves no brow point...)."""
    rs = ruleset(rs_id)
    touched = {part_of(r.target) for r in rs.rules if r.units == unit}
    assert touched <= ALLOWED_PARTS[unit]
    if len(unit) == 1:
        n = build_identity(1, POPULATIONS[0]).neutral
        moved = np.flatnonzero(np.abs(rs.displacement(n, {unit[0]: 1.0})).max(axis=1) > 0)
        assert {part_of(landmark_model().names[i]) for i in moved} <= ALLOWED_PARTS[unit]


# --- combinations 1+2, 1+4, 1+2+4 --------------------------------------------------------------

@pytest.mark.parametrize("rs_id", RULESETS)
def test_single_unit_is_exactly_its_own_rows(rs_id: str, identity: Identity):
    """With AU1 alone no combination acts: the displacement is the sum of AU1's own rows."""
    rs, n = ruleset(rs_id), identity.neutral
    for au in (1, 2, 4):
        np.testing.assert_allclose(rs.displacement(n, {au: 1.0}), rows_displacement(rs, n, (au,), 1.0),
                                   atol=1e-12)
        assert rs.applied_units({au: 1.0}) == [str(au)]


@pytest.mark.parametrize("rs_id", RULESETS)
@pytest.mark.parametrize("combo", [(1, 2), (1, 4)], ids=unit_id)
def test_pair_combination_adds_exactly_its_rows(rs_id: str, combo: tuple[int, int], identity: Identity):
    """With both units acting, the result differs from the two units alone by exactly the combination's rows."""
    rs, n = ruleset(rs_id), identity.neutral
    a, b = combo
    together = rs.displacement(n, {a: 1.0, b: 1.0})
    apart = rs.displacement(n, {a: 1.0}) + rs.displacement(n, {b: 1.0})
    extra = rows_displacement(rs, n, combo, 1.0)
    assert np.abs(extra).max() > MIN_MOVE
    np.testing.assert_allclose(together - apart, extra, atol=1e-12)
    assert "+".join(map(str, combo)) in rs.applied_units({a: 1.0, b: 1.0})


@pytest.mark.parametrize("rs_id", RULESETS)
def test_only_the_most_specific_combination_acts(rs_id: str, identity: Identity):
    """With 1, 2 and 4 acting, 1+2+4 replaces 1+2 and 1+4 (Table 3.14's correction for fear's brows)."""
    rs, n = ruleset(rs_id), identity.neutral
    vector = {1: 1.0, 2: 1.0, 4: 1.0}
    expected = sum(rows_displacement(rs, n, u, 1.0) for u in [(1,), (2,), (4,), (1, 2, 4)])
    np.testing.assert_allclose(rs.displacement(n, vector), expected, atol=1e-12)
    applied = rs.applied_units(vector)
    assert "1+2+4" in applied and "1+2" not in applied and "1+4" not in applied


@pytest.mark.parametrize("rs_id", RULESETS)
def test_no_combination_without_all_its_units(rs_id: str, identity: Identity):
    """2+4 has no rows of its own, and a unit at intensity 0 does not complete a combination."""
    rs, n = ruleset(rs_id), identity.neutral
    np.testing.assert_allclose(rs.displacement(n, {2: 1.0, 4: 1.0}),
                               rs.displacement(n, {2: 1.0}) + rs.displacement(n, {4: 1.0}), atol=1e-12)
    np.testing.assert_array_equal(rs.displacement(n, {1: 1.0, 2: 0.0}), rs.displacement(n, {1: 1.0}))
    assert rs.applied_units({1: 1.0, 2: 0.0, 4: 0.0}) == ["1"]


@pytest.mark.parametrize("rs_id", RULESETS)
@pytest.mark.parametrize(("vector", "combo", "level"), [
    ({1: 0.8, 2: 0.3}, (1, 2), 0.3),
    ({1: 0.25, 4: 0.9}, (1, 4), 0.25),
    ({1: 0.6, 2: 0.9, 4: 0.4}, (1, 2, 4), 0.4),
], ids=["1+2", "1+4", "1+2+4"])
def test_combination_acts_at_its_weakest_units_intensity(rs_id, vector, combo, level, identity: Identity):
    rs, n = ruleset(rs_id), identity.neutral
    singles = sum(rs.displacement(n, {au: v}) for au, v in vector.items())
    np.testing.assert_allclose(rs.displacement(n, vector) - singles, rows_displacement(rs, n, combo, level),
                               atol=1e-12)


# --- intensity ---------------------------------------------------------------------------------

@pytest.mark.parametrize("rs_id", RULESETS)
def test_intensity_zero_moves_nothing(rs_id: str, identity: Identity):
    """I = 0 is exactly the neutral face, for every unit alone and all of them together."""
    rs, n = ruleset(rs_id), identity.neutral
    singles = sorted({u[0] for u in rs.units if len(u) == 1})
    for au in singles:
        assert not rs.displacement(n, {au: 0.0}).any(), au
    assert not rs.displacement(n, {au: 0.0 for au in singles}).any()
    assert not rs.displacement(n, {}).any()
    assert rs.applied_units({au: 0.0 for au in singles}) == []


def slide_targets(rs: RuleSet, unit: tuple[int, ...]) -> set[int]:
    return {idx(r.target) for r in rs.rules if r.units == unit and r.form == "slide"}


@pytest.mark.parametrize(("rs_id", "unit"), [pytest.param(rs, u, id=f"{rs}-{unit_id(u)}")
                                             for rs in RULESETS for u in units_of(rs)])
def test_feature_points_move_with_the_intensity_response_and_monotonically(rs_id: str, unit: tuple[int, ...]):
    """Equation 3.2: PE = PN + alpha * f(I) * |span|: the paper's f(I) = I (half the intensity moves a
    feature point half as far), the refined set's f(0.5) = 0.7 (rulesets.json)."""
    rs = ruleset(rs_id)
    n = build_identity(7, POPULATIONS[1]).neutral
    feature = np.ones(len(n), dtype=bool)
    feature[[idx(r.target) for r in rs.rules if r.form in ("slide", "offset")]] = False
    full = rs.displacement(n, {a: 1.0 for a in unit})[feature]
    previous = np.zeros_like(full)
    for level in (0.1, 0.25, 0.5, 0.75, 1.0):
        d = rs.displacement(n, {a: level for a in unit})[feature]
        np.testing.assert_allclose(d, rs.shown(level) * full, rtol=1e-12, atol=1e-12)
        grew = np.linalg.norm(d, axis=1) - np.linalg.norm(previous, axis=1)
        moved = np.linalg.norm(full, axis=1) > 0
        assert (grew[moved] > 0).all()
        previous = d


SLIDING_UNITS = [pytest.param(rs, au, id=f"{rs}-AU{au}") for rs in RULESETS for au in (1, 2, 6)]


@pytest.mark.parametrize(("rs_id", "au"), SLIDING_UNITS)
def test_wrinkles_slide_into_place_as_intensity_rises(rs_id: str, au: int, identity: Identity):
    """Table 3.14's wrinkle rows PE = PN + (I - 1) * |span|: a wrinkle starts one span away and reaches
    its place at full intensity; the slide shrinks as I rises (the exception to monotonic growth)."""
    rs, n = ruleset(rs_id), identity.neutral
    ax = {"x": 0, "y": 1}
    # The coordinates only slides move (the refined AU1 also shortens its forehead lines).
    slid = {(idx(r.target), ax[r.axis]) for r in rs.rules if r.units == (au,) and r.form == "slide"}
    other = {(idx(r.target), ax[r.axis]) for r in rs.rules if r.units == (au,) and r.form != "slide"}
    rows, cols = map(list, zip(*sorted(slid - other)))
    near_zero = rs.displacement(n, {au: 1e-9})[rows, cols]
    assert np.abs(near_zero).max() > 0.1
    previous = np.abs(near_zero)
    for level in (0.25, 0.5, 0.75):
        d = rs.displacement(n, {au: level})[rows, cols]
        np.testing.assert_allclose(d, (1.0 - rs.shown(level)) / (1.0 - rs.shown(1e-9)) * near_zero,
                                   rtol=1e-9, atol=1e-12)
        size = np.abs(d)
        assert (size[previous > 0] < previous[previous > 0]).all()
        previous = size
    np.testing.assert_allclose(rs.displacement(n, {au: 1.0})[rows, cols], 0.0, atol=1e-12)


@pytest.mark.parametrize(("rs_id", "au"), SLIDING_UNITS)
def test_wrinkle_slides_act_only_while_the_unit_acts(rs_id: str, au: int, identity: Identity):
    """At I = 0 the absent wrinkle does not slide at all (it would otherwise sit a full span away)."""
    rs, n = ruleset(rs_id), identity.neutral
    targets = sorted(slide_targets(rs, (au,)))
    assert not rs.displacement(n, {au: 0.0})[targets].any()
    assert rs.displacement(n, {au: 1e-6})[targets].any()


def test_forehead_lines_start_below_and_crows_feet_start_toward_the_eye(identity: Identity):
    """The slides' directions: forehead lines rise into place with the brows; crow's feet slide outward."""
    rs, n = ruleset("paper"), identity.neutral
    d1 = rs.displacement(n, {1: 0.5})
    for p in ("pt2_c", "pt3_m", "pt4_b"):
        assert d1[idx(p), 1] > 0
    d6 = rs.displacement(n, {6: 0.5})
    for k in range(1, 10):
        assert d6[idx(f"po{k}_l"), 0] < 0 < d6[idx(f"po{k}_r"), 0]


# --- the paper's printed numbers ---------------------------------------------------------------

def _y(n, p):
    return n[idx(p), 1]


def _x(n, p):
    return n[idx(p), 0]


PRINTED = [
    # (id, vector, point, axis, expected displacement at that vector from the neutral face n)
    ("AU12-cheY=+1.0-mouth-height", {12: 1.0}, "ch_l", 1, lambda n: -1.0 * (_y(n, "li") - _y(n, "ls"))),
    ("AU12-chdY=+1.0-mouth-height", {12: 1.0}, "ch_r", 1, lambda n: -1.0 * (_y(n, "li") - _y(n, "ls"))),
    ("AU12-cheX=+0.1", {12: 1.0}, "ch_l", 0, lambda n: 0.1 * abs(_x(n, "ch_l") - _x(n, "ls"))),
    ("AU12-half", {12: 0.5}, "ch_l", 1, lambda n: -0.5 * (_y(n, "li") - _y(n, "ls"))),
    ("AU5-pseY=+0.6-opening", {5: 1.0}, "ps_l", 1, lambda n: -0.6 * (_y(n, "pi_l") - _y(n, "ps_l"))),
    ("AU5B", {5: 0.4}, "ps_r", 1, lambda n: -0.4 * 0.6 * (_y(n, "pi_r") - _y(n, "ps_r"))),
    ("AU4-p1eX=-0.05-brow-width", {4: 1.0}, "p1_l", 0, lambda n: -0.05 * abs(_x(n, "p2_l") - _x(n, "p1_l"))),
    ("AU4-p1dX=+0.05-brow-width", {4: 1.0}, "p1_r", 0, lambda n: 0.05 * abs(_x(n, "p2_r") - _x(n, "p1_r"))),
    ("AU1-p1eY=+0.09-brow-height", {1: 1.0}, "p1_l", 1, lambda n: -0.09 * abs(_y(n, "p1_l") - _y(n, "os_l"))),
    ("AU6-pieY=+0.3-opening", {6: 1.0}, "pi_l", 1, lambda n: -0.3 * (_y(n, "pi_l") - _y(n, "ps_l"))),
    ("AU7-pseY=-0.5-opening", {7: 1.0}, "ps_l", 1, lambda n: 0.5 * (_y(n, "pi_l") - _y(n, "ps_l"))),
    ("AU9-aleY=+0.06-nose-height", {9: 1.0}, "al_l", 1, lambda n: -0.06 * abs(_y(n, "sn") - _y(n, "mf_l"))),
    ("AU16-liY=-1.2-mouth-height", {16: 1.0}, "li", 1, lambda n: 1.2 * (_y(n, "li") - _y(n, "ls"))),
    ("AU27-liY=-2.0-mouth-height", {27: 1.0}, "li", 1, lambda n: 2.0 * (_y(n, "li") - _y(n, "ls"))),
]


@pytest.mark.parametrize(("vector", "point", "axis", "expected"), [p[1:] for p in PRINTED],
                         ids=[p[0] for p in PRINTED])
def test_paper_rule_set_reproduces_table_3_14(vector, point, axis, expected, identity: Identity):
    n = identity.neutral
    got = ruleset("paper").displacement(n, vector)[idx(point), axis]
    assert got == pytest.approx(expected(n), rel=1e-12, abs=1e-12)


def test_paper_sadness_combination_raises_the_brow_top_by_one_and_a_half_heights(identity: Identity):
    """Table 3.14's 1+4 row pas1eY = pas1eY + 1.5 * i * (p1eY - oseY), kept as printed in `paper`."""
    rs, n = ruleset("paper"), identity.neutral
    extra = rs.displacement(n, {1: 1.0, 4: 1.0}) - rs.displacement(n, {1: 1.0}) - rs.displacement(n, {4: 1.0})
    assert extra[idx("pas1_l"), 1] == pytest.approx(-1.5 * abs(_y(n, "p1_l") - _y(n, "os_l")), rel=1e-12)


def test_refined_kept_rules_are_the_papers_rules():
    """A refined rule marked "kept" is the paper's rule, value, span, note and all; its row names the paper's."""
    paper = {r.key: r for r in ruleset("paper").rules}
    kept = [r for r in ruleset("refined").rules if r.change == "kept"]
    assert len(kept) > 30
    for r in kept:
        p = paper[r.key]
        assert (r.alpha, r.span, r.note, r.row) == (p.alpha, p.span, p.note, f"paper {p.row}"), r


def test_refined_rule_set_documents_every_change():
    """Every refined rule the paper does not have, or has with other values, says why beside it."""
    paper = {r.key: r for r in ruleset("paper").rules}
    for r in ruleset("refined").rules:
        assert r.change in ("kept", "replaced", "added"), r
        if r.change == "replaced":
            assert r.row == f"refined, replaces paper {paper[r.key].row}" and r.note, r
            assert (r.alpha, r.span) != (paper[r.key].alpha, paper[r.key].span), r
        elif r.change == "added":
            assert r.key not in paper and r.row == "refined" and r.note, r


@pytest.mark.parametrize("unit", [u for u in units_of("refined")
                                  if all(r.change == "kept" for r in ruleset("refined").rules if r.units == u)
                                  and {r.key for r in ruleset("paper").rules if r.units == u}
                                  == {r.key for r in ruleset("refined").rules if r.units == u}], ids=unit_id)
def test_refined_units_without_changes_equal_the_papers(unit: tuple[int, ...], identity: Identity):
    """A unit whose refined rules are all kept moves the face as the paper's does at the intensity the
    refined response shows (f(0.7) of the full movement)."""
    n = identity.neutral
    refined = ruleset("refined")
    np.testing.assert_allclose(refined.displacement(n, {a: 0.7 for a in unit}),
                               ruleset("paper").displacement(n, {a: refined.shown(0.7) for a in unit}),
                               rtol=1e-12, atol=1e-12)


def test_refined_adds_units_and_keeps_every_paper_unit():
    assert set(units_of("paper")) < set(units_of("refined"))
    assert set(units_of("refined")) - set(units_of("paper")) == {(10,), (24,)}


@pytest.mark.parametrize("rs_id", RULESETS)
def test_mover_gives_exactly_the_displacers_movements(rs_id: str):
    """Framing moves a few coordinates in Python floats: the very values the arrays give."""
    rs = ruleset(rs_id)
    coords = list(range(0, 2 * len(landmark_model().names), 3))
    levels = np.array([rs.unit_intensities(v) for v in ({1: 0.4, 2: 1.0}, {12: 0.75, 6: 0.3}, {26: 1.0, 27: 0.5})])
    for identity in all_identities():
        moved = rs.mover(levels, coords)(identity.neutral)
        full = rs.displacer(levels)(identity.neutral).reshape(len(levels), -1)
        assert moved == full[:, coords].tolist()
