"""A scene's strokes packed (app.render.scene): they read as Strokes, and a changed stroke is drawn changed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from app.render.scene import Scene, Stroke, Strokes, stroke_layout
from app.render.svg import render_svg
from tests.render_fixtures import face_scene


@pytest.fixture()
def scene() -> Scene:
    loose = face_scene(jitter=0.5, seed=2)
    return dataclasses.replace(loose, strokes=Strokes.pack(loose.strokes))


def test_packed_strokes_read_as_the_strokes_they_pack(scene: Scene) -> None:
    loose = face_scene(jitter=0.5, seed=2).strokes
    assert len(scene.strokes) == len(loose)
    for packed, stroke in zip(scene.strokes, loose, strict=True):
        assert (packed.name, packed.closed, packed.width, packed.kind) == (stroke.name, stroke.closed, stroke.width,
                                                                           stroke.kind)
        assert np.array_equal(packed.points, stroke.points)
    assert scene.strokes[-1] is list(scene.strokes)[-1]  # made once


def test_packed_and_loose_strokes_draw_the_same_bytes(scene: Scene) -> None:
    loose = face_scene(jitter=0.5, seed=2)
    assert render_svg(scene) == render_svg(loose)


def test_equal_layouts_are_one_object() -> None:
    a = Strokes.pack(face_scene(seed=1).strokes)
    b = Strokes.pack(face_scene(jitter=1.0, seed=9).strokes)
    assert a.layout is b.layout
    assert stroke_layout(("x",), ("feature",), (False,), (2,)) is not a.layout


@pytest.mark.parametrize("change", ["points", "width", "points in place"])
def test_a_stroke_changed_after_reading_is_drawn_changed(scene: Scene, change: str) -> None:
    before = render_svg(scene)
    stroke = next(s for s in scene.strokes if s.name == "lip_upper")
    if change == "points":
        stroke.points = stroke.points + 3.0
    elif change == "width":
        stroke.width = 2.5
    else:
        stroke.points += 3.0
    loose = dataclasses.replace(scene, strokes=tuple(Stroke(s.name, s.points.copy(), s.closed, s.width, s.kind)
                                                     for s in scene.strokes))
    assert render_svg(scene) != before
    assert render_svg(scene) == render_svg(loose)
