"""One animation request as typed, validated values; its canonical form and its key, computed once.

    AnimationRequest(motion=ExpressionMotion(profile)              an emotion, blend or `aus`
                            | TransitionMotion(start, end, profile) through neutral to another
                            | SeriesMotion(series, options),        a recorded action-unit series
                     base=FaceRequest(identity, expression, drawing),
                     timing=Timing(duration, fps, loop),
                     format="svg" | "apng" | "webp" | "gif" | "sheet" | "atlas" | "json")

The base is the face: its identity and drawing options, and what it shows at the peak (an
expression's whole expression; a transition's peak intensity and rule set; a series' rule
set). It is normalized to what the motion uses, so two requests that animate the same faces
compare equal. Validated where it is made, cost included: the raster formats draw frames x
size^2 pixels, at most MAX_PIXELS (fewer for WebP and sprite sheets); a GIF cannot show
frames under 20 ms. The key is built
like a face's (app.versions.make_key), from the canonical parameters - for a series, from
the resampled per-frame vectors (their hash), so the same motion gives the same key whatever
file it came in.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any, ClassVar

from app.errors import InputError
from app.grammar.expression_spec import ExpressionSpec
from app.motion.limits import MAX_PIXELS, MAX_SHEET_PIXELS, MAX_WEBP_PIXELS, MotionError, TooMuchWork
from app.motion.profile import Profile
from app.motion.schedule import Frame, expression_frames, series_frames, transition_frames
from app.motion.series import Series, SeriesOptions
from app.motion.timing import Timing
from app.quantities import plain
from app.request import FaceRequest
from app.versions import make_key

FORMATS = ("svg", "apng", "webp", "gif", "sheet", "atlas", "json")
RASTER = ("apng", "webp", "gif", "sheet", "atlas")
# The formats with a tighter pixel bound than MAX_PIXELS (app/motion/limits.py says why).
PIXEL_LIMITS = {"webp": (MAX_WEBP_PIXELS, "MAX_WEBP_PIXELS"), "sheet": (MAX_SHEET_PIXELS, "MAX_SHEET_PIXELS"),
                "atlas": (MAX_SHEET_PIXELS, "MAX_SHEET_PIXELS")}
MEDIA_TYPES = {"svg": "image/svg+xml", "apng": "image/apng", "webp": "image/webp", "gif": "image/gif",
               "sheet": "image/png", "atlas": "application/json", "json": "application/json"}
IDENTITY_AND_DRAWING = ("seed", "population", "asymmetry", "ruleset", "size", "stroke", "background", "line_width",
                        "padding", "crop")
EXPRESSION_FIELDS = ("emotion", "blend", "aus", "variant", "intensity")


@dataclass(frozen=True)
class ExpressionMotion:
    """The base's expression rising from neutral, held at its apex and falling back."""

    profile: Profile
    kind: ClassVar[str] = "expression"
    default_loop: ClassVar[bool] = True  # back at neutral: it can start again


@dataclass(frozen=True)
class TransitionMotion:
    """From one emotion through neutral to another, which is then held (paper section 3.3.1)."""

    start: str  # emotion ids (synonyms are resolved here)
    end: str
    profile: Profile
    kind: ClassVar[str] = "transition"
    default_loop: ClassVar[bool] = False  # it ends on another face than it starts

    def __post_init__(self) -> None:
        for name, attribute in (("from", "start"), ("to", "end")):
            value = getattr(self, attribute)
            try:
                emotion = ExpressionSpec(value).emotion
            except InputError as exc:
                raise MotionError(str(exc), field=name, value=value, allowed=exc.allowed) from None
            object.__setattr__(self, attribute, emotion)


@dataclass(frozen=True)
class SeriesMotion:
    """A recorded action-unit series, resampled at the animation's frames."""

    series: Series
    options: SeriesOptions
    kind: ClassVar[str] = "series"
    default_loop: ClassVar[bool] = False  # a recording plays once


Motion = ExpressionMotion | TransitionMotion | SeriesMotion


