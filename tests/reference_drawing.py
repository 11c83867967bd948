"""A straightforward drawing of a face, to hold the fast pipeline to (tests/test_drawing_reference.py).

The pipeline plans what depends on the expression, the curve layout and the widths once and
then works on whole arrays; this draws the same face the plain way, one rule, one stroke and
one number at a time, from the documented formulas:

- expression: each rule moves its point by alpha * factor * |span| (paper Equation 3.2, the
  rule set's response curve), the sums taken in rule order; attachments follow with their
  weights; the relations (app.grammar.holding, shared) hold the face;
- frame: the neutral outline and every outline-moving prototype's outline, each converted to
  Bezier points on its own;
- scene: a Stroke per drawn curve, a Circle per pupil clipped to its eye opening;
- SVG: every path point a sum over its spline matrix row in column order (as a sparse product
  adds), every number spelled by Python's own formatting, strokes grouped by width with sorted().

The identity (seeded sampling and landmarks) is shared: tests/test_request_digests.py pins it.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np

from app.depict import _eye_outline_matrix, _eye_points
from app.geometry.box import Box
from app.geometry.splines import to_bezier
from app.grammar.actions import RuleSet, rulesets
from app.grammar.emotions import emotion_catalogue, merge_max, scale
from app.grammar.expression import LINE_WIDTH_MM, ExpressedFace, fade
from app.grammar.expression_spec import RANDOM_VARIANT, ExpressionSpec
from app.grammar.face_model import face_model
from app.grammar.frame import FACE_MARGIN_MM, Frame
from app.grammar.identity import Identity, identity_of
from app.grammar.landmarks import point_index
from app.grammar.seeding import Streams
from app.render.options import RenderOptions
from app.render.paths import path_matrix
from app.render.scene import Circle, Scene, Stroke
from app.request import FaceRequest


def box_of(points: np.ndarray) -> Box:
    x0, y0 = points.min(axis=0).tolist()
    x1, y1 = points.max(axis=0).tolist()
    return Box(x0, y0, x1, y1)


# --- expression -------------------------------------------------------------------------------

def variant(emotion: str, requested: str | None, rules: RuleSet, streams: Streams) -> str:
    if requested is None:
        return rules.prototypes[emotion]
    if requested == RANDOM_VARIANT:
        ids = list(emotion_catalogue().emotions[emotion].variants)
        return ids[min(int(streams.uniform(f"or:variant:{emotion}") * len(ids)), len(ids) - 1)]
    return requested


def vector_of(spec: ExpressionSpec, rules: RuleSet, streams: Streams) -> tuple[dict[str, str], dict[int, float]]:
    cat = emotion_catalogue()
    emotions = list(spec.blend) if spec.blend is not None else [spec.emotion]
    variants = {e: variant(e, spec.variant, rules, streams) for e in emotions}
    weights = dict(spec.blend) if spec.blend is not None else {spec.emotion: 100.0}
    parts = [scale(cat.emotions[e].variants[variants[e]].vector, weights[e] / 100.0 * (spec.intensity / 100.0))
             for e in emotions]
    vector = merge_max(*parts) if spec.blend is not None else parts[0]
    if spec.aus:
        vector = merge_max(vector, spec.aus)
    return variants, {au: v for au, v in vector.items() if v > 0.0}


def displacement(neutral: np.ndarray, rules: RuleSet, vector: dict[int, float]) -> np.ndarray:
    """Every rule in turn: PE = PN + alpha * factor * |span|, factor by the rule's form."""
    levels = rules.unit_intensities(vector).tolist()
    spans, index = rulesets().spans, point_index()
    delta = [[0.0, 0.0] for _ in range(len(neutral))]
    for rule in rules.rules:
        level = levels[rules.units.index(rule.units)]
        if rule.form == "slide":
            factor = level - 1.0 if level > 0.0 else 0.0
        elif rule.form == "offset":
            factor = 1.0 if level > 0.0 else 0.0
        else:
            factor = level
        span = spans[rule.span]
        ax = "xy".index(span.axis)
        length = abs(float(neutral[index[span.a], ax]) - float(neutral[index[span.b], ax]))
        coef = rule.alpha * (-1.0 if rule.axis == "y" else 1.0)  # the file's y points up
        delta[index[rule.target]]["xy".index(rule.axis)] += coef * factor * length
    return np.array(delta)


