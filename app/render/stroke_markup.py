"""How the SVG writer groups a layout's strokes by width: planned once per layout and widths.

`render_svg` writes a scene's strokes as <path>s grouped by stroke width, narrowest first and
in scene order within a group, and leaves out the strokes of width 0. Every stroke's path data
is spelled in path order, in the document's one spelling pass (`app.render.numbers`), each
path's first number after a marker byte, so one split cuts the paths apart; which paths go in
which group with which tags depends only on the layout and the widths, so it is planned once
for all the faces that share them (one expression of many characters), and a face's strokes
cost their share of the spelling pass, one split and a join per group.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from app.render.numbers import fixed
from app.render.paths import FIRST_CONTROL, START, PathPlan, path_plan
from app.render.scene import StrokeLayout

# Prefix byte of each path point's x, by PathPlan.row_role: a new path (a marker, cut on later),
# its C command, or a space; a y always follows a comma.
ROLE_PREFIX = np.zeros(3, dtype=np.uint8)
ROLE_PREFIX[[0, START, FIRST_CONTROL]] = [ord(" "), 1, ord("C")]
ROLE_PREFIX.setflags(write=False)
PATH_START = b"\x01"
_NEXT_PATH = b'"/><path d="M'


@dataclass(frozen=True)
class WidthGroup:
    opening: bytes  # up to the first path's data
    strokes: tuple[int, ...]  # the strokes drawn at this width, in scene order
    closing: bytes


@lru_cache(maxsize=256)
def layout_plan(layout: StrokeLayout) -> tuple[PathPlan, np.ndarray]:
    """The layout's path plan, and the prefix byte of every number of its path points (in path order)."""
    plan = path_plan(layout.signature)
    prefix = np.full((len(plan.row_role), 2), ord(","), dtype=np.uint8)
    prefix[:, 0] = ROLE_PREFIX.take(plan.row_role)
    prefix.setflags(write=False)
    return plan, prefix.reshape(-1)


@lru_cache(maxsize=1024)
def width_groups(layout: StrokeLayout, widths: tuple[float, ...], line_width: float) -> tuple[WidthGroup, ...]:
    """The strokes of this layout drawn at `widths` (mm) times `line_width`, grouped by written width."""
    groups: dict[int, list[int]] = {}
    for k, width in enumerate(widths):
        w = width * line_width
        if w > 0:  # a positive width is written in micrometres, never as 0
            groups.setdefault(max(round(w * 1000), 1), []).append(k)
    return tuple(_group(microns, tuple(strokes)) for microns, strokes in sorted(groups.items()))


def _group(microns: int, strokes: tuple[int, ...]) -> WidthGroup:
    width = fixed(microns, 3).encode()
    if len(strokes) > 1:
        return WidthGroup(b'<g stroke-width="%s"><path d="M' % width, strokes, b'"/></g>')
    return WidthGroup(b'<path stroke-width="%s" d="M' % width, strokes, b'"/>')


def markup(groups: tuple[WidthGroup, ...], spelled: bytes) -> list[bytes]:
    """The <path> elements, from the layout's spelled path points (see `layout_plan`)."""
    paths = spelled.split(PATH_START)[1:]
    out: list[bytes] = []
    for g in groups:
        out += (g.opening, _NEXT_PATH.join([paths[k] for k in g.strokes]), g.closing)
    return out
