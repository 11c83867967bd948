"""Landmark positions from measurements: paper Equation 3.1 and Tables 3.1-3.13.

The oracle below is transcribed by hand from the paper's tables, with the corrections the model makes
where the printed tables are wrong written beside each formula. Face space: mm, origin at the vertex v,
x to the image's right, y down; the subject's left (`_l`) is drawn on the image's right (s = +1).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from app.grammar.identity import build_identity, central_identity
from app.grammar.landmarks import LandmarkError, LandmarkRule, compile_rules, landmark_model, load_landmarks
from app.grammar.norms import anthropometry
from app.grammar.sampling import MeasurementSampler
from app.grammar.seeding import Streams
from tests.conftest import NAW_PROFILES

PROFILES = NAW_PROFILES
SIDES = ((1.0, "l"), (-1.0, "r"))
TOL = 1e-9


def oracle(m: dict[str, float]) -> dict[str, tuple[float, float]]:
    """Every landmark from the measurement dict, in the paper's order of dependency."""
    p: dict[str, tuple[float, float]] = {}

    def x(name: str) -> float:
        return p[name][0]

    def y(name: str) -> float:
        return p[name][1]

    # Table 3.13 (auxiliaries): v = (0, 0).
    p["v"] = (0.0, 0.0)
    # Table 3.13 prints n = (v + v_n, v): the columns are swapped; n lies v_n below v on the midline.
    p["n"] = (x("v"), y("v") + m["v_n"])
    for s, k in SIDES:
        # Table 3.2: en = n -/+ 0.5 en_en; vertical printed n + v_en - v_n, i.e. n + n_se (nasion-to-canthus height).
        p[f"en_{k}"] = (x("n") + s * 0.5 * m["en_en"], y("n") + m["n_se"])
    # Table 3.13: se = (n, en).
    p["se"] = (x("n"), y("en_l"))
    # Table 3.1: tr on n's vertical, tr_n above n.
    p["tr"] = (x("n"), y("n") - m["tr_n"])
    for s, k in SIDES:
        # Table 3.13: ft = (n -/+ 0.5 ft_ft, tr + 0.5 tr_g).
        p[f"ft_{k}"] = (x("n") + s * 0.5 * m["ft_ft"], y("tr") + 0.5 * m["tr_g"])
        en = f"en_{k}"
        # Table 3.2: ex printed "n - 0.5*2.5cm*(en_en) - ex_en" (left) and "n + 0.5 en_en - ex_en" (right):
        # the stray 2.5cm is dropped and the eye extends outward by en_ex on both sides.
        p[f"ex_{k}"] = (x(en) + s * m["en_ex"], y(en))
        # Table 3.2: ps, pi = en -/+ 0.5 ex_en horizontally, en -/+ 0.5 ps_pi vertically.
        p[f"ps_{k}"] = (x(en) + s * 0.5 * m["en_ex"], y(en) - 0.5 * m["ps_pi"])
        p[f"pi_{k}"] = (x(en) + s * 0.5 * m["en_ex"], y(en) + 0.5 * m["ps_pi"])
        # Table 3.3 (printed as pas1): the brow's inner end p1 = (en, n) (Tables 3.1 and 3.14 call it p1).
        p[f"p1_{k}"] = (x(en), y("n"))
        # Table 3.3 (printed as pas2, from en): the outer end p2 lies beyond ex by half of ft_ft - ex_ex (Table 3.1).
        p[f"p2_{k}"] = (x(f"ex_{k}") + s * 0.5 * (m["ft_ft"] - m["ex_ex"]), y("n"))
        # Table 3.3: os printed p1 -/+ 0.5 (p1 + p2), i.e. the midpoint of p1 and p2 (Table 3.1); vertical
        # printed n + g_sn - n_sn: the glabella's height above n (n_g), drawn upward.
        p[f"os_{k}"] = (0.5 * (x(f"p1_{k}") + x(f"p2_{k}")), y("n") - m["n_g"])
        pi = f"pi_{k}"
        # Table 3.4: pp1 = (en, pi + 0.15 pi_or).
        p[f"pp1_{k}"] = (x(en), y(pi) + 0.15 * m["pi_or"])
        # Table 3.4: or = (en -/+ 0.5 ex_en, pi + pi_or).
        p[f"or_{k}"] = (x(en) + s * 0.5 * m["en_ex"], y(pi) + m["pi_or"])
        # Table 3.4 prints pp2 = en -/+ ex_en; Table 3.1 says 90% of en_ex from en (kept inside the outer corner).
        p[f"pp2_{k}"] = (x(en) + s * 0.9 * m["en_ex"], y(pi) + 0.15 * m["pi_or"])
        # Table 3.5: mf = (n -/+ 0.5 mf_mf, n + 0.5 n_sn) (the table's 50%, not Table 3.1's "5% below en").
        p[f"mf_{k}"] = (x("n") + s * 0.5 * m["mf_mf"], y("n") + 0.5 * m["n_sn"])
        # Table 3.5: al = (n -/+ 0.5 al_al, n + 0.85 n_sn) (the table's 85%, not Table 3.1's 90%).
        p[f"al_{k}"] = (x("n") + s * 0.5 * m["al_al"], y("n") + 0.85 * m["n_sn"])
        # Table 3.5: ac = (n -/+ 0.5 ac_ac, n + n_sn).
        p[f"ac_{k}"] = (x("n") + s * 0.5 * m["ac_ac"], y("n") + m["n_sn"])
    # Table 3.5: sn = (n, n + n_sn).
    p["sn"] = (x("n"), y("n") + m["n_sn"])
    # Table 3.6: ls = (n, n + n_sto - ls_sto) (printed with a capital N).
    p["ls"] = (x("n"), y("n") + m["n_sto"] - m["ls_sto"])
    # Table 3.6: sto = (n, ls + ls_sto), drawn twice (upper and lower lip) so the lips can part.
    p["sts"] = (x("n"), y("ls") + m["ls_sto"])
    p["sti"] = (x("n"), y("ls") + m["ls_sto"])
    # Table 3.6 prints li = ls + 2 ls_sto; Farkas' lower vermilion height sto_li is used instead.
    p["li"] = (x("n"), y("sti") + m["sto_li"])
    for s, k in SIDES:
        # Table 3.6: ch = (n -/+ ch_sto, ls + ls_sto).
        p[f"ch_{k}"] = (x("n") + s * m["ch_sto"], y("ls") + m["ls_sto"])
        # Table 3.7: pupil horizontal se -/+ pupil_se; vertical printed or + pupil_or (below the orbit):
        # taken on the canthal line (en's height).
        p[f"pupil_{k}"] = (x("se") + s * m["pupil_se"], y(f"en_{k}"))
        # Table 3.8 prints po4 = en -/+ 2 and po5 = po4 - 2 on both sides: the crow's feet start 2 mm outside
        # the OUTER corner ex (the table's title) and step outward on both sides.
        ex = f"ex_{k}"
        p[f"po4_{k}"] = (x(ex) + s * 2, y(ex))
        p[f"po5_{k}"] = (x(f"po4_{k}") + s * 2, y(f"po4_{k}"))
        p[f"po6_{k}"] = (x(f"po5_{k}") + s * 2, y(f"po4_{k}"))
        p[f"po1_{k}"] = (x(f"po4_{k}"), y(f"po4_{k}") - 2)
        p[f"po2_{k}"] = (x(f"po5_{k}"), y(f"po1_{k}") - 2)
        p[f"po3_{k}"] = (x(f"po6_{k}"), y(f"po2_{k}") - 2)
        p[f"po7_{k}"] = (x(f"po4_{k}"), y(f"po4_{k}") + 2)
        p[f"po8_{k}"] = (x(f"po5_{k}"), y(f"po7_{k}") + 2)
        p[f"po9_{k}"] = (x(f"po6_{k}"), y(f"po8_{k}") + 2)
    # Table 3.9 prints pt3 = (n, tr + 0.5 tr_g) for all three lines; Table 3.1 puts them at 25%, 50%, 75% of tr_g.
    # pt1 is numbered from the subject's left (the paper's e side), drawn at +x; the table prints pt3 - 0.5 ft_ft.
    for row, frac in (("c", 0.25), ("m", 0.5), ("b", 0.75)):
        c = f"pt3_{row}"
        p[c] = (x("n"), y("tr") + frac * m["tr_g"])
        p[f"pt1_{row}"] = (x(c) + 0.5 * m["ft_ft"], y(c))
        p[f"pt2_{row}"] = (x(c) + 0.25 * m["ft_ft"], y(c) + 0.1 * m["tr_g"])
        p[f"pt4_{row}"] = (x(c) - 0.25 * m["ft_ft"], y(c) + 0.1 * m["tr_g"])
        p[f"pt5_{row}"] = (x(c) - 0.5 * m["ft_ft"], y(c))
    # Table 3.10 (captioned 'cheeks' by mistake): the vertical lines between the brows.
    for s, k in SIDES:
        p1 = f"p1_{k}"
        p[f"pis1_{k}"] = (x(p1) + 0.84 * (x("n") - x(p1)), y("n") - 0.06 * m["n_se"])
        p[f"pis2_{k}"] = (x(p1) + 0.87 * (x("n") - x(p1)), y("n") + 0.02 * m["n_se"])
        p[f"pis3_{k}"] = (x(p1) + 0.62 * (x("n") - x(p1)), y("n") + 0.46 * m["n_se"])
    p["pis1_c"] = (x("n"), y("pis1_l"))
    # Table 3.10 prints pis2(c) = pis3(e) and pis3(c) = its own midpoint: the rows are swapped.
    p["pis3_c"] = (x("n"), y("pis3_l"))
    p["pis2_c"] = (x("n"), 0.5 * (y("pis1_c") + y("pis3_c")))
    # Table 3.11: horizontal lines across the nasal root, at mf's x (psn1 on the subject's left).
    for row, (outer, middle) in (("c", (0.25, 0.5)), ("m", (0.5, 0.6)), ("b", (0.75, None))):
        p[f"psn1_{row}"] = (x("mf_l"), y("n") + outer * m["n_se"])
        p[f"psn2_{row}"] = (x("n"), y("se") if middle is None else y("n") + middle * m["n_se"])  # psn2(b) = se
        p[f"psn3_{row}"] = (x("mf_r"), y("n") + outer * m["n_se"])
    # Table 3.11: the nose's side lines, printed al + c al_al on both sides (which puts the right side's
    # lines outside the nose): mirrored, inward from the ala on both sides.
    side_lines = ((0.22, 0.27), (0.24, 0.34), (0.4, 0.39), (0.2, 0.36), (0.26, 0.39), (0.28, 0.46))
    for s, k in SIDES:
        for i, (c, d) in enumerate(side_lines, start=1):
            p[f"pn{i}_{k}"] = (x(f"al_{k}") - s * c * m["al_al"], y("n") + d * m["n_sn"])
    # Table 3.12: the nasolabial line. The printed horizontal signs alternate (+0.1 +0.5 -0.8 -1.1 -1.1) and
    # the right side repeats the left's rows: read as magnitudes from the ala toward and past the mouth corner.
    for s, k in SIDES:
        al, ch, mf = f"al_{k}", f"ch_{k}", f"mf_{k}"
        pb1 = (x(al) + 0.1 * (x(ch) - x(al)), y(mf) + 0.6 * (y("sn") - y(mf)))
        p[f"pb1_{k}"] = pb1
        for i, (a, b) in enumerate(((0.5, 0.15), (0.8, 0.35), (1.1, 0.55), (1.1, 0.8)), start=2):
            p[f"pb{i}_{k}"] = (x(al) + a * (x(ch) - x(al)), pb1[1] + b * (y(ch) - pb1[1]))
    # Table 3.1 (contour): eu at tr's height, zy at or's height, t at the middle of pi_or.
    for s, k in SIDES:
        p[f"eu_{k}"] = (x("n") + s * 0.5 * m["eu_eu"], y("tr"))
        p[f"zy_{k}"] = (x("n") + s * 0.5 * m["zy_zy"], y(f"or_{k}"))
        # t: only its height is given (no t-t norm); a quarter of the way from zy to eu.
        p[f"t_{k}"] = (0.75 * x(f"zy_{k}") + 0.25 * x(f"eu_{k}"), y(f"pi_{k}") + 0.5 * m["pi_or"])
    # Table 3.1: gn on n's vertical, n_gn below n.
    p["gn"] = (x("n"), y("n") + m["n_gn"])
    for s, k in SIDES:
        # Not in the paper: the gonion from Farkas' go-go, 40% of sto-gn below the mouth line (no height norm).
        p[f"go_{k}"] = (x("n") + s * 0.5 * m["go_go"], y("sts") + 0.4 * m["sto_gn"])
        # Not in the paper: the chin's sides, so the outline rounds the chin (a tenth of sto-gn above it,
        # or the outline through go, pg and gn dents upward at the chin).
        p[f"pg_{k}"] = (x("n") + s * 0.18 * m["go_go"], y("gn") - 0.1 * m["sto_gn"])
    # Not in the paper: lines on the nose's side walls inside the nose lines (AU9), for rule sets that draw them.
    inner_lines = ((0.45, 0.08), (0.65, 0.14), (0.85, 0.22), (0.5, 0.24), (0.75, 0.31), (0.95, 0.4))
    for s, k in SIDES:
        mf = f"mf_{k}"
        for i, (c, d) in enumerate(inner_lines, start=1):
            p[f"pw{i}_{k}"] = (x("n") + c * (x(mf) - x("n")), y(mf) + d * (y("sn") - y(mf)))
    return p


