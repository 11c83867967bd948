"""Face and transition parameters: parsed, validated by the domain, and canonicalized.

Canonical form: defaults filled in, synonyms resolved to emotion ids, numbers rounded
(intensities and blend weights to 2 decimals, line width and padding to 3) and written as
integers when whole, the seed as its integer, colours as lower-case #rrggbb, action-unit
vectors as "au:percent" sorted by unit, blends ordered by weight (ties keep the order
given, since the first named wins a tie). Two requests with the same canonical form get the
same key and the same bytes; the canonical values are what is drawn, not the raw ones.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from functools import cache
from typing import Any
from urllib.parse import urlencode

from app.grammar.actions import rulesets
from app.grammar.emotions import emotion_catalogue, parse_blend, parse_vector
from app.grammar.expression import ExpressionSpec, ruleset
from app.grammar.identity import population
from app.grammar.norms import catalogue
from app.grammar.seeding import SEED_MAX, normalize_seed
from app.problems import Issue, bad_request, shown
from app.query import Param, ParamError, checked_values, decode_query, parse_values, raise_if
from app.render.svg import SIZE_MAX, SIZE_MIN, RenderOptions
from app.versions import make_key

FORMATS = ("svg", "png", "json")
CROPS = ("head", "face")
INTENSITY_DECIMALS, OPTION_DECIMALS = 2, 3
LINE_WIDTH_RANGE, PADDING_RANGE = (0.25, 4.0), (0.0, 0.5)
STEPS_RANGE = (2, 101)
CSS_COLOURS = {
    "black": "#000000", "white": "#ffffff", "gray": "#808080", "grey": "#808080", "darkgray": "#a9a9a9",
    "darkgrey": "#a9a9a9", "dimgray": "#696969", "dimgrey": "#696969", "silver": "#c0c0c0",
    "red": "#ff0000", "green": "#008000", "blue": "#0000ff", "navy": "#000080", "maroon": "#800000",
}
_NUMBER = re.compile(r"[+-]?([0-9]{1,20}(\.[0-9]{0,20})?|\.[0-9]{1,20})([eE][+-]?[0-9]{1,3})?")
_INTEGER = re.compile(r"[0-9]{1,12}")
_SIGNED_INTEGER = re.compile(r"-?[0-9]{1,40}")  # ASCII only: int() also reads other scripts' digits
_HEX = re.compile(r"#?([0-9a-fA-F]{3}|[0-9a-fA-F]{6})")


def normalized(value: float, decimals: int = INTENSITY_DECIMALS) -> int | float:
    """A number rounded to `decimals`; whole values come back as int (50.0 -> 50)."""
    value = round(float(value), decimals) + 0.0  # + 0.0: never -0.0
    return int(value) if value == int(value) else value


def number(text: str, low: float, high: float, decimals: int) -> int | float:
    """A decimal in [low, high], normalized."""
    if not _NUMBER.fullmatch(text):
        raise ParamError(f"{text!r} is not a decimal number", f"a number {low:g}..{high:g}")
    value = float(text)
    if not math.isfinite(value) or not low <= value <= high:
        raise ParamError(f"{text} is out of range", f"a number {low:g}..{high:g}")
    return normalized(value, decimals)


def integer(text: str, low: int, high: int) -> int:
    if not _INTEGER.fullmatch(text):
        raise ParamError(f"{text!r} is not a whole number", f"an integer {low}..{high}")
    value = int(text)
    if not low <= value <= high:
        raise ParamError(f"{value} is out of range", f"an integer {low}..{high}")
    return value


def seed(text: str) -> int:
    """Digits are the seed itself (0..2^63-1); any other text is hashed into one."""
    if _SIGNED_INTEGER.fullmatch(text):
        return normalize_seed(int(text))
    return normalize_seed(text)


def colour(text: str, transparent: bool = False) -> str:
    key = text.lower()
    if transparent and key in ("transparent", "none"):
        return "transparent"
    if key in CSS_COLOURS:
        return CSS_COLOURS[key]
    m = _HEX.fullmatch(key)
    if not m:
        raise ParamError(f"{text!r} is not a colour")
    digits = m.group(1)
    return "#" + (digits if len(digits) == 6 else "".join(c * 2 for c in digits))


def emotion(text: str) -> str:
    return emotion_catalogue().resolve(text)


def choice(text: str, allowed: tuple[str, ...]) -> str:
    key = text
    if key not in allowed:
        raise ParamError(f"{text!r} is not one of {', '.join(allowed)}")
    return key


def percent_text(value: float) -> str:
    return str(normalized(value))


def aus(text: str) -> str:
    """Canonical vector text "1:60,4:80,15:100" (FACS letters become their percent)."""
    return ",".join(f"{au}:{percent_text(v * 100)}" for au, v in parse_vector(text).items())


def blend(text: str) -> str:
    weights = parse_blend(text)
    ordered = sorted(weights.items(), key=lambda kv: -round(kv[1], INTENSITY_DECIMALS))
    return ",".join(f"{e}:{percent_text(w)}" for e, w in ordered)


def variant(text: str) -> str:
    # Variant ids hold "+" ("10+23+25"), which an unencoded query turns into spaces.
    return text.replace(" ", "+")


def _emotion_allowed() -> str:
    return ", ".join(emotion_catalogue().emotions) + " (or a synonym such as happy, angry, afraid)"


@cache
def _colour_allowed(transparent: bool) -> str:
    extra = ", or transparent" if transparent else ""
    return f"#rgb, #rrggbb (URL-encode '#' as %23) or one of {', '.join(CSS_COLOURS)}{extra}"


def drawing_params() -> dict[str, Param]:
    lw, pad = LINE_WIDTH_RANGE, PADDING_RANGE
    return {p.name: p for p in (
        Param("size", 8, f"an integer {SIZE_MIN}..{SIZE_MAX} (pixels)", lambda t: integer(t, SIZE_MIN, SIZE_MAX)),
        Param("stroke", 32, _colour_allowed(False), colour),
        Param("background", 32, _colour_allowed(True), lambda t: colour(t, transparent=True)),
        Param("line_width", 16, f"a number {lw[0]:g}..{lw[1]:g}",
              lambda t: number(t, *lw, OPTION_DECIMALS)),
        Param("padding", 16, f"a number {pad[0]:g}..{pad[1]:g}", lambda t: number(t, *pad, OPTION_DECIMALS)),
        Param("crop", 8, "head or face", lambda t: choice(t, CROPS)),
    )}


def identity_params() -> dict[str, Param]:
    return {p.name: p for p in (
        Param("intensity", 24, "a number 0..100 (percent)", lambda t: number(t, 0, 100, INTENSITY_DECIMALS)),
        Param("seed", 128, f"an integer 0..{SEED_MAX}, or any other text (hashed into a seed)", seed),
        Param("ruleset", 32, ", ".join(rulesets().rulesets), lambda t: ruleset(t).id),
        Param("population", 64, ", ".join(catalogue().populations), lambda t: population(t).id),
        Param("asymmetry", 16, "a number 0..1 (0: a symmetric face; 1: each side of each part moves "
              "by about one SD on its own)", lambda t: number(t, 0, 1, OPTION_DECIMALS)),
    )}


@cache
def face_params() -> dict[str, Param]:
    own = (
        Param("emotion", 32, _emotion_allowed(), emotion),
        Param("format", 8, "svg, png or json", lambda t: choice(t, FORMATS)),
        Param("aus", 256, "action units with intensities 0-100 or FACS letters A-E, e.g. 1:60,4:80,15:E", aus),
        Param("blend", 256, "emotion:weight pairs with weights 0-100, e.g. anger:70,disgust:30", blend),
        Param("variant", 32, "an EMFACS variant id of the emotion (see /v1/emotions), or random", variant),
    )
    return {**{p.name: p for p in own}, **identity_params(), **drawing_params()}


@cache
def transition_params() -> dict[str, Param]:
    own = (
        Param("from", 32, _emotion_allowed(), emotion),
        Param("to", 32, _emotion_allowed(), emotion),
        Param("steps", 4, f"an integer {STEPS_RANGE[0]}..{STEPS_RANGE[1]}", lambda t: integer(t, *STEPS_RANGE)),
        Param("format", 8, "svg, png or json (of the frames' images)", lambda t: choice(t, FORMATS)),
    )
    return {**{p.name: p for p in own}, **identity_params(), **drawing_params()}


@cache
def defaults() -> dict[str, Any]:
    opts = RenderOptions()
    return {
        "emotion": "neutral", "intensity": 100, "seed": 0, "format": "svg", "size": opts.size,
        "aus": None, "blend": None, "variant": None,
        "ruleset": rulesets().default, "population": catalogue().default_population, "asymmetry": 0,
        "stroke": opts.stroke, "background": opts.background, "line_width": 1, "padding": opts.padding,
        "crop": opts.crop,
    }


DRAWING = ("size", "stroke", "background", "line_width", "padding", "crop")
URL_ORDER = ("emotion", "blend", "aus", "variant", "intensity", "seed", "population", "asymmetry", "ruleset",
             *DRAWING)
OMITTED_WHEN_DEFAULT = (*DRAWING, "asymmetry")


@dataclass(frozen=True)
class FaceQuery:
    """One face request in canonical form."""

    emotion: str | None  # None when a blend gives the expression
    intensity: int | float
    seed: int
    format: str
    size: int
    aus: str | None
    blend: str | None
    variant: str | None
    ruleset: str
    population: str
    asymmetry: int | float
    stroke: str
    background: str  # #rrggbb or "transparent"
    line_width: int | float
    padding: int | float
    crop: str

    def canonical(self) -> dict[str, Any]:
        return asdict(self)

    @property
    def key(self) -> str:
        return make_key("face", self.canonical())

    def with_format(self, fmt: str) -> FaceQuery:
        return FaceQuery(**{**self.canonical(), "format": fmt})

    def expression(self) -> ExpressionSpec:
        vector = None if self.aus is None else {int(a): float(v) / 100 for a, v in
                                                (item.split(":") for item in self.aus.split(","))}
        weights = None if self.blend is None else {e: float(w) for e, w in
                                                   (item.split(":") for item in self.blend.split(","))}
        return ExpressionSpec(self.emotion or "neutral", float(self.intensity), self.variant, weights, vector,
                              self.ruleset)

    def render_options(self) -> RenderOptions:
        background = None if self.background == "transparent" else self.background
        return RenderOptions(self.size, self.stroke, background, float(self.line_width), float(self.padding),
                             self.crop)  # type: ignore[arg-type]

    def query_string(self) -> str:
        """The canonical query, without format: identity always, drawing options when not default."""
        values, base = self.canonical(), defaults()
        if self.emotion is not None and self.variant == prototype(self.ruleset, self.emotion):
            values["variant"] = None  # the default, left out of the URL
        pairs = [(n, values[n]) for n in URL_ORDER if values[n] is not None
                 and (n not in OMITTED_WHEN_DEFAULT or n == "size" or values[n] != base[n])]
        return urlencode(pairs)

    def url(self, versioned: bool = True) -> str:
        return f"{'/v1' if versioned else ''}/faces.{self.format}?{self.query_string()}"


def _conflicts(given: Mapping[str, Any], suffix: str | None) -> list[Issue]:
    issues = []
    if suffix and "format" in given and given["format"] != suffix:
        issues.append(Issue("format", f"format={given['format']} contradicts the path's .{suffix} suffix; "
                            "give one, or make them agree", given["format"], f"{suffix} (or leave format out)",
                            code="conflicting-parameters"))
    if "blend" in given and given.get("emotion", "neutral") != "neutral":
        issues.append(Issue("blend", f"blend replaces the emotion, but emotion={given['emotion']} was also given; "
                            "give either emotion (with intensity) or blend (with weights)", given["blend"],
                            "blend without emotion (or with emotion=neutral)", code="conflicting-parameters"))
    return issues


def _variant_issue(chosen: str | None, emotions: list[str]) -> Issue | None:
    if chosen is None or chosen == "random":
        return None
    cat = emotion_catalogue()
    for e in emotions:
        if chosen not in cat.emotions[e].variants:
            allowed = ", ".join([*cat.emotions[e].variants, "random"])
            return Issue("variant", f"unknown variant {chosen!r} for {e}; expected one of: {allowed}",
                         shown(chosen), allowed)
    return None


def parse_face(pairs: list[tuple[str, str]], suffix: str | None = None) -> FaceQuery:
    """The canonical face for decoded query pairs; `suffix` is the path's format, if any."""
    params = face_params()
    values, issues = checked_values(pairs, params)
    given = parse_values(values, params, issues)
    issues += _conflicts(given, suffix)
    blended = [e.split(":")[0] for e in given["blend"].split(",")] if "blend" in given else None
    if (issue := _variant_issue(given.get("variant"), blended or [given.get("emotion", "neutral")])) is not None:
        issues.append(issue)
    raise_if(issues)
    merged = {**defaults(), **({"format": suffix} if suffix else {}), **given}
    if merged["blend"] is not None:
        merged["emotion"] = None
    elif merged["variant"] is None:
        # Defaults filled in: the rule set's prototype is the variant drawn, so naming it is the same face.
        merged["variant"] = prototype(merged["ruleset"], merged["emotion"])
    return FaceQuery(**merged)


