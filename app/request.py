"""A face request as typed, validated values; its canonical form and its key, computed once.

    FaceRequest(identity=IdentitySpec(seed, population, asymmetry),
                expression=ExpressionSpec(emotion, intensity, variant, blend, aus, ruleset),
                drawing=RenderOptions(size, stroke, background, line_width, padding, crop),
                format="svg" | "png" | "json")

Each part validates and normalizes itself when constructed (synonyms resolved, numbers
rounded to what is drawn, defaults filled in), so a FaceRequest is canonical by
construction: two requests for the same face compare equal and have one key. The canonical
form is the flat dictionary of the sixteen parameters (the manifest's `params`); the key is
SHA-256 over it together with the model's version (`app.versions.make_key`), the ETag of
every response that carries the face.

A `TransitionRequest` is a transition between two emotions through neutral: one identity,
one rule set, the peak intensity of each end, the drawing options and a number of steps.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

from app.errors import InputError
from app.grammar.actions import rulesets
from app.grammar.expression import transition_schedule
from app.grammar.expression_spec import ExpressionSpec
from app.grammar.identity import IdentitySpec
from app.quantities import plain, whole
from app.query_string import urlencode
from app.render.options import TRANSPARENT, RenderOptions
from app.versions import make_key

FORMATS = ("svg", "png", "json")
STEPS_RANGE = (2, 101)
DEFAULT_STEPS = 9
# What a transition's key names: its frame list, whose frames say when they are shown. A kind
# of its own, so that a cache holding a list without the times never answers under its ETag.
TRANSITION_KIND = "transition-timed"
# The order of the parameters in a canonical URL; drawing options are written when they
# differ from their defaults (size always: a game asks for its size).
URL_ORDER = ("emotion", "blend", "aus", "variant", "intensity", "seed", "population", "asymmetry", "ruleset",
             "size", "stroke", "background", "line_width", "padding", "crop")
_OMITTED_WHEN_DEFAULT = ("stroke", "background", "line_width", "padding", "crop", "asymmetry")


def _drawing_canonical(options: RenderOptions) -> dict[str, Any]:
    return {"size": options.size, "stroke": options.stroke, "background": options.background or TRANSPARENT,
            "line_width": plain(options.line_width), "padding": plain(options.padding), "crop": options.crop}


def _identity_canonical(spec: IdentitySpec) -> dict[str, Any]:
    return {"seed": spec.seed, "population": spec.population, "asymmetry": plain(spec.asymmetry)}


# The default drawing options, made once: options are frozen, so every request can share them.
DEFAULT_DRAWING = RenderOptions()
_DEFAULTS = {**_drawing_canonical(DEFAULT_DRAWING), **_identity_canonical(IdentitySpec())}


@dataclass(frozen=True)
class FaceRequest:
    identity: IdentitySpec = field(default_factory=IdentitySpec)
    expression: ExpressionSpec = field(default_factory=ExpressionSpec)
    drawing: RenderOptions = DEFAULT_DRAWING
    format: str = "svg"

    def __post_init__(self) -> None:
        if self.format not in FORMATS:
            raise InputError(f"{self.format!r} is not a face format", field="format", value=self.format,
                             allowed=", ".join(FORMATS))

    @classmethod
    def of(cls, *, emotion: str = "neutral", intensity: float = 100, seed: int | str = 0,
           population: str | None = None, size: int = 512, format: str = "svg",  # noqa: A002
           ruleset: str | None = None, **more: Any) -> FaceRequest:
        """A request from plain values, as forms and scripts name faces (keyword arguments of the
        three parts: variant, blend, aus, asymmetry, age, stroke, background, line_width, padding, crop)."""
        expression = {k: more.pop(k) for k in ("variant", "blend", "aus") if k in more}
        identity = {k: more.pop(k) for k in ("asymmetry", "age") if k in more}
        return cls(IdentitySpec(seed, population, **identity),
                   ExpressionSpec(emotion, intensity, ruleset=ruleset, **expression),
                   RenderOptions(size, **more), format)

    @cached_property
    def canonical(self) -> dict[str, Any]:
        """The sixteen parameters in canonical form (the values that are drawn)."""
        expression = self.expression.canonical()
        expression["intensity"] = plain(expression["intensity"])
        return {**expression, **_identity_canonical(self.identity), "format": self.format,
                **_drawing_canonical(self.drawing)}

    @cached_property
    def key(self) -> str:
        return make_key("face", self.canonical)

    def with_format(self, fmt: str) -> FaceRequest:
        return replace(self, format=fmt)

    def query_string(self) -> str:
        """The canonical query, without format: identity always, drawing options when not default."""
        values = dict(self.canonical)
        expression = self.expression
        if expression.blend is None and expression.variant == _prototype(expression.ruleset, expression.emotion):
            values["variant"] = None  # the default, left out of the URL
        pairs = [(n, values[n]) for n in URL_ORDER if values[n] is not None
                 and (n not in _OMITTED_WHEN_DEFAULT or values[n] != _DEFAULTS[n])]
        return urlencode(pairs)

    def url(self, versioned: bool = True) -> str:
        return f"{'/v1' if versioned else ''}/faces.{self.format}?{self.query_string()}"


def _prototype(ruleset_id: str, emotion: str) -> str:
    return rulesets().rulesets[ruleset_id].prototypes[emotion]


@dataclass(frozen=True)
class TransitionRequest:
    start: str  # emotion ids (ExpressionSpec resolves synonyms)
    end: str
    steps: int = DEFAULT_STEPS
    base: FaceRequest = field(default_factory=FaceRequest)  # identity, peak intensity, rule set, drawing, format

    def __post_init__(self) -> None:
        for name, value in (("from", self.start), ("to", self.end)):
            try:
                emotion = ExpressionSpec(value).emotion
            except InputError as exc:
                raise InputError(str(exc), field=name, value=value, allowed=exc.allowed) from None
            object.__setattr__(self, "start" if name == "from" else "end", emotion)
        object.__setattr__(self, "steps", whole(self.steps, *STEPS_RANGE, "steps"))

    @cached_property
    def canonical(self) -> dict[str, Any]:
        face = dict(self.base.canonical)
        for unused in ("emotion", "aus", "blend", "variant"):
            face.pop(unused)
        return {"from": self.start, "to": self.end, "steps": self.steps, **face}

    @cached_property
    def key(self) -> str:
        return make_key(TRANSITION_KIND, self.canonical)

    def frames(self) -> list[tuple[FaceRequest, str]]:
        """Each frame's face and phase ("from" or "to"): the start expression lowered from its
        peak to 0, the neutral turning point, the end expression raised from 0 (section 3.3.1)."""
        base, peak = self.base, self.base.expression.intensity
        ruleset = base.expression.ruleset
        emotion = {"from": self.start, "to": self.end, "neutral": "neutral"}
        out = []
        for phase, k in transition_schedule(self.steps):
            expression = ExpressionSpec(emotion[phase], peak * k, ruleset=ruleset)
            out.append((replace(base, expression=expression), "from" if phase == "neutral" else phase))
        return out
