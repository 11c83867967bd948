"""Opaque stimuli are one length whatever face they show, and the padding changes no pixel."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from app import pipeline
from app.api.face_params import parse_face
from app.forms.vocabulary import ANSWER_CHOICES
from app.model_docs import DOCUMENTS
from app.padding import PaddingError, floor_length, padded, padded_length, unpadded

STYLES = ["size=512", "size=128&line_width=4", "size=300&background=transparent",
          "size=256&crop=face&stroke=red&background=navy", "size=512&line_width=0.25&stroke=%23808080"]
POPULATIONS = [p["id"] for p in DOCUMENTS["populations"]()["populations"]]


def face(query: str, fmt: str) -> tuple[bytes, bytes]:
    """(the face's bytes, its stimulus bytes)."""
    request = parse_face(query, fmt)
    content = pipeline.render(request)
    return content, padded(content, fmt, request.drawing)


def query_for(emotion: str, seed: int, style: str, extra: str = "") -> str:
    shown = "" if emotion == "neutral" else f"&emotion={emotion}&intensity=100"
    return f"seed={seed}{shown}&{style}{extra}"


@pytest.mark.parametrize("fmt", ["png", "svg"])
@pytest.mark.parametrize("style", STYLES)
def test_every_emotion_has_one_length(style: str, fmt: str) -> None:
    natural, stimulus = set(), set()
    for seed in (11, 12):
        for emotion in ANSWER_CHOICES:
            content, pad = face(query_for(emotion, seed, style), fmt)
            natural.add(len(content))
            stimulus.add(len(pad))
    assert len(natural) > 1  # the faces themselves differ in length: the test has something to hide
    assert stimulus == {floor_length(fmt, parse_face(style, fmt).drawing)}


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**63 - 1), emotion=st.sampled_from(ANSWER_CHOICES), intensity=st.integers(1, 100),
       population=st.sampled_from(POPULATIONS), ruleset=st.sampled_from(["paper", "refined"]),
       style=st.sampled_from(STYLES), fmt=st.sampled_from(["png", "svg"]),
       extra=st.sampled_from(["", "&variant=random", "&aus=4:100,5:100,9:100,12:100,26:100"]))
def test_no_face_outgrows_its_floor(seed: int, emotion: str, intensity: int, population: str, ruleset: str,
                                    style: str, fmt: str, extra: str) -> None:
    """A face longer than the floor would go up the ladder, and its length would then say 'among the
    longest': over populations, rule sets, variants and extra units none does."""
    shown = "" if emotion == "neutral" else f"&emotion={emotion}&intensity={intensity}"
    query = f"seed={seed}{shown}&population={population}&ruleset={ruleset}&{style}{extra if shown else ''}"
    _, stimulus = face(query, fmt)
    assert len(stimulus) == floor_length(fmt, parse_face(style, fmt).drawing)


@pytest.mark.parametrize("style", STYLES)
def test_a_padded_png_is_the_same_image(style: str) -> None:
    content, pad = face(query_for("surprise", 5, style), "png")
    Image.open(io.BytesIO(pad)).verify()  # chunk lengths and CRCs
    before, after = Image.open(io.BytesIO(content)), Image.open(io.BytesIO(pad))
    assert (after.mode, after.size) == (before.mode, before.size)
    assert np.array_equal(np.asarray(after), np.asarray(before))
    assert unpadded(pad, "png") == content and unpadded(content, "png") == content


@pytest.mark.parametrize("style", STYLES)
def test_a_padded_svg_is_the_same_document(style: str) -> None:
    content, pad = face(query_for("happiness", 5, style), "svg")
    assert ET.tostring(ET.fromstring(pad)) == ET.tostring(ET.fromstring(content))
    assert pad.endswith(b"\n") == content.endswith(b"\n")
    assert unpadded(pad, "svg") == content and unpadded(content, "svg") == content


@given(natural=st.integers(0, 10**7), floor=st.integers(1, 10**6), overhead=st.sampled_from([0, 12]))
def test_the_ladder_is_the_least_doubling_that_holds_the_face(natural: int, floor: int, overhead: int) -> None:
    length = padded_length(natural, floor, overhead)
    steps = length // floor
    assert length % floor == 0 and steps & (steps - 1) == 0  # the floor times a power of two
    assert length >= natural + overhead and (length == floor or length // 2 < natural + overhead)


def test_a_face_over_the_floor_goes_up_the_ladder(monkeypatch: pytest.MonkeyPatch) -> None:
    content, _ = face("seed=3&size=128", "png")
    drawing = parse_face("size=128", "png").drawing
    monkeypatch.setattr("app.padding.floor_length", lambda fmt, d: 512)
    pad = padded(content, "png", drawing)
    assert len(pad) in (1024, 2048, 4096, 8192) and len(pad) // 2 < len(content) + 12 <= len(pad)
    Image.open(io.BytesIO(pad)).verify()


@pytest.mark.parametrize(("content", "fmt", "message"), [
    (b"\x89PNG\r\n\x1a\nnot a whole png", "png", "IEND"),
    (b"<svg></svg><!-- tail -->", "svg", "end tag"),
    (b"<svg></svg>", "gif", "png or svg"),
])
def test_what_is_not_a_whole_image_is_refused(content: bytes, fmt: str, message: str) -> None:
    with pytest.raises(PaddingError, match=message):
        padded(content, fmt, parse_face("size=128", "png").drawing)


def test_over_http_the_opaque_lengths_are_one(app, client) -> None:
    """What a participant's network panel shows: one Content-Length for every emotion, and no coding."""
    service = app.state.service
    lengths = set()
    for emotion in ANSWER_CHOICES:
        path = service.stimulus_path(parse_face(query_for(emotion, 21, "size=256"), "png"))
        for method in (client.get, client.head):
            r = method(path, headers={"Accept-Encoding": "gzip"})
            assert r.status_code == 200 and "content-encoding" not in r.headers
            lengths.add(int(r.headers["content-length"]))
    assert lengths == {floor_length("png", parse_face("size=256", "png").drawing)}