def _both(*bases: str) -> list[str]:
    return [f"{b}_{k}" for b in bases for k in ("l", "r")]


TABLES = {
    "3.1": ["tr", "gn", *_both("eu", "zy", "t", "go", "pg")],
    "3.2": _both("en", "ex", "ps", "pi"),
    "3.3": _both("p1", "p2", "os"),
    "3.4": _both("pp1", "or", "pp2"),
    "3.5": [*_both("mf", "al", "ac"), "sn"],
    "3.6": ["ls", "sts", "sti", "li", *_both("ch")],
    "3.7": _both("pupil"),
    "3.8": _both(*(f"po{i}" for i in range(1, 10))),
    "3.9": [f"pt{i}_{row}" for row in "cmb" for i in range(1, 6)],
    "3.10": [*_both("pis1", "pis2", "pis3"), "pis1_c", "pis2_c", "pis3_c"],
    "3.11": [*(f"psn{i}_{row}" for row in "cmb" for i in range(1, 4)), *_both(*(f"pn{i}" for i in range(1, 7)))],
    "3.12": _both(*(f"pb{i}" for i in range(1, 6))),
    "3.13": ["v", "n", "se", *_both("ft")],
}
TABLES["addition"] = _both(*(f"pw{i}" for i in range(1, 7)))
# Section 3.2's brow points, and the upper lip's shoulders (with their helper on the inner line), are
# tested against a spline below, as are the helpers on the nose line and on the lines between the brows.
SUBDIVISION = _both("pas1", "pas2", "lsq", "stq", "alw", "pisw")


