"""The animation query parameters: two tables, read once into a typed `AnimationRequest`.

GET /v1/animations takes the face parameters of /v1/faces (the face table itself, so the
same names, bounds and messages), `from` and `to` for a transition, and the motion
parameters below. POST /v1/animations takes the identity and drawing parameters, the frame
rate, loop and format, and how to read the series in its body. As for faces, each `Param`
reads syntax only; the motion's constructors (Timing, Profile, SeriesOptions,
AnimationRequest) validate and normalize, and every problem found is reported together.

A value the domain refuses is a 400 naming its parameter. A body that is not a usable
series (`SeriesError`) or a request over a cost limit (`TooMuchWork`) is a 422, answered by
`app.api.problems`, and only once the parameters are right: a client fixes those first.

These tables are the only lists of the animation parameters: the command line's options
and the OpenAPI document read them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache
from typing import Any, TypeVar

from app.api.face_params import DRAWING, IDENTITY, build_part, face_from_pairs, face_params, transition_params
from app.api.problems import Issue, Problem, issue_of, shown
from app.api.query import (
    Param,
    ParamError,
    checked_values,
    choice,
    decimal,
    decode_query,
    integer,
    parse_values,
    raise_if,
)
from app.errors import InputError
from app.motion.limits import DURATION_RANGE, FPS_RANGE, GIF_MIN_DELAY_MS, SeriesError, TooMuchWork
from app.motion.profile import EASINGS, FACS_SHARES, Profile
from app.motion.request import FORMATS, AnimationRequest, ExpressionMotion, SeriesMotion, TransitionMotion
from app.motion.series import (
    DEFAULT_MIN_CONFIDENCE,
    MAX_FACE_ID,
    SMOOTHING_RANGE,
    SOURCE_FPS_RANGE,
    SOURCES,
    UNTRACKED,
    SeriesOptions,
    read,
    resample,
)
from app.motion.timing import DEFAULT_DURATION, DEFAULT_FPS, Timing, frame_rate
from app.request import FaceRequest

T = TypeVar("T")
FACE_ONLY = ("emotion", "aus", "blend", "variant")  # what from and to replace in a transition
TIMING = ("duration", "fps")
SERIES = ("source", "min_confidence", "untracked", "smoothing", "source_fps", "face_id")
BOOLEANS = {"true": True, "false": False, "1": True, "0": False}


def boolean(text: str) -> bool:
    if text not in BOOLEANS:
        raise ParamError(f"{text!r} is not true or false", "true or false (or 1, 0)")
    return BOOLEANS[text]


def _string(allowed: tuple[str, ...], default: str) -> dict[str, Any]:
    return {"type": "string", "enum": list(allowed), "default": default}


def _common() -> list[Param]:
    low, high = FPS_RANGE
    return [
        Param("fps", 4, f"an integer {low}..{high} (frames per second; at most {1000 // GIF_MIN_DELAY_MS} for gif)",
              integer, {"type": "integer", "minimum": low, "maximum": high, "default": DEFAULT_FPS}),
        Param("loop", 8, "true or false (default: true for an expression, false for a transition or a series)",
              boolean, {"type": "string", "enum": list(BOOLEANS)}),
        Param("format", 8, ", ".join(FORMATS), choice(FORMATS), _string(FORMATS, "svg")),
    ]


@cache
def get_params() -> dict[str, Param]:
    """GET /v1/animations: the face's parameters (its format excepted), from, to, and the motion's."""
    low, high = DURATION_RANGE
    face = {n: p for n, p in face_params().items() if n != "format"}
    ends = {n: transition_params()[n] for n in ("from", "to")}
    own = [
        Param("duration", 16, f"a number of seconds {low:g}..{high:g}", decimal,
              {"type": "number", "minimum": low, "maximum": high, "default": DEFAULT_DURATION}),
        Param("easing", 16, ", ".join(EASINGS), choice(EASINGS), _string(EASINGS, "facs")),
        Param("hold", 16, f"seconds at the apex, 0..duration (default: {FACS_SHARES[1]:.0%} of the duration for "
              "facs, else 0)", decimal, {"type": "number", "minimum": 0, "maximum": high}),
        *_common(),
    ]
    return {**face, **ends, **{p.name: p for p in own}}


@cache
def post_params() -> dict[str, Param]:
    """POST /v1/animations: identity and drawing, fps, loop, format, and how to read the series."""
    s_low, s_high = SMOOTHING_RANGE
    f_low, f_high = SOURCE_FPS_RANGE
    face = {n: face_params()[n] for n in (*IDENTITY, "ruleset", *DRAWING)}
    own = [
        *_common(),
        Param("source", 16, ", ".join(SOURCES) + " (which tool wrote the body; auto tells by its columns)",
              choice(SOURCES), _string(SOURCES, "auto")),
        Param("min_confidence", 16, "a number 0..1: rows tracked with less confidence count as untracked", decimal,
              {"type": "number", "minimum": 0, "maximum": 1, "default": DEFAULT_MIN_CONFIDENCE}),
        Param("untracked", 8, "skip or hold (what untracked rows show)", choice(UNTRACKED),
              _string(UNTRACKED, "skip")),
        Param("smoothing", 16, f"a number of seconds {s_low:g}..{s_high:g} (Gaussian; 0: none)", decimal,
              {"type": "number", "minimum": s_low, "maximum": s_high, "default": 0}),
        Param("source_fps", 16, f"the analysed video's frames per second, {f_low:g}..{f_high:g} (py-feat numbers "
              "frames)", decimal, {"type": "number", "minimum": f_low, "maximum": f_high}),
        Param("face_id", 8, "the face to follow in an OpenFace file of several faces", integer,
              {"type": "integer", "minimum": 0, "maximum": MAX_FACE_ID}),
    ]
    return {**face, **{p.name: p for p in own}}


class _Found:
    """The problems of one request: 400 issues, and the first 422 error, kept for when there are none."""

    def __init__(self, issues: list[Issue]) -> None:
        self.issues = issues
        self.over: InputError | None = None

    def attempt(self, make: Callable[[], T]) -> T | None:
        try:
            return make()
        except (SeriesError, TooMuchWork) as exc:
            self.over = self.over or exc
        except InputError as exc:
            self.issues.append(issue_of(exc))
        return None

    def part(self, make: Callable[..., T], values: Mapping[str, Any],
             dependent: Mapping[str, str] | None = None) -> T | None:
        """`make(**values)`, every bad value reported as the face parser does (`build_part`; a hold
        is `dependent`: a hold of its duration); a series error or a cost over a limit is kept as
        `over`, the request's one answer."""
        try:
            return build_part(make, values, self.issues, dependent, passing=(SeriesError, TooMuchWork))
        except (SeriesError, TooMuchWork) as exc:
            self.over = self.over or exc
            return None

    def face(self, pairs: list[tuple[str, str]]) -> FaceRequest | None:
        try:
            return face_from_pairs(pairs)
        except Problem as exc:
            self.issues.extend(exc.issues)
            return None

    def raise_any(self) -> None:
        raise_if(self.issues)
        if self.over is not None:
            raise self.over


