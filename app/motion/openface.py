"""OpenFace 2 output (FeatureExtraction, FaceLandmarkVidMulti) as an action-unit series.

The CSV layout, as OpenFace's RecorderCSV writes it (columns separated by ", "):

    frame, face_id, timestamp, confidence, success       (OpenFace 2.0.x has no face_id)
    gaze_0_x ... gaze_angle_y, eye_lmk_x_0 ... eye_lmk_Z_55           (with -gaze)
    pose_Tx ... pose_Rz                                               (with -pose)
    x_0 ... y_67, X_0 ... Z_67                                        (-2Dfp, -3Dfp)
    p_scale, p_rx, p_ry, p_rz, p_tx, p_ty, p_0 ... p_33               (-pdmparams)
    AU01_r ... AU45_r    intensities 0-5, units 1 2 4 5 6 7 9 10 12 14 15 17 20 23 25 26 45
    AU01_c ... AU45_c    presence 0/1, the same units and 28                         (-aus)

`timestamp` is in seconds; `success` is 1 when the face was tracked, `confidence` the
tracker's certainty 0..1. Intensities are divided by 5. Units the model does not draw
(14, 17, 45) are ignored and listed; presence columns are not needed, and a unit with
presence only (28) is listed as ignored too. A file from FaceLandmarkVidMulti holds rows of
several faces (face_id); one is chosen with `face_id`.
"""

from __future__ import annotations

import re

import numpy as np

from app.motion.limits import SeriesError
from app.motion.recorded import Recorded, check_increasing, check_range, split_units, unit_of
from app.motion.tables import Table, duplicates

INTENSITY_MAX = 5.0
_KNOWN = re.compile(
    r"frame|face|face_id|timestamp|confidence|success"
    r"|gaze_[01]_[xyz]|gaze_angle_[xy]|eye_lmk_[xyXYZ]_\d{1,3}"
    r"|pose_[TR][xyz]|[xyXYZ]_\d{1,3}"
    r"|p_scale|p_r[xyz]|p_t[xy]|p_\d{1,3}"
    r"|AU\d\d_[rc]"
)
ALLOWED = ("OpenFace 2 columns: frame, face_id, timestamp, confidence, success, gaze_*, eye_lmk_*, pose_*, "
           "x_*, y_*, X_*, Y_*, Z_*, p_*, AUxx_r, AUxx_c")


def looks_like(header: tuple[str, ...]) -> bool:
    return any(unit_of(h, suffix="_r") is not None for h in header) or "timestamp" in header and "success" in header


def columns(header: tuple[str, ...]) -> list[int]:
    """The columns `read` uses: intensities, time, tracking and face."""
    used = ("timestamp", "success", "confidence", "face_id")
    return [i for i, h in enumerate(header) if h in used or unit_of(h, suffix="_r") is not None]


def read(table: Table, min_confidence: float, face_id: int | None) -> Recorded:
    header = table.header
    unknown = [h for h in header if not _KNOWN.fullmatch(h)]
    if unknown:
        raise SeriesError(f"unknown column(s) for OpenFace output: {', '.join(map(repr, unknown[:5]))}", ALLOWED)
    if twice := duplicates(header):
        raise SeriesError(f"column(s) {', '.join(twice)} appear more than once", "each column once")
    if "timestamp" not in header:
        raise SeriesError("an OpenFace file without timestamp is of single images (FaceLandmarkImg); "
                          "a series comes from FeatureExtraction", "a FeatureExtraction CSV with timestamp")
    for required in ("confidence", "success"):
        if required not in header:
            raise SeriesError(f"the OpenFace file has no {required} column", ALLOWED)
    intensity = {unit_of(h, suffix="_r"): h for h in header if unit_of(h, suffix="_r") is not None}
    presence = {unit_of(h, suffix="_c") for h in header if unit_of(h, suffix="_c") is not None}
    if not intensity:
        raise SeriesError("the OpenFace file has no intensity columns (AUxx_r)"
                          + ("; it has presence columns (AUxx_c) only" if presence else ""),
                          "FeatureExtraction output with -aus (AU01_r ... AU45_r)")
    table = _one_face(table, face_id)
    drawn, ignored = split_units(intensity)
    values = np.empty((table.size, len(drawn)))
    for j, unit in enumerate(drawn):
        column = table.numbers(intensity[unit])
        check_range(column, INTENSITY_MAX, table.lines, intensity[unit])
        values[:, j] = column / INTENSITY_MAX
    times = table.numbers("timestamp")
    check_increasing(times, table.lines, "timestamp",
                     "" if "face_id" in header else " (several faces? give face_id, or keep one face's rows)")
    success = table.numbers("success")
    if not np.isin(success, (0.0, 1.0)).all():
        k = int(np.flatnonzero(~np.isin(success, (0.0, 1.0)))[0])
        raise SeriesError(f"line {table.lines[k]}, column success: {success[k]:g} is not 0 or 1", "0 or 1")
    confidence = table.numbers("confidence")
    check_range(confidence, 1.0, table.lines, "confidence")
    tracked = (success == 1.0) & (confidence >= min_confidence)
    return Recorded("openface", times, drawn, values, tracked,
                    tuple(sorted({*ignored, *(presence - set(intensity))})))


def _one_face(table: Table, face_id: int | None) -> Table:
    """The rows of one face: the file's only face, or the face_id asked for."""
    if "face_id" not in table.header:
        if face_id is not None:
            raise SeriesError("face_id was given but the file has no face_id column", "leave face_id out")
        return table
    ids = table.numbers("face_id")
    faces = sorted({int(i) for i in ids.tolist()})
    if face_id is None:
        if len(faces) > 1:
            raise SeriesError(f"the file holds {len(faces)} faces (face_id {', '.join(map(str, faces[:10]))}); "
                              "give face_id to choose one", f"face_id, one of {', '.join(map(str, faces[:10]))}")
        return table
    if face_id not in faces:
        raise SeriesError(f"face_id {face_id} is not in the file", f"one of {', '.join(map(str, faces[:10]))}")
    keep = np.flatnonzero(ids == face_id).tolist()
    return table.rows(keep)
