"""The face and transition query parameters: one table, read once into a typed request.

Each parameter's text is read by its `Param` (syntax only: an ASCII number, a choice, the
action-unit and blend notations), then handed to the domain's constructors (IdentitySpec,
ExpressionSpec, RenderOptions, FaceRequest), which validate and normalize it: defaults,
ranges and synonyms live there, stated once. Every problem found is reported together, each
naming its parameter: syntax problems of every parameter, and the first problem of each
part (identity, expression, drawing).

This table is the only list of the face parameters: the command line's options, the
OpenAPI document and the canonical URL order all read it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache, lru_cache
from typing import Any, TypeVar

from app.api.problems import Issue, issue_of, shown
from app.api.query import (
    Param,
    choice,
    decimal,
    decode_query,
    integer,
    integer_or_text,
    raise_if,
    read,
    read_pairs,
)
from app.errors import InputError
from app.grammar.actions import rulesets
from app.grammar.emotions import emotion_catalogue
from app.grammar.expression_spec import ActionUnits, Blend, ExpressionSpec
from app.grammar.identity import IdentitySpec
from app.grammar.populations import ages_text, allowed_text
from app.grammar.seeding import SEED_MAX
from app.render.options import (
    CROPS,
    LINE_WIDTH_RANGE,
    PADDING_RANGE,
    SIZE_MAX,
    SIZE_MIN,
    RenderOptions,
    colour_allowed,
)
from app.request import DEFAULT_STEPS, FORMATS, STEPS_RANGE, FaceRequest, TransitionRequest

IDENTITY = ("seed", "population", "asymmetry", "age")
EXPRESSION = ("emotion", "intensity", "variant", "blend", "aus", "ruleset")
DRAWING = ("size", "stroke", "background", "line_width", "padding", "crop")

T = TypeVar("T")


def _emotion_allowed() -> str:
    return ", ".join(emotion_catalogue().emotions) + " (or a synonym such as happy, angry, afraid)"


def _variant(text: str) -> str:
    # Variant ids hold "+" ("10+23+25"), which an unencoded query turns into spaces.
    return text.replace(" ", "+")


def _range(low: float, high: float) -> str:
    return f"a number {low:g}..{high:g}"


def _string(**schema: Any) -> dict[str, Any]:
    return {"type": "string", **schema}


@cache
def _defaults() -> dict[str, Any]:
    return FaceRequest().canonical


def _drawing_params() -> list[Param]:
    d, lw, pad = _defaults(), LINE_WIDTH_RANGE, PADDING_RANGE
    return [
        Param("size", 8, f"an integer {SIZE_MIN}..{SIZE_MAX} (pixels)", integer,
              {"type": "integer", "minimum": SIZE_MIN, "maximum": SIZE_MAX, "default": d["size"]}),
        Param("stroke", 32, colour_allowed(False), str, _string(default=d["stroke"], examples=["#333333", "navy"])),
        Param("background", 32, colour_allowed(True), str,
              _string(default=d["background"], examples=["#ffffff", "transparent"])),
        Param("line_width", 16, _range(*lw), decimal,
              {"type": "number", "minimum": lw[0], "maximum": lw[1], "default": d["line_width"]}),
        Param("padding", 16, _range(*pad), decimal,
              {"type": "number", "minimum": pad[0], "maximum": pad[1], "default": d["padding"]}),
        Param("crop", 8, " or ".join(CROPS), str, _string(enum=list(CROPS), default=d["crop"])),
    ]


def _identity_params() -> list[Param]:
    d = _defaults()
    return [
        Param("intensity", 24, "a number 0..100 (percent)", decimal,
              {"type": "number", "minimum": 0, "maximum": 100, "default": d["intensity"]}),
        Param("seed", 128, f"an integer 0..{SEED_MAX}, or any other text (hashed into a seed)", integer_or_text,
              _string(default=str(d["seed"]), examples=["42", "participant-7"])),
        Param("ruleset", 32, ", ".join(rulesets().rulesets), str,
              _string(enum=list(rulesets().rulesets), default=d["ruleset"])),
        Param("population", 512, allowed_text(), str,
              _string(default=d["population"], examples=["naw-18-25-female", "3dfn-female",
                                                         "naw-18-25-female:50,hk-chinese-18-35-female:50"])),
        Param("age", 3, f"a year of age along an age curve ({ages_text()}); folded into the population's id",
              integer, {"type": "integer", "minimum": 0, "maximum": 130}),
        Param("asymmetry", 16, "a number 0..1 (0: a symmetric face; 1: each side of each part moves by about one "
              "SD on its own)", decimal, {"type": "number", "minimum": 0, "maximum": 1, "default": d["asymmetry"]}),
    ]


def _table(params: list[Param]) -> dict[str, Param]:
    return {p.name: p for p in params}


@cache
def face_params() -> dict[str, Param]:
    d = _defaults()
    own = [
        Param("emotion", 32, _emotion_allowed(), str, _string(default=d["emotion"], examples=["happiness", "angry"])),
        Param("format", 8, "svg, png or json", choice(FORMATS), _string(enum=list(FORMATS), default=d["format"])),
        Param("aus", 256, "action units with intensities 0-100 or FACS letters A-E, e.g. 1:60,4:80,15:E",
              ActionUnits.parse, _string(examples=["1:60,4:80,15:E"])),
        Param("blend", 256, "emotion:weight pairs with weights 0-100, e.g. anger:70,disgust:30", Blend.parse,
              _string(examples=["anger:70,disgust:30"])),
        Param("variant", 32, "an EMFACS variant id of the emotion (see /v1/emotions), or random", _variant,
              _string(examples=["random", "table-2.2"])),
    ]
    return _table([*own, *_identity_params(), *_drawing_params()])


@cache
def transition_params() -> dict[str, Param]:
    own = [
        Param("from", 32, _emotion_allowed(), str, _string(examples=["anger"])),
        Param("to", 32, _emotion_allowed(), str, _string(examples=["happiness"])),
        Param("steps", 4, f"an integer {STEPS_RANGE[0]}..{STEPS_RANGE[1]}", integer,
              {"type": "integer", "minimum": STEPS_RANGE[0], "maximum": STEPS_RANGE[1], "default": DEFAULT_STEPS}),
        Param("format", 8, "svg, png or json (of the frames' images)", choice(FORMATS),
              _string(enum=list(FORMATS), default="svg", description="format of the frames' image URLs")),
    ]
    return _table([*own, *_identity_params(), *_drawing_params()])


def build_part(make: Callable[..., T], values: Mapping[str, Any], issues: list[Issue],
               dependent: Mapping[str, str] | None = None, passing: tuple[type[InputError], ...] = ()) -> T | None:
    """`make(**values)`, or None with the part's problems added to `issues`.

    The constructor stops at the first bad value; to report every bad value of the part, each
    other value is then tried on its own. A `dependent` value means nothing alone (a variant is a
    variant of its emotion, an age an age of its population): it is tried with the value it
    depends on, which is tried with it. Only a failing request pays for that. Errors of the
    `passing` kinds are the caller's to handle: raised from the whole call, and ignored from a
    value tried alone (over a limit only with the others' defaults is not that value's fault).
    """
    dependent = dependent or {}
    try:
        return make(**values)
    except passing:
        raise
    except InputError as exc:
        found = [exc]
    for name, value in values.items():
        if name != found[0].field and name not in dependent:
            riders = {d: values[d] for d, anchor in dependent.items() if anchor == name and d in values}
            try:
                make(**{name: value, **riders})
            except passing:
                pass
            except InputError as exc:
                if (exc.field, str(exc)) not in {(e.field, str(e)) for e in found}:
                    found.append(exc)
    issues.extend(issue_of(exc) for exc in found)
    return None


_SHARED = (ExpressionSpec, RenderOptions)  # see _shared


def _part(make: Callable[..., Any], names: tuple[str, ...], given: Mapping[str, Any], issues: list[Issue],
          dependent: Mapping[str, str] | None = None) -> Any:
    """One part of the request from the given values (its constructor fills in the rest). A value
    whose dependent did not parse is left out: judged without it, it would be wrongly blamed."""
    unparsed = {i.parameter for i in issues}
    blind = {anchor for d, anchor in (dependent or {}).items() if d in unparsed}
    values = {n: given[n] for n in names if n in given and n not in blind}
    if make in _SHARED:
        try:
            return _shared(make, tuple((n, type(v), v) for n, v in values.items()))
        except InputError:
            pass  # build_part reports every bad value
        except TypeError:  # a value that cannot be a key (none of the parsers returns one today)
            pass
    return build_part(make, values, issues, dependent)


@lru_cache(maxsize=1024)
def _shared(make: Callable[..., Any], values: tuple[tuple[str, type, Any], ...]) -> Any:
    """The expression and drawing parts, made once for the values that name them: requests name
    few of them (a study shows a few emotions and intensities in one drawing style) and they are
    frozen, so every request naming the same values can share one: parsing a query with a new
    seed takes about 17 us instead of 31. The seed, new in every cold request, is in the identity
    part, which is made afresh."""
    return make(**{name: value for name, _, value in values})


def _is_neutral(text: str) -> bool:
    try:
        return emotion_catalogue().resolve(text) == "neutral"
    except InputError:
        return False


def _conflicts(given: Mapping[str, Any], suffix: str | None) -> list[Issue]:
    issues = []
    if suffix and "format" in given and given["format"] != suffix:
        issues.append(Issue("format", f"format={given['format']} contradicts the path's .{suffix} suffix; "
                            "give one, or make them agree", given["format"], f"{suffix} (or leave format out)",
                            code="conflicting-parameters"))
    if "blend" in given and not _is_neutral(given.get("emotion", "neutral")):
        issues.append(Issue("blend", f"blend replaces the emotion, but emotion={given['emotion']} was also given; "
                            "give either emotion (with intensity) or blend (with weights)", shown(given["blend"].text()),
                            "blend without emotion (or with emotion=neutral)", code="conflicting-parameters"))
    return issues


def parse_face(raw: bytes | str, suffix: str | None = None) -> FaceRequest:
    """The face a raw query asks for; `suffix` is the path's format ("png"), if any."""
    return face_from_pairs(decode_query(raw), suffix)


