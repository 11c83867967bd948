"""What the renderer draws: strokes through control points, and circles, in face millimetres.

This is the hand-over point of the pipeline: the model produces a `Scene`, the renderer turns
it into SVG and PNG and knows nothing else about faces. Coordinates are millimetres in face
space with the origin at the vertex (top of the head), x to the image's right and y down.

A scene's strokes are any sequence of `Stroke`s. The model hands them over packed
(`Strokes`): every stroke's points in one array, laid out by a `StrokeLayout` that the faces
drawing the same curves share, so that a writer plans its work once per layout and then
handles a face's points in a few array operations. A packed sequence still reads as
`Stroke`s (made on first reading) for the manifest and the animations.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import overload

import numpy as np

from app.geometry.box import Box

__all__ = ["Box", "Circle", "Scene", "Stroke", "StrokeLayout", "Strokes", "stroke_layout"]


# Strokes and circles are made afresh for every face (about 40 per face), so they are plain
# slotted dataclasses: a frozen dataclass's __init__ costs four times as much.
@dataclass(slots=True)
class Stroke:
    """A smooth curve that passes through its control points (an interpolating spline)."""

    name: str  # stable curve name, e.g. "eye_upper_l" (l/r = the subject's left/right); never drawn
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


# eq=False: a layout is compared and hashed by identity, so that the writers' caches keyed by
# it cost a pointer, not a walk over its tuples; `stroke_layout` makes equal layouts one object.
@dataclass(frozen=True, eq=False)
class StrokeLayout:
    """A sequence of strokes apart from their points and widths: names, kinds, closed flags and
    point counts."""

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    closed: tuple[bool, ...]
    counts: tuple[int, ...]

    @cached_property
    def signature(self) -> tuple[tuple[int, bool], ...]:
        """(point count, closed) per stroke: what the Bezier conversion depends on."""
        return tuple(zip(self.counts, self.closed))

    @cached_property
    def starts(self) -> tuple[int, ...]:
        """Each stroke's first row in the packed points, then the total."""
        return tuple(np.cumsum((0, *self.counts)).tolist())


@lru_cache(maxsize=1024)
def stroke_layout(names: tuple[str, ...], kinds: tuple[str, ...], closed: tuple[bool, ...],
                  counts: tuple[int, ...]) -> StrokeLayout:
    """The one layout object of these strokes (equal layouts are the same object)."""
    return StrokeLayout(names, kinds, closed, counts)


class Strokes(Sequence[Stroke]):
    """Strokes packed: a layout, every stroke's points in one (rows, 2) array, and their widths.

    Read as a sequence it gives `Stroke`s, made once, whose points are views of the packed
    array; a stroke changed afterwards (its points or width replaced) is packed anew by `pack`.
    """

    __slots__ = ("_items", "_made", "layout", "points", "widths")

    def __init__(self, layout: StrokeLayout, points: np.ndarray, widths: tuple[float, ...]) -> None:
        self.layout = layout
        self.points = points
        self.widths = widths
        self._items: tuple[Stroke, ...] | None = None
        self._made: tuple[tuple[str, np.ndarray, bool, float, str], ...] = ()

    @classmethod
    def pack(cls, strokes: Sequence[Stroke]) -> Strokes:
        """Any sequence of strokes, packed (a packed one as it is, unless a stroke read from it was changed)."""
        if isinstance(strokes, Strokes) and strokes._unchanged():
            return strokes
        strokes = tuple(strokes)
        layout = stroke_layout(tuple(s.name for s in strokes), tuple(s.kind for s in strokes),
                               tuple(bool(s.closed) for s in strokes), tuple(len(s.points) for s in strokes))
        points = np.concatenate([s.points for s in strokes], dtype=np.float64) if strokes else np.zeros((0, 2))
        return cls(layout, points, tuple(s.width for s in strokes))

    def _unchanged(self) -> bool:
        """Whether every Stroke handed out still holds what it was made with."""
        if self._items is None:
            return True
        return all(s.name == n and s.points is p and s.closed == c and s.width == w and s.kind == k
                   for s, (n, p, c, w, k) in zip(self._items, self._made))

    def _strokes(self) -> tuple[Stroke, ...]:
        if self._items is None:
            lay, starts = self.layout, self.layout.starts
            self._made = tuple((lay.names[k], self.points[starts[k]:starts[k + 1]], lay.closed[k], self.widths[k],
                                lay.kinds[k]) for k in range(len(lay.names)))
            self._items = tuple(Stroke(*made) for made in self._made)
        return self._items

    def __len__(self) -> int:
        return len(self.layout.names)

    @overload
    def __getitem__(self, index: int) -> Stroke: ...
    @overload
    def __getitem__(self, index: slice) -> tuple[Stroke, ...]: ...
    def __getitem__(self, index: int | slice) -> Stroke | tuple[Stroke, ...]:
        return self._strokes()[index]

    def __iter__(self) -> Iterator[Stroke]:
        return iter(self._strokes())


@dataclass(frozen=True)
class Scene:
    strokes: Sequence[Stroke]  # a tuple of Strokes, or packed (Strokes)
    circles: tuple[Circle, ...]
    # The frame: for the whole head, a box the drawn strokes are added to (so a lip below the
    # chin is not cut off); for the "face only" crop, the crop itself.
    head: Box
    face: Box
