"""Exports: each parses under its consumer's rules; participants' files carry no answers unless the
addresses are readable; the ZIP streams, keeps researcher files apart and is reproducible."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import re
import types
import zipfile

import pytest

from app.forms.design import FormItem, FormSet, FormSpec, build_form_set
from app.forms.exports import answer_key, gorilla_csv, psychopy_csv, stream_zip, to_json, to_jspsych
from app.forms.tables import answer_key_csv
from app.forms.vocabulary import ANSWER_CHOICES

PSYCHOPY_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def fake_face_key(params: dict) -> str:
    return hashlib.sha256(json.dumps(sorted(params.items())).encode()).hexdigest()[:24]


class FakeRender:
    """Tiny deterministic images; counts calls to show each image is rendered once."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, str]] = []

    def __call__(self, params: dict, fmt: str) -> bytes:
        self.calls.append((json.dumps(params, sort_keys=True), fmt))
        body = json.dumps(params, sort_keys=True).encode()
        return b"\x89PNG\r\n\x1a\n" + body if fmt == "png" else b"<svg>" + body + b"</svg>"


class Addresses:
    """Addresses as a test sees them: opaque names are a hash, readable ones the item's own URL and key."""

    def __init__(self, readable: bool) -> None:
        self.readable = readable

    def name(self, item: FormItem, fmt: str) -> str:
        return hashlib.sha256(f"{item.key}/{fmt}".encode()).hexdigest()[:24]

    def url(self, item: FormItem, fmt: str) -> str:
        return f"https://x.example/{'faces' if self.readable else 'stimuli'}/{self.name(item, fmt)}.{fmt}"

    def file(self, item: FormItem, fmt: str) -> str:
        return f"images/{fmt}/{item.key if self.readable else self.name(item, fmt)}.{fmt}"


OPAQUE, READABLE = Addresses(False), Addresses(True)
ANSWER_FIELDS = {"correct_response", "correct_index", "correct_answer", "ANSWER", "emotion", "intensity", "seed",
                 "population", "repeat_of", "image_key"}

SPECS = {
    "defaults": {},
    "practice-stratified": {"practice_items": 2, "identity": "stratified",
                            "populations": ["naw-18-25-female", "naw-18-25-male"], "versions": 3},
    "item-svg": {"identity": "item", "image_format": "svg", "versions": 2, "ruleset": "paper"},
}


@pytest.fixture(scope="module", params=list(SPECS))
def form_set(request: pytest.FixtureRequest) -> FormSet:
    return build_form_set(FormSpec(**SPECS[request.param]), fake_face_key)


def test_json_round_trips(form_set: FormSet) -> None:
    text = to_json(form_set, OPAQUE)
    doc = json.loads(text)
    fmt = form_set.spec.image_format
    for version in doc["versions"]:
        for row in version["items"]:
            item = form_set.version(row["version"]).items[row["position"] - 1]
            assert (row.pop("stimulus_url"), row.pop("stimulus_file")) == (OPAQUE.url(item, fmt), OPAQUE.file(item, fmt))
    assert FormSet.model_validate(doc) == form_set
    assert text == to_json(form_set, OPAQUE)


def test_opaque_jspsych_version_has_no_answers(form_set: FormSet) -> None:
    doc = json.loads(json.dumps(to_jspsych(form_set, OPAQUE, 1)))
    assert doc["choices"] == list(ANSWER_CHOICES) == [
        "happiness", "sadness", "surprise", "anger", "disgust", "fear", "neutral"]
    rows = doc["timeline_variables"]
    items = form_set.version(1).items
    assert len(rows) == len(items)
    for row, item in zip(rows, items):
        assert set(row) == {"stimulus", "item_id", "version", "position", "practice"}
        assert row["stimulus"] == OPAQUE.url(item, form_set.spec.image_format)
        assert row["item_id"] == item.item_id and row["position"] == item.position and row["version"] == 1
    assert doc["preload"] == list(dict.fromkeys(r["stimulus"] for r in rows))
    assert doc["set_key"] == form_set.key


