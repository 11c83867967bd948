"""Action-unit series: OpenFace and py-feat files as the tools write them drive the expected vectors."""

from __future__ import annotations

import csv
import io
import json
import math
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.motion.limits import MotionError
from app.motion.series import SeriesOptions, read, resample

DEFAULT_INT_DIGITS = sys.get_int_max_str_digits()

OPENFACE_REG = [1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45]
OPENFACE_CLASS = sorted([*OPENFACE_REG, 28])
PYFEAT_AUS = [1, 2, 4, 5, 6, 7, 9, 10, 11, 12, 14, 15, 17, 20, 23, 24, 25, 26, 28, 43]
EMOTIONS = ["anger", "disgust", "fear", "happiness", "sadness", "surprise", "neutral"]


def openface_header(face_id: bool = True) -> list[str]:
    """FeatureExtraction's header with every output on, in RecorderCSV's order."""
    cols = ["frame", *(["face_id"] if face_id else []), "timestamp", "confidence", "success"]
    cols += ["gaze_0_x", "gaze_0_y", "gaze_0_z", "gaze_1_x", "gaze_1_y", "gaze_1_z", "gaze_angle_x", "gaze_angle_y"]
    cols += [f"eye_lmk_{a}_{i}" for a in "xyXYZ" for i in range(56)]
    cols += ["pose_Tx", "pose_Ty", "pose_Tz", "pose_Rx", "pose_Ry", "pose_Rz"]
    cols += [f"{a}_{i}" for a in "xy" for i in range(68)] + [f"{a}_{i}" for a in "XYZ" for i in range(68)]
    cols += ["p_scale", "p_rx", "p_ry", "p_rz", "p_tx", "p_ty"] + [f"p_{i}" for i in range(34)]
    cols += [f"AU{u:02d}_r" for u in OPENFACE_REG] + [f"AU{u:02d}_c" for u in OPENFACE_CLASS]
    return cols


def openface_csv(rows: list[dict], face_id: bool = True) -> bytes:
    """Rows (timestamp, success, confidence, AU intensities 0-5 by unit, face) written as OpenFace does."""
    header = openface_header(face_id)
    lines = [", ".join(header)]
    for i, row in enumerate(rows):
        values = {"frame": str(i + 1), "face_id": str(row.get("face", 0)), "timestamp": f"{row['t']:.3f}",
                  "confidence": f"{row.get('confidence', 0.98):.2f}", "success": str(row.get("success", 1))}
        for u in OPENFACE_REG:
            values[f"AU{u:02d}_r"] = f"{row.get('aus', {}).get(u, 0.0):.2f}"
        for u in OPENFACE_CLASS:
            values[f"AU{u:02d}_c"] = "1.0" if row.get("aus", {}).get(u, 0.0) > 1 else "0.0"
        lines.append(", ".join(values.get(h, "0.5") for h in header))
    return ("\n".join(lines) + "\n").encode()


