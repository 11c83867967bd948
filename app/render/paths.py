"""A scene's strokes as SVG path points: every stroke's Bezier segments from one sparse product.

A stroke's path is its M point followed by three points per C segment (see
`app.geometry.splines` for why each is a fixed linear map of the stroke's points). The
strokes of a face repeat their shapes from face to face, so the block-diagonal map of all
of them is built once per sequence of shapes and cached.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from itertools import pairwise

import numpy as np
from scipy import sparse

try:  # the routine csr_array @ ndarray runs, without its dispatch (several us for a face)
    from scipy.sparse._sparsetools import csr_matvecs as _csr_matvecs
except ImportError:  # pragma: no cover - a SciPy that moved it: the public product
    _csr_matvecs = None

from app.geometry.splines import bezier_matrix
from app.render.scene import Scene, Stroke, Strokes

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
    packed = Strokes.pack(strokes)
    plan = path_plan(packed.layout.signature)
    if not len(packed):
        return np.zeros((0, 2)), plan
    return plan.matrix @ packed.points, plan


def path_points_into(plan: PathPlan, points: np.ndarray, out: np.ndarray) -> None:
    """`plan.matrix @ points` (points (n, 2)) written into `out`, a C-contiguous float64 run of
    zeros of 2 * rows: the same CSR routine as the public product, so the same sums bit for bit."""
    matrix = plan.matrix
    rows, columns = matrix.shape
    x = np.ascontiguousarray(points, dtype=np.float64)
    if _csr_matvecs is None or x.shape != (columns, 2):
        out[:] = (matrix @ x).reshape(-1)
        return
    _csr_matvecs(rows, columns, 2, matrix.indptr, matrix.indices, matrix.data, x.reshape(-1), out)


def scene_beziers(scene: Scene) -> list[np.ndarray]:
    """Bezier segments, (segments, 4, 2) per stroke, aligned with scene.strokes.

    All strokes come from one sparse product (see path_points), so these are exactly the
    control points the SVG writer uses.
    """
    points, plan = path_points(scene.strokes)
    segments = points[plan.segment_rows]
    bounds = plan.segment_start.tolist()
    return [segments[a:b] for a, b in pairwise(bounds)]
