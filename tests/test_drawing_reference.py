"""The pipeline draws what the straightforward drawing draws (tests/reference_drawing.py), to the byte.

The pipeline plans per expression, per curve layout and per widths, and works on whole arrays;
these tests draw random requests - emotions at any intensity, blends, action-unit vectors,
variants, both rule sets, asymmetry, populations, crops, colours, sizes, line widths, padding -
both ways and compare the SVG bytes, and the expressed points, frames and scenes bit for bit.
Each request is drawn twice, so that both a plan's first use and its reuse are compared.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app import pipeline
from app.grammar.emotions import emotion_catalogue
from app.grammar.expression_spec import ActionUnits, Blend
from app.grammar.frame import frame_of
from app.request import FaceRequest
from tests import reference_drawing as reference
from tests.conftest import EMOTIONS, RULESETS

POPULATIONS = (None, "naw-18-25-female", "naw-18-25-male", "kenyan-18-30", "hk-chinese-18-35-female", "3dfn-7-male",
               "saudi-20-24", "naw-18-25-female:30,iranian-adult-male:70")
UNITS = emotion_catalogue().known_aus
COLOURS = ("#000000", "#1f3a93", "navy", "#abc")


@st.composite
def expressions(draw: st.DrawFn) -> dict:
    kind = draw(st.sampled_from(["emotion", "blend", "aus"]))
    intensity = draw(st.one_of(st.sampled_from([0, 25, 50, 100]), st.floats(0, 100)))
    out: dict = {"intensity": intensity, "ruleset": draw(st.sampled_from([None, *RULESETS]))}
    if kind == "blend":
        names = draw(st.lists(st.sampled_from(EMOTIONS[1:]), min_size=2, max_size=3, unique=True))
        out["blend"] = Blend.of({e: draw(st.floats(1, 100)) for e in names})
        out["variant"] = draw(st.sampled_from([None, "random", "table-2.2"]))
    else:
        out["emotion"] = draw(st.sampled_from(EMOTIONS))
        variants = list(emotion_catalogue().emotions[out["emotion"]].variants)
        out["variant"] = draw(st.sampled_from([None, "random", *variants]))
    if kind == "aus" or draw(st.booleans()):
        units = draw(st.lists(st.sampled_from(UNITS), min_size=1, max_size=6, unique=True))
        out["aus"] = ActionUnits.of({u: draw(st.floats(0, 1)) for u in units})
    return out


@st.composite
def requests(draw: st.DrawFn) -> FaceRequest:
    seed = draw(st.one_of(st.integers(0, 2**63 - 1), st.text(min_size=1, max_size=12)))
    drawing = {
        "size": draw(st.integers(32, 2048)),
        "crop": draw(st.sampled_from(["head", "face"])),
        "stroke": draw(st.sampled_from(COLOURS)),
        "background": draw(st.sampled_from(["#ffffff", "transparent", "#f0e8d8"])),
        "line_width": draw(st.floats(0.25, 4)),
        "padding": draw(st.floats(0, 0.5)),
    }
    return FaceRequest.of(seed=seed, population=draw(st.sampled_from(POPULATIONS)),
                          asymmetry=draw(st.one_of(st.just(0.0), st.floats(0, 1))), **draw(expressions()), **drawing)


def assert_same_model(request: FaceRequest) -> None:
    composed = pipeline.compose(request)
    face, scene = composed.face, composed.scene
    ref_face, ref_scene = reference.compose(request)
    assert np.array_equal(face.points, ref_face.points)
    assert (face.variants, face.vector, face.applied_units) == (ref_face.variants, ref_face.vector,
                                                               ref_face.applied_units)
    assert face.widths == ref_face.widths
    assert face.relations_acted == ref_face.relations_acted
    assert frame_of(request.identity, face.ruleset.id) == reference.frame(face.identity, face.ruleset.id)
    assert (scene.head, scene.face) == (ref_scene.head, ref_scene.face)
    assert [(s.name, s.closed, s.width, s.kind) for s in scene.strokes] == [
        (s.name, s.closed, s.width, s.kind) for s in ref_scene.strokes]
    for s, r in zip(scene.strokes, ref_scene.strokes, strict=True):
        assert np.array_equal(s.points, r.points), s.name
    for c, r in zip(scene.circles, ref_scene.circles, strict=True):
        assert (c.name, c.center, c.radius, c.filled, c.width) == (r.name, r.center, r.radius, r.filled, r.width)
        assert np.array_equal(c.clip, r.clip)


@settings(max_examples=150, deadline=None)
@given(requests())
def test_random_requests_draw_the_reference_bytes(request: FaceRequest) -> None:
    expected = reference.render_svg(request)
    assert pipeline.render(request) == expected
    assert pipeline.render(request) == expected  # the plans made by the first drawing, reused


@settings(max_examples=60, deadline=None)
@given(requests())
def test_random_requests_express_frame_and_depict_as_the_reference(request: FaceRequest) -> None:
    assert_same_model(request)


@pytest.mark.parametrize("ruleset", RULESETS)
@pytest.mark.parametrize("emotion", EMOTIONS)
@pytest.mark.parametrize("intensity", [0, 35, 100])
def test_every_emotion_draws_the_reference_bytes(emotion: str, ruleset: str, intensity: float) -> None:
    for seed, crop in ((3, "head"), ("participant-9", "face")):
        request = FaceRequest.of(emotion=emotion, intensity=intensity, ruleset=ruleset, seed=seed, crop=crop)
        assert pipeline.render(request) == reference.render_svg(request)
        assert_same_model(request)


def test_the_reference_is_not_the_pipeline() -> None:
    """The reference writes its own numbers: a stroke moved by 0.01 mm changes its bytes."""
    request = FaceRequest.of(emotion="fear", intensity=60, seed=12)
    face, scene = reference.compose(request)
    moved = reference.Scene(tuple(reference.Stroke(s.name, s.points + 0.01, s.closed, s.width, s.kind)
                                  for s in scene.strokes), scene.circles, scene.head, scene.face)
    assert reference.svg(moved, request.drawing) != pipeline.render(request)
    assert reference.svg(scene, request.drawing) == pipeline.render(request)