def pyfeat_csv(rows: list[dict], index: str = "frame") -> bytes:
    """A Fex as detect_video returns it (indexed by frame) saved with DataFrame.to_csv."""
    header = ["FaceRectX", "FaceRectY", "FaceRectWidth", "FaceRectHeight", "FaceScore"]
    header += [f"x_{i}" for i in range(68)] + [f"y_{i}" for i in range(68)] + ["Pitch", "Roll", "Yaw"]
    header += [f"AU{u:02d}" for u in PYFEAT_AUS] + EMOTIONS + ["Identity"]
    header += [f"Identity_{i}" for i in range(1, 513)] + ["input", "frame", "approx_time"]
    lines = [",".join([index, *header])]
    for row in rows:
        face = row.get("score") is not None
        values = {"FaceScore": f"{row['score']}" if face else "", "input": "clip.mp4", "frame": str(row["frame"]),
                  "approx_time": f"00:{row['frame'] // 30:02d}", "Identity": "Person_0" if face else ""}
        for u in PYFEAT_AUS:
            values[f"AU{u:02d}"] = repr(row.get("aus", {}).get(u, 0.0)) if face else ""
        fields = [values.get(h, "0.25" if face else "") for h in header]
        lines.append(",".join([str(row["frame"]) if index == "frame" else str(row["frame"] // 1), *fields]))
    return ("\n".join(lines) + "\n").encode()


def test_openface_drives_the_expected_vectors() -> None:
    # 30 fps for 1 s: AU12 rises 0 -> 5 (0 -> 100 %), AU6 stays at 2.5 (50 %); AU45 (blink) is not drawn.
    rows = [{"t": i / 30, "aus": {12: 5 * i / 30, 6: 2.5, 45: 1.0, 17: 3.0}} for i in range(31)]
    recorded = read(openface_csv(rows), SeriesOptions())
    assert recorded.source == "openface" and recorded.ignored == (14, 17, 28, 45)
    series = resample(recorded, SeriesOptions(), fps=10, loop=False)
    assert series.timing.intervals == 10 and len(series.percent) == 11
    for k in range(11):
        assert series.vector(k) == {6: 50.0, **({12: pytest.approx(10.0 * k, abs=0.01)} if k else {})}
    assert series.report["ignored_units"] == ["AU14", "AU17", "AU28", "AU45"]


@pytest.mark.parametrize(("untracked", "expected"), [("skip", 60.0), ("hold", 40.0)])
def test_openface_untracked_rows_are_skipped_or_held(untracked: str, expected: float) -> None:
    # AU12 = 2, then two lost frames (success 0, values 0), then 4 at t = 0.3: at t = 0.2 skipping
    # interpolates 2 -> 4 (60 %), holding keeps 2 (40 %) until the track comes back.
    rows = [{"t": 0.0, "aus": {12: 2.0}}, {"t": 0.1, "aus": {12: 2.0}},
            {"t": 0.2, "success": 0}, {"t": 0.25, "confidence": 0.1, "aus": {12: 5.0}}, {"t": 0.3, "aus": {12: 4.0}}]
    options = SeriesOptions(untracked=untracked)
    series = resample(read(openface_csv(rows), options), options, fps=10, loop=False)
    assert series.report["untracked_rows"] == 2
    assert series.vector(2)[12] == pytest.approx(expected)


def test_openface_several_faces_need_a_face_id() -> None:
    rows = [{"t": i / 10, "face": f, "aus": {12: 5.0 * f}} for i in range(5) for f in (0, 1)]
    body = openface_csv(rows)
    with pytest.raises(MotionError, match="2 faces"):
        read(body, SeriesOptions())
    series = resample(read(body, SeriesOptions(face_id=1)), SeriesOptions(face_id=1), fps=10, loop=False)
    assert all(series.vector(k) == {12: 100.0} for k in range(5))


def test_openface_2_0_without_face_id_is_read() -> None:
    rows = [{"t": i / 25, "aus": {4: 2.0}} for i in range(26)]
    series = resample(read(openface_csv(rows, face_id=False), SeriesOptions()), SeriesOptions(), 25, False)
    assert series.vector(12) == {4: 40.0}


@pytest.mark.parametrize("index", ["frame", ""])
def test_pyfeat_drives_the_expected_vectors(index: str) -> None:
    # 30 fps video, every 3rd frame analysed; frame 30 found no face.
    rows = [{"frame": f, "score": 0.99, "aus": {1: 0.8, 12: f / 60, 43: 0.9}} for f in range(0, 61, 3)]
    rows[10] = {"frame": 30, "score": None}
    options = SeriesOptions(source_fps=30)
    recorded = read(pyfeat_csv(rows, index), options)
    assert recorded.source == "py-feat" and recorded.ignored == (11, 14, 17, 28, 43)
    assert recorded.tracked.sum() == 20
    series = resample(recorded, options, fps=5, loop=False)
    assert series.timing.duration == 2.0 and len(series.percent) == 11
    for k in range(11):
        assert series.vector(k) == pytest.approx({1: 80.0, 12: 50.0 * k / 5} if k else {1: 80.0})


def test_pyfeat_low_face_scores_are_untracked_and_fps_is_required() -> None:
    rows = [{"frame": f, "score": 0.3 if f == 1 else 0.9, "aus": {12: 1.0 if f == 1 else 0.0}} for f in range(3)]
    with pytest.raises(MotionError, match="source_fps"):
        read(pyfeat_csv(rows), SeriesOptions())
    options = SeriesOptions(source_fps=10)
    series = resample(read(pyfeat_csv(rows), options), options, fps=10, loop=False)
    assert series.vector(1) == {} and series.report["untracked_rows"] == 1


def test_long_form_csv_and_json_agree() -> None:
    rows = [(0, 12, 0.0), (0, 4, 0.5), (0.5, 12, 1.0), (1.0, 12, 0.0), (1.0, 45, 1.0)]
    csv_body = ("time,au,intensity\n" + "\n".join(f"{t},{a},{v}" for t, a, v in rows)).encode()
    json_body = json.dumps([{"time": t, "au": f"AU{a}", "intensity": v} for t, a, v in rows]).encode()
    a = resample(read(csv_body, SeriesOptions()), SeriesOptions(), 4, False)
    b = resample(read(json_body, SeriesOptions()), SeriesOptions(), 4, False)
    assert np.array_equal(a.percent, b.percent) and a.units == (4, 12) and a.report["ignored_units"] == ["AU45"]
    assert [a.vector(k) for k in range(5)] == [{4: 50.0}, {4: 50.0, 12: 50.0}, {4: 50.0, 12: 100.0},
                                               {4: 50.0, 12: 50.0}, {4: 50.0}]


def test_smoothing_evens_out_jitter() -> None:
    rows = [(i / 20, 12, 0.6 + (0.3 if i % 2 else -0.3)) for i in range(41)]
    body = ("time,au,intensity\n" + "\n".join(f"{t},{a},{v}" for t, a, v in rows)).encode()
    raw = resample(read(body, SeriesOptions()), SeriesOptions(), 20, False)
    smooth = resample(read(body, SeriesOptions(smoothing=0.1)), SeriesOptions(smoothing=0.1), 20, False)
    assert np.ptp(raw.percent[5:-5]) == pytest.approx(60.0) and np.ptp(smooth.percent[5:-5]) < 5


BAD = [
    (b"", {}, "empty"),
    (b"\xff\xfe\x00t", {}, "not UTF-8"),
    (b"time,au,intensity\n", {}, "no rows"),
    (b"time,au,intensity\n0,12,0.5\n", {}, "must span"),
    (b"time,au,intensity\n0,12,0.5\n1,12,0.5\n0.5,12,0.5\n", {}, "does not increase"),
    (b"time,au,intensity\n0,12,nan\n1,12,0.5\n", {}, "not a finite number"),
    (b"time,au,intensity\n0,12,1.5\n1,12,0.5\n", {}, "out of range"),
    (b"time,au,intensity\n0,12,0.5\n0,12,0.6\n", {}, "again"),
    (b"time,au,intensity\n0,foo,0.5\n1,12,0.5\n", {}, "not an action unit"),
    (b"time,au,intensity,extra\n0,12,0.5,1\n", {}, "exactly the columns|cannot tell"),
    (b"time,au,intensity\n0,12\n", {}, "fields"),
    (b"time,au,intensity\n0,14,0.5\n1,45,0.5\n", {}, "no action unit the model draws"),
    (b"time,au,intensity\n0,12,0.5\n100,12,0.5\n", {}, "at most"),
    (b"time,au,intensity\n0,12,0.5\n1e308,12,0.5\n", {}, "at most"),
    (b'[{"time": 0, "au": 12, "intensity": NaN}]', {}, "NaN"),
    (b'[{"time": 0, "au": 12, "intensity": 0.1, "x": 1}]', {}, "exactly the keys"),
    (b'{"time": 0}', {}, "not an array"),
    (b"[]", {}, "empty"),
    (b"[1, 2]", {}, "is a int; each item needs"),
    (b'[{"time": "0", "au": 12, "intensity": 0.1}]', {}, "not a finite number"),
    (b'[{"time": 0, "au": true, "intensity": 0.1}]', {}, "not an action unit"),
    (b"[" * 100000, {}, "not valid JSON"),
    (b'[{"time": 0, "au": 12, "intensity": 0}, {"time": 1%s, "au": 12, "intensity": 1}]' % (b"0" * 400), {},
     "item 1, time: '1000.*not a finite number"),
    (b'[{"time": 0, "au": 12, "intensity": 0}, {"time": 1%s, "au": 12, "intensity": 1}]' % (b"0" * 5000), {},
     "item 1, time: '1000.*not a finite number"),
    (b'[{"time": 0, "au": 1%s, "intensity": 0}]' % (b"0" * 5000), {}, "item 0: '1000.*not an action unit"),
    (b'[{"time": 0, "au": 12, "intensity": -1%s}]' % (b"0" * 400), {}, "item 0, intensity: '-1000.*not a finite"),
    (b"time,au,intensity\n0,12,0\n1%s,12,1\n" % (b"0" * 5000), {}, "line 3, column time.*not a finite number"),
    (b"a,b,c\n1,2,3\n", {}, "cannot tell"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]).replace(b"pose_Tx", b"pose_Tq"), {}, "unknown column"),
    (openface_csv([{"t": 0.1}, {"t": 0.0}]), {}, "does not increase"),
    (openface_csv([{"t": 0.0}, {"t": 0.1, "aus": {12: 7.0}}]), {}, "out of range"),
    (openface_csv([{"t": 0.0, "success": 0}, {"t": 0.1, "success": 0}]), {}, "no row of the series was tracked"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]).replace(b", 0.98,", b", nan,", 1), {}, "not a finite number"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]), {"source": "py-feat"}, "unknown column"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]), {"face_id": 3}, "face_id 3 is not in the file"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]), {"source_fps": 30}, "source_fps applies to py-feat"),
    (openface_csv([{"t": 0.0}, {"t": 0.1}]), {"source_fps": 30, "source": "openface"}, "source_fps applies"),
    (b"time,au,intensity\n0,12,0\n1,12,1\n", {"source_fps": 30}, "source_fps applies to py-feat"),
    (b'[{"time": 0, "au": 12, "intensity": 0}, {"time": 1, "au": 12, "intensity": 1}]', {"source_fps": 30},
     "source_fps applies to py-feat"),
    (b"face, confidence, AU01_r\n0, 0.9, 1.0\n", {}, "single images"),
    (b"frame, timestamp, confidence, success, AU01_c\n1, 0, 0.9, 1, 1\n", {}, "no intensity columns"),
    (pyfeat_csv([{"frame": 0, "score": 0.9}, {"frame": 1, "score": 0.9}]), {}, "source_fps"),
    (pyfeat_csv([{"frame": 0, "score": 0.9}, {"frame": 0, "score": 0.8}]), {"source_fps": 30}, "does not increase"),
    (pyfeat_csv([{"frame": 0, "score": 0.9, "aus": {12: 2.0}}, {"frame": 1, "score": 0.9}]), {"source_fps": 30},
     "out of range"),
]


