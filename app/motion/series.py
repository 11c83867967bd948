"""An action-unit time series in, one action-unit vector per output frame out.

    body --read (OpenFace, py-feat, long form)--> Recorded rows
         --untracked rows skipped or held-------> rows to follow
         --linear interpolation at the frames' times, optional Gaussian smoothing-->
         intensities per frame, in percent rounded as a face URL rounds them

Untracked rows (OpenFace success = 0, no face found by py-feat, or confidence under
`min_confidence`): "skip" leaves them out, so the face moves straight from the last tracked
row to the next; "hold" keeps the last tracked values through them (the first tracked
values before the first one). Smoothing is a Gaussian of `smoothing` seconds' standard
deviation over the output frames, for the frame-to-frame jitter of automatic AU coding.
Each frame's vector, rounded to 0.01 percent, is exactly what /v1/faces?aus=... draws.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from app.grammar.emotions import emotion_catalogue
from app.motion import longform, openface, pyfeat
from app.motion.limits import MotionError, SeriesError, number
from app.motion.recorded import Recorded
from app.motion.tables import ColumnChoice, decode, every_column, read_csv
from app.motion.timing import Timing, timing_for_span

SOURCES = ("auto", "openface", "py-feat", "long")
UNTRACKED = ("skip", "hold")
SMOOTHING_RANGE = (0.0, 2.0)  # seconds
SOURCE_FPS_RANGE = (1.0, 1000.0)
DEFAULT_MIN_CONFIDENCE = 0.5
OPTION_DECIMALS = 3
MAX_FACE_ID = 10**6
MIN_SIGMA_FRAMES = 0.05  # a narrower Gaussian weighs its neighbours by less than 1e-86: no smoothing at all


@dataclass(frozen=True)
class SeriesOptions:
    """How to read and follow a series, validated and normalized where constructed (numbers
    rounded to 3 decimals, as every option of a request is)."""

    source: str = "auto"
    min_confidence: float = DEFAULT_MIN_CONFIDENCE
    untracked: str = "skip"
    smoothing: float = 0.0  # seconds (standard deviation)
    source_fps: float | None = None  # py-feat: frames per second of the analysed video
    face_id: int | None = None  # OpenFace FaceLandmarkVidMulti: which face

    def __post_init__(self) -> None:
        for name, allowed in (("source", SOURCES), ("untracked", UNTRACKED)):
            value = getattr(self, name)
            if value not in allowed:
                raise MotionError(f"unknown {name} {value!r}", field=name, value=value, allowed=", ".join(allowed))
        numbers = {"min_confidence": number(self.min_confidence, 0, 1, OPTION_DECIMALS, "min_confidence"),
                   "smoothing": number(self.smoothing, *SMOOTHING_RANGE, OPTION_DECIMALS, "smoothing",
                                       " seconds (0: none)")}
        if self.source_fps is not None:
            numbers["source_fps"] = number(self.source_fps, *SOURCE_FPS_RANGE, OPTION_DECIMALS, "source_fps",
                                           " frames per second")
        face_id = self.face_id
        if face_id is not None and (isinstance(face_id, bool) or not isinstance(face_id, int)
                                    or not 0 <= face_id <= MAX_FACE_ID):
            raise MotionError(f"face_id {face_id!r} is out of range", field="face_id", value=face_id,
                              allowed=f"an integer 0..{MAX_FACE_ID}")
        for name, value in numbers.items():
            object.__setattr__(self, name, value)


@dataclass(frozen=True, eq=False)  # eq=False: an array does not compare to one truth value
class Series:
    """The per-frame action-unit vectors of a recorded series, and what became of its rows."""

    timing: Timing
    units: tuple[int, ...]
    percent: np.ndarray  # (samples, units), 0..100 rounded to 0.01
    report: dict

    def vector(self, sample: int) -> dict[int, float]:
        """The sample's units in percent, zeros left out."""
        return {u: float(p) for u, p in zip(self.units, self.percent[sample].tolist()) if p > 0}


