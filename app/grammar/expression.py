"""Expressions: an identity's neutral control points moved by action units (paper section 3.3).

`express(identity, spec)` resolves what the face should show (an emotion at an intensity,
a blend, an action-unit vector on top, an EMFACS variant), derives the grammar's parse graph
for it (the context - the acting units - chooses the part variants), and moves the points:

    neutral --(rule set: Table 3.14 envelope rules x intensity)--> features
            --(attachments: wrinkles move with their parts)----> wrinkles
            --(wrinkle slide rules)-----------------------------> expressed points

Wrinkle strokes fade in: their width goes from 0 to the normal width as the intensity of
the unit that causes them rises (section 3.3.1). Intensity 0 is exactly the neutral face.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from app.grammar.actions import RuleSet, rulesets
from app.grammar.andor import ParseGraph
from app.grammar.emotions import ExpressionError, emotion_catalogue, merge_max, scale
from app.grammar.expression_spec import RANDOM_VARIANT, ExpressionSpec
from app.grammar.face_model import Curve, face_model
from app.grammar.identity import Identity
from app.grammar.landmarks import point_index
from app.grammar.seeding import Streams

LINE_WIDTH_MM = 1.0  # the drawing's standard stroke; wrinkles reach it at full intensity (section 3.3.1)


@dataclass(frozen=True)
class ExpressedFace:
    identity: Identity
    spec: ExpressionSpec
    ruleset: RuleSet
    face_type: str
    variants: dict[str, str]  # emotion -> EMFACS variant id
    vector: dict[int, float]  # the final action-unit intensities, 0-1
    applied_units: list[str]  # rule units that acted ("1", "1+2", ...)
    points: np.ndarray  # (P, 2) expressed positions
    parse_graph: ParseGraph
    curves: list[Curve]
    widths: dict[str, float] = field(default_factory=dict)  # curve -> stroke width (mm)
    # Which relation of relations.csv held the face together, and the largest movement it made (mm).
    relations_acted: dict[str, float] = field(default_factory=dict)

    def point(self, name: str) -> tuple[float, float]:
        x, y = self.points[point_index()[name]]
        return float(x), float(y)

    def curve(self, name: str) -> Curve:
        return face_model().curves[name]


def ruleset(ruleset_id: str | None) -> RuleSet:
    """A rule set by id (None: the default); ExpressionError for an unknown id."""
    rs = rulesets()
    key = rs.default if ruleset_id is None else ruleset_id
    if key not in rs.rulesets:
        raise ExpressionError(f"unknown rule set {ruleset_id!r}; expected one of: {', '.join(rs.rulesets)}",
                              field="ruleset", value=ruleset_id, allowed=", ".join(rs.rulesets))
    return rs.rulesets[key]


def _pick_variant(emotion: str, requested: str | None, rules: RuleSet, streams: Streams) -> str:
    """The variant drawn: the prototype, one drawn by the seed, or the one asked for (validated
    by ExpressionSpec)."""
    if requested is None:
        return rules.prototypes[emotion]
    if requested == RANDOM_VARIANT:
        # The same stream name the grammar's variant OR node would read.
        ids = list(emotion_catalogue().emotions[emotion].variants)
        u = streams.uniform(f"or:variant:{emotion}")
        return ids[min(int(u * len(ids)), len(ids) - 1)]
    return requested


def _variants(spec: ExpressionSpec, rules: RuleSet, streams: Streams) -> tuple[tuple[str, str], ...]:
    """(emotion, variant drawn) for the emotion or each emotion of the blend, strongest first."""
    emotions = spec.blend if spec.blend is not None else (spec.emotion,)
    return tuple((e, _pick_variant(e, spec.variant, rules, streams)) for e in emotions)


def _vector(spec: ExpressionSpec, variants: Mapping[str, str]) -> dict[int, float]:
    """The action-unit vector the spec shows with these variants (units at 0 left out)."""
    cat = emotion_catalogue()
    factor = spec.intensity / 100.0
    if spec.blend is not None:
        parts = [scale(cat.emotions[e].variants[variants[e]].vector, w / 100.0 * factor)
                 for e, w in spec.blend.items()]
        vector = merge_max(*parts)
    else:
        vector = scale(cat.emotions[spec.emotion].variants[variants[spec.emotion]].vector, factor)
    if spec.aus:
        vector = merge_max(vector, spec.aus)
    return {au: v for au, v in vector.items() if v > 0.0}


def resolve(spec: ExpressionSpec, rules: RuleSet, streams: Streams) -> tuple[str, dict[str, str], dict[int, float]]:
    """(face type, variants used, action-unit vector) for a spec."""
    variants = dict(_variants(spec, rules, streams))
    return spec.face_type, variants, _vector(spec, variants)


@dataclass(frozen=True)
class _Plan:
    """What an expression does to any face: its vector, the rules that act and how far (as a
    function of the neutral face), the units applied, each curve's width. A game shows a few
    expressions of many characters, so this is worked out once per expression."""

    face_type: str
    variants: dict[str, str]
    vector: dict[int, float]
    active: frozenset[int]
    applied: tuple[str, ...]
    displace: Callable[[np.ndarray], np.ndarray]  # neutral (P, 2) -> the rules' displacement (1, P, 2)
    rules: RuleSet
    # The widths of the curves a derivation draws, by the curve list it hands out (the same list
    # object every time for a derivation that draws nothing at random), kept alive beside them.
    _widths: dict[int, tuple[list[Curve], dict[str, float]]] = field(default_factory=dict, repr=False)

    def widths(self, curves: list[Curve]) -> dict[str, float]:
        """Each drawn curve's stroke width at this expression's vector."""
        hit = self._widths.get(id(curves))
        if hit is None or hit[0] is not curves:
            hit = (curves, {c.name: _width(c, self.vector, self.rules) for c in curves})
            if len(self._widths) < 16:
                self._widths[id(curves)] = hit
        return dict(hit[1])


@lru_cache(maxsize=512)  # a plan is a few kB (its acting rules)
def _plan(spec: ExpressionSpec, variants: tuple[tuple[str, str], ...]) -> _Plan:
    rules = rulesets().rulesets[spec.ruleset]
    vector = _vector(spec, dict(variants))
    levels = rules.unit_intensities(vector)
    return _Plan(spec.face_type, dict(variants), vector, frozenset(vector), tuple(rules.applied_units(vector, levels)),
                 rules.displacer(levels[None]), rules)


def express(identity: Identity, spec: ExpressionSpec | None = None) -> ExpressedFace:
    spec = ExpressionSpec() if spec is None else spec  # built on call: importing must not load data
    rules = rulesets().rulesets[spec.ruleset]
    streams = Streams(identity.seed)
    plan = _plan(spec, _variants(spec, rules, streams))
    model = face_model()
    pg, curves = model.derive_with_curves(plan.face_type, plan.variants[plan.face_type], plan.active, streams,
                                          rules.drawing)
    neutral = identity.neutral
    # The relations hold the features the rules moved, then the wrinkles that follow them.
    points, acted = model.holding.hold(neutral, plan.displace(neutral)[0], curves, model.attachments.follow)
    widths = plan.widths(curves)
    return ExpressedFace(identity, spec, rules, plan.face_type, dict(plan.variants), dict(plan.vector),
                         list(plan.applied), points, pg, curves, widths, acted)


@dataclass(frozen=True)
class _OutlinePlan:
    """How framing moves a rule set's prototypes, worked out once per rule set: only the coordinates it
    reads are moved (the head outline's, then the few others the outline's relations read), a few
    dozen values a handful of rules move, as Python floats (`RuleSet.mover`)."""

    move: Callable[[np.ndarray], list[list[float]]]  # neutral (P, 2) -> k rows of the columns' movements
    outline: np.ndarray  # the first columns: the head outline's flat coordinates (x, y per point, in curve order)
    held: tuple[int, ...]  # the column of each of Holding.outline_coordinates (what its relations read)


@lru_cache(maxsize=8)
def _outline_plan(ruleset_id: str) -> _OutlinePlan | None:
    """The rule set's prototypes (at full intensity) whose rules can move the head outline - those
    moving its points, or the lower lip's inner line, which only the jaw-opening units move and which
    pushes the lower lip, and so the chin, down (chin-below-lips) - as a plan moving only the
    coordinates framing reads: the outline's and those its relations read."""
    rules, model = ruleset(ruleset_id), face_model()
    index = point_index()
    outline = {p for c in model.curves.values() if c.kind == "contour" for p in c.points}
    trigger = np.array(sorted(index[p] for p in outline | {"sti"}), dtype=np.intp)
    cat = emotion_catalogue()
    vectors = (cat.emotions[e].variants[v].vector for e, v in rules.prototypes.items())
    rows = [rules.unit_intensities(v) for v in vectors if np.intersect1d(rules.moved_points(v), trigger).size]
    if not rows:
        return None
    contour = model.curves["contour"].index.tolist()
    columns = [2 * p + axis for p in contour for axis in (0, 1)]
    columns += sorted(set(model.holding.outline_coordinates) - set(columns))
    held = tuple(columns.index(c) for c in model.holding.outline_coordinates)
    return _OutlinePlan(rules.mover(np.array(rows), columns), np.array(columns[:2 * len(contour)]), held)


