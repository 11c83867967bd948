"""What the service computes: form sets whose URLs resolve, the ZIP, analyses, manifests, transitions."""

from __future__ import annotations

import csv
import io
import json
import re
import zipfile
from urllib.parse import quote

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.api.app import create_app
from app.config import Settings
from app.forms import FormSet
from app.grammar.expression import ExpressionSpec, express, transition
from app.grammar.identity import build_identity
from app.padding import unpadded
from app.render.png import render_png
from app.render.svg import fixed_mm
from app.request import FaceRequest, TransitionRequest
from tests.conftest import TEST_SECRET

SPECS = {
    "defaults": {},
    "svg-paper-female": {"versions": 2, "image_format": "svg", "ruleset": "paper",
                         "populations": ["naw-18-25-female"], "size": 256},
    "stratified-practice": {"versions": 2, "identity": "stratified", "practice_items": 2,
                            "populations": ["naw-18-25-female", "naw-18-25-male"], "intensities": [50, 100],
                            "repeat_intensity": 50},
}


def post_forms(client: TestClient, spec: dict, query: str = "") -> object:
    return client.post(f"/v1/forms{query}", content=json.dumps(spec), headers={"Content-Type": "application/json"})


@pytest.fixture(scope="module", params=list(SPECS))
def form_set(request: pytest.FixtureRequest, client: TestClient) -> FormSet:
    r = post_forms(client, SPECS[request.param])
    assert r.status_code == 200
    return FormSet.model_validate(r.json())


def test_item_urls_answer_with_the_item_key(client: TestClient, form_set: FormSet) -> None:
    seen = set()
    for item in form_set.items():
        if item.key in seen:
            continue
        seen.add(item.key)
        r = client.get(item.url)
        assert r.status_code == 200, r.text
        assert r.headers["etag"] == f'"{item.key}"'
        assert r.headers["content-type"] == {"png": "image/png", "svg": "image/svg+xml"}[form_set.spec.image_format]


def test_defaults_reproduce_the_study(form_set: FormSet) -> None:
    if form_set.spec.versions == 10:
        assert [len(v.items) for v in form_set.versions] == [31] * 10


def test_form_exports(client: TestClient) -> None:
    doc = post_forms(client, {"versions": 3}, "?format=jspsych&version=2").json()
    assert doc["version"] == 2 and len(doc["timeline_variables"]) == 31
    all_versions = post_forms(client, {"versions": 3}, "?format=jspsych").json()
    assert len(all_versions["versions"]) == 3
    for fmt in ("psychopy", "gorilla"):
        r = post_forms(client, {"versions": 3}, f"?format={fmt}&version=3")
        assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
        rows = list(csv.DictReader(io.StringIO(r.text)))
        assert len(rows) == 31


def test_zip_streams_and_opens(client: TestClient) -> None:
    spec = {"versions": 2, "identity": "version"}
    with client.stream("POST", "/v1/forms?format=zip&images=png,svg", content=json.dumps(spec), headers={"Content-Type": "application/json"}) as r:
        assert r.status_code == 200 and r.headers["content-type"] == "application/zip"
        assert "attachment" in r.headers["content-disposition"] and "content-length" not in r.headers
        chunks = list(r.iter_raw())
    assert len(chunks) > 1
    archive = zipfile.ZipFile(io.BytesIO(b"".join(chunks)))
    assert archive.testzip() is None
    names = archive.namelist()
    assert names[0] == "README.txt" and names[-1] == "researcher/manifest.json"
    assert {"experiment/jspsych/version_01.json", "experiment/psychopy/version_02.csv",
            "experiment/gorilla/version_01.csv", "researcher/answer_key.csv", "researcher/answer_key.json",
            "researcher/formset.json"} <= set(names)
    key = json.loads(archive.read("researcher/answer_key.json"))
    for row in key["items"][:3]:
        png = archive.read("experiment/" + row["stimulus_file"])
        # The participant's copy is the opaque URL's (padded, app.padding); less the padding, the readable face.
        assert png == client.get(row["stimulus_url"]).content
        assert unpadded(png, "png") == client.get(row["readable_url"]).content != png
    for suffix in (".png", ".svg"):  # a participant's folder: one file size, whatever the faces show
        sizes = {i.file_size for i in archive.infolist() if i.filename.startswith("experiment/")
                 and i.filename.endswith(suffix) and "/runtime/" not in i.filename}
        assert len(sizes) == 1, (suffix, sizes)
    manifest = json.loads(archive.read("researcher/manifest.json"))
    for image in manifest["images"][:3]:
        query = "&".join(f"{k}={v}" for k, v in image["params"].items() if k != "format")
        assert unpadded(archive.read(image["paths"]["svg"]), "svg") == client.get(f"/v1/faces.svg?{query}").content


MODEL_FIELDS = ("package", "model_key", "model", "libraries")