def read(body: bytes, options: SeriesOptions, json_body: bool | None = None) -> Recorded:
    """The series in `body`: JSON when `json_body` (None: guessed from the first character)."""
    text = decode(body)
    is_json = text.lstrip()[:1] in ("[", "{") if json_body is None else json_body
    if is_json:
        if options.source not in ("auto", "long"):
            raise SeriesError(f"a JSON body is the long form, not {options.source}", "source=long or auto")
        _no_source_fps(options, "long")
        return longform.read_json(text)
    table = read_csv(text, lambda header: COLUMNS.get(_source(options, header), every_column)(header))
    source = _source(options, table.header)
    if source != "py-feat":
        _no_source_fps(options, source)
    if source == "openface":
        return openface.read(table, options.min_confidence, options.face_id)
    if options.face_id is not None:  # a query parameter the body has no use for: a 400 naming it, as source_fps
        raise MotionError(f"face_id applies to OpenFace files, which track several faces; this {source} series has "
                          "one", field="face_id", value=options.face_id, allowed="leave face_id out")
    if source == "py-feat":
        return pyfeat.read(table, options.min_confidence, options.source_fps)
    return longform.read_table(table)


def _source(options: SeriesOptions, header: tuple[str, ...]) -> str:
    return options.source if options.source != "auto" else detect(header)


# The columns each tool's reader uses; the long form uses all three.
COLUMNS: dict[str, ColumnChoice] = {"openface": openface.columns, "py-feat": pyfeat.columns}


def _no_source_fps(options: SeriesOptions, source: str) -> None:
    # OpenFace and the long form give times: a frame rate would change nothing but the key.
    if options.source_fps is not None:
        raise MotionError(f"source_fps applies to py-feat files, which number frames; this {source} series gives "
                          "times", field="source_fps", value=options.source_fps, allowed="leave source_fps out")


def detect(header: tuple[str, ...]) -> str:
    if longform.looks_like(header):
        return "long"
    if openface.looks_like(header):
        return "openface"
    if pyfeat.looks_like(header):
        return "py-feat"
    shown = ", ".join(header[:8]) + (", ..." if len(header) > 8 else "")
    raise SeriesError(f"cannot tell which tool wrote a CSV with the columns {shown}",
                      "OpenFace 2 output (AUxx_r columns), py-feat output (AUxx and frame), or time,au,intensity; "
                      "or name it with source=")


def resample(recorded: Recorded, options: SeriesOptions, fps: int, loop: bool) -> Series:
    if not recorded.units:
        given = ", ".join(f"AU{u}" for u in recorded.ignored) or "none"
        raise SeriesError(f"the series has no action unit the model draws (it gives: {given})",
                          "units " + ", ".join(map(str, emotion_catalogue().known_aus)))
    tracked = recorded.tracked
    if not tracked.any():
        raise SeriesError(f"no row of the series was tracked (success = 1 and confidence >= "
                          f"{options.min_confidence:g})", "a series with tracked rows, or a lower min_confidence")
    times = recorded.times - recorded.times[0]
    timing = timing_for_span(float(times[-1]), fps, loop)
    values = recorded.values
    if options.untracked == "hold":
        last_good = np.maximum.accumulate(np.where(tracked, np.arange(tracked.size), -1))
        values = values[np.where(last_good < 0, int(np.argmax(tracked)), last_good)]
    else:
        times, values = times[tracked], values[tracked]
    grid = timing.sample_times()
    out = np.zeros((grid.size, len(recorded.units)))
    for j in range(len(recorded.units)):
        given = np.isfinite(values[:, j])
        if given.any():
            out[:, j] = np.interp(grid, times[given], values[given, j])
    sigma = options.smoothing * timing.intervals / timing.duration  # in frames
    if sigma >= MIN_SIGMA_FRAMES:
        out = gaussian_filter1d(out, sigma, axis=0, mode="nearest")
    percent = np.round(np.clip(out, 0.0, 1.0) * 100, 2) + 0.0
    report = {"source": recorded.source, "rows": int(tracked.size), "untracked_rows": int((~tracked).sum()),
              "untracked": options.untracked, "min_confidence": options.min_confidence,
              "units": [f"AU{u}" for u in recorded.units], "ignored_units": [f"AU{u}" for u in recorded.ignored],
              "span_seconds": round(timing.duration, 6)}
    return Series(timing, recorded.units, percent, report)
