"""A sequence of scenes as one animated SVG document (SMIL), beside the still writer.

A face's curves keep their structure from frame to frame - the same strokes through the
same number of points - so each stroke is one <path> whose `d` is animated through the
frames' path data, and its stroke width through the frames' widths:

    <svg ... viewBox="(one box holding every frame)">
    <rect .../>
    <g fill="none" stroke=... stroke-linecap="round" stroke-linejoin="round">
      <path stroke-width="w0" d="d0"><animate attributeName="d" values="d0;d1;..."
            keyTimes="0;0.02;...;1" dur="2s" repeatCount="indefinite"/>...</path>
                                    (a key time is left out where the value holds still)
      <path stroke-width="1" d="..."/>                      (a stroke that does not move)
    </g>
    <defs><clipPath id="k..."><path d="..."><animate .../></path></clipPath></defs>
    <g fill=...><circle cx cy r clip-path><animate attributeName="cx" .../>...</circle></g>
    </svg>

Numbers are spelled by the still writer's own routines (app.render.svg's path_data,
width_text, clip_data), so the values at a frame's key time are, digit for digit, the path
data and widths of that frame's still SVG. Between
key times the browser interpolates linearly. A stroke some frames do not draw (a wrinkle
before its unit acts) has width 0 there and the path of the nearest frame that draws it,
so it fades in where it appears. The base attributes are the first frame's, which is what
a viewer without SMIL (and the PNG rasterizer) shows. Like the still writer: no ids but
the clip paths' content hashes, no names, nothing but the drawing.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import replace
from functools import reduce

from app.render.options import RenderOptions
from app.render.scene import Box, Circle, Scene, Stroke
from app.render.svg import (clip_data, crop_box, fixed, fixed_mm, path_data, stroke_reach, view_box_text,
                            width_text)


def union_frame(scenes: Sequence[Scene]) -> list[Scene]:
    """The scenes with one head box and one face box that hold every frame's crop, so that the
    character keeps its size and place through the animation.

    A face's frame is its identity's (app.grammar.frame), so the boxes of one character's
    frames are usually equal already; a frame that reaches farther (a lip below the chin, a
    feature beyond the face box) widens the crop of every frame, not its own alone. Equal
    scenes (the same object) stay one object.
    """
    head = reduce(Box.union, (crop_box(s, "head") for s in scenes))
    face = reduce(Box.union, (s.face for s in scenes))
    framed: dict[int, Scene] = {}
    return [framed.setdefault(id(s), replace(s, head=head, face=face)) for s in scenes]


def _stroke_order(scenes: Sequence[Scene]) -> list[str]:
    """Every stroke name, each new one placed after the stroke it follows where it first appears."""
    order: list[str] = []
    for scene in scenes:
        previous = None
        for stroke in scene.strokes:
            if stroke.name not in order:
                order.insert(order.index(previous) + 1 if previous is not None else 0, stroke.name)
            previous = stroke.name
    return order


def _complete(scenes: Sequence[Scene], names: list[str]) -> list[tuple[Stroke, ...]]:
    """Each frame's strokes in `names` order; a missing stroke takes the nearest frame's points, width 0."""
    present = [{s.name: s for s in scene.strokes} for scene in scenes]
    out = []
    for k, strokes in enumerate(present):
        row = []
        for name in names:
            stroke = strokes.get(name)
            if stroke is None:
                nearest = min((j for j, other in enumerate(present) if name in other), key=lambda j: (abs(j - k), j))
                source = present[nearest][name]
                stroke = Stroke(name, source.points, source.closed, 0.0, source.kind)
            row.append(stroke)
        out.append(tuple(row))
    return out


class _Timeline:
    """The timing attributes of the <animate> elements.

    A key time whose value equals both its neighbours' is left out of that element: linear
    interpolation between the neighbours gives the same value, so nothing changes on screen
    and a held apex costs two key times, not twenty.
    """

    def __init__(self, key_times: Sequence[float], duration: float, loop: bool) -> None:
        self.keys = [fixed(round(t * 10**6), 6).encode() for t in key_times]
        ending = b'repeatCount="indefinite"' if loop else b'fill="freeze"'
        self.tail = b'dur="%ss" %s' % (fixed(round(duration * 1000), 3).encode(), ending)

    def animate(self, attribute: bytes, values: Sequence[bytes]) -> bytes:
        if all(v == values[0] for v in values):
            return b""
        last = len(values) - 1
        kept = [k for k in range(len(values))
                if k in (0, last) or not values[k - 1] == values[k] == values[k + 1]]
        return b'<animate attributeName="%s" values="%s" keyTimes="%s" %s/>' % (
            attribute, b";".join(values[k] for k in kept), b";".join(self.keys[k] for k in kept), self.tail)


def render_animated_svg(scenes: Sequence[Scene], key_times: Sequence[float], duration: float, loop: bool,
                        options: RenderOptions = RenderOptions()) -> bytes:
    """One SVG document animating `scenes`, shown at `key_times` (fractions 0..1 of `duration` s)."""
    if len(scenes) != len(key_times) or len(scenes) < 2:
        raise ValueError(f"an animation needs two or more scenes, one per key time; got {len(scenes)} scenes "
                         f"and {len(key_times)} key times")
    scenes = union_frame(scenes)
    x, y, side = view_box_text(crop_box(scenes[0], options.crop), options.padding,
                               stroke_reach(scenes, options.line_width))
    timeline = _Timeline(key_times, duration, loop)
    colour = options.stroke.encode()
    parts = [b'<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="%s %s %s %s">'
             % (options.size, options.size, x, y, side, side)]
    if options.background is not None:
        parts.append(b'<rect x="%s" y="%s" width="%s" height="%s" fill="%s"/>'
                     % (x, y, side, side, options.background.encode()))
    lines = _strokes(scenes, options, timeline)
    defs, filled, open_circles = _circles(scenes, options, timeline)
    if lines or open_circles:
        parts += (b'<g fill="none" stroke="%s" stroke-linecap="round" stroke-linejoin="round">' % colour,
                  *lines, *open_circles, b"</g>")
    if defs:
        parts += (b"<defs>", *defs, b"</defs>")
    if filled:
        parts += (b'<g fill="%s">' % colour, *filled, b"</g>")
    parts.append(b"</svg>")
    return b"".join(parts)


def _strokes(scenes: Sequence[Scene], options: RenderOptions, timeline: _Timeline) -> list[bytes]:
    names = _stroke_order(scenes)
    if not names:
        return []
    frames = _complete(scenes, names)
    data = [path_data(strokes) for strokes in frames]
    out = []
    for j in range(len(names)):
        widths = [width_text(strokes[j].width, options.line_width) for strokes in frames]
        if all(w == b"0" for w in widths):
            continue
        ds = [d[j] for d in data]
        out.append(_element(b'<path stroke-width="%s" d="%s"' % (widths[0], ds[0]),
                            timeline.animate(b"d", ds) + timeline.animate(b"stroke-width", widths), b"path"))
    return out


def _circles(scenes: Sequence[Scene], options: RenderOptions,
             timeline: _Timeline) -> tuple[list[bytes], list[bytes], list[bytes]]:
    """(clip path definitions, filled discs, open circles), each animated through the frames."""
    names = [c.name for c in scenes[0].circles]
    if any([c.name for c in s.circles] != names for s in scenes):
        raise ValueError("the frames draw different circles; an animation needs the same ones in every frame")
    defs, filled, opened = [], [], []
    for j in range(len(names)):
        circles: list[Circle] = [s.circles[j] for s in scenes]
        widths = [width_text(c.width, options.line_width) for c in circles]
        if all(w == b"0" for w in widths) or all(c.radius <= 0 for c in circles):
            continue
        cx = [fixed_mm(c.center[0]).encode() for c in circles]
        cy = [fixed_mm(c.center[1]).encode() for c in circles]
        r = [fixed_mm(c.radius).encode() for c in circles]
        motion = (timeline.animate(b"cx", cx) + timeline.animate(b"cy", cy) + timeline.animate(b"r", r))
        head = b'<circle cx="%s" cy="%s" r="%s"' % (cx[0], cy[0], r[0])
        if not circles[0].filled:
            opened.append(_element(head + b' stroke-width="%s"' % widths[0],
                                   motion + timeline.animate(b"stroke-width", widths), b"circle"))
            continue
        if circles[0].clip is not None:
            outlines = [clip_data(c.clip) for c in circles]
            ident = b"k" + hashlib.blake2b(b";".join(outlines), digest_size=6).hexdigest().encode()
            defs.append(b'<clipPath id="%s">%s</clipPath>'
                        % (ident, _element(b'<path d="%s"' % outlines[0], timeline.animate(b"d", outlines), b"path")))
            head += b' clip-path="url(#%s)"' % ident
        filled.append(_element(head, motion, b"circle"))
    return defs, filled, opened


def _element(start: bytes, children: bytes, tag: bytes) -> bytes:
    return start + (b">" + children + b"</" + tag + b">" if children else b"/>")