def follow(delta: np.ndarray) -> np.ndarray:
    """Attached points move by weight times their anchor's movement, on the axes their mask allows."""
    att = face_model().attachments
    moved = delta.copy()
    extra = np.zeros_like(delta)
    for point, anchor, weight, mask in zip(att.point.tolist(), att.anchor.tolist(), att.weight.tolist(),
                                           att.mask.tolist()):
        for ax in (0, 1):
            if mask[ax]:
                extra[point, ax] += weight * float(delta[anchor, ax])
    return moved + extra


def width(curve, vector: dict[int, float], rules: RuleSet) -> float:
    if curve.kind != "wrinkle":
        return LINE_WIDTH_MM
    strongest = min(1.0, max((vector.get(au, 0.0) for au in curve.fades_with), default=0.0))
    return LINE_WIDTH_MM * fade(rules.shown(strongest) if rules.response else strongest)


def express(identity: Identity, spec: ExpressionSpec) -> ExpressedFace:
    rules = rulesets().rulesets[spec.ruleset]
    streams = Streams(identity.seed)
    variants, vector = vector_of(spec, rules, streams)
    model = face_model()
    pg, curves = model.derive_with_curves(spec.face_type, variants[spec.face_type], frozenset(vector), streams,
                                          rules.drawing)
    delta = displacement(identity.neutral, rules, vector)
    points, acted = model.holding.hold(identity.neutral, delta, curves, follow)
    levels = rules.unit_intensities(vector)
    return ExpressedFace(identity, spec, rules, spec.face_type, variants, vector, rules.applied_units(vector, levels),
                         points, pg, curves, {c.name: width(c, vector, rules) for c in curves}, acted)


# --- frame and scene --------------------------------------------------------------------------

def frame(identity: Identity, ruleset_id: str) -> Frame:
    rules, model, index = rulesets().rulesets[ruleset_id], face_model(), point_index()
    neutral = identity.neutral
    contour = model.curves["contour"].index
    head = box_of(to_bezier(neutral[contour], True).reshape(-1, 2))
    trigger = [index[p] for c in model.curves.values() if c.kind == "contour" for p in c.points] + [index["sti"]]
    cat = emotion_catalogue()
    for emotion, v in rules.prototypes.items():
        vector = cat.emotions[emotion].variants[v].vector
        if not np.intersect1d(rules.moved_points(vector), trigger).size:
            continue
        delta = displacement(neutral, rules, {au: x for au, x in vector.items() if x > 0.0})
        if model.holding.hold_outline(neutral, delta) or delta[contour].any():
            outline = box_of(to_bezier(neutral[contour] + delta[contour], True).reshape(-1, 2))
            head = head.union(outline)
    zy = abs(float(neutral[index["zy_l"], 0]))
    face = Box(-zy - FACE_MARGIN_MM, float(neutral[index["tr"], 1]), zy + FACE_MARGIN_MM,
               head.y1 + 0.5 * FACE_MARGIN_MM)
    return Frame(head, face)


def depict(face: ExpressedFace, frame: Frame) -> Scene:
    strokes, circles = [], []
    for curve in face.curves:
        if curve.kind == "pupil":
            side = curve.name.removeprefix("pupil")
            clip = np.einsum("skn,nd->skd", _eye_outline_matrix(), face.points[_eye_points(side)])
            x, y = face.points[curve.index[0]]
            circles.append(Circle(curve.name, (float(x), float(y)), face.identity.measurements["pupil_radius"],
                                  True, face.widths[curve.name], clip))
        else:
            strokes.append(Stroke(curve.name, face.points[curve.index], curve.closed, face.widths[curve.name],
                                  curve.kind))
    model = face_model()
    features = np.concatenate([c.index for c in model.curves.values() if c.kind == "feature"])
    # Below the chin of this face's own outline, where it drops past the frame's (AU27 and the like).
    chin = box_of(to_bezier(face.points[model.curves["contour"].index], True).reshape(-1, 2)).y1 + 0.5 * FACE_MARGIN_MM
    face_box = frame.face if chin <= frame.face.y1 else Box(frame.face.x0, frame.face.y0, frame.face.x1, chin)
    return Scene(tuple(strokes), tuple(circles), frame.head, face_box.union(box_of(face.points[features])))


# --- SVG --------------------------------------------------------------------------------------

def number(q: int, decimals: int) -> str:
    """q units of 10**-decimals, shortest form."""
    text = f"{abs(q) / 10**decimals:.{decimals}f}".rstrip("0").rstrip(".")
    return ("-" if q < 0 else "") + text


