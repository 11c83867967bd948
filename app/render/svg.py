"""A Scene as one small, stable SVG document.

The document carries the drawing and nothing else: no title, description, comments, ids,
classes or data attributes, so a face inlined in a page does not give its emotion,
intensity or seed away. Its shape is fixed:

    <svg xmlns=... width=size height=size viewBox="x y side side">
    <rect .../>                                         (unless the background is None)
    <g fill="none" stroke=... stroke-linecap="round" stroke-linejoin="round">
      <g stroke-width="w"><path d="M..C.."/>...</g>     (strokes sharing a width)
      <path stroke-width="w" d="..."/>                  (a width used by one stroke only)
      <circle ... stroke-width="w"/>                    (open circles)
    </g>
    <defs><clipPath id="k..."><path d="M..C..Z"/></clipPath>...</defs>   (eye openings)
    <g fill=stroke colour><circle [clip-path="url(#k...)"] .../>...</g>   (filled circles)
    </svg>

A clip path's id is "k" and 12 hex digits of a hash of its own path data: it says nothing
about the face, and two faces inlined in one page can share an id only when their clip
outlines are identical, in which case either definition draws the same.

Numbers are face millimetres rounded to 0.01 mm (0.08 px at 2048 px for a head), stroke
widths to 0.001 mm, written shortest-form: no trailing zeros or bare point, never "-0"
("12.3", "-0.05", "7"). Stroke coordinates must lie within +-999.99 mm (ValueError
otherwise, which also catches NaN). The viewBox is rounded outwards so that it always
contains the crop box. Strokes are grouped by width, narrowest first and in scene order
within a group; with one colour and opaque paint the drawing order does not show. A stroke
or circle of width <= 0 is left out; a positive width is never written as 0. Filled
circles (pupils) are discs of their radius, not outlined, so the line width scale does
not change their size.

Speed: a face has ~1,000 coordinates. They are spelled by NumPy in one pass
(`app.render.numbers`), and what the strokes' markup depends on apart from their points (which
rows are written in what order, the byte before each number, the width groups' tags) is
planned once per stroke layout and widths (`app.render.stroke_markup`), so a face's strokes
cost one sparse product (written straight into the array the document's numbers are spelled
from), their share of one spelling pass, a split and a join per width group.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from app.geometry.box import Box, bounds, edges
from app.render.numbers import fixed, fixed_cents, fixed_mm, runs_prefix, runs_slices, spell_laid_out
from app.render.numbers import spell as _spell
from app.render.options import RenderOptions
from app.render.paths import path_points, path_points_into
from app.render.scene import Circle, Scene, Stroke, StrokeLayout, Strokes
from app.render.stroke_markup import PATH_START, layout_plan, markup, width_groups

__all__ = ["RenderOptions", "clip_data", "crop_box", "fixed", "fixed_mm", "path_data", "render_svg", "view_box",
           "stroke_reach", "view_box_text", "width_text"]


def _view_box(box: Box, padding: float, reach: float = 0.0) -> tuple[int, int, int]:
    """(x, y, side) in 0.01 mm: a square centred on the box, rounded outwards to contain it, its
    padding at least `reach` (half the widest line: how far ink reaches beyond a path)."""
    return _view_box_of(box.x0, box.y0, box.x1, box.y1, padding, reach)


def _view_box_of(x0: float, y0: float, x1: float, y1: float, padding: float,
                 reach: float = 0.0) -> tuple[int, int, int]:
    """`_view_box` of the box with these edges (the writer's own crop box is never made a Box)."""
    span = max(x1 - x0, y1 - y0)
    # A padding too small to hold half a line (padding=0) would cut the head's outline at the edge.
    half = max(span * (0.5 + padding), span * 0.5 + reach)
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    # Rounding to 1e-6 first keeps float noise (-920.0000000001) from widening the box.
    left, top = math.floor(round((cx - half) * 100, 6)), math.floor(round((cy - half) * 100, 6))
    right, bottom = math.ceil(round((cx + half) * 100, 6)), math.ceil(round((cy + half) * 100, 6))
    return left, top, max(right - left, bottom - top)


def _crop_box(scene: Scene, crop: str, points: np.ndarray) -> Box:
    if crop == "face":
        return scene.face
    return bounds(points, scene.head) if len(points) else scene.head


def crop_box(scene: Scene, crop: str) -> Box:
    """What a crop shows: "face" as the scene frames it; "head" the frame and every stroke drawn
    (each Bezier segment lies inside its control points' hull), so a lip below the chin shows."""
    return _crop_box(scene, crop, path_points(scene.strokes)[0])


def _reach(widths: Iterable[float], circles: Iterable[Circle], line_width: float) -> float:
    """Half the widest line in mm, of strokes and open circles: how far the ink of a line reaches
    beyond the path it follows."""
    return 0.5 * line_width * max([0.0, *widths, *(c.width for c in circles if not c.filled and c.radius > 0)])


def stroke_reach(scenes: Sequence[Scene], line_width: float) -> float:
    """`_reach` of the widest line of any of the scenes."""
    return max((_reach(Strokes.pack(s.strokes).widths, s.circles, line_width) for s in scenes), default=0.0)


def view_box(scene: Scene, options: RenderOptions) -> tuple[float, float, float]:
    """The SVG's viewBox as (x, y, side) in face millimetres, as written."""
    x, y, side = _view_box(crop_box(scene, options.crop), options.padding, stroke_reach((scene,), options.line_width))
    return x / 100, y / 100, side / 100


@lru_cache(maxsize=64)
def _clip_prefix(numbers: int) -> np.ndarray:
    """Prefix bytes for a closed outline's numbers: "M" x "," y "C" x "," y " " x ...."""
    prefix = np.full(numbers, ord(","), dtype=np.uint8)
    prefix[0::2] = ord(" ")
    prefix[0], prefix[2::6] = ord("M"), ord("C")
    prefix.setflags(write=False)
    return prefix


@lru_cache(maxsize=16)
def _outline_rows(segments: int) -> np.ndarray:
    """The rows of a closed outline's (segments * 4, 2) Bezier points that its path writes: the
    start, then each segment's two controls and end."""
    rows = np.concatenate([[0], (4 * np.arange(segments)[:, None] + np.arange(1, 4)).reshape(-1)])
    rows.setflags(write=False)
    return rows


def _outline_numbers(outline: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A closed outline's numbers and prefixes, for `spell`."""
    values = outline.reshape(-1, 2).take(_outline_rows(len(outline)), axis=0).reshape(-1)
    return values, _clip_prefix(values.size)


@dataclass(frozen=True)
class _NumbersPlan:
    """How a document's numbers are spelled in one pass, in three runs laid out in one array (see
    `runs_slices`) - the strokes' path points, the clip outlines, each circle's centre and radius."""

    prefix: np.ndarray  # every number's prefix, as `runs_prefix`
    clip_rows: np.ndarray  # the rows of the outlines' stacked Bezier points that are written
    size: int  # the array's length
    points: slice  # where each run lies in it
    outlines: slice
    circles: slice


@lru_cache(maxsize=256)
def _numbers_plan(layout: StrokeLayout, outlines: tuple[int, ...], circles: int) -> _NumbersPlan:
    """The plan for strokes of this layout, clip outlines of these segment counts and `circles` circles."""
    rows = [4 * sum(outlines[:k]) + _outline_rows(n) for k, n in enumerate(outlines)]
    clip_prefix = [_clip_prefix(2 * len(r)) for r in rows]
    runs = [layout_plan(layout)[1], np.concatenate([np.zeros(0, np.uint8), *clip_prefix]),
            np.full(3 * circles, ord(" "), dtype=np.uint8)]
    clip_rows = np.concatenate([np.zeros(0, np.intp), *rows])
    clip_rows.setflags(write=False)
    size, (points, clips, discs) = runs_slices(tuple(len(r) for r in runs))
    return _NumbersPlan(runs_prefix(runs), clip_rows, size, points, clips, discs)


def _clip_path(spelled: bytes) -> tuple[bytes, bytes]:
    """(id, <clipPath> element) of a spelled closed outline, its leading "M" left off."""
    d = b"M%sZ" % spelled
    ident = b"k" + hashlib.blake2b(d, digest_size=6).hexdigest().encode()
    return ident, b'<clipPath id="%s"><path d="%s"/></clipPath>' % (ident, d)


_CIRCLE = b'<circle cx="%s" cy="%s" r="%s"'
_SVG_OPEN = b'<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="%s %s %s %s">'
_RECT = b'<rect x="%s" y="%s" width="%s" height="%s" fill="%s"/>'
_LINES_OPEN = b'<g fill="none" stroke="%s" stroke-linecap="round" stroke-linejoin="round">'


def render_svg(scene: Scene, options: RenderOptions = RenderOptions()) -> bytes:
    """The scene as an SVG document of options.size px square."""
    strokes = Strokes.pack(scene.strokes)
    line_width = options.line_width
    shown = [c for c in scene.circles if c.width * line_width > 0 and c.radius > 0]
    clipped = [c for c in shown if c.filled and c.clip is not None]
    # Every number of the document in one spelling pass: strokes, clip outlines, circles, each
    # run written straight into its place in one array.
    plan = _numbers_plan(strokes.layout, tuple([len(c.clip) for c in clipped]), len(shown))
    values = np.zeros(plan.size)
    points = values[plan.points].reshape(-1, 2)
    if len(strokes):
        path_points_into(layout_plan(strokes.layout)[0], strokes.points, values[plan.points])
    if clipped:
        outlines = np.concatenate([c.clip.reshape(-1, 2) for c in clipped], dtype=np.float64)
        # The rows are all in range: mode "clip" only spares the copy of `out` that "raise" makes.
        outlines.take(plan.clip_rows, axis=0, out=values[plan.outlines].reshape(-1, 2), mode="clip")
    if shown:
        values[plan.circles] = [v for c in shown for v in (*c.center, c.radius)]
    reach = _reach(strokes.widths, shown, line_width)
    if options.crop == "face":
        box = scene.face
        x, y, side = map(fixed_cents, _view_box_of(box.x0, box.y0, box.x1, box.y1, options.padding, reach))
    else:
        head = scene.head
        x0, y0, x1, y1 = edges(points) if len(points) else (head.x0, head.y0, head.x1, head.y1)
        # The head frame's union with the strokes' bounds, as `bounds(points, scene.head)` makes it.
        x, y, side = map(fixed_cents, _view_box_of(min(head.x0, x0), min(head.y0, y0), max(head.x1, x1),
                                                   max(head.y1, y1), options.padding, reach))
    paths, clip_text, circle_text = spell_laid_out(values, plan.prefix)
    colour = options.stroke.encode()
    parts = [_SVG_OPEN % (options.size, options.size, x, y, side, side)]
    if options.background is not None:
        parts.append(_RECT % (x, y, side, side, options.background.encode()))
    lines = markup(width_groups(strokes.layout, strokes.widths, line_width), paths)
    outline_texts = iter(clip_text.split(b"M")[1:])  # one per clipped circle, in order
    numbers = circle_text.split(b" ")[1:]
    filled, clips = [], {}
    for k, c in enumerate(shown):
        circle = _CIRCLE % tuple(numbers[3 * k:3 * k + 3])
        if c.filled:
            # A pupil is a disc of its anthropometric radius, whatever the line width.
            if c.clip is not None:
                ident, element = _clip_path(next(outline_texts))
                clips[ident] = element
                filled.append(circle + b' clip-path="url(#%s)"/>' % ident)
            else:
                filled.append(circle + b"/>")
        else:
            w = c.width * line_width
            lines.append(circle + b' stroke-width="%s"/>' % fixed(max(round(w * 1000), 1), 3).encode())
    if lines:
        parts += (_LINES_OPEN % colour, *lines, b"</g>")
    if clips:
        parts += (b"<defs>", *clips.values(), b"</defs>")
    if filled:
        parts += (b'<g fill="%s">' % colour, *filled, b"</g>")
    parts.append(b"</svg>")
    return b"".join(parts)


# Spelling for writers of other documents from the same scenes (app.render.animated_svg): the
# pieces of render_svg's markup, digit for digit, one at a time.


def path_data(strokes: Sequence[Stroke]) -> list[bytes]:
    """Each stroke's `d` attribute, as render_svg writes it."""
    points, _ = path_points(strokes)
    _, prefix = layout_plan(Strokes.pack(strokes).layout)
    return [b"M" + chunk for chunk in _spell(points.reshape(-1), prefix).split(PATH_START)[1:]]


def width_text(width: float, line_width: float) -> bytes:
    """A stroke's or an open circle's stroke-width as written; b"0" where render_svg leaves it out."""
    w = width * line_width
    return fixed(max(round(w * 1000), 1), 3).encode() if w > 0 else b"0"


def clip_data(outline: np.ndarray) -> bytes:
    """The `d` of a clip path for a closed outline given as Bezier segments (k, 4, 2)."""
    return _spell(*_outline_numbers(outline)) + b"Z"


def view_box_text(box: Box, padding: float, reach: float = 0.0) -> tuple[bytes, bytes, bytes]:
    """x, y and side of the viewBox render_svg writes for a crop box (`reach`: `stroke_reach`)."""
    x, y, side = map(fixed_cents, _view_box(box, padding, reach))
    return x, y, side