def face_from_pairs(pairs: list[tuple[str, str]], suffix: str | None = None) -> FaceRequest:
    """The face for decoded (name, text) pairs (the command line gives them so)."""
    given, issues = read_pairs(pairs, face_params())
    issues += _conflicts(given, suffix)
    identity = _part(IdentitySpec, IDENTITY, given, issues, {"age": "population"})
    expression = None if any(i.parameter == "blend" for i in issues) else _part(ExpressionSpec, EXPRESSION, given,
                                                                                 issues, {"variant": "emotion"})
    drawing = _part(RenderOptions, DRAWING, given, issues)
    raise_if(issues)
    return FaceRequest(identity, expression, drawing, suffix or given.get("format", "svg"))


def parse_transition(raw: bytes | str) -> TransitionRequest:
    params = transition_params()
    given, issues = read(raw, params)
    for required in ("from", "to"):
        if required not in given and not any(i.parameter == required for i in issues):
            issues.append(Issue(required, f"{required} is required", None, params[required].allowed))
    identity = _part(IdentitySpec, IDENTITY, given, issues, {"age": "population"})
    expression = _part(ExpressionSpec, ("intensity", "ruleset"), given, issues)
    drawing = _part(RenderOptions, DRAWING, given, issues)
    raise_if(issues)
    base = FaceRequest(identity, expression, drawing, given.get("format", "svg"))
    return TransitionRequest(given["from"], given["to"], given.get("steps", DEFAULT_STEPS), base)

