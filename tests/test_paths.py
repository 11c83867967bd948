"""A scene's strokes as SVG path points: the same Bezier segments as each stroke's own spline."""

from __future__ import annotations

import numpy as np

from app.geometry.splines import to_bezier
from app.render.paths import path_plan, path_points, path_points_into, scene_beziers
from app.render.scene import Strokes
from tests.render_fixtures import face_scene


def test_scene_beziers_align_with_strokes() -> None:
    scene = face_scene(jitter=1.5, seed=3)
    batched = scene_beziers(scene)
    assert len(batched) == len(scene.strokes)
    for stroke, seg in zip(scene.strokes, batched, strict=True):
        np.testing.assert_allclose(seg, to_bezier(stroke.points, stroke.closed), atol=1e-12)


def test_path_points_are_the_beziers_laid_out_for_a_path() -> None:
    scene = face_scene(jitter=1.5, seed=4)
    points, plan = path_points(scene.strokes)
    for i, seg in enumerate(scene_beziers(scene)):
        rows = points[plan.row_start[i] : plan.row_start[i + 1]]
        np.testing.assert_allclose(rows[0], seg[0, 0], atol=1e-12)
        np.testing.assert_allclose(rows[1:].reshape(-1, 3, 2), seg[:, 1:], atol=1e-12)
        assert (plan.row_stroke[plan.row_start[i] : plan.row_start[i + 1]] == i).all()


def test_path_points_of_no_strokes() -> None:
    points, plan = path_points(())
    assert points.shape == (0, 2)
    assert plan.row_start.tolist() == [0]


def test_path_points_into_is_the_sparse_product_bit_for_bit() -> None:
    for seed in range(200):
        strokes = Strokes.pack(face_scene(jitter=1.5, seed=seed).strokes)
        plan = path_plan(strokes.layout.signature)
        out = np.zeros(2 * plan.matrix.shape[0])
        path_points_into(plan, strokes.points, out)
        assert out.tobytes() == (plan.matrix @ strokes.points).tobytes()