@pytest.fixture(scope="module", params=PROFILES)
def mean_face(request):
    ident = central_identity(request.param)
    return ident, oracle(ident.measurements)


def _check(mean_face, names: list[str]) -> None:
    ident, expected = mean_face
    for name in names:
        got = ident.point(name)
        assert got[0] == pytest.approx(expected[name][0], abs=TOL), f"{name}.x"
        assert got[1] == pytest.approx(expected[name][1], abs=TOL), f"{name}.y"


@pytest.mark.parametrize("name", TABLES["3.1"])
def test_table_3_1_contour(mean_face, name: str) -> None:
    """Table 3.1 (contour): tr, eu, zy, t, gn; go and pg added to shape the jaw and chin."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.2"])
def test_table_3_2_eyes(mean_face, name: str) -> None:
    """Table 3.2: en, ex, ps, pi of both eyes."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.3"])
def test_table_3_3_brows(mean_face, name: str) -> None:
    """Table 3.3: the brows' ends p1, p2 and top os."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.4"])
def test_table_3_4_lower_lids(mean_face, name: str) -> None:
    """Table 3.4: the lower lids pp1, or, pp2."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.5"])
def test_table_3_5_nose(mean_face, name: str) -> None:
    """Table 3.5: mf, al, ac, sn."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.6"])
def test_table_3_6_lips(mean_face, name: str) -> None:
    """Table 3.6: ls, sto (upper and lower), li, ch."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.7"])
