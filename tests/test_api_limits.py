"""Bounded work: each request's cost is checked before the work starts, and named with its setting."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient

from app.api.app import create_app
from app.config import Settings
from tests.conftest import TEST_SECRET

JSON = {"Content-Type": "application/json"}


@pytest.mark.parametrize(("path", "media"), [
    ("/v1/forms", "application/x-www-form-urlencoded"), ("/v1/forms", "text/plain"),
    ("/v1/forms", "multipart/form-data; boundary=x"), ("/v1/analysis", "text/plain"),
    ("/v1/game/rounds", "text/plain"), ("/v1/animations", "application/x-www-form-urlencoded")])
def test_simple_cross_site_bodies_are_refused(client: TestClient, path: str, media: str) -> None:
    """A page on any site may send these without a CORS preflight: none of them may start work."""
    r = client.post(path, content=b"{}", headers={"Content-Type": media})
    assert r.status_code == 415 and r.headers["content-type"] == "application/problem+json"
    assert r.json()["parameter"] == "content-type"


@pytest.mark.parametrize("media", ["application/json", "application/json; charset=utf-8", "application/ld+json"])
def test_json_bodies_are_taken(client: TestClient, media: str) -> None:
    assert client.post("/v1/forms?format=answer-key", content=b"{}", headers={"Content-Type": media}).status_code == 200


def test_an_export_over_the_pixel_budget_names_its_setting() -> None:
    client = TestClient(create_app(Settings(secret=TEST_SECRET, max_export_pixels=100 * 256 * 256)))
    ok = client.post("/v1/forms?format=zip", content=json.dumps({"versions": 1, "size": 256}), headers=JSON)
    assert ok.status_code == 200  # 25 images of 256 px
    r = client.post("/v1/forms?format=zip", content=json.dumps({"versions": 1, "size": 1024}), headers=JSON)
    assert r.status_code == 422 and r.json()["type"].endswith("export-too-large")
    assert "FACESTIM_MAX_EXPORT_PIXELS" in r.json()["detail"]


def test_a_design_over_the_item_budget_is_refused_before_it_is_built() -> None:
    client = TestClient(create_app(Settings(secret=TEST_SECRET, max_form_items=1000)))
    r = client.post("/v1/forms", content=json.dumps({"versions": 40}), headers=JSON)  # 40 x 31 items
    assert r.status_code == 422 and "FACESTIM_MAX_FORM_ITEMS" in r.json()["detail"]
    assert client.post("/v1/forms", content=json.dumps({"versions": 30}), headers=JSON).status_code == 200


def test_the_default_item_bound_refuses_a_design_of_18000_items() -> None:
    client = TestClient(create_app(Settings(secret=TEST_SECRET)))
    spec = {"versions": 200, "identity": "item", "practice_items": 20, "neutral_items": 4,
            "intensities": list(range(10, 101, 10)), "repeat_intensity": 100}  # 200 x 90 items
    r = client.post("/v1/forms?format=json", content=json.dumps(spec), headers=JSON)
    doc = r.json()
    assert r.status_code == 422 and doc["type"].endswith("design-too-large") and doc["value"] == "18000"
    assert "FACESTIM_MAX_FORM_ITEMS" in doc["detail"] and "at most 4000" in doc["detail"]


def test_an_analysis_over_the_cell_budget_is_refused() -> None:
    client = TestClient(create_app(Settings(secret=TEST_SECRET, max_analysis_cells=1000)))
    answers = "respondent,item_id,answer\n" + "".join(f"r{i},v01-p01,fear\n" for i in range(400))
    r = client.post("/v1/analysis", content=json.dumps({"spec": {}, "answers": answers}), headers=JSON)
    assert r.status_code == 422 and "FACESTIM_MAX_ANALYSIS_CELLS" in r.json()["detail"]


def _answers(rows: int, as_list: bool) -> str | list[dict]:
    if as_list:
        return [{"respondent": f"r{i}", "item_id": "v01-p01", "answer": "fear"} for i in range(rows)]
    return "respondent,item_id,answer\n" + "".join(f"r{i},v01-p01,fear\n" for i in range(rows))


@pytest.mark.parametrize("as_list", [False, True])
def test_an_analysis_over_the_row_bound_is_refused_naming_it(as_list: bool) -> None:
    client = TestClient(create_app(Settings(secret=TEST_SECRET, max_answer_rows=300)))
    r = client.post("/v1/analysis", content=json.dumps({"spec": {}, "answers": _answers(310, as_list)}),
                    headers=JSON)
    doc = r.json()
    assert r.status_code == 422 and doc["type"].endswith("analysis-too-large") and doc["parameter"] == "answers"
    assert "FACESTIM_MAX_ANSWER_ROWS" in doc["detail"] and "300" in doc["allowed"]
    assert client.post("/v1/analysis", content=json.dumps({"spec": {}, "answers": _answers(290, as_list)}),
                       headers=JSON).status_code == 200


def test_a_second_export_at_once_is_told_to_come_back(app) -> None:
    from app.api.form_params import FormsQuery, form_spec

    service = app.state.service
    spec = form_spec(b'{"versions": 1, "size": 64}')
    first = service.forms(spec, FormsQuery(format="zip"), "http://h")
    with pytest.raises(Exception) as busy:
        service.forms(spec, FormsQuery(format="zip"), "http://h")
    assert busy.value.status == 503 and busy.value.headers["Retry-After"]
    data = b"".join(first.chunks)  # the first export runs to its end and gives its slot back
    assert data.startswith(b"PK")
    second = service.forms(spec, FormsQuery(format="zip"), "http://h")
    assert b"".join(second.chunks) == data
    abandoned = service.forms(spec, FormsQuery(format="zip"), "http://h")
    next(abandoned.chunks)
    abandoned.chunks.close()  # a client that leaves gives the slot back too
    assert b"".join(service.forms(spec, FormsQuery(format="zip"), "http://h").chunks) == data


def test_zip_images_rendered_in_parallel_are_the_serial_ones(app) -> None:
    from app.forms import build_form_set, stream_zip
    from app.forms.design import FormSpec
    from app.pipeline import image_key, render_image

    service = app.state.service
    form_set = build_form_set(FormSpec(versions=2, identity="version", size=96), image_key)
    addresses = service.addresses("http://h")
    serial = b"".join(stream_zip(form_set, render_image, addresses, ("png", "svg"), workers=1))
    assert b"".join(stream_zip(form_set, render_image, addresses, ("png", "svg"), workers=3)) == serial


def test_form_sets_are_kept_within_the_byte_budget() -> None:
    from app.api.endpoints import FORM_ITEM_BYTES, Service
    from app.api.form_params import form_spec
    from app.stimuli import Tokens

    budget = 3 * 310 * FORM_ITEM_BYTES  # room for three sets of the study's design, not sixteen
    service = Service(budget, Tokens(TEST_SECRET.encode()))
    for seed in range(16):
        service.form_set(form_spec(json.dumps({"randomization_seed": seed}).encode()))
        assert service.cache.bytes <= budget
    assert service.cache.stats()["evictions"] >= 12


def test_no_redirect_takes_its_host_from_the_request(client: TestClient) -> None:
    r = client.get("/v1/faces/", headers={"Host": "evil.example"}, follow_redirects=False)
    assert r.status_code == 404 and "location" not in r.headers