def _pick(given: Mapping[str, Any], names: tuple[str, ...]) -> dict[str, Any]:
    return {n: given[n] for n in names if n in given}


@cache
def _elsewhere(method: str) -> dict[str, str]:
    """Where the parameters of the other form of /v1/animations apply, for a `method` request that
    gives them."""
    if method == "GET":
        return {n: "applies to POST /v1/animations, which animates a recorded series"
                for n in post_params() if n not in get_params()}
    return {n: "applies to GET /v1/animations; a posted series gives its own times"
            for n in get_params() if n not in post_params()}


def _split(raw: bytes | str, params: Mapping[str, Param],
           method: str) -> tuple[dict[str, str], dict[str, Any], _Found]:
    """(the face's raw values, the motion's parsed values, the problems so far)."""
    values, issues = checked_values(decode_query(raw), params, _elsewhere(method))
    face = set(face_params()) - {"format"}
    own = {n: p for n, p in params.items() if n not in face}
    given = parse_values({n: v for n, v in values.items() if n in own}, own, issues)
    return {n: v for n, v in values.items() if n in face}, given, _Found(issues)


def parse_animation(raw: bytes | str) -> AnimationRequest:
    """GET /v1/animations: an expression, or with from and to a transition."""
    params = get_params()
    face_values, given, found = _split(raw, params, "GET")
    transition = "from" in given or "to" in given or any(i.parameter in ("from", "to") for i in found.issues)
    if transition:
        for end in ("from", "to"):
            if end not in given and not any(i.parameter == end for i in found.issues):
                found.issues.append(Issue(end, f"a transition needs both from and to; {end} is missing", None,
                                          params[end].allowed))
        for name in FACE_ONLY:
            if name in face_values:
                found.issues.append(Issue(name, f"{name} does not apply to a transition (from and to give the "
                                          "emotions)", shown(face_values[name]), "leave it out, or drop from and to",
                                          code="conflicting-parameters"))
    base = found.face([(n, v) for n, v in face_values.items() if not (transition and n in FACE_ONLY)])
    kind = TransitionMotion if transition else ExpressionMotion
    timing = found.part(Timing, {**_pick(given, TIMING), "loop": given.get("loop", kind.default_loop)})
    profile = None
    if not any(i.parameter == "duration" for i in found.issues):  # reported once, by the timing
        profile = found.part(Profile, _pick(given, ("easing", "duration", "hold")), dependent={"hold": "duration"})
    motion = None
    if profile is not None and transition and "from" in given and "to" in given:
        motion = found.attempt(lambda: TransitionMotion(given["from"], given["to"], profile))
    elif profile is not None and not transition:
        motion = ExpressionMotion(profile)
    found.raise_any()
    assert base is not None and timing is not None and motion is not None
    return AnimationRequest(motion, base, timing, given.get("format", "svg"))


def parse_series_animation(raw: bytes | str, body: bytes, json_body: bool | None) -> AnimationRequest:
    """POST /v1/animations: a face driven by the action-unit series in `body` (JSON when
    `json_body`; None: told by its first character)."""
    face_values, given, found = _split(raw, post_params(), "POST")
    base = found.face(list(face_values.items()))
    options = found.part(SeriesOptions, _pick(given, SERIES))
    fps = found.attempt(lambda: frame_rate(given.get("fps", DEFAULT_FPS)))
    found.raise_any()  # the parameters first: reading the body is the costly part
    assert base is not None and options is not None and fps is not None
    series = resample(read(body, options, json_body), options, fps, given.get("loop", SeriesMotion.default_loop))
    return AnimationRequest(SeriesMotion(series, options), base, series.timing, given.get("format", "svg"))