def test_table_3_7_pupils(mean_face, name: str) -> None:
    """Table 3.7: the pupils' centres, and the radius 0.4 ps_pi."""
    _check(mean_face, [name])
    ident, _ = mean_face  # the radius (raio) is a measurement
    assert ident.measurements["pupil_radius"] == pytest.approx(0.4 * ident.measurements["ps_pi"], abs=TOL)


@pytest.mark.parametrize("name", TABLES["3.8"])
def test_table_3_8_crows_feet(mean_face, name: str) -> None:
    """Table 3.8: the crow's feet po1-po9 at the eyes' outer corners."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.9"])
def test_table_3_9_forehead(mean_face, name: str) -> None:
    """Table 3.9: three forehead lines of five points."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.10"])
def test_table_3_10_inner_brows(mean_face, name: str) -> None:
    """Table 3.10: the vertical lines between the brows."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.11"])
def test_table_3_11_nose_wrinkles(mean_face, name: str) -> None:
    """Table 3.11: lines across the nasal root and on the nose's sides."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.12"])
def test_table_3_12_cheeks(mean_face, name: str) -> None:
    """Table 3.12: the nasolabial lines."""
    _check(mean_face, [name])


@pytest.mark.parametrize("name", TABLES["3.13"])
def test_table_3_13_auxiliaries(mean_face, name: str) -> None:
    """Table 3.13: v, n, se, ft."""
    _check(mean_face, [name])


