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
            circles.append(Circle(curve.name, (float(pts[0, 0]), float(pts[0, 1])), radius, True, width))
        else:
            strokes.append(Stroke(curve.name, pts, curve.closed, width, curve.kind))
    head = _head_box(face)
    return Scene(tuple(strokes), tuple(circles), head, _face_box(face, head))


def _head_box(face: ExpressedFace) -> Box:
    contour = next(c for c in face.curves if c.kind == "contour")
    # A Bezier segment lies inside its control points' hull, so their bounds contain the outline.
    ctrl = to_bezier(face.points[contour.index], True).reshape(-1, 2)
    lo, hi = ctrl.min(axis=0), ctrl.max(axis=0)
    return Box(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def _face_box(face: ExpressedFace, head: Box) -> Box:
    """Brows to chin and cheek to cheek: the crop for "face only"."""
    feature = np.vstack([face.points[c.index] for c in face.curves if c.kind != "contour"])
    zy = abs(face.point("zy_l")[0])
    top = min(float(feature[:, 1].min()), face.point("os_l")[1]) - FACE_MARGIN_MM
    bottom = min(head.y1, face.point("gn")[1] + FACE_MARGIN_MM)
    return Box(-zy - FACE_MARGIN_MM, top, zy + FACE_MARGIN_MM, bottom)
