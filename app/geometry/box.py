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


def bounds(points: np.ndarray) -> Box:
    """The smallest box holding (n, 2) points."""
    # A column at a time and the ufuncs' own reduce: a face writes a few boxes, and NumPy's
    # axis-0 reduction over two columns, through ndarray.min, costs twice as much.
    xs, ys = points[:, 0], points[:, 1]
    return Box(float(_MIN(xs)), float(_MIN(ys)), float(_MAX(xs)), float(_MAX(ys)))