def _used_by(motion: Motion, base: FaceRequest) -> FaceRequest:
    """The base with only what the motion draws from it (and the frames' own format, svg)."""
    spec = base.expression
    if isinstance(motion, TransitionMotion):
        spec = ExpressionSpec(intensity=spec.intensity, ruleset=spec.ruleset)
    elif isinstance(motion, SeriesMotion):
        spec = ExpressionSpec(ruleset=spec.ruleset)
    return FaceRequest(base.identity, spec, base.drawing, "svg")


@dataclass(frozen=True)
class AnimationRequest:
    motion: Motion
    base: FaceRequest
    timing: Timing
    format: str = "svg"

    def __post_init__(self) -> None:
        if self.format not in FORMATS:
            raise MotionError(f"unknown format {self.format!r}", field="format", value=self.format,
                              allowed=", ".join(FORMATS))
        motion = self.motion
        # Inconsistent parts are the caller's code at fault, not a request's value.
        if isinstance(motion, SeriesMotion):
            if motion.series.timing != self.timing:
                raise AssertionError("a series animation plays on its series' timing")
        elif motion.profile.duration != self.timing.duration:
            raise AssertionError("the profile and the timing must share one duration")
        object.__setattr__(self, "base", _used_by(motion, self.base))
        if self.format == "gif":
            self.timing.check_gif()
        if self.format in RASTER:
            size = self.base.drawing.size
            pixels = self.timing.frame_count * size**2
            limit, name = PIXEL_LIMITS.get(self.format, (MAX_PIXELS, "MAX_PIXELS"))
            if pixels > limit:
                raise TooMuchWork(f"{self.timing.frame_count} frames of {size} x {size} px are {pixels:,} pixels; "
                                  f"format={self.format} allows at most {limit:,} ({name})", field="size",
                                  value=size, allowed=f"frames x size^2 at most {limit:,} for format={self.format} "
                                  "(a smaller size, fewer fps or a shorter duration; or format=svg)")

    @property
    def kind(self) -> str:
        return self.motion.kind

    @property
    def media_type(self) -> str:
        return MEDIA_TYPES[self.format]

    def with_format(self, fmt: str) -> AnimationRequest:
        return replace(self, format=fmt)

    @cached_property
    def canonical(self) -> dict[str, Any]:
        face, motion = self.base.canonical, self.motion
        out: dict[str, Any] = {"kind": motion.kind}
        if isinstance(motion, ExpressionMotion):
            out |= {k: face[k] for k in EXPRESSION_FIELDS}
        elif isinstance(motion, TransitionMotion):
            out |= {"from": motion.start, "to": motion.end, "intensity": face["intensity"]}
        out |= {k: face[k] for k in IDENTITY_AND_DRAWING}
        out |= {"duration": plain(self.timing.duration), "fps": self.timing.fps, "loop": self.timing.loop,
                "format": self.format}
        if isinstance(motion, SeriesMotion):
            o = motion.options
            out |= {"source": o.source, "min_confidence": o.min_confidence, "untracked": o.untracked,
                    "smoothing": o.smoothing, "source_fps": o.source_fps, "face_id": o.face_id,
                    "series": motion.series.report, "frames_sha256": _series_hash(motion.series)}
        else:
            out |= {"easing": motion.profile.easing, "hold": plain(motion.profile.hold)}
        return out

    @cached_property
    def key(self) -> str:
        return make_key("animation", self.canonical)

    def frames(self) -> list[Frame]:
        motion = self.motion
        if isinstance(motion, SeriesMotion):
            return series_frames(self.base, motion.series)
        if isinstance(motion, TransitionMotion):
            return transition_frames(self.base, motion.start, motion.end, self.timing, motion.profile)
        return expression_frames(self.base, self.timing, motion.profile)


def _series_hash(series: Series) -> str:
    digest = hashlib.sha256(",".join(map(str, series.units)).encode())
    digest.update(series.percent.astype("<f8").tobytes())
    return digest.hexdigest()
