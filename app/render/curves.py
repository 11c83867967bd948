"""From an expressed face to the drawable scene: its curves' control points and stroke widths."""

from __future__ import annotations

import numpy as np

from app.grammar.expression import ExpressedFace
from app.render.scene import Box, Circle, Scene, Stroke
from app.render.splines import to_bezier

FACE_MARGIN_MM = 6.0


def build_scene(face: ExpressedFace) -> Scene:
    strokes: list[Stroke] = []
    circles: list[Circle] = []
    radius = face.identity.measurements["pupil_r"]
    for curve in face.curves:
        pts = face.points[curve.index]
        width = face.widths[curve.name]
        if curve.kind == "pupil":
            clip = _eye_opening(face, curve.name.removeprefix("pupil"))
            circles.append(Circle(curve.name, (float(pts[0, 0]), float(pts[0, 1])), radius, True, width, clip))
        else:
            strokes.append(Stroke(curve.name, pts, curve.closed, width, curve.kind))
    head = _head_box(face)
    return Scene(tuple(strokes), tuple(circles), head, _face_box(face, head))


def _eye_opening(face: ExpressedFace, side: str) -> np.ndarray:
    """The closed outline between the eye's upper and lower curves (en -> ex -> en)."""
    upper = to_bezier(face.points[face.curve(f"eye_upper{side}").index], False)
    lower = to_bezier(face.points[face.curve(f"eye_lower{side}").index], False)
    return np.concatenate([upper, lower[::-1, ::-1]])


def _bounds(points: np.ndarray) -> Box:
    lo, hi = points.min(axis=0), points.max(axis=0)
    return Box(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _union(a: Box, b: Box) -> Box:
    return Box(min(a.x0, b.x0), min(a.y0, b.y0), max(a.x1, b.x1), max(a.y1, b.y1))


def _contour_box(face: ExpressedFace, points: np.ndarray) -> Box:
    contour = face.curve("contour")
    # A Bezier segment lies inside its control points' hull, so their bounds contain the outline.
    return _bounds(to_bezier(points[contour.index], True).reshape(-1, 2))


def _head_box(face: ExpressedFace) -> Box:
    """The neutral head, lengthened by the rule set's largest single jaw drop.

    Every expression of one identity under one rule set gets the same frame, so a series of
    stimuli shows the character at one size and place; a face that still leaves the frame
    (several jaw units at once) widens only its own frame.
    """
    neutral = face.identity.neutral
    box = _contour_box(face, neutral)
    drop = face.ruleset.largest_shift(neutral, face.identity.names.index("gn"), 1)
    box = Box(box.x0, box.y0, box.x1, box.y1 + max(drop, 0.0))
    return _union(box, _contour_box(face, face.points))


def _face_box(face: ExpressedFace, head: Box) -> Box:
    """Brows to chin and cheek to cheek: the crop for "face only", framed like the head."""
    ident = face.identity
    zy = abs(ident.point("zy_l")[0])
    # From the hairline (the forehead lines of AU1/AU2 belong to the face) to the chin.
    box = Box(-zy - FACE_MARGIN_MM, ident.point("tr")[1], zy + FACE_MARGIN_MM,
              ident.point("gn")[1] + (head.y1 - _contour_box(face, ident.neutral).y1) + FACE_MARGIN_MM)
    return _union(box, _bounds(np.vstack([face.points[c.index] for c in face.curves if c.kind == "feature"])))