@pytest.mark.parametrize("query", ["?format=zip", "?format=zip&stimuli=readable"])
def test_the_zip_names_the_model_that_drew_it_as_version_does(client: TestClient, query: str) -> None:
    archive = zipfile.ZipFile(io.BytesIO(post_forms(client, {"versions": 1}, query).content))
    version = client.get("/version").json()
    for member in ("researcher/manifest.json", "researcher/answer_key.json"):
        drawn_by = json.loads(archive.read(member))["drawn_by"]
        assert drawn_by == {name: version[name] for name in MODEL_FIELDS}, member
    assert version["model"]["data_sha256"] and version["model"]["rulesets"] and version["libraries"]["skia-python"]


def test_the_answer_key_names_the_model_and_still_opens_the_analysis(client: TestClient) -> None:
    key = post_forms(client, {"versions": 1}, "?format=answer-key").json()
    assert key["drawn_by"]["model_key"] == client.get("/version").json()["model_key"]
    item = key["items"][0]
    r = client.post("/v1/analysis", json={"answer_key": key, "answers": [
        {"respondent": "P1", "version": 1, "item_id": item["item_id"], "answer": item["correct_answer"]}]})
    assert r.status_code == 200, r.text


def test_zip_is_reproducible(client: TestClient) -> None:
    a = post_forms(client, {"versions": 1}, "?format=zip").content
    b = post_forms(client, {"versions": 1}, "?format=zip").content
    assert a == b


def test_too_many_images_for_a_zip() -> None:
    client = TestClient(create_app(Settings(max_zip_images=100, secret=TEST_SECRET)))
    r = post_forms(client, {"versions": 4, "identity": "version"}, "?format=zip")  # 4 x 25 images: fine
    assert r.status_code == 200
    r = post_forms(client, {"versions": 5, "identity": "version"}, "?format=zip")
    assert r.status_code == 422 and r.json()["type"].endswith("too-many-images")


def answers_csv(form_set: FormSet) -> str:
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(["respondent", "age", "sex", "version", "position", "answer"])
    for n, version in enumerate(form_set.versions[:4]):
        for item in version.items:
            answer = item.correct_answer if n % 2 == 0 else "neutral"
            writer.writerow([f"r{n}", 20 + 15 * n, "female" if n < 2 else "male", version.version, item.position,
                             answer])
    writer.writerow(["r9", 30, "f", 99, 1, "happy"])  # a version that does not exist
    return out.getvalue()


def post_analysis(client: TestClient, body: dict, query: str = "") -> object:
    return client.post(f"/v1/analysis{query}", content=json.dumps(body), headers={"Content-Type": "application/json"})


def test_analysis_json_csv_svg(client: TestClient) -> None:
    form_set = FormSet.model_validate(post_forms(client, {}).json())
    body = {"spec": {}, "answers": answers_csv(form_set), "age_bins": [25, 55]}
    doc = post_analysis(client, body).json()
    assert doc["set_key"] == form_set.key and doc["counts"]["respondents"] == 4
    assert doc["counts"]["rejected_rows"] == 1 and "version" in doc["rejected_rows"][0]["reason"]
    happy = next(c for c in doc["recognition"] if c["emotion"] == "happiness" and c["intensity"] == 100)
    assert happy["percent"] == 50.0
    table = post_analysis(client, body, "?format=csv&table=confusion")
    assert table.headers["content-type"].startswith("text/csv") and table.text.startswith("true_emotion,answer")
    for chart in ("recognition", "sex", "age", "confusion"):
        r = post_analysis(client, body, f"?format=svg&chart={chart}")
        assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml" and "<svg" in r.text[:100]


def test_analysis_takes_rows_as_a_list(client: TestClient) -> None:
    rows = [{"respondent": "a", "version": 1, "position": 1, "answer": "happy"},
            {"respondent": "a", "version": 1, "position": "x", "answer": "happy"}]
    doc = post_analysis(client, {"spec": {"versions": 2}, "answers": rows}).json()
    assert doc["counts"]["respondents"] == 1 and len(doc["rejected_rows"]) == 1


SAMPLE = [("happiness", 37, 12345), ("anger", 81, 777), ("fear", 55, 4242), ("surprise", 100, 98765),
          ("disgust", 23, 31337), ("sadness", 64, 5150)]


@pytest.mark.parametrize(("emotion", "intensity", "seed"), SAMPLE)
@pytest.mark.parametrize("fmt", ["svg", "png"])
def test_images_do_not_give_the_answer_away(client: TestClient, emotion: str, intensity: int, seed: int,
                                            fmt: str) -> None:
    body = client.get(f"/v1/faces.{fmt}?emotion={emotion}&intensity={intensity}&seed={seed}").content
    lowered = body.lower()
    words = {emotion, emotion[:5], "emotion", "intensity", "seed", "happy", "angry", "afraid", "sad"}
    for word in words:
        assert word.encode() not in lowered
    if fmt == "svg":
        numbers = set(re.findall(rb"[-\d.]+", body))
        assert str(seed).encode() not in body and str(intensity).encode() not in numbers
        assert not re.search(rb"<(title|desc|metadata|text)|data-|class=|<!--", body)
    else:
        chunks = chunk_types(body)
        assert chunks == ["IHDR", "IDAT", "IEND"] or set(chunks) == {"IHDR", "IDAT", "IEND"}


