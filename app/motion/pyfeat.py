"""py-feat's Fex output (Detector.detect_video / detect_image, saved with to_csv) as a series.

The columns, as py-feat's Detector builds a Fex (feat/detector.py, feat/utils):

    FaceRectX, FaceRectY, FaceRectWidth, FaceRectHeight, FaceScore     the face box
    x_0 ... x_67, y_0 ... y_67                                         landmarks
    Pitch, Roll, Yaw                                                   head pose
    AU01, AU02, AU04, AU05, AU06, AU07, AU09, AU10, AU11, AU12, AU14, AU15, AU17, AU20,
    AU23, AU24, AU25, AU26, AU28, AU43                                 action units, 0-1
    anger, disgust, fear, happiness, sadness, surprise, neutral        emotions
    Identity, Identity_1 ... Identity_512                              face identity
    input, frame, approx_time

plus, in other versions, X, Y, Z, valence, arousal, gaze_*, mesh_x_*/mesh_y_* and the
capitalized emotions (Neutral, Happy, ...). pandas writes the index as a first column:
unnamed, or `frame` again (detect_video indexes by frame); both are read.

Times: py-feat gives frame numbers, and `approx_time` only in whole seconds ("00:01"), so
the video's frame rate `source_fps` is needed: time = frame / source_fps. A frame where no
face was found has an empty FaceScore and empty intensities (pandas' NaN): it is an
untracked frame. Rows whose FaceScore is under `min_confidence` are untracked too (py-feat's
own face detection threshold is 0.5). Units the model does not draw (11, 14, 17, 28, 43)
are ignored and listed.
"""

from __future__ import annotations

import re

import numpy as np

from app.motion.limits import SeriesError
from app.motion.recorded import Recorded, check_increasing, check_range, split_units, unit_of
from app.motion.tables import Table, duplicates

_KNOWN = re.compile(
    r"frame|input|approx_time|FaceRect(X|Y|Width|Height)|FaceScore|[xy]_\d{1,3}|Pitch|Roll|Yaw|[XYZ]"
    r"|AU\d\d|anger|disgust|fear|happiness|sadness|surprise|neutral"
    r"|Neutral|Happy|Sad|Surprise|Fear|Disgust|Anger|valence|arousal|gaze_(pitch|yaw|angle)"
    r"|Identity(_\d{1,3})?|mesh_[xy]_\d{1,3}"
)
ALLOWED = ("py-feat Fex columns: FaceRect*, FaceScore, x_*, y_*, Pitch, Roll, Yaw, AUxx, the emotions, "
           "Identity*, input, frame, approx_time")


def looks_like(header: tuple[str, ...]) -> bool:
    return any(unit_of(h) is not None for h in header) and ("FaceScore" in header or "frame" in header)


def columns(header: tuple[str, ...]) -> list[int]:
    """The columns `read` uses: pandas' index, frame, the units and the face score."""
    return [i for i, h in enumerate(header) if i == 0 or h in ("frame", "FaceScore") or unit_of(h) is not None]


def read(table: Table, min_confidence: float, source_fps: float | None) -> Recorded:
    table = _without_index(table)
    header = table.header
    unknown = [h for h in header if not _KNOWN.fullmatch(h)]
    if unknown:
        raise SeriesError(f"unknown column(s) for py-feat output: {', '.join(map(repr, unknown[:5]))}", ALLOWED)
    if twice := duplicates(header):
        raise SeriesError(f"column(s) {', '.join(twice)} appear more than once", "each column once")
    if "frame" not in header:
        raise SeriesError("the py-feat file has no frame column", "a Fex CSV with its frame column")
    if source_fps is None:
        raise SeriesError("py-feat numbers frames and gives approx_time in whole seconds only; give source_fps, "
                          "the frame rate of the video it analysed", "source_fps, e.g. 30")
    columns = {unit_of(h): h for h in header if unit_of(h) is not None}
    drawn, ignored = split_units(columns)
    score = table.numbers("FaceScore", empty_is_nan=True) if "FaceScore" in header else None
    raw = np.column_stack([table.numbers(columns[u], empty_is_nan=True) for u in sorted(columns)])
    face_found = ~np.isnan(raw).all(axis=1) if score is None else ~np.isnan(score)
    partial = np.flatnonzero(face_found & np.isnan(raw).any(axis=1))
    if partial.size:
        k = int(partial[0])
        raise SeriesError(f"line {table.lines[k]}: some action units are empty on a frame with a face",
                          "every AU column filled where a face was found, all empty where none was")
    for j, unit in enumerate(sorted(columns)):
        check_range(raw[face_found, j], 1.0, [table.lines[k] for k in np.flatnonzero(face_found)], columns[unit])
    times = table.numbers("frame") / source_fps
    check_increasing(times, table.lines, "frame", " (several faces in a frame? keep one face's rows)")
    tracked = face_found.copy()
    if score is not None:
        check_range(score[face_found], 1.0, [table.lines[k] for k in np.flatnonzero(face_found)], "FaceScore")
        tracked &= np.nan_to_num(score, nan=0.0) >= min_confidence
    keep = [sorted(columns).index(u) for u in drawn]
    return Recorded("py-feat", times, drawn, raw[:, keep], tracked, ignored)


def _without_index(table: Table) -> Table:
    """The table without the index column pandas writes first (unnamed, or a copy of frame)."""
    header = table.header
    first_is_index = header[:1] == ("",) or (header.count("frame") == 2 and header[0] == "frame")
    if not first_is_index:
        return table
    if header[0] == "frame":
        other = header.index("frame", 1)
        if any(_number(a) != _number(b) for a, b in zip(table.column(0), table.column(other))):
            raise SeriesError("the file has two frame columns that differ", "one frame column")
    return table.without_first_column()


def _number(text: str) -> float | str:
    try:
        return float(text)
    except ValueError:
        return text