@pytest.mark.parametrize(("body", "options", "message"), BAD, ids=[f"{i:02d}" for i in range(len(BAD))])
def test_bad_series_are_clear_domain_errors(body: bytes, options: dict, message: str) -> None:
    opts = SeriesOptions(**options)
    with pytest.raises(MotionError, match=message) as caught:
        resample(read(body, opts), opts, 25, False)
    assert isinstance(caught.value, ValueError) and caught.value.allowed


def test_huge_series_are_refused() -> None:
    body = b"time,au,intensity\n" + b"".join(b"%d,12,0.5\n" % i for i in range(100_001))
    with pytest.raises(MotionError, match="more than 100000 rows"):
        read(body, SeriesOptions())
    wide = ",".join(f"AU{i:02d}_r" for i in range(1, 99)) + "," + ",".join(f"x_{i}" for i in range(2000))
    with pytest.raises(MotionError, match="columns"):
        read(wide.encode() + b"\n", SeriesOptions())


@st.composite
def long_series(draw):
    """A valid long-form series: ordered times, a few drawn units each sampled at some of them."""
    steps = draw(st.lists(st.floats(0.01, 0.5), min_size=1, max_size=30))
    times = np.cumsum([0.0, *steps])
    units = draw(st.lists(st.sampled_from([1, 2, 4, 6, 12, 15, 26]), min_size=1, max_size=4, unique=True))
    rows = []
    for t in times.tolist():
        for u in units:
            if draw(st.booleans()) or t == times[0]:
                rows.append((t, u, draw(st.floats(0, 1))))
    return rows


