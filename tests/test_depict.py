"""From an expressed face to the drawable scene (app.depict, app.grammar.frame): strokes, pupils
clipped to the eye, one frame per identity."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from app.depict import _eye_openings, _eye_outline_matrix, depict
from app.geometry.splines import to_bezier
from app.grammar.emotions import emotion_catalogue
from app.grammar.expression import ExpressedFace, ExpressionSpec, express
from app.grammar.face_model import face_model
from app.grammar.frame import FACE_MARGIN_MM, frame_of
from app.grammar.identity import Identity, build_identity
from app.render.scene import Box, Scene
from app.render.svg import crop_box
from tests.conftest import EMOTIONS, NAW_PROFILES, RULESETS, SEEDS

POPULATIONS = NAW_PROFILES
IDENTITIES = [(seed, pop) for pop in POPULATIONS for seed in SEEDS]
IDENTITY_IDS = [f"{pop.rsplit('-', 1)[1]}-{seed}" for seed, pop in IDENTITIES]
CASES = [pytest.param(rs, e, id=f"{rs}-{e}") for rs in RULESETS for e in EMOTIONS]
SAMPLES = np.linspace(0.0, 1.0, 65)


@pytest.fixture(scope="module", params=IDENTITIES, ids=IDENTITY_IDS)
def identity(request) -> Identity:
    return build_identity(*request.param)


def build_scene(face: ExpressedFace) -> Scene:
    return depict(face, frame_of(face.identity.spec, face.ruleset.id))


def scene_of(ident: Identity, emotion: str, rs_id: str, **kw) -> tuple[ExpressedFace, Scene]:
    face = express(ident, ExpressionSpec(emotion, ruleset=rs_id, **kw))
    return face, build_scene(face)


def sample(segments: np.ndarray) -> np.ndarray:
    """Dense points along cubic Bezier segments (k, 4, 2), in order."""
    s = SAMPLES[:, None]
    basis = np.hstack([(1 - s) ** 3, 3 * (1 - s) ** 2 * s, 3 * (1 - s) * s**2, s**3])
    return np.einsum("kj,sjd->skd", basis, segments).reshape(-1, 2)


def inside(polygon: np.ndarray, point: tuple[float, float]) -> bool:
    """Even-odd ray casting."""
    x, y = point
    xs, ys = polygon[:, 0], polygon[:, 1]
    xn, yn = np.roll(xs, -1), np.roll(ys, -1)
    crosses = (ys > y) != (yn > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = xs + (y - ys) * (xn - xs) / (yn - ys)
    return bool(np.count_nonzero(crosses & (x < at)) % 2)


def contains(box: Box, pts: np.ndarray, tol: float = 1e-9) -> bool:
    return bool((pts[:, 0] >= box.x0 - tol).all() and (pts[:, 0] <= box.x1 + tol).all()
                and (pts[:, 1] >= box.y0 - tol).all() and (pts[:, 1] <= box.y1 + tol).all())


def box_tuple(box: Box) -> tuple[float, float, float, float]:
    return (box.x0, box.y0, box.x1, box.y1)


# --- strokes -----------------------------------------------------------------------------------

@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
@pytest.mark.parametrize("intensity", [100.0, 35.0])
def test_one_stroke_per_drawn_curve_with_its_width(rs_id: str, emotion: str, intensity: float):
    face = express(build_identity(7, POPULATIONS[0]), ExpressionSpec(emotion, intensity, ruleset=rs_id))
    scene = build_scene(face)
    drawn = [c for c in face_model().curves.values() if face.parse_graph.contains(f"curve:{c.name}")]
    expected = [c.name for c in drawn if c.kind != "pupil"]
    assert sorted(s.name for s in scene.strokes) == sorted(expected)
    by_name = {s.name: s for s in scene.strokes}
    for c in drawn:
        if c.kind == "pupil":
            continue
        stroke = by_name[c.name]
        np.testing.assert_array_equal(stroke.points, face.points[c.index])
        assert (stroke.closed, stroke.kind) == (c.closed, c.kind)
        assert stroke.width == face.widths[c.name]
    assert {c.name for c in scene.circles} == {"pupil_l", "pupil_r"}


def test_wrinkle_strokes_fade_with_intensity():
    ident = build_identity(1, POPULATIONS[1])
    for rs_id in RULESETS:
        for intensity in (20.0, 60.0, 100.0):
            face = express(ident, ExpressionSpec("surprise", intensity, ruleset=rs_id))
            widths = {s.name: s.width for s in build_scene(face).strokes}
            # Wrinkles fade in with the rule set's intensity response (the paper's is linear), eased.
            shown = face.ruleset.shown(intensity / 100.0)
            assert widths["forehead_m"] == pytest.approx(1 - (1 - shown) ** 2)
            assert (face.ruleset.shown(0.6) > 0.6) == (rs_id == "refined")
            assert widths["brow_l"] == 1.0


# --- pupils ------------------------------------------------------------------------------------

@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
def test_pupils_are_filled_discs_of_the_sampled_radius(rs_id: str, emotion: str, identity: Identity):
    face, scene = scene_of(identity, emotion, rs_id)
    for circle in scene.circles:
        assert circle.filled
        assert circle.radius == identity.measurements["pupil_radius"]
        assert circle.center == pytest.approx(face.point(circle.name))


@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
def test_pupil_clip_is_the_closed_eye_opening(rs_id: str, emotion: str, identity: Identity):
    """The clip runs en -> ps -> ex along the upper lid and back ex -> pi -> en along the lower one."""
    face, scene = scene_of(identity, emotion, rs_id)
    for circle in scene.circles:
        side = circle.name.removeprefix("pupil")
        clip = np.asarray(circle.clip)
        assert clip.ndim == 3 and clip.shape[1:] == (4, 2)
        np.testing.assert_allclose(clip[1:, 0], clip[:-1, 3], atol=1e-12)  # continuous
        np.testing.assert_allclose(clip[0, 0], face.point(f"en{side}"), atol=1e-12)
        np.testing.assert_allclose(clip[-1, 3], face.point(f"en{side}"), atol=1e-12)  # closed
        ends = [tuple(p) for p in clip[:, 3]]
        for name in ("ps", "ex", "pi"):
            assert any(np.allclose(p, face.point(f"{name}{side}"), atol=1e-12) for p in ends), name
        upper = to_bezier(face.points[face.curve(f"eye_upper{side}").index], False)
        lower = to_bezier(face.points[face.curve(f"eye_lower{side}").index], False)
        np.testing.assert_allclose(clip, np.concatenate([upper, lower[::-1, ::-1]]), atol=1e-9)


def test_both_eyes_in_one_product_are_each_eyes_own_product_to_the_bit() -> None:
    rng = np.random.default_rng(8)
    matrix = _eye_outline_matrix()
    for _ in range(5000):
        eyes = rng.normal(0, 50, (2, 4, 2)) * rng.uniform(0.01, 10)
        face = SimpleNamespace(points=eyes.reshape(8, 2))
        both = _eye_openings(face, np.arange(8).reshape(2, 4))
        for k in range(2):
            assert both[k].tobytes() == np.einsum("skn,nd->skd", matrix, eyes[k]).tobytes()


@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
def test_pupil_centre_lies_inside_the_eye_opening(rs_id: str, emotion: str, identity: Identity):
    """The iris shows: its centre is inside the clip outline (paper anger's lid only reaches it)."""
    _, scene = scene_of(identity, emotion, rs_id)
    for circle in scene.circles:
        outline = sample(np.asarray(circle.clip))
        cx, cy = circle.center
        if rs_id == "paper" and emotion == "anger":
            # AU5+AU7 (+AU4): Table 3.14 raises the lower lid by half the opening, flat through the
            # pupil's centre. The disc's upper half must still show.
            assert inside(outline, (cx, cy - 0.5 * circle.radius))
            continue
        assert inside(outline, (cx, cy))


def test_paper_anger_keeps_the_pupil_centre_inside_the_narrowed_eye(identity: Identity):
    """Table 3.14's AU7 (pieY + 0.5 * opening) would put the lower lid through the pupil's centre; the
    pupil-in-opening relation keeps the centre at least a quarter of the opening from either lid."""
    face, scene = scene_of(identity, "anger", "paper")
    assert face.relations_acted["pupil-in-opening"] > 0.3
    for circle in scene.circles:
        side = circle.name.removeprefix("pupil")
        upper, lower = face.point(f"ps{side}")[1], face.point(f"pi{side}")[1]
        t = (circle.center[1] - upper) / (lower - upper)
        assert 0.25 < t < 0.75
        assert inside(sample(np.asarray(circle.clip)), circle.center)


# --- frames ------------------------------------------------------------------------------------

FRAME_RULESETS = ["paper", "refined"]


@pytest.mark.parametrize("rs_id", FRAME_RULESETS)
def test_head_and_face_frames_are_the_same_for_every_emotion(rs_id: str, identity: Identity):
    """One character, one frame: a series of stimuli shows the person at one size and place."""
    scenes = {e: scene_of(identity, e, rs_id)[1] for e in EMOTIONS}
    for intensity in (25.0, 60.0):
        for e in EMOTIONS:
            scenes[f"{e}-{intensity:g}"] = build_scene(express(identity, ExpressionSpec(e, intensity, ruleset=rs_id)))
    head = box_tuple(scenes["neutral"].head)
    face = box_tuple(scenes["neutral"].face)
    for name, scene in scenes.items():
        assert box_tuple(crop_box(scene, "head")) == pytest.approx(head, abs=1e-9), name
        assert box_tuple(scene.face) == pytest.approx(face, abs=1e-9), name


@pytest.mark.parametrize(("rs_id", "au"), [
    pytest.param(rs, au, id=f"{rs}-AU{au}")
    for rs in RULESETS for au in (16, 25, 26)])
def test_frame_is_the_same_for_any_one_jaw_unit(rs_id: str, au: int, identity: Identity):
    """A single mouth- or jaw-opening unit (AU16, AU25, AU26) stays inside the shared frame."""
    head = build_scene(express(identity, ExpressionSpec("neutral", ruleset=rs_id))).head
    scene = build_scene(express(identity, ExpressionSpec(aus={au: 1.0}, ruleset=rs_id)))
    assert box_tuple(crop_box(scene, "head")) == pytest.approx(box_tuple(head), abs=1e-9)


def test_several_jaw_units_widen_only_their_own_frame(identity: Identity):
    """AU26 + AU27 together drop the chin beyond the shared frame; that face's head crop grows to hold it."""
    shared = build_scene(express(identity, ExpressionSpec("neutral", ruleset="refined"))).head
    face = express(identity, ExpressionSpec(aus={26: 1.0, 27: 1.0}, ruleset="refined"))
    scene = build_scene(face)
    head = crop_box(scene, "head")
    contour = to_bezier(face.points[face.curve("contour").index], True).reshape(-1, 2)
    assert contains(head, contour) and box_tuple(scene.head) == pytest.approx(box_tuple(shared), abs=1e-9)
    assert head.y1 > shared.y1
    assert (head.x0, head.y0, head.x1) == pytest.approx((shared.x0, shared.y0, shared.x1), abs=1e-9)
    again = crop_box(build_scene(express(identity, ExpressionSpec("neutral", ruleset="refined"))), "head")
    assert box_tuple(again) == pytest.approx(box_tuple(shared), abs=1e-9)


@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
def test_head_frame_holds_every_stroke_at_full_intensity(rs_id: str, emotion: str, identity: Identity):
    """Every Bezier control point (so every drawn curve) and every pupil lies inside the head frame."""
    _, scene = scene_of(identity, emotion, rs_id)
    for stroke in scene.strokes:
        assert contains(scene.head, to_bezier(stroke.points, stroke.closed).reshape(-1, 2)), stroke.name
    for c in scene.circles:
        r = c.radius
        assert contains(scene.head, np.array([[c.center[0] - r, c.center[1] - r], [c.center[0] + r, c.center[1] + r]]))


def _variant_cases():
    for rs in RULESETS:
        for emotion in emotion_catalogue().emotions.values():
            for vid in emotion.variants:
                yield pytest.param(rs, emotion.id, vid, id=f"{rs}-{emotion.id}-{vid}")


@pytest.mark.parametrize(("rs_id", "emotion", "variant"), list(_variant_cases()))
def test_head_frame_holds_every_stroke_for_every_variant(rs_id: str, emotion: str, variant: str):
    """Every EMFACS variant at full intensity, on faces of both profiles, is drawn inside its head crop
    (the shared frame, widened for the variants that drop the jaw farther than any prototype)."""
    failures = []
    for seed, pop in IDENTITIES + [(2, POPULATIONS[0]), (1000, POPULATIONS[0])]:
        _, scene = scene_of(build_identity(seed, pop), emotion, rs_id, variant=variant)
        head = crop_box(scene, "head")
        for stroke in scene.strokes:
            if not contains(head, to_bezier(stroke.points, stroke.closed).reshape(-1, 2)):
                failures.append(f"{pop} seed {seed}: {stroke.name}")
    assert not failures, failures


@pytest.mark.parametrize(("rs_id", "emotion"), CASES)
def test_face_frame_holds_every_feature(rs_id: str, emotion: str, identity: Identity):
    """The "face only" crop runs hairline to chin and holds every feature's points."""
    face, scene = scene_of(identity, emotion, rs_id)
    for c in face.curves:
        if c.kind == "feature":
            assert contains(scene.face, face.points[c.index]), c.name
    assert scene.face.y0 == pytest.approx(identity.point("tr")[1])
    assert scene.face.y1 > face.point("gn")[1]


def _chin(face: ExpressedFace) -> float:
    """The lowest point the head outline can reach (its Bezier control points' hull)."""
    return float(to_bezier(face.points[face.curve("contour").index], True).reshape(-1, 2)[:, 1].max())


@pytest.mark.parametrize(("rs_id", "emotion", "variant"), list(_variant_cases()))
def test_face_crop_holds_the_chin_for_every_variant(rs_id: str, emotion: str, variant: str):
    """The face crop runs from the brows to below the chin: the variants that drop the jaw past the
    prototypes (surprise 27, 1+2+27, 5B+27; fear 20+27) lower it, with the frame's margin below."""
    for seed, pop in IDENTITIES + [(7, POPULATIONS[0])]:
        face, scene = scene_of(build_identity(seed, pop), emotion, rs_id, variant=variant)
        assert crop_box(scene, "face").y1 >= scene.face.y1 >= _chin(face) + 0.5 * FACE_MARGIN_MM - 1e-9, (pop, seed)


@pytest.mark.parametrize("aus", [{27: 1.0}, {26: 1.0, 27: 1.0}, {au: 1.0 for au in (1, 2, 5, 20, 25, 26, 27)}])
def test_face_crop_holds_the_chin_of_units_combined(aus: dict[int, float], identity: Identity):
    face = express(identity, ExpressionSpec(aus=aus, ruleset="refined"))
    scene = build_scene(face)
    assert scene.face.y1 >= _chin(face) + 0.5 * FACE_MARGIN_MM - 1e-9
    # Only downward: the brows, cheeks and the top of the crop stay where the frame puts them.
    frame = frame_of(identity.spec, "refined").face
    assert (scene.face.y0, scene.face.x0, scene.face.x1) == pytest.approx((frame.y0, frame.x0, frame.x1))
