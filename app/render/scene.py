"""What the renderer draws: strokes through control points, and circles, in face millimetres.

This is the hand-over point of the pipeline: the expression model produces a `Scene`, the
renderer turns it into SVG and PNG. Coordinates are millimetres in face space with the
origin at the vertex (top of the head), x to the image's right and y down.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


# Strokes and circles are made afresh for every face (about 40 per face), so they are plain
# slotted dataclasses: a frozen dataclass's __init__ costs four times as much.
@dataclass(slots=True)
class Stroke:
    """A smooth curve that passes through its control points (an interpolating spline)."""

    name: str  # stable curve name, e.g. "eye_upper_l" (l/r = the subject's left/right)
    points: np.ndarray  # (n, 2) float64, n >= 2
    closed: bool = False
    width: float = 1.0  # stroke width in mm before the caller's line-width scale
    kind: str = "feature"  # "feature" | "wrinkle" | "contour"


@dataclass(slots=True)
class Circle:
    name: str
    center: tuple[float, float]
    radius: float
    filled: bool = True
    width: float = 1.0
    # A closed outline the disc is clipped to, as cubic Bezier segments (k, 4, 2): the eye's
    # opening, so lids that close over the iris hide it.
    clip: np.ndarray | None = None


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


@dataclass(frozen=True)
class Scene:
    strokes: tuple[Stroke, ...]
    circles: tuple[Circle, ...]
    head: Box  # the whole head outline
    face: Box  # brows to chin, for the "face only" crop
    # The strokes' Bezier path points as computed while framing, (strokes, points, plan); the
    # SVG writer reuses them only while they belong to these very strokes.
    paths: tuple | None = field(default=None, compare=False, repr=False)

    def path_points(self) -> tuple | None:
        if self.paths is not None and self.paths[0] is self.strokes:
            return self.paths[1], self.paths[2]
        return None
