"""When each frame of an animation is shown: sample times and frame durations.

An animation of duration D at f frames per second is n = round(D * f) intervals (at
least one) sampled at t_i = i * D / n, i = 0..n: both ends are samples, so a transition
ends exactly on its target and an expression exactly back at neutral. The frames of the
raster formats are the samples shown one after the other, each for D / n:

    loop on    samples 0..n-1, n frames lasting D in all (sample n is the start again,
               for an expression; for a transition the loop jumps back to the start)
    loop off   samples 0..n, n + 1 frames; the last stays on screen

The animated SVG uses all n + 1 samples as key times 0..1 of one D-second animation.
Durations are rounded on the format's clock cumulatively (frame i lasts
round(c * t_{i+1}) - round(c * t_i) ticks), so they add up to the duration exactly
instead of drifting: 30 fps in milliseconds is 33, 34, 33, 33, 34, ...
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.motion.limits import (
    DURATION_RANGE,
    FPS_RANGE,
    GIF_MIN_DELAY_MS,
    MAX_FRAMES,
    SECONDS_DECIMALS,
    MotionError,
    SeriesError,
    TooMuchWork,
    number,
)

DEFAULT_DURATION = 2.0  # seconds: an expression's onset, apex and offset, unhurried
DEFAULT_FPS = 25  # PAL video's rate; smooth enough for a line drawing, and 40 ms GIF delays


@dataclass(frozen=True)
class Timing:
    """An animation's clock, validated and normalized where constructed: the duration in
    whole milliseconds within DURATION_RANGE, an integer frame rate within FPS_RANGE, and
    duration x fps (the intervals n) at most MAX_FRAMES."""

    duration: float = DEFAULT_DURATION  # seconds
    fps: int = DEFAULT_FPS
    loop: bool = True

    def __post_init__(self) -> None:
        low, high = DURATION_RANGE
        object.__setattr__(self, "duration", number(self.duration, low, high, SECONDS_DECIMALS, "duration",
                                                     " (seconds)"))
        frame_rate(self.fps)
        if not isinstance(self.loop, bool):
            raise MotionError(f"loop must be true or false, not {self.loop!r}", field="loop", value=self.loop,
                              allowed="true or false")
        # The bound is on duration x fps, as said: the frame a still (loop off) ending adds is not counted.
        if self.intervals > MAX_FRAMES:
            raise TooMuchWork(f"{self.duration:g} s at {self.fps} fps is duration x fps = {self.intervals} frames; "
                              f"at most {MAX_FRAMES}", field="fps", value=self.fps,
                              allowed=f"duration x fps at most {MAX_FRAMES} (a shorter duration or fewer fps)")

    @property
    def intervals(self) -> int:
        return max(1, round(self.duration * self.fps))

    @property
    def frame_count(self) -> int:
        """Frames of the raster formats (see the module docstring)."""
        return self.intervals if self.loop else self.intervals + 1

    def sample_times(self) -> np.ndarray:
        """The n + 1 sample times in seconds, 0 and the duration included."""
        return np.arange(self.intervals + 1) * self.duration / self.intervals

    def key_times(self) -> np.ndarray:
        """The samples as fractions 0..1 of the duration (the SVG's keyTimes)."""
        return np.arange(self.intervals + 1) / self.intervals

    def durations(self, ticks_per_second: int) -> list[int]:
        """Each raster frame's duration in ticks of the format's clock (1000: ms, 100: GIF)."""
        n = self.intervals
        edges = [round(ticks_per_second * self.duration * i / n) for i in range(n + 1)]
        out = [b - a for a, b in zip(edges, edges[1:])]
        return out if self.loop else [*out, out[-1]]

    def check_gif(self) -> None:
        shortest = min(self.durations(100)) * 10
        if shortest < GIF_MIN_DELAY_MS:
            raise MotionError(f"at {self.fps} fps a GIF frame would last {shortest} ms; GIF delays are whole "
                              f"centiseconds and browsers slow any under {GIF_MIN_DELAY_MS} ms down to 100 ms",
                              field="fps", value=self.fps,
                              allowed=f"at most {1000 // GIF_MIN_DELAY_MS} fps for GIF (or apng, webp)")


def frame_rate(fps: object) -> int:
    """`fps` if it is an integer within FPS_RANGE, else a MotionError naming it."""
    low, high = FPS_RANGE
    if isinstance(fps, bool) or not isinstance(fps, int) or not low <= fps <= high:
        raise MotionError(f"fps {fps!r} is out of range", field="fps", value=fps,
                          allowed=f"an integer {low}..{high} (frames per second)")
    return fps


def timing_for_span(span: float, fps: int, loop: bool) -> Timing:
    """The timing of a recorded series `span` seconds long, its errors named in the series' terms
    (the body's, not the duration parameter's: a series has no duration parameter)."""
    frame_rate(fps)
    low, high = DURATION_RANGE
    span = round(span, SECONDS_DECIMALS) if math.isfinite(span) else span  # as Timing will hold it
    if not math.isfinite(span) or span < low:
        raise SeriesError(f"the series spans {span!r} s; it must span at least {low:g} s",
                          f"rows whose times span {low:g}..{high:g} s")
    allowed = f"a series of at most {min(high, MAX_FRAMES / fps):g} s at {fps} fps (or fewer fps)"
    if span > high:
        raise TooMuchWork(f"the series spans {span:g} s; at most {high:g} s", field="body", allowed=allowed)
    if round(span * fps) > MAX_FRAMES:
        raise TooMuchWork(f"the series spans {span:g} s, span x fps = {round(span * fps)} frames at {fps} fps; "
                          f"at most {MAX_FRAMES} frames", field="body", allowed=allowed)
    return Timing(span, fps, loop)
