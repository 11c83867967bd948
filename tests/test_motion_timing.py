"""Timings, easings and the onset-apex-offset profile."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.errors import InputError
from app.motion.limits import MAX_FRAMES, MotionError, TooMuchWork
from app.motion.profile import RAMPS, Profile, default_hold
from app.motion.timing import Timing

durations = st.floats(0.1, 30.0).map(lambda d: round(d, 3))
fps = st.integers(1, 60)


@settings(max_examples=200, deadline=None)
@given(durations, fps, st.booleans())
def test_frame_durations_add_up_exactly(duration: float, rate: int, loop: bool) -> None:
    try:
        timing = Timing(duration, rate, loop)
    except TooMuchWork:
        assert max(1, round(duration * rate)) > MAX_FRAMES
        return
    for clock in (1000, 100):
        ticks = timing.durations(clock)
        assert len(ticks) == timing.frame_count
        shown = sum(ticks[:timing.intervals])
        assert shown == round(clock * duration)
        assert max(ticks) - min(ticks) <= 1  # evenly spread, never drifting
    times = timing.sample_times()
    assert times[0] == 0 and times[-1] == pytest.approx(duration) and np.all(np.diff(times) > 0)


@pytest.mark.parametrize(("duration", "rate", "loop", "frames"), [(2, 25, True, 50), (2, 25, False, 51),
                                                                  (1, 30, True, 30), (0.1, 1, False, 2)])
def test_frame_counts(duration: float, rate: int, loop: bool, frames: int) -> None:
    assert Timing(duration, rate, loop).frame_count == frames


@pytest.mark.parametrize(("duration", "rate", "field"), [(0.05, 25, "duration"), (31, 25, "duration"),
                                                         (2, 0, "fps"), (2, 61, "fps"), (float("nan"), 25, "duration"),
                                                         (20, 60, "fps")])
def test_bad_timings_name_their_field(duration: float, rate: int, field: str) -> None:
    with pytest.raises(MotionError) as caught:
        Timing(duration, rate, True)
    error = caught.value
    assert error.field == field and error.allowed and error.value is (duration if field == "duration" else rate)


@pytest.mark.parametrize("loop", [True, False])
@pytest.mark.parametrize(("duration", "rate", "fits"), [(10, 60, True), (24, 25, True), (30, 20, True),
                                                        (10.008, 60, True), (10.009, 60, False), (24.04, 25, False)])
def test_the_frame_limit_is_duration_times_fps(duration: float, rate: int, fits: bool, loop: bool) -> None:
    if fits:
        assert Timing(duration, rate, loop).intervals <= MAX_FRAMES
        return
    with pytest.raises(TooMuchWork, match=f"duration x fps = {round(duration * rate)} frames; at most 600") as caught:
        Timing(duration, rate, loop)
    assert caught.value.allowed.startswith("duration x fps at most 600")


def test_gif_needs_frames_of_20_ms() -> None:
    Timing(2, 50, True).check_gif()
    with pytest.raises(MotionError, match="20 ms"):
        Timing(2, 51, True).check_gif()


def test_ease_in_out_is_the_css_curve() -> None:
    # Independent of the bisection: solve x(u) = s for the cubic's root in [0, 1].
    for s in np.linspace(0, 1, 21):
        roots = np.roots([1 - 3 * 0.58 + 3 * 0.42, 3 * 0.58 - 6 * 0.42, 3 * 0.42, -s])
        u = min(r.real for r in roots if abs(r.imag) < 1e-9 and -1e-9 <= r.real <= 1 + 1e-9)
        assert RAMPS["ease-in-out"](np.array(s)) == pytest.approx(3 * u**2 - 2 * u**3, abs=1e-12)


@pytest.mark.parametrize("easing", list(RAMPS))
def test_ramps_rise_from_0_to_1(easing: str) -> None:
    s = np.linspace(0, 1, 101)
    level = RAMPS[easing](s)
    assert level[0] == 0 and level[-1] == pytest.approx(1) and np.all(np.diff(level) >= -1e-12)
    assert RAMPS[easing](np.array(0.5)) == pytest.approx(0.5)  # all three are symmetric


def test_facs_defaults() -> None:
    profile = Profile("facs", 2.0)
    assert profile.hold == 0.9 and profile.ramps() == pytest.approx((0.5, 0.6))
    assert Profile() == profile and Profile("facs", 2.0, default_hold("facs", 2.0)) == profile
    assert default_hold("linear", 2.0) == default_hold("ease-in-out", 2.0) == Profile("linear").hold == 0


@pytest.mark.parametrize(("given", "expected"), [
    ({"duration": 1.23449}, (1.234, 25, True)), ({"duration": 3, "fps": 10, "loop": False}, (3.0, 10, False)),
    ({}, (2.0, 25, True))])
def test_timings_are_normalized_to_milliseconds(given: dict, expected: tuple) -> None:
    timing = Timing(**given)
    assert (timing.duration, timing.fps, timing.loop) == expected
    assert Timing(**given) == timing


@pytest.mark.parametrize(("args", "field"), [
    (("bounce", 2.0, 0.0), "easing"), (("facs", 2.0, 2.5), "hold"), (("linear", 2.0, -0.1), "hold"),
    (("linear", 2.0, float("nan")), "hold"), (("linear", 0.01, 0.0), "duration"), (("linear", 2.0, "1"), "hold")])
def test_bad_profiles_name_their_field(args: tuple, field: str) -> None:
    with pytest.raises(MotionError) as caught:
        Profile(*args)
    assert isinstance(caught.value, InputError) and caught.value.field == field and caught.value.allowed


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(list(RAMPS)), durations, st.floats(0, 1), fps)
def test_expression_profile_rises_holds_and_falls(easing: str, duration: float, share: float, rate: int) -> None:
    profile = Profile(easing, duration, duration * share)
    t = np.linspace(0, duration, 301)
    level, phases = profile.expression(t)
    rise, fall = profile.ramps()
    assert np.all((level >= 0) & (level <= 1))
    assert rise + profile.hold + fall == pytest.approx(duration)
    if rise > 0:
        assert level[0] == 0
    if fall > 0:
        assert level[-1] == pytest.approx(0, abs=1e-9)
    top = int(np.argmax(level))
    assert np.all(np.diff(level[:top + 1]) >= -1e-12) and np.all(np.diff(level[top:]) <= 1e-12)
    assert set(phases) <= {"onset", "apex", "offset"}


@settings(max_examples=100, deadline=None)
@given(st.sampled_from(list(RAMPS)), durations, st.floats(0, 0.99))
def test_transition_profile_goes_through_neutral(easing: str, duration: float, share: float) -> None:
    profile = Profile(easing, duration, duration * share)
    t = np.linspace(0, duration, 401)
    level, phases = profile.transition(t)
    assert level[0] == pytest.approx(1) and level[-1] == pytest.approx(1)
    first_to = phases.index("to") if "to" in phases else len(phases)
    assert all(p in ("from", "neutral") for p in phases[:first_to]) and "from" not in phases[first_to:]
    assert np.all(np.diff(level[:first_to]) <= 1e-12)