def head_outlines(neutral: np.ndarray, rules: RuleSet) -> np.ndarray:
    """The head outline's control points (1 + k, n, 2): the neutral face's, then each prototype
    expression's that moves it, as drawn: the rules, then the relations that move the outline (the
    jaw a dropped lip pushes down)."""
    model = face_model()
    plan = _outline_plan(rules.id)
    if plan is None:
        return neutral.take(model.curves["contour"].index, axis=0)[None]
    still = neutral.reshape(-1).take(plan.outline).tolist()
    rows = plan.move(neutral)
    # Whether the rules moved the outline, read before the relations act: where no relation acts
    # (hold_outline reports nothing), they move nothing, so it is the same question asked after.
    n = len(still)
    ruled = [any(row[:n]) for row in rows]
    held = model.holding.hold_outline_rows(neutral, rows, plan.held)
    # The kept outlines' coordinates added as Python floats (the same sums as arrays), so that the
    # stack is made by one array call.
    outlines = still + [x + d for row, acted, by_rules in zip(rows, held, ruled) if acted or by_rules
                        for x, d in zip(still, row)]
    return np.array(outlines).reshape(-1, n // 2, 2)


def _width(curve: Curve, vector: Mapping[int, float], rules: RuleSet) -> float:
    if curve.kind != "wrinkle":
        return LINE_WIDTH_MM
    strongest = min(1.0, max((vector.get(au, 0.0) for au in curve.fades_with), default=0.0))
    return LINE_WIDTH_MM * fade(rules.shown(strongest) if rules.response else strongest)


def fade(level: float) -> float:
    """How far a wrinkle has faded in when its unit acts at `level` (0-1): an ease-out,
    1 - (1 - level)^2, from 0 to the full line at full intensity (section 3.3.1 fades them in
    linearly). Lines show early (a quarter intensity draws them at 44% of the full width, where
    a linear fade drew 25% and they vanished in a small PNG), and the width written in an SVG is
    not the intensity itself (a linear fade wrote intensity=37 as stroke-width="0.37")."""
    level = min(1.0, max(0.0, level))
    return 1.0 - (1.0 - level) ** 2




def transition_schedule(steps: int) -> list[tuple[str, float]]:
    """(phase, fraction of the peak intensity) of each frame of a transition.

    Phases: "from" lowers the start expression to 0, "neutral" is the turning point (an odd
    number of steps lands on it exactly), "to" raises the end expression from 0; the frames
    are evenly spaced in intensity (paper section 3.3.1).
    """
    if steps < 2:
        raise ExpressionError(f"a transition needs at least 2 steps, got {steps}")
    out = []
    for t in np.linspace(0.0, 2.0, steps):
        phase, k = ("from", 1.0 - t) if t <= 1.0 else ("to", t - 1.0)
        out.append(("neutral" if k == 0.0 else phase, float(k)))
    return out


def transition(identity: Identity, start: ExpressionSpec, end: ExpressionSpec, steps: int) -> list[ExpressedFace]:
    """`steps` faces from `start` to `end` through the neutral face (see `transition_schedule`)."""
    frames = []
    for phase, k in transition_schedule(steps):
        if phase == "neutral":
            spec = ExpressionSpec("neutral", 0.0, None, None, None, start.ruleset)
        else:
            source = start if phase == "from" else end
            spec = _at(source, source.intensity * k)
        frames.append(express(identity, spec))
    return frames


def _at(spec: ExpressionSpec, intensity: float) -> ExpressionSpec:
    return spec.at(float(intensity))