def test_every_landmark_is_checked_by_a_table() -> None:
    covered = [n for names in TABLES.values() for n in names] + SUBDIVISION
    assert len(covered) == len(set(covered))
    assert set(covered) == set(landmark_model().names)


@pytest.mark.parametrize("seed", [0, 1, 7, 2**63 - 1, "alice"])
def test_oracle_holds_for_sampled_faces(seed: int | str) -> None:
    """Tables 3.1-3.13 for sampled (not only mean) faces."""
    ident = build_identity(seed)
    expected = oracle(ident.measurements)
    for name in (n for names in TABLES.values() for n in names):
        assert ident.point(name) == pytest.approx(expected[name], abs=TOL), name


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("seed", [None, 0, 7, "alice"])
@pytest.mark.parametrize("side", ["l", "r"])
def test_brow_subdivision_points_lie_on_the_natural_spline(profile: str, seed, side: str) -> None:
    """Section 3.2: pas1 and pas2 are the natural cubic spline through p1, os, p2 at parameters 0.5 and 1.5."""
    ident = central_identity(profile) if seed is None else build_identity(seed, profile)
    knots = np.array([ident.point(f"{b}_{side}") for b in ("p1", "os", "p2")])
    spline = CubicSpline([0.0, 1.0, 2.0], knots, bc_type="natural")
    assert ident.point(f"pas1_{side}") == pytest.approx(tuple(spline(0.5)), abs=TOL)
    assert ident.point(f"pas2_{side}") == pytest.approx(tuple(spline(1.5)), abs=TOL)


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("seed", [None, 0, 7, "alice"])
@pytest.mark.parametrize(("point", "centre"), [("lsq", "ls"), ("stq", "sts")])
def test_lip_shoulders_lie_on_the_lips_natural_spline(profile: str, seed, point: str, centre: str) -> None:
    """The upper lip's shoulders (and the helper below them) are where the spline through the corners
    and the centre passes at parameter 1.5 (0.5 for the right side): a five-point lip draws the same arc."""
    ident = central_identity(profile) if seed is None else build_identity(seed, profile)
    knots = np.array([ident.point(n) for n in ("ch_r", centre, "ch_l")])
    spline = CubicSpline([0.0, 1.0, 2.0], knots, bc_type="natural")
    assert ident.point(f"{point}_l") == pytest.approx(tuple(spline(1.5)), abs=TOL)
    assert ident.point(f"{point}_r") == pytest.approx(tuple(spline(0.5)), abs=TOL)


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("seed", [None, 0, 7, "alice"])
@pytest.mark.parametrize("side", ["l", "r"])
def test_the_nose_swell_helper_lies_on_the_nose_line_at_its_widest(profile: str, seed, side: str) -> None:
    """alw is where the natural spline through mf, al, ac, sn passes at parameter 1.375, outside al
    and about where the drawn nose line is widest."""
    ident = central_identity(profile) if seed is None else build_identity(seed, profile)
    knots = np.array([ident.point(n) for n in (f"mf_{side}", f"al_{side}", f"ac_{side}", "sn")])
    spline = CubicSpline([0.0, 1.0, 2.0, 3.0], knots, bc_type="natural")
    assert ident.point(f"alw_{side}") == pytest.approx(tuple(spline(1.375)), abs=TOL)
    widest = np.abs(spline(np.linspace(1.0, 2.0, 201))[:, 0]).max()
    assert abs(ident.point(f"al_{side}")[0]) < abs(ident.point(f"alw_{side}")[0]) <= widest
    assert widest - abs(ident.point(f"alw_{side}")[0]) < 0.02


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("asymmetry", [0.5, 1.0])
def test_the_nose_swell_helper_moves_with_its_nostril(profile: str, asymmetry: float) -> None:
    """asymmetry moves each nostril's points together (sn stays): the helper stays within a few
    hundredths of a mm of the spline (its weights on mf, al, ac add up to 1.06, not 1)."""
    ident = build_identity(3, profile, asymmetry)
    for side in ("l", "r"):
        knots = np.array([ident.point(n) for n in (f"mf_{side}", f"al_{side}", f"ac_{side}", "sn")])
        spline = CubicSpline([0.0, 1.0, 2.0, 3.0], knots, bc_type="natural")
        assert np.abs(np.array(ident.point(f"alw_{side}")) - spline(1.375)).max() < 0.08