def mm(value: float) -> str:
    return number(round(value * 100), 2)


def pair(p) -> str:
    return f"{mm(p[0])},{mm(p[1])}"


def path_points(stroke: Stroke) -> list[tuple[float, float]]:
    """The stroke's path points, each a sum over its spline row's nonzero entries in column order."""
    m = path_matrix(len(stroke.points), stroke.closed)
    pts = stroke.points.tolist()
    out = []
    for row in m.tolist():
        x = y = 0.0
        for c, p in zip(row, pts):
            if c != 0.0:
                x += c * p[0]
                y += c * p[1]
        out.append((x, y))
    return out


def view_box(box: Box, padding: float, reach: float) -> tuple[int, int, int]:
    span = max(box.x1 - box.x0, box.y1 - box.y0)
    half = max(span * (0.5 + padding), span * 0.5 + reach)  # at least half the widest line beyond the paths
    cx, cy = (box.x0 + box.x1) / 2, (box.y0 + box.y1) / 2
    x0, y0 = math.floor(round((cx - half) * 100, 6)), math.floor(round((cy - half) * 100, 6))
    x1, y1 = math.ceil(round((cx + half) * 100, 6)), math.ceil(round((cy + half) * 100, 6))
    return x0, y0, max(x1 - x0, y1 - y0)


def svg(scene: Scene, options: RenderOptions) -> bytes:
    paths = [path_points(s) for s in scene.strokes]
    box = scene.face
    if options.crop == "head":
        box = scene.head
        for p in paths:
            box = box.union(box_of(np.array(p)))
    lines_drawn = [s.width for s in scene.strokes] + [c.width for c in scene.circles if not c.filled and c.radius > 0]
    reach = 0.5 * options.line_width * max(lines_drawn, default=0.0)
    x, y, side = (number(v, 2) for v in view_box(box, options.padding, reach))
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{options.size}" height="{options.size}" '
           f'viewBox="{x} {y} {side} {side}">']
    if options.background is not None:
        out.append(f'<rect x="{x}" y="{y}" width="{side}" height="{side}" fill="{options.background}"/>')
    groups: dict[int, list[str]] = {}
    for stroke, p in zip(scene.strokes, paths):
        w = stroke.width * options.line_width
        if w > 0:
            d = "M" + pair(p[0]) + "C" + " ".join(pair(q) for q in p[1:])
            groups.setdefault(max(round(w * 1000), 1), []).append(d)
    lines = []
    for microns, ds in sorted(groups.items()):
        w = number(microns, 3)
        if len(ds) > 1:
            lines.append(f'<g stroke-width="{w}">' + "".join(f'<path d="{d}"/>' for d in ds) + "</g>")
        else:
            lines.append(f'<path stroke-width="{w}" d="{ds[0]}"/>')
    clips, filled = {}, []
    for c in scene.circles:
        w = c.width * options.line_width
        if w <= 0 or c.radius <= 0:
            continue
        circle = f'<circle cx="{mm(c.center[0])}" cy="{mm(c.center[1])}" r="{mm(c.radius)}"'
        if not c.filled:
            lines.append(circle + f' stroke-width="{number(max(round(w * 1000), 1), 3)}"/>')
        elif c.clip is None:
            filled.append(circle + "/>")
        else:
            d = "M" + pair(c.clip[0, 0]) + "".join("C" + " ".join(pair(q) for q in seg[1:]) for seg in c.clip) + "Z"
            ident = "k" + hashlib.blake2b(d.encode(), digest_size=6).hexdigest()
            clips[ident] = f'<clipPath id="{ident}"><path d="{d}"/></clipPath>'
            filled.append(circle + f' clip-path="url(#{ident})"/>')
    if lines:
        out += (f'<g fill="none" stroke="{options.stroke}" stroke-linecap="round" stroke-linejoin="round">',
                *lines, "</g>")
    if clips:
        out += ("<defs>", *clips.values(), "</defs>")
    if filled:
        out += (f'<g fill="{options.stroke}">', *filled, "</g>")
    out.append("</svg>")
    return "".join(out).encode()


def compose(request: FaceRequest) -> tuple[ExpressedFace, Scene]:
    identity = identity_of(request.identity)
    face = express(identity, request.expression)
    return face, depict(face, frame(identity, face.ruleset.id))


def render_svg(request: FaceRequest) -> bytes:
    return svg(compose(request)[1], request.drawing)