@settings(max_examples=80, deadline=None)
@given(long_series(), st.integers(1, 60), st.floats(0, 0.5))
def test_random_series_resample_within_bounds(rows, fps, smoothing) -> None:
    body = json.dumps([{"time": t, "au": u, "intensity": v} for t, u, v in rows]).encode()
    span = rows[-1][0] - rows[0][0]
    options = SeriesOptions(smoothing=smoothing)
    try:
        series = resample(read(body, options), options, fps, False)
    except MotionError as exc:
        assert span < 0.1 or "at most" in str(exc)
        return
    assert series.timing.duration == pytest.approx(span, abs=5e-4)  # in whole milliseconds
    assert len(series.percent) == max(1, round(series.timing.duration * fps)) + 1
    assert np.isfinite(series.percent).all() and (series.percent >= 0).all() and (series.percent <= 100).all()
    if smoothing == 0:  # each unit's samples are its rows' values interpolated: never beyond them
        for j, u in enumerate(series.units):
            given_values = [v * 100 for _, unit, v in rows if unit == u]
            assert min(given_values) - 0.01 <= series.percent[:, j].min()
            assert series.percent[:, j].max() <= max(given_values) + 0.01


@settings(max_examples=150, deadline=None)
@given(st.one_of(st.binary(max_size=300), st.text(max_size=300).map(str.encode),
                 st.lists(st.sampled_from(["time", "au", "intensity", ",", "\n", "0", "12", "0.5", "-1", "nan",
                                           "AU12_r", "timestamp", "success", "frame", "FaceScore", "[", "{", '"'
                                           ]), max_size=60).map(lambda xs: "".join(xs).encode())),
       st.sampled_from(["auto", "openface", "py-feat", "long"]))