@pytest.mark.parametrize(("aus", "ruleset"), [({9: 1.0}, "paper"), ({9: 1.0, 10: 1.0}, "refined"),
                                             ({12: 1.0, 26: 1.0}, "refined")])
def test_the_nose_swell_helper_follows_the_expressed_nose(aus: dict, ruleset: str) -> None:
    """The rules move the nostril wings (AU9) and the face around them: the helper follows the nose's
    points with the spline's weights (attachments.csv), so it stays on the drawn nose line."""
    from app.grammar.expression import ExpressionSpec, express

    face = express(build_identity(11, "kenyan-18-30", 0.5), ExpressionSpec(aus=aus, ruleset=ruleset))
    for side in ("l", "r"):
        knots = np.array([face.point(n) for n in (f"mf_{side}", f"al_{side}", f"ac_{side}", "sn")])
        spline = CubicSpline([0.0, 1.0, 2.0, 3.0], knots, bc_type="natural")
        assert np.abs(np.array(face.point(f"alw_{side}")) - spline(1.375)).max() < 0.08


def _glabella_spline(face, side: str) -> CubicSpline:
    knots = np.array([face.point(f"pis{i}_{side}") for i in (1, 2, 3)])
    return CubicSpline([0.0, 1.0, 2.0], knots, bc_type="natural")


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("seed", [None, 0, 7, "alice"])
@pytest.mark.parametrize("asymmetry", [0.0, 1.0])
def test_the_glabella_helper_lies_where_the_side_line_bows_nearest_the_midline(profile: str, seed,
                                                                               asymmetry: float) -> None:
    """pisw is the natural spline through pis1, pis2, pis3 at parameter 11/16, within a hundredth of a mm
    of where the line between them comes nearest the midline; asymmetry moves it with its brow."""
    ident = central_identity(profile) if seed is None else build_identity(seed, profile, asymmetry)
    for side in ("l", "r"):
        spline = _glabella_spline(ident, side)
        assert ident.point(f"pisw_{side}") == pytest.approx(tuple(spline(0.6875)), abs=1e-6)
        nearest = np.abs(spline(np.linspace(0.0, 1.0, 401))[:, 0]).min()
        assert nearest <= abs(ident.point(f"pisw_{side}")[0]) < nearest + 0.01