def test_readable_jspsych_version_keeps_the_answers(form_set: FormSet) -> None:
    doc = json.loads(json.dumps(to_jspsych(form_set, READABLE, 1)))
    for row, item in zip(doc["timeline_variables"], form_set.version(1).items):
        assert row["correct_response"] == item.emotion == doc["choices"][row["correct_index"]]
        assert row["intensity"] == item.intensity and row["practice"] == item.practice


def test_jspsych_whole_set_and_file_stimuli(form_set: FormSet) -> None:
    doc = to_jspsych(form_set, OPAQUE, stimulus="file")
    assert [v["version"] for v in doc["versions"]] == [v.version for v in form_set.versions]
    fmt = form_set.spec.image_format
    assert all(re.fullmatch(rf"images/{fmt}/[0-9a-f]+\.{fmt}", s) for s in doc["preload"])
    assert set(doc["preload"]) == {s for v in doc["versions"] for s in v["preload"]}


@pytest.mark.parametrize("addresses", [OPAQUE, READABLE], ids=["opaque", "readable"])
def test_psychopy_conditions_are_strict(form_set: FormSet, addresses: Addresses) -> None:
    for version in form_set.versions:
        text = psychopy_csv(form_set, version.version, addresses)
        lines = text.split("\r\n")
        assert lines[-1] == ""
        header = lines[0].split(",")
        assert all(PSYCHOPY_NAME.match(name) for name in header)
        # No quoting, no commas inside cells: a naive split gives the header's width.
        assert '"' not in text and all(len(line.split(",")) == len(header) for line in lines[1:-1])
        rows = list(csv.DictReader(io.StringIO(text)))
        assert [r["item_id"] for r in rows] == [i.item_id for i in version.items]
        if addresses.readable:
            assert all(r["correct_answer"] == i.emotion for r, i in zip(rows, version.items))
        else:
            assert not set(rows[0]) & ANSWER_FIELDS
        # Relative to the conditions file, which sits in psychopy/ beside images/.
        assert all(r["image"].startswith(f"../images/{form_set.spec.image_format}/") for r in rows)
        assert {r["practice"] for r in rows} <= {"0", "1"}


@pytest.mark.parametrize("addresses", [OPAQUE, READABLE], ids=["opaque", "readable"])
def test_gorilla_spreadsheet(form_set: FormSet, addresses: Addresses) -> None:
    rows = list(csv.DictReader(io.StringIO(gorilla_csv(form_set, 1, addresses))))
    items = form_set.version(1).items
    fmt = form_set.spec.image_format
    assert list(rows[0])[:3] == ["randomise_trials", "display", "ANSWER" if addresses.readable else "Stimulus"]
    assert len(rows) == len(items)
    for row, item in zip(rows, items):
        assert row["randomise_trials"] == ""  # order already constrained; Gorilla must not reshuffle
        assert row["display"] == ("practice" if item.practice else "trial")
        assert row["Stimulus"] == addresses.file(item, fmt).rsplit("/", 1)[1]
        assert row["item_id"] == item.item_id and row["image_url"] == addresses.url(item, fmt)
        assert (row.get("ANSWER") == item.emotion) if addresses.readable else not set(row) & ANSWER_FIELDS


def test_gorilla_bookend_rows(form_set: FormSet) -> None:
    rows = list(csv.DictReader(io.StringIO(
        gorilla_csv(form_set, 1, READABLE, instructions_display="instructions", end_display="end"))))
    assert rows[0]["display"] == "instructions" and rows[-1]["display"] == "end"
    assert rows[0]["ANSWER"] == rows[0]["Stimulus"] == ""


def test_answer_key_holds_every_answer(form_set: FormSet) -> None:
    key = answer_key(form_set, OPAQUE)
    fmt = form_set.spec.image_format
    assert key["set_key"] == form_set.key and FormSpec(**key["spec"]) == form_set.spec
    rows = list(csv.DictReader(io.StringIO(answer_key_csv(form_set, OPAQUE))))
    items = list(form_set.items())
    assert len(key["items"]) == len(rows) == len(items)
    for row, csv_row, item in zip(key["items"], rows, items):
        assert (row["item_id"], row["emotion"], row["intensity"], row["seed"]) == (
            item.item_id, item.emotion, item.intensity, item.seed)
        assert row["stimulus_url"] == OPAQUE.url(item, fmt) and row["stimulus_file"] == OPAQUE.file(item, fmt)
        assert csv_row["item_id"] == item.item_id and csv_row["correct_answer"] == item.correct_answer