def chunk_types(png: bytes) -> list[str]:
    out, pos = [], 8
    while pos < len(png):
        length = int.from_bytes(png[pos:pos + 4], "big")
        out.append(png[pos + 4:pos + 8].decode())
        pos += 12 + length
    return out


def test_headers_do_not_give_the_answer_away(client: TestClient) -> None:
    r = client.get("/v1/faces.png?emotion=anger&intensity=81&seed=777")
    # The ETag (a hash) and the request id (random) are hex, whose digits may spell "777" by
    # chance, and the length is a number: those are checked for their form, every other header
    # for the words and numbers of the request.
    assert re.fullmatch(r'"[0-9a-f]{32}"', r.headers["etag"])
    assert re.fullmatch(r"[0-9a-f]{32}", r.headers["x-request-id"])
    assert int(r.headers["content-length"]) == len(r.content)
    formed = {"etag", "x-request-id", "content-length"}
    text = " ".join(f"{k}: {v}" for k, v in r.headers.items() if k not in formed).lower()
    assert "anger" not in text and "777" not in text and "81" not in text


def test_manifest_curves_are_the_svg_paths(client: TestClient) -> None:
    query = "emotion=surprise&intensity=80&seed=21"
    manifest = client.get(f"/v1/faces.json?{query}").json()
    svg = client.get(f"/v1/faces.svg?{query}").text
    paths = [np.array(re.findall(r"-?[\d.]+", d), dtype=float) for d in re.findall(r'<path[^>]* d="(M[^"]+)"', svg)
             if "Z" not in d]  # clip outlines end in Z
    for curve in (c for c in manifest["curves"] if c["drawn"]):
        segments = np.array(curve["bezier"])
        expected = np.concatenate([segments[0, 0], segments[:, 1:].reshape(-1)])
        # Both are the same control points; the SVG writes 0.01 mm, the manifest 0.0001 mm.
        assert any(p.shape == expected.shape and np.abs(p - expected).max() <= 0.0051 for p in paths), curve["name"]
    for pupil in manifest["pupils"]:
        assert f'cx="{fixed_mm(pupil["center"][0])}"' in svg


@pytest.mark.parametrize("steps", [2, 3, 5, 9, 11])
def test_transition_schedule_is_the_models(steps: int) -> None:
    identity = build_identity(3)
    start, end = ExpressionSpec("anger", 100), ExpressionSpec("happiness", 100)
    model = transition(identity, start, end, steps)
    schedule = TransitionRequest("anger", "happiness", steps, FaceRequest.of(seed=3)).frames()
    assert len(model) == len(schedule) == steps
    for face, (request, _) in zip(model, schedule):
        ours = express(identity, request.expression)
        assert ours.face_type == face.face_type
        assert np.allclose(ours.points, face.points, atol=1e-3)


def test_png_is_rasterized_from_the_svg(client: TestClient) -> None:
    png = client.get("/v1/faces.png?seed=6060&emotion=fear&size=200").content
    svg = client.get("/v1/faces.svg?seed=6060&emotion=fear&size=200").content
    assert png == render_png(svg, 200)


def test_form_params_with_unicode_seed(client: TestClient) -> None:
    r = client.get(f"/v1/faces.svg?seed={quote('joão')}")
    assert r.status_code == 200


@pytest.mark.parametrize(("row", "column", "kind"), [
    ({"version": True, "position": 1}, "version", "a boolean"),
    ({"version": 1, "position": True}, "position", "a boolean"),
    ({"version": 1, "position": 1, "age": False}, "age", "a boolean"),
    ({"version": 1, "position": 1, "set_key": ["x"]}, "set_key", "an array"),
    ({"version": 1, "position": 1, "sex": {"is": "f"}}, "sex", "an object"),
])
def test_analysis_cells_are_numbers_text_or_null(client: TestClient, row: dict, column: str, kind: str) -> None:
    """A cell of another JSON type is said once, naming its row and column (not once per type of the
    union it is not)."""
    rows = [{"respondent": "a", "answer": "happy", **row}]
    r = post_analysis(client, {"spec": {"versions": 2}, "answers": rows})
    assert r.status_code == 422 and r.json()["parameter"] == f"answers.0.{column}" and len(r.json()["errors"]) == 1
    assert kind in r.json()["detail"] and "row 0" in r.json()["detail"]


@pytest.mark.parametrize("body", [{"versions": "2"}, {"versions": 2.0}, {"no_same_emotion_adjacent": "no"},
                                  {"size": True}])
def test_a_form_spec_takes_no_lax_values(client: TestClient, body: dict) -> None:
    assert post_forms(client, body).status_code == 422
