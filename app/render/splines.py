"""Strokes as cubic Bezier curves: interpolating cubic splines, converted exactly.

The source paper (section 3.2) draws each facial feature as a cubic B-spline over a few
control points, mostly three. A B-spline approximates its control points: the curve passes
near them, not through them. Our control points are anthropometric landmarks that lie ON
the feature (an eye's upper curve passes through en, ps and ex), so a stroke here is an
INTERPOLATING cubic spline: C2-continuous and through every point.

Parameterization is uniform, t = 0, 1, ..., n-1. With so few points per stroke a chordal or
centripetal parameterization buys little shape, while uniform knots make the whole
conversion a fixed linear map of the points: the derivatives D solve a tridiagonal (open)
or cyclic (closed) system whose matrix depends only on n, so D = K(n) P. End conditions:
natural (zero curvature) for open strokes, periodic for closed ones; a 2-point open stroke
comes out as a straight line.

Each spline segment is a cubic Hermite piece, which is exactly a cubic Bezier with
B0 = P_i, B1 = P_i + D_i/3, B2 = P_{i+1} - D_{i+1}/3, B3 = P_{i+1}. Every Bezier control
point is thus a fixed linear combination of the stroke's points. The matrix is built once
per (n, closed); a face's strokes, whose shapes (n, closed) repeat from face to face, get
one block-diagonal sparse matrix, cached per sequence of shapes, so all of a face's curves
come from a single sparse product.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import pairwise

import numpy as np
from scipy import sparse

from app.render.scene import Scene, Stroke


def _derivative_matrix(n: int, closed: bool) -> np.ndarray:
    """K with D = K @ P: the spline's first derivatives at the points, per unit of t."""
    a = np.zeros((n, n))
    r = np.zeros((n, n))
    for i in range(n):
        if closed:
            # Accumulate with += so that n == 2 (both neighbours are the same point) works.
            prev, nxt = (i - 1) % n, (i + 1) % n
            a[i, i] += 4.0
            a[i, prev] += 1.0
            a[i, nxt] += 1.0
            r[i, nxt] += 3.0
            r[i, prev] -= 3.0
        elif i == 0:
            a[0, 0], a[0, 1] = 2.0, 1.0
            r[0, 0], r[0, 1] = -3.0, 3.0
        elif i == n - 1:
            a[i, i - 1], a[i, i] = 1.0, 2.0
            r[i, i - 1], r[i, i] = -3.0, 3.0
        else:
            a[i, i - 1], a[i, i], a[i, i + 1] = 1.0, 4.0, 1.0
            r[i, i - 1], r[i, i + 1] = -3.0, 3.0
    return np.linalg.solve(a, r)


@lru_cache(maxsize=64)
def bezier_matrix(n: int, closed: bool) -> np.ndarray:
    """M of shape (segments, 4, n): the Bezier control points of each segment are M @ P.

    An open stroke has n-1 segments, a closed one n (the last returns to the first point).
    The returned array is shared and read-only.
    """
    if n < 2:
        raise ValueError(f"a stroke needs at least 2 points, got {n}")
    k = _derivative_matrix(n, closed)
    eye = np.eye(n)
    segments = n if closed else n - 1
    m = np.empty((segments, 4, n))
    for i in range(segments):
        j = (i + 1) % n
        m[i, 0] = eye[i]
        m[i, 1] = eye[i] + k[i] / 3.0
        m[i, 2] = eye[j] - k[j] / 3.0
        m[i, 3] = eye[j]
    m.setflags(write=False)
    return m


def to_bezier(points: np.ndarray, closed: bool) -> np.ndarray:
    """The cubic Bezier segments, shape (segments, 4, 2), of the spline through `points`."""
    p = np.asarray(points, dtype=np.float64)
    m = bezier_matrix(p.shape[0], closed)
    return (m.reshape(-1, p.shape[0]) @ p).reshape(m.shape[0], 4, 2)


START, FIRST_CONTROL = 1, 2  # roles of a path's first two points in PathPlan.row_role


@dataclass(frozen=True)
class PathPlan:
    """How to turn a scene's concatenated stroke points into SVG path points in one product.

    A stroke's path points are its M point followed by three points per C segment:
    P0, B1, B2, P1, B1, B2, P2, ... The block-diagonal sparse `matrix` maps all strokes'
    points, concatenated, to all strokes' path points; a sparse product is much cheaper
    than per-stroke or per-point-count products for a face's few hundred points.
    """

    matrix: sparse.csr_array  # (rows, points)
    row_start: np.ndarray  # (strokes + 1,) first output row of each stroke, then the total
    row_stroke: np.ndarray  # (rows,) which stroke each output row belongs to
    row_role: np.ndarray  # (rows,) uint8: START (the M point), FIRST_CONTROL, or 0 (any other point)
    segment_rows: np.ndarray  # (segments, 4) the rows holding each Bezier segment's 4 points
    segment_start: np.ndarray  # (strokes + 1,) first segment of each stroke, then the total


def path_matrix(n: int, closed: bool) -> np.ndarray:
    """(1 + 3 * segments, n): the path point sequence P0, B1, B2, P1, ... as a map of P."""
    m = bezier_matrix(n, closed)
    return np.concatenate([m[0, :1], m[:, 1:].reshape(-1, n)])


@lru_cache(maxsize=256)
def path_plan(signature: tuple[tuple[int, bool], ...]) -> PathPlan:
    """The plan for strokes with the given sequence of (point count, closed)."""
    blocks = [path_matrix(n, closed) for n, closed in signature]
    row_start = np.cumsum([0] + [b.shape[0] for b in blocks]).astype(np.intp)
    row_stroke = np.repeat(np.arange(len(blocks)), np.diff(row_start))
    row_role = np.zeros(row_start[-1], dtype=np.uint8)
    row_role[row_start[:-1]] = START
    row_role[row_start[:-1] + 1] = FIRST_CONTROL
    # Consecutive segments share an end point: a stroke's segment j is its rows 3j..3j+3.
    first_rows = [r0 + 3 * np.arange((b.shape[0] - 1) // 3) for r0, b in zip(row_start, blocks)]
    segment_rows = np.concatenate([np.zeros(0, np.intp), *first_rows])[:, None] + np.arange(4)
    segment_start = np.cumsum([0] + [len(f) for f in first_rows]).astype(np.intp)
    matrix = sparse.csr_array(sparse.block_diag(blocks, format="csr") if blocks else (0, 0))
    for a in (row_start, row_stroke, row_role, segment_rows, segment_start):
        a.setflags(write=False)
    return PathPlan(matrix, row_start, row_stroke, row_role, segment_rows, segment_start)


def path_points(strokes: Sequence[Stroke]) -> tuple[np.ndarray, PathPlan]:
    """Every stroke's path points stacked, shape (rows, 2), and the plan that locates them."""
    plan = path_plan(tuple([(len(s.points), s.closed) for s in strokes]))
    if not strokes:
        return np.zeros((0, 2)), plan
    points = np.concatenate([s.points for s in strokes], dtype=np.float64)
    return plan.matrix @ points, plan


def scene_beziers(scene: Scene) -> list[np.ndarray]:
    """Bezier segments, (segments, 4, 2) per stroke, aligned with scene.strokes.

    All strokes come from one sparse product (see path_points), so these are exactly the
    control points the SVG writer uses.
    """
    points, plan = path_points(scene.strokes)
    segments = points[plan.segment_rows]
    bounds = plan.segment_start.tolist()
    return [segments[a:b] for a, b in pairwise(bounds)]
