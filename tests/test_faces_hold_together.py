"""Faces that hold together for every input: no parts crossing, nothing outside the head, pupils in
their eyes, at every intensity, and nothing jumping as intensity rises.

The checker (scripts/defects.py) samples every drawn stroke's cubic Bezier segments into a fine
polyline and looks for crossings, points outside the head outline and pupil centres outside the
eye opening; the same script prints the counts and the worst cases for any number of faces.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import defects  # noqa: E402

from app.grammar.expression import ExpressionSpec, express  # noqa: E402
from app.grammar.face_model import face_model  # noqa: E402
from app.grammar.identity import build_identity  # noqa: E402

RANDOM_FACES = 2000


def _batches(count: int, size: int = 250) -> list[tuple[int, int]]:
    return [(k, min(size, count - k)) for k in range(0, count, size)]


@pytest.mark.slow
@pytest.mark.parametrize(("first", "size"), _batches(RANDOM_FACES), ids=lambda v: str(v))
def test_random_faces_hold_together(first: int, size: int):
    """2,000 random requests - action-unit vectors with letters A-E, blends, single emotions at random
    intensities and variants, asymmetry 0-1, every population, both rule sets, random seeds - draw no
    crossing parts, nothing outside the head and no pupil centre outside its eye."""
    rng = np.random.default_rng(first)
    bad = []
    for _ in range(size):
        request = defects.random_request(rng)
        found = defects.defects(*defects.draw(request))
        if found:
            bad.append(f"{request.command()}: {found}")
    assert not bad, "\n".join(bad[:10])


def test_the_random_requests_cover_what_the_issue_lists():
    rng = np.random.default_rng(0)
    requests = [defects.random_request(rng) for _ in range(RANDOM_FACES)]
    specs = [r.spec for r in requests]
    letters = {v for s in specs if s.aus for v in s.aus.values()}
    assert letters == {0.2, 0.4, 0.6, 0.8, 1.0}  # A-E
    assert sum(bool(s.blend) for s in specs) > 300 and sum(s.ruleset == "paper" for s in specs) > 800
    drawn = {r.population for r in requests}
    assert {"naw-18-25", "naw-18-25-female", "naw-18-25-male"} <= drawn and len(drawn) > 60  # children, ancestries
    assert sum(r.asymmetry == 1.0 for r in requests) > 300
    assert sum(bool(s.aus) and len(s.aus) >= 10 for s in specs) > 100  # extremes: most units at E


# The defects the service drew before these relations (each row: the request, as `python -m app face`).
ISSUE_TABLE = [
    ("upper-lip-crosses-nose", 0, 0.0, ExpressionSpec("surprise", 100, ruleset="paper")),
    ("upper-lip-crosses-nose-refined", 1, 0.0, ExpressionSpec("disgust", 100)),
    ("lower-lip-below-chin", 0, 0.0, ExpressionSpec(aus={16: 1.0, 27: 1.0}, ruleset="paper")),
    ("lower-lip-below-chin-20", 0, 0.0, ExpressionSpec(aus={20: 1.0, 27: 1.0}, ruleset="paper")),
    ("lower-lip-below-chin-6-12", 0, 0.0, ExpressionSpec(aus={6: 1.0, 12: 1.0, 25: 1.0, 27: 1.0}, ruleset="paper")),
    ("pupil-outside", 0, 0.0, ExpressionSpec("anger", 100, ruleset="paper")),
    ("pupils-hidden", 0, 0.0, ExpressionSpec(blend={"happiness": 100, "sadness": 100})),
    ("nose-root-lines-cross", 1, 0.0, ExpressionSpec("disgust", 100)),
    ("brows-and-furrows-tangle", 1, 0.0, ExpressionSpec(aus={4: 1.0, 7: 1.0, 9: 1.0, 10: 1.0})),
    ("glabella-lines-cross", 2, 1.0, ExpressionSpec("anger", 100)),
    ("glabella-lines-cross-sadness", 2, 1.0, ExpressionSpec("sadness", 100)),
    ("glabella-lines-cross-fear", 2, 1.0, ExpressionSpec("fear", 100)),
    ("chin-notch", 500, 0.0, ExpressionSpec(aus={27: 1.0})),
    ("every-unit-at-E", 2, 0.0, ExpressionSpec(aus={au: 1.0 for au in (1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 16, 20, 23, 24,
                                                                      25, 26, 27)}, ruleset="paper")),
]


@pytest.mark.parametrize(("seed", "asymmetry", "spec"), [c[1:] for c in ISSUE_TABLE], ids=[c[0] for c in ISSUE_TABLE])
def test_the_faces_that_did_not_hold_together_now_do(seed: int, asymmetry: float, spec: ExpressionSpec):
    face, scene = defects.draw(defects.Request(seed, "naw-18-25", asymmetry, spec))
    assert defects.defects(face, scene) == []


# Faces that did not hold together once the requests drew every population (scripts/defects.py's
# worst cases): a mouth hardly wider than the nose (children, Kenyan and African-American profiles),
# tall lips over a short lower face, a nasal root wide for the nose; and the relation that now acts.
POPULATION_TABLE = [
    ("nasolabial-through-wing-kenyan", 869830, "kenyan-18-30", 1.0,
     ExpressionSpec(blend={"disgust": 100, "fear": 50, "surprise": 50}, intensity=50), "nasolabial-clear-of-wing"),
    ("nasolabial-through-wing-child", 971153, "3dfn-3-female", 0.97,
     ExpressionSpec("surprise", 75, variant="random", aus={1: 0.8, 5: 0.6, 12: 0.4}), "nasolabial-clear-of-wing"),
    ("nasolabial-through-wing-african-american", 938689, "african-american-18-30-male", 0.47,
     ExpressionSpec(aus={1: 0.4, 9: 0.8, 10: 0.6, 27: 0.8}), "nasolabial-clear-of-wing"),
    ("nasolabial-bends-back-past-the-wing-child", 70, "3dfn-3", 1.0, ExpressionSpec("happiness"),
     "nasolabial-clear-of-wing"),
    ("mouth-corners-below-the-jaw", 601434, "african-american-18-30", 0.45,
     ExpressionSpec(aus={15: 1.0, 16: 0.2, 20: 0.6, 23: 0.4, 25: 0.6}), "mouth-inside-jaw"),
    ("nose-side-lines-cross-the-root-line", 46490, "hk-chinese-18-35", 0.38,
     ExpressionSpec(aus={7: 0.8, 9: 1.0, 26: 0.6}, ruleset="paper"), "nose-sides-below-root"),
    ("upper-lip-through-the-nostrils", 152156, "african-american-18-30", 0.16,
     ExpressionSpec(aus={au: 1.0 for au in (2, 9, 10, 12, 16, 23, 24, 25, 26, 27)}, ruleset="paper"),
     "lip-below-nostrils"),
    ("glabella-side-line-bows-across-the-centre-line", 330413, "3dfn-31", 1.0,
     ExpressionSpec("anger", 25, ruleset="paper"), "glabella-lines-apart"),
    ("nasolabial-line-into-the-lower-lid", 41, "african-american-18-30", 1.0, ExpressionSpec("happiness"),
     "nasolabial-below-lid"),
]


@pytest.mark.parametrize(("seed", "population", "asymmetry", "spec", "relation"), [c[1:] for c in POPULATION_TABLE],
                         ids=[c[0] for c in POPULATION_TABLE])
def test_the_faces_of_every_population_hold_together(seed: int, population: str, asymmetry: float,
                                                     spec: ExpressionSpec, relation: str):
    face, scene = defects.draw(defects.Request(seed, population, asymmetry, spec))
    assert defects.defects(face, scene) == []
    assert face.relations_acted[relation] > 0


@pytest.mark.parametrize(("seed", "population", "asymmetry", "spec", "relation"), [c[1:] for c in POPULATION_TABLE],
                         ids=[c[0] for c in POPULATION_TABLE])
def test_the_relations_of_every_population_act_smoothly(seed: int, population: str, asymmetry: float,
                                                        spec: ExpressionSpec, relation: str):
    """Those faces at 0-100% in steps of 0.25%: no point jumps, the lines these relations move (the
    nasolabial line, the nose's side lines, the lines between the brows) included, while the same
    curves are drawn."""
    ident = build_identity(seed, population, asymmetry)
    model = face_model()
    watched = np.unique(np.concatenate([_feature_points(), *(model.curves[c].index for c in model.curves
                                                             if c.startswith(("nasolabial", "nose_side", "glabella")))]))
    previous, steps, acted = None, [], 0.0
    for t in np.linspace(0.0, 1.0, 401):
        aus = {au: v * t for au, v in spec.aus.items()} if spec.aus else None
        intensity = spec.intensity * t if not spec.aus else 100.0 * t
        face = express(ident, ExpressionSpec(spec.emotion, intensity, spec.variant, spec.blend, aus, spec.ruleset))
        drawn = tuple(c.name for c in face.curves)
        if previous is not None and previous[0] == drawn:
            steps.append(np.abs(face.points[watched] - previous[1]).max())
        previous = (drawn, face.points[watched])
        acted = max(acted, face.relations_acted.get(relation, 0.0))
    steps = np.array(steps)
    assert acted > 0
    assert steps.max() < 0.5
    assert steps.max() < 4.0 * np.median(steps[steps > 0]) + 0.02


@pytest.mark.parametrize("seed", [0, 7])
def test_pupils_stay_mostly_visible_in_narrowed_eyes(seed: int):
    """The happiness + sadness blend narrowed the eyes until 29% of each pupil showed."""
    face, scene = defects.draw(defects.Request(seed, "naw-18-25", 0.0,
                                               ExpressionSpec(blend={"happiness": 100, "sadness": 100})))
    for circle in scene.circles:
        opening = defects.sample(circle.clip)
        xs = np.linspace(-1, 1, 81)
        disc = np.array([(circle.center[0] + circle.radius * x, circle.center[1] + circle.radius * y)
                         for x in xs for y in xs if x * x + y * y <= 1])
        assert defects.inside(disc, opening).mean() > 0.5, circle.name


# --- nothing jumps as intensity rises ----------------------------------------------------------

def _feature_points() -> np.ndarray:
    curves = face_model().curves.values()
    return np.unique(np.concatenate([c.index for c in curves if c.kind != "wrinkle"]))


@pytest.mark.parametrize("case", range(40))
def test_points_move_continuously_as_intensity_rises(case: int):
    """Scaling a random request's intensity in steps of 0.25% moves no feature point by more than a
    small, even step: every relation's resolution is smooth (no jump, not even a kink's worth)."""
    rng = np.random.default_rng(10_000 + case)
    request = defects.random_request(rng)
    ident = build_identity(request.seed, request.population, request.asymmetry)
    s = request.spec
    full = s.intensity if not s.aus else 100.0
    features = _feature_points()
    previous, steps = None, []
    for t in np.linspace(0.0, 1.0, 401):
        aus = {au: v * t for au, v in s.aus.items()} if s.aus else None
        face = express(ident, ExpressionSpec(s.emotion, full * t, s.variant, s.blend, aus, s.ruleset))
        points = face.points[features]
        if previous is not None:
            steps.append(np.abs(points - previous).max())
        previous = points
    steps = np.array(steps)
    # Rules move a point by at most a few mouth heights over the whole range: 0.25% of that is well
    # under 0.5 mm; a jump of a relation switching on (or off) would stand out of its neighbours.
    assert steps.max() < 0.5, (request.command(), steps.max())
    moving = steps[steps > 0]
    assert not len(moving) or steps.max() < 4.0 * np.median(moving) + 0.02, request.command()


def test_the_continuity_cases_exercise_the_relations():
    acted = set()
    for case in range(40):
        request = defects.random_request(np.random.default_rng(10_000 + case))
        acted |= set(defects.draw(request)[0].relations_acted)
    assert {"lip-below-nose", "pupil-in-opening", "eye-open", "chin-below-lips"} <= acted


# --- the report ---------------------------------------------------------------------------------

def test_the_manifest_lists_which_relation_acted_and_by_how_much(client):
    m = client.get("/v1/faces.json?emotion=surprise&ruleset=paper&seed=0").json()
    acted = m["relations_acted"]
    assert acted["lip-below-nose"] > 1.0 and all(v > 0 for v in acted.values())
    names = {r["params"]["relation"] for r in m["parse_graph"]["relations"] if "relation" in r["params"]}
    assert set(acted) <= names  # every relation that acted is one of the face's derived relations
    neutral = client.get("/v1/faces.json?emotion=neutral&seed=0").json()
    assert neutral["relations_acted"] == {}