def _zip(form_set: FormSet, render: FakeRender, formats: tuple[str, ...]) -> tuple[list[bytes], bytes]:
    stream = stream_zip(form_set, render, OPAQUE, formats)
    assert isinstance(stream, types.GeneratorType)
    assert render.calls == []  # nothing happens before the first chunk is asked for
    chunks = list(stream)
    return chunks, b"".join(chunks)


@pytest.mark.parametrize("formats", [("png",), ("svg",), ("png", "svg")])
def test_zip_holds_every_image_once_and_a_manifest(form_set: FormSet, formats: tuple[str, ...]) -> None:
    render = FakeRender()
    chunks, data = _zip(form_set, render, formats)
    keys = list(dict.fromkeys(i.key for i in form_set.items()))
    assert len(render.calls) == len(keys) * len(formats) == len(set(render.calls))
    assert len(chunks) > 2 and max(map(len, chunks)) < len(data)
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        assert archive.testzip() is None
        names = archive.namelist()
        assert len(names) == len(set(names))
        first = {i.key: i for i in reversed(list(form_set.items()))}
        for fmt in formats:
            assert sorted(n for n in names if n.startswith(f"experiment/images/{fmt}/")) == sorted(
                "experiment/" + OPAQUE.file(first[k], fmt) for k in keys)
        versions = [f"version_{v.version:02d}" for v in form_set.versions]
        for folder, ext in (("jspsych", "json"), ("psychopy", "csv"), ("gorilla", "csv")):
            assert [n for n in names if n.startswith(f"experiment/{folder}/")] == [
                f"experiment/{folder}/{v}.{ext}" for v in versions]
        assert names[0] == "README.txt" and names[-1] == "researcher/manifest.json"
        assert {"researcher/formset.json", "researcher/answer_key.json", "researcher/answer_key.csv"} <= set(names)
        manifest = json.loads(archive.read("researcher/manifest.json"))
        assert manifest["set_key"] == form_set.key
        assert [f["path"] for f in manifest["files"]] == names[:-1]
        for entry in manifest["files"]:
            assert hashlib.sha256(archive.read(entry["path"])).hexdigest() == entry["sha256"]
        assert sorted(img["key"] for img in manifest["images"]) == sorted(keys)
        for info in archive.infolist():
            # Deflated throughout (PNGs at level 0): streaming readers refuse stored members
            # whose sizes follow in a data descriptor.
            assert info.compress_type == zipfile.ZIP_DEFLATED
            if info.filename.endswith(".png") or info.filename.startswith("experiment/images/"):
                # The participant's images at level 0: compressed, padded SVGs' sizes named emotions.
                assert info.compress_size >= info.file_size
            assert info.date_time == (1980, 1, 1, 0, 0, 0)
        jspsych = json.loads(archive.read(f"experiment/jspsych/{versions[0]}.json"))
        assert {"experiment/" + p for p in jspsych["preload"]} <= set(names)


def test_zip_bytes_are_reproducible(form_set: FormSet) -> None:
    first = b"".join(stream_zip(form_set, FakeRender(), OPAQUE))
    assert first == b"".join(stream_zip(form_set, FakeRender(), OPAQUE))


@pytest.mark.parametrize(("formats", "fragment"), [((), "formats is empty"), (("gif",), "formats has 'gif'"),
                                                   (("png", "png"), "lists a format twice")])
def test_zip_rejects_bad_formats(formats: tuple[str, ...], fragment: str) -> None:
    form_set = build_form_set(FormSpec(versions=1), fake_face_key)
    with pytest.raises(ValueError, match=re.escape(fragment)):
        next(stream_zip(form_set, FakeRender(), OPAQUE, formats))