@pytest.mark.parametrize(("emotion", "ruleset"), [("anger", "paper"), ("anger", "refined"), ("sadness", "paper"),
                                                  ("fear", "refined")])
def test_the_glabella_helper_follows_the_expressed_lines(emotion: str, ruleset: str) -> None:
    """The brows move the lines between them (attachments.csv), the refined set moves them by its own
    rules, and the relations push them apart: the helper follows each, so it stays on the drawn line."""
    from app.grammar.expression import ExpressionSpec, express

    for seed in range(6):
        face = express(build_identity(seed, "3dfn-31", 1.0), ExpressionSpec(emotion, ruleset=ruleset))
        for side in ("l", "r"):
            spline = _glabella_spline(face, side)
            assert face.point(f"pisw_{side}") == pytest.approx(tuple(spline(0.6875)), abs=2e-3)


@pytest.mark.parametrize("profile", PROFILES)
def test_left_is_drawn_on_the_image_right(profile: str) -> None:
    """Subject's left (`_l`) at x > 0, its mirror `_r` at x < 0; centre points on the midline or named by side."""
    ident = central_identity(profile)
    side = {r.point: r.side for r in landmark_model().rules}
    for name, (x, _) in ident.landmarks().items():
        if side[name] == "l":
            assert x > 0 and name.endswith("_l"), name
        elif side[name] == "r":
            assert x < 0 and name.endswith("_r"), name
    for name in ("v", "n", "se", "tr", "sn", "ls", "sts", "sti", "li", "gn", "pt3_c", "pis1_c", "psn2_b"):
        assert ident.point(name)[0] == 0.0, name
    assert ident.point("pt1_m")[0] > 0 > ident.point("pt5_m")[0]  # numbered from the subject's left
    assert ident.point("psn1_c")[0] > 0 > ident.point("psn3_c")[0]


# --- anatomy over many seeds ------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=list(anthropometry().profiles))
def many_faces(request) -> list[tuple[dict[str, float], dict[str, tuple[float, float]]]]:
    """(measurements, landmarks) of 1000 seeds of the reference profiles, 40 of every other profile."""
    sampler, lm = MeasurementSampler(anthropometry(), request.param), landmark_model()
    faces = []
    for seed in range(1000 if request.param in PROFILES else 40):
        values = sampler.sample(Streams(seed))
        faces.append((sampler.as_dict(values),
                      {n: (float(x), float(y)) for n, (x, y) in zip(lm.names, lm.positions(values))}))
    return faces


def _y(face, name: str) -> float:
    return face[name][1]


def test_features_are_in_anatomical_order(many_faces) -> None:
    """Vertex above hairline above brows above eyes above nose tip above mouth above chin (y down)."""
    for _, face in many_faces:
        for k in ("l", "r"):
            assert _y(face, "v") < _y(face, "tr") < _y(face, f"os_{k}") < _y(face, f"p1_{k}") < _y(face, f"en_{k}")
            assert max(_y(face, f"ps_{k}"), _y(face, f"en_{k}")) < _y(face, f"pi_{k}") < _y(face, f"or_{k}")
            assert _y(face, f"pi_{k}") < _y(face, f"al_{k}") < _y(face, "sn")
            assert _y(face, f"ex_{k}") < _y(face, f"al_{k}")
        assert _y(face, "sn") < _y(face, "ls") < _y(face, "sts") <= _y(face, "sti") < _y(face, "li")
        assert _y(face, "li") < _y(face, "pg_l") < _y(face, "gn")
        ys = [p[1] for p in face.values()]
        assert min(ys) == _y(face, "v") == 0.0 and max(ys) == _y(face, "gn")