def prototype(ruleset_id: str, emotion: str) -> str:
    return rulesets().rulesets[ruleset_id].prototypes[emotion]


def face_from_query(raw: bytes | str, suffix: str | None = None) -> FaceQuery:
    return parse_face(decode_query(raw), suffix)


def face_from_params(params: Mapping[str, object]) -> FaceQuery:
    """The canonical face for parameter values given as Python values (forms, the CLI)."""
    return parse_face([(str(k), str(v)) for k, v in params.items()])


@dataclass(frozen=True)
class TransitionQuery:
    start: str
    end: str
    steps: int
    base: FaceQuery  # identity, intensity (each end's peak), format and drawing options

    def canonical(self) -> dict[str, Any]:
        face = self.base.canonical()
        for unused in ("emotion", "aus", "blend", "variant"):
            face.pop(unused)
        return {"from": self.start, "to": self.end, "steps": self.steps, **face}

    @property
    def key(self) -> str:
        return make_key("transition", self.canonical())


def parse_transition(raw: bytes | str) -> TransitionQuery:
    params = transition_params()
    values, issues = checked_values(decode_query(raw), params)
    given = parse_values(values, params, issues)
    for required in ("from", "to"):
        if required not in given and required not in values and not any(i.parameter == required for i in issues):
            issues.append(Issue(required, f"{required} is required", None, params[required].allowed))
    raise_if(issues)
    face = {k: v for k, v in given.items() if k not in ("from", "to", "steps")}
    base = FaceQuery(**{**defaults(), **face})
    return TransitionQuery(given["from"], given["to"], given.get("steps", 9), base)


def reject(parameter: str, detail: str, value: object = None, allowed: str | None = None) -> None:
    raise bad_request([Issue(parameter, detail, None if value is None else shown(value), allowed)])