def test_any_body_is_read_or_refused_with_a_domain_error(body: bytes, source: str) -> None:
    options = SeriesOptions(source=source, source_fps=30)
    try:
        series = resample(read(body, options), options, 25, False)
    except MotionError as exc:
        assert str(exc) and exc.field in ("body", "source_fps") and exc.allowed
        return
    assert np.isfinite(series.percent).all() and not math.isnan(series.timing.duration)


TOOL_FILES = [
    (lambda: openface_csv([{"t": 0.0, "aus": {12: 3.0}}, {"t": 0.5, "aus": {12: 1.0}}]),
     lambda i, h: h in ("timestamp", "success", "confidence", "face_id") or h.endswith("_r")),
    (lambda: pyfeat_csv([{"frame": 0, "score": 0.9, "aus": {12: 0.5}}, {"frame": 1, "score": 0.9}]),
     lambda i, h: i == 0 or h in ("frame", "FaceScore") or h[:2] == "AU" and h[2:].isdigit()),
]


@pytest.mark.parametrize(("make", "used"), TOOL_FILES)
def test_a_tools_file_is_read_keeping_only_the_columns_its_reader_uses(make, used, monkeypatch) -> None:
    from app.motion import series, tables
    kept: list[tuple[int, ...]] = []
    real = tables.read_csv

    def recording(text: str, choose=tables.every_column) -> tables.Table:
        table = real(text, choose)
        kept.append(tuple(table.fields))
        return table

    monkeypatch.setattr(series, "read_csv", recording)
    body = make()
    read(body, SeriesOptions(source_fps=30.0) if b"FaceScore" in body else SeriesOptions())  # py-feat numbers frames
    header = [h.strip() for h in body.decode().splitlines()[0].split(",")]
    assert kept == [tuple(i for i, h in enumerate(header) if used(i, h))]
    assert len(kept[0]) < len(header) / 10