def test_eyes_pupils_and_brows(many_faces) -> None:
    for _, face in many_faces:
        for s, k in SIDES:
            en, ex, pupil = face[f"en_{k}"], face[f"ex_{k}"], face[f"pupil_{k}"]
            assert s * en[0] < s * pupil[0] < s * ex[0]
            assert face[f"ps_{k}"][1] < pupil[1] < face[f"pi_{k}"][1]
            radius = 0.4 * (face[f"pi_{k}"][1] - face[f"ps_{k}"][1])
            assert face[f"ps_{k}"][1] < pupil[1] - radius and pupil[1] + radius < face[f"pi_{k}"][1]
            assert s * face[f"p1_{k}"][0] < s * face[f"os_{k}"][0] < s * face[f"p2_{k}"][0]
            assert s * face[f"p2_{k}"][0] > s * ex[0]  # the brow reaches beyond the eye
            assert s * face[f"pp1_{k}"][0] < s * face[f"pp2_{k}"][0] < s * ex[0]
            assert 0 < s * face[f"mf_{k}"][0] < s * en[0]
            assert s * face[f"ac_{k}"][0] < s * face[f"al_{k}"][0] < s * face[f"ch_{k}"][0]


def test_head_outline_is_wider_than_the_features(many_faces) -> None:
    outline = set(_both("eu", "zy", "t", "go", "pg")) | {"v", "gn"}
    for _, face in many_faces:
        half = min(face["eu_l"][0], face["zy_l"][0])
        inner = [abs(p[0]) for n, p in face.items() if n not in outline and not n.startswith("ft_")]
        assert max(inner) < half
        assert face["go_l"][0] > max(abs(face[n][0]) for n in ("ch_l", "pb5_l", "li"))
        assert face["pg_l"][0] < face["go_l"][0] < face["zy_l"][0] < face["eu_l"][0]


def test_tragion_sits_at_its_ansur_height(many_faces) -> None:
    """v_n follows from ANSUR's tragion-to-vertex height: t (Table 3.1, the middle of pi-or) lies v_t below v."""
    for m, face in many_faces:
        for k in ("l", "r"):
            assert face[f"t_{k}"][1] == pytest.approx(m["v_t"], abs=TOL)
            assert face[f"pi_{k}"][1] < face[f"t_{k}"][1] < face[f"or_{k}"][1]


# --- malformed landmark rules -----------------------------------------------------------------------------


def _rule(point: str, x: str, y: str, side: str = "") -> LandmarkRule:
    base = point.removesuffix(f"_{side}") if side else point
    return LandmarkRule(point, base, side, x, y, "test", "")


@pytest.mark.parametrize(
    ("rules", "fragment"),
    [
        ([_rule("v", "0", "0"), _rule("n", "v.x", "v.y + zz")], "unknown measurement 'zz'"),
        ([_rule("n", "v.x", "v_n")], "not defined above this row"),
        ([_rule("v", "0", "0"), _rule("n", "s*v.x", "v_n")], "centre row"),
        ([_rule("v", "0", "0"), _rule("n", "en_en*v_n", "v_n")], "multiplies two non-constant terms"),
        ([_rule("v", "0", "0"), _rule("v", "0", "1")], "defined twice"),
    ],
    ids=["unknown measurement", "point defined below", "side sign in a centre row", "non-linear", "duplicate"],
)
def test_malformed_rules_raise(rules: list[LandmarkRule], fragment: str) -> None:
    with pytest.raises(LandmarkError, match=fragment) as info:
        compile_rules(rules, tuple(anthropometry().measurements), "landmarks.csv")
    assert "landmarks.csv" in str(info.value)


def test_bad_sides_in_file(tmp_path: Path) -> None:
    path = tmp_path / "landmarks.csv"
    path.write_text("point,sides,x,y,table,note\nv,middle,0,0,3.13,\n", encoding="utf-8")
    with pytest.raises(LandmarkError, match=r"landmarks.csv row 2 \(v\)"):
        load_landmarks(path)


def test_matrix_form_matches_formulas() -> None:
    """The compiled matrix gives the same positions as evaluating each point's formula."""
    lm = landmark_model()
    ident = central_identity("naw-18-25-male")
    for name in ("en_l", "p2_r", "pb3_l", "go_r", "pis2_c"):
        fx, fy = lm.forms[f"{name}.x"], lm.forms[f"{name}.y"]
        assert ident.point(name) == pytest.approx((fx.evaluate(ident.measurements), fy.evaluate(ident.measurements)),
                                                  abs=TOL)
