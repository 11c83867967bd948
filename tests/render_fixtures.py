"""A synthetic, face-like Scene for the renderer's tests and benchmark.

Shaped like a face model's output (about 60 strokes of 2..7 points, a closed head contour,
two filled pupils, wrinkles at zero and partial widths) but built by hand, so the renderer
can be tested without the face model. Several names carry emotion words ("anger_brow_l")
so that tests can check that no name leaks into the SVG.
"""

from __future__ import annotations

import numpy as np

from app.render.scene import Box, Circle, Scene, Stroke

HEAD = Box(-70.0, 0.0, 70.0, 230.0)
FACE = Box(-70.0, 92.0, 70.0, 230.0)

# A horizontal 2-point stroke: the renderer must draw it as a straight line.
STRAIGHT = "lip_line"
STRAIGHT_FROM = (-22.0, 186.0)
STRAIGHT_TO = (22.0, 186.0)

EMOTION_WORDS = ("anger", "disgust", "fear", "happiness", "sadness", "surprise", "neutral")

_Spec = tuple[str, list[tuple[float, float]], bool, float, str]


def _mirror(name: str, pts: list[tuple[float, float]], closed: bool, width: float, kind: str) -> list[_Spec]:
    """The subject's left side (image right, x > 0) and its mirror image."""
    left = [(abs(x), y) for x, y in pts]
    right = [(-x, y) for x, y in left]
    return [(f"{name}_l", left, closed, width, kind), (f"{name}_r", right, closed, width, kind)]


def _specs() -> list[_Spec]:
    f, w, c = "feature", "wrinkle", "contour"
    specs: list[_Spec] = [
        ("head_contour", [(0, 0), (60, 30), (70, 130), (32, 220), (-32, 220), (-70, 130), (-60, 30)],
         True, 1.2, c),
        ("hairline", [(-55, 55), (-30, 35), (0, 30), (30, 35), (55, 55)], False, 0.8, c),
        (STRAIGHT, [STRAIGHT_FROM, STRAIGHT_TO], False, 1.0, f),
        ("lip_upper", [(-24, 186), (-12, 178), (0, 180), (12, 178), (24, 186)], False, 0.8, f),
        ("lip_lower", [(-24, 186), (-10, 196), (0, 197), (10, 196), (24, 186)], False, 0.8, f),
        ("nose_tip", [(-7, 162), (0, 166), (7, 162)], False, 0.8, f),
        ("columella", [(0, 166), (0, 169)], False, 0.6, f),
        ("chin_crease", [(-10, 207), (0, 205), (10, 207)], False, 0.6, f),
        ("surprise_forehead_1", [(-40, 62), (-15, 58), (15, 58), (40, 62)], False, 0.45, w),
        ("surprise_forehead_2", [(-42, 72), (-15, 68), (15, 68), (42, 72)], False, 0.3, w),
        ("surprise_forehead_3", [(-40, 82), (0, 79), (40, 82)], False, 0.15, w),
        ("surprise_forehead_4", [(-30, 90), (0, 88), (30, 90)], False, 0.0, w),
        ("sadness_brow_fold", [(-8, 88), (0, 84), (8, 88)], False, 0.0, w),
    ]
    mirrored: list[list[_Spec]] = [
        _mirror("ear", [(70, 105), (78, 100), (81, 118), (77, 140), (70, 150)], False, 0.8, c),
        _mirror("neck", [(38, 205), (40, 229)], False, 1.0, c),
        _mirror("jaw", [(66, 150), (58, 185), (42, 208), (22, 222)], False, 0.4, c),
        _mirror("anger_brow_upper", [(14, 98), (25, 93), (38, 93), (50, 98)], False, 0.8, f),
        _mirror("anger_brow_lower", [(14, 101), (25, 97), (38, 97), (50, 101)], False, 0.8, f),
        _mirror("eye_upper", [(16, 117), (31, 110), (46, 116)], False, 0.8, f),
        _mirror("eye_lower", [(16, 117), (31, 121), (46, 116)], False, 0.8, f),
        _mirror("eye_crease", [(18, 112), (31, 106), (44, 111)], False, 0.5, f),
        _mirror("iris", [(31, 110.5), (36, 115.5), (31, 120.5), (26, 115.5)], True, 0.6, f),
        _mirror("lower_lid_bag", [(20, 123), (31, 126), (42, 123)], False, 0.3, w),
        _mirror("nose_bridge", [(9, 118), (8, 138), (9, 152)], False, 0.6, f),
        _mirror("nose_ala", [(7, 162), (13, 163), (17, 158), (13, 152)], False, 0.8, f),
        _mirror("nostril", [(4, 165), (8, 163), (6, 167)], True, 0.5, f),
        _mirror("philtrum", [(3, 170), (4, 179)], False, 0.4, f),
        _mirror("mouth_corner", [(24, 186), (26, 188)], False, 0.6, f),
        _mirror("cheek", [(40, 140), (46, 150), (48, 162)], False, 0.3, w),
        _mirror("cheek_dimple", [(30, 188), (31, 193)], False, 0.25, w),
        _mirror("anger_glabella", [(4, 98), (5, 108)], False, 0.5, w),
        _mirror("disgust_nose_wrinkle", [(8, 125), (12, 128), (15, 127)], False, 0.35, w),
        _mirror("happiness_crow_1", [(49, 112), (56, 108)], False, 0.35, w),
        _mirror("happiness_crow_2", [(50, 116), (57, 116)], False, 0.2, w),
        _mirror("happiness_crow_3", [(49, 120), (56, 124)], False, 0.0, w),
        _mirror("nasolabial", [(16, 160), (23, 172), (27, 184), (28, 196)], False, 0.5, w),
        _mirror("fear_neck", [(18, 226), (20, 229)], False, 0.25, w),
        _mirror("sadness_marionette", [(27, 192), (28, 202), (26, 212)], False, 0.0, w),
    ]
    for pair in mirrored:
        specs.extend(pair)
    return specs


def face_scene(jitter: float = 0.0, seed: int = 0) -> Scene:
    """The fixture face; `jitter` (mm) moves every point by a seeded random offset."""
    rng = np.random.default_rng(seed)
    strokes = []
    for name, pts, closed, width, kind in _specs():
        p = np.array(pts, dtype=np.float64)
        if jitter and name != STRAIGHT:
            p = p + rng.uniform(-jitter, jitter, p.shape)
        strokes.append(Stroke(name=name, points=p, closed=closed, width=width, kind=kind))
    circles = (
        Circle("fear_pupil_l", (31.0, 115.5), 2.4, filled=True, width=0.8),
        Circle("fear_pupil_r", (-31.0, 115.5), 2.4, filled=True, width=0.8),
    )
    return Scene(strokes=tuple(strokes), circles=circles, head=HEAD, face=FACE)