@pytest.mark.parametrize("text", ["a,b\r\n1,2\r\n1\r\n", "a,b\n1,2\n1,2,3\n", "a,b\r1,2\r1\r"])
def test_every_row_is_checked_even_where_no_column_is_kept(text: str) -> None:
    from app.motion.tables import read_csv
    with pytest.raises(MotionError, match="line 3 has"):
        read_csv(text, lambda header: [0])


def huge_integer() -> st.SearchStrategy[int]:
    """Integers past any float, up to past the digits Python parses from text."""
    return st.integers(300, 5000).map(lambda digits: 10**digits - 1) | st.integers(-(2**70), 2**70)


JSON_SCALARS = st.one_of(st.none(), st.booleans(), huge_integer(), st.floats(allow_nan=False),
                         st.text(max_size=8), st.sampled_from(["AU12", "12", "au06", " 6 "]))
JSON_VALUES = st.recursive(JSON_SCALARS, lambda inner: st.lists(inner, max_size=3)
                           | st.dictionaries(st.text(max_size=4), inner, max_size=3), max_leaves=8)
ROW_VALUES = st.one_of(JSON_SCALARS, JSON_VALUES, st.sampled_from([0, 0.5, 1, 12, 6]))
JSON_ROWS = st.lists(st.fixed_dictionaries({"time": ROW_VALUES, "au": ROW_VALUES, "intensity": ROW_VALUES})
                     | JSON_VALUES, max_size=6)


def _json_text(doc) -> bytes:
    sys.set_int_max_str_digits(0)  # writing the document, not reading it: the reader keeps Python's limit
    try:
        return json.dumps(doc).encode()
    finally:
        sys.set_int_max_str_digits(DEFAULT_INT_DIGITS)


@settings(max_examples=200, deadline=None)
@given(st.one_of(JSON_ROWS, JSON_VALUES))
def test_any_json_document_is_read_or_refused_with_a_domain_error(doc) -> None:
    options = SeriesOptions()
    try:
        series = resample(read(_json_text(doc), options, json_body=True), options, 25, False)
    except MotionError as exc:
        assert str(exc) and exc.field == "body" and exc.allowed
        return
    assert np.isfinite(series.percent).all()


CSV_FIELDS = st.one_of(st.integers(300, 5000).map(lambda digits: "9" * digits),
                       st.floats().map(str), st.text(max_size=6),
                       st.sampled_from(["0", "0.5", "1", "12", "AU12", "nan", "inf", "-1", "1e999", ""]))


@settings(max_examples=150, deadline=None)
@given(st.sampled_from([("time", "au", "intensity"), ("frame", "AU12", "FaceScore"),
                        ("frame", "timestamp", "confidence", "success", "AU12_r")]).flatmap(
    lambda header: st.tuples(st.just(header), st.lists(st.lists(CSV_FIELDS, min_size=len(header),
                                                                max_size=len(header)), max_size=5))))
def test_any_csv_rows_are_read_or_refused_with_a_domain_error(table) -> None:
    header, rows = table
    text = io.StringIO()
    csv.writer(text).writerows([header, *rows])
    options = SeriesOptions(source_fps=30) if "FaceScore" in header else SeriesOptions()
    try:
        series = resample(read(text.getvalue().encode(), options), options, 25, False)
    except MotionError as exc:
        assert str(exc) and exc.field == "body" and exc.allowed
        return
    assert np.isfinite(series.percent).all()
