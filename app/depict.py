"""From an expressed face and its frame to the scene the renderer draws.

The renderer knows strokes, discs and boxes, not faces: this is where a face's curves
become strokes with their widths, its pupils discs clipped to the eye openings, and its
frame the scene's boxes (the face crop widened to hold this expression's features).

The curves a face draws repeat from face to face (they depend on the face type, the variant
and the acting units), so what depends on them alone - the stroke layout, the points to
gather, the pupils - is worked out once per list of curves; a face then costs one gather.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from app.geometry.box import bounds
from app.geometry.splines import bezier_matrix
from app.grammar.expression import ExpressedFace
from app.grammar.face_model import Curve, face_model
from app.grammar.frame import Frame, holding_chin
from app.grammar.landmarks import point_index
from app.render.scene import Circle, Scene, StrokeLayout, Strokes, stroke_layout


@dataclass(frozen=True)
class _Drawing:
    """What a list of curves draws: the strokes' layout and the points each stroke passes through
    (concatenated), and the pupils as (curve name, centre point, eye side)."""

    layout: StrokeLayout
    index: np.ndarray
    pupils: tuple[tuple[str, int, str], ...]
    eyes: np.ndarray  # (pupils, 4): each pupil's eye's (en, ps, ex, pi), for its clip outline


@lru_cache(maxsize=256)
def _drawing(names: tuple[str, ...]) -> _Drawing:
    curves = [face_model().curves[n] for n in names]
    lines = [c for c in curves if c.kind != "pupil"]
    layout = stroke_layout(tuple(c.name for c in lines), tuple(c.kind for c in lines), tuple(c.closed for c in lines),
                           tuple(len(c.index) for c in lines))
    index = np.concatenate([np.zeros(0, np.intp), *(c.index for c in lines)])
    pupils = tuple((c.name, int(c.index[0]), c.name.removeprefix("pupil")) for c in curves if c.kind == "pupil")
    eyes = np.array([_eye_points(side) for _, _, side in pupils], dtype=np.intp).reshape(-1, 4)
    eyes.setflags(write=False)
    return _Drawing(layout, index, pupils, eyes)


# Derivations that draw nothing at random hand out the same curve list every time
# (FaceModel.derive_with_curves), so the list itself keys its drawing first: a pointer, not a
# tuple of names hashed per face. The entry holds the list, so its id stays its own.
_BY_LIST: dict[int, tuple[list[Curve], _Drawing]] = {}


def _drawing_of(curves: list[Curve]) -> _Drawing:
    hit = _BY_LIST.get(id(curves))
    if hit is not None and hit[0] is curves:
        return hit[1]
    drawing = _drawing(tuple(c.name for c in curves))
    if len(_BY_LIST) < 4096:
        _BY_LIST[id(curves)] = (curves, drawing)
    return drawing


@lru_cache(maxsize=1)
def _eye_outline_matrix() -> np.ndarray:
    """Linear map from an eye's (en, ps, ex, pi) to its opening's closed Bezier outline."""
    upper = bezier_matrix(3, False)  # (2, 4, 3) over (en, ps, ex)
    lower = bezier_matrix(3, False)  # over (en, pi, ex)
    out = np.zeros((4, 4, 4))
    out[:2, :, :3] = upper
    rev = lower[::-1, ::-1]  # ex -> en
    out[2:, :, 0], out[2:, :, 2], out[2:, :, 3] = rev[:, :, 0], rev[:, :, 2], rev[:, :, 1]
    return out


@lru_cache(maxsize=2)
def _eye_points(side: str) -> np.ndarray:
    index = point_index()
    return np.array([index[f"{p}{side}"] for p in ("en", "ps", "ex", "pi")], dtype=np.intp)


def _eye_openings(face: ExpressedFace, eyes: np.ndarray) -> np.ndarray:
    """The closed outline between each eye's upper and lower curves (en -> ex -> en), the eyes
    given as rows of `eyes`, in one product (an eye's own product, "skn,nd->skd", sums each
    number over n in the same order: the same outline to the bit)."""
    return np.einsum("skn,end->eskd", _eye_outline_matrix(), face.points.take(eyes, axis=0))


@lru_cache(maxsize=1)
def _contour_points() -> np.ndarray:
    return face_model().curves["contour"].index


@lru_cache(maxsize=1)
def _feature_points() -> np.ndarray:
    return np.unique(np.concatenate([c.index for c in face_model().curves.values() if c.kind == "feature"]))


def depict(face: ExpressedFace, frame: Frame) -> Scene:
    drawing = _drawing_of(face.curves)
    widths = face.widths
    strokes = Strokes(drawing.layout, face.points.take(drawing.index, axis=0),
                      tuple(map(widths.__getitem__, drawing.layout.names)))
    radius = face.identity.measurements["pupil_radius"]
    circles = []
    if drawing.pupils:
        openings = _eye_openings(face, drawing.eyes)
        for k, (name, point, _) in enumerate(drawing.pupils):
            x, y = face.points[point].tolist()
            circles.append(Circle(name, (x, y), radius, True, widths[name], openings[k]))
    face_box = bounds(face.points.take(_feature_points(), axis=0),
                      holding_chin(frame.face, face.points.take(_contour_points(), axis=0)))
    return Scene(strokes, tuple(circles), frame.head, face_box)
