"""Axis-aligned boxes in face millimetres (x to the image's right, y down)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Box:
    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return self.x1 - self.x0

    @property
    def height(self) -> float:
        return self.y1 - self.y0

    def union(self, other: Box) -> Box:
        return Box(min(self.x0, other.x0), min(self.y0, other.y0), max(self.x1, other.x1), max(self.y1, other.y1))


_MIN, _MAX = np.minimum.reduce, np.maximum.reduce


def edges(points: np.ndarray) -> tuple[float, float, float, float]:
    """x0, y0, x1, y1 of the smallest box holding (n > 0, 2) points, without making the Box."""
    # The ufuncs' own reduce along contiguous rows of the transposed copy: a face writes a few
    # boxes, and a reduction down a column (strided), or through ndarray.min, costs more.
    columns = points.T.copy()
    x0, y0 = _MIN(columns, axis=1).tolist()
    x1, y1 = _MAX(columns, axis=1).tolist()
    return x0, y0, x1, y1


def bounds(points: np.ndarray, around: Box | None = None) -> Box:
    """The smallest box holding (n, 2) points (and the box `around`: `around.union(bounds(points))`,
    without the box in between)."""
    x0, y0, x1, y1 = edges(points)
    if around is not None:
        return Box(min(around.x0, x0), min(around.y0, y0), max(around.x1, x1), max(around.y1, y1))
    return Box(x0, y0, x1, y1)
