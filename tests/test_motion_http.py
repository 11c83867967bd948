"""/v1/animations over HTTP: formats, keys and 304s, series bodies, and problems (never a 500)."""

from __future__ import annotations

import io
import json

import pytest
from fastapi.testclient import TestClient
from PIL import Image

from app.api import animation_routes
from app.api.animation_params import get_params, post_params
from app.api.openapi import document
from app.motion.limits import MotionError
from tests.test_motion_series import openface_csv, pyfeat_csv

A = "/v1/animations"
SMALL = "seed=4&size=64&fps=5"
TYPES = {"svg": "image/svg+xml", "apng": "image/apng", "webp": "image/webp", "gif": "image/gif",
         "sheet": "image/png", "atlas": "application/json", "json": "application/json"}


@pytest.mark.parametrize("fmt", list(TYPES))
def test_every_format_is_served_with_its_key(client: TestClient, fmt: str) -> None:
    url = f"{A}?emotion=happiness&{SMALL}&format={fmt}"
    r = client.get(url)
    assert r.status_code == 200 and r.headers["content-type"].startswith(TYPES[fmt])
    etag = r.headers["etag"]
    assert r.headers["cache-control"] == "public, max-age=31536000, immutable"
    again = client.get(url, headers={"If-None-Match": etag})
    assert again.status_code == 304 and again.content == b"" and again.headers["etag"] == etag
    assert client.get(url).content == r.content
    assert client.head(url).status_code == 200
    if fmt in ("apng", "webp", "gif"):
        assert Image.open(io.BytesIO(r.content)).n_frames > 1


def test_keys_follow_canonical_parameters(client: TestClient) -> None:
    a = client.get(f"{A}?emotion=happy&{SMALL}&format=gif").headers["etag"]
    b = client.get(f"{A}?fps=5&size=64&seed=4&emotion=happiness&format=gif&easing=facs&duration=2").headers["etag"]
    c = client.get(f"{A}?emotion=happiness&{SMALL}&format=gif&loop=false").headers["etag"]
    assert a == b != c
    for etag in (a, c):
        assert "happ" not in etag


def test_every_frame_is_the_face_at_its_url(client: TestClient) -> None:
    doc = client.get(f"{A}?from=fear&to=surprise&{SMALL}&format=json").json()
    assert doc["format"] == "facestim.animation/1" and len(doc["frames"]) == 11
    assert [f["phase"] for f in doc["frames"]][:1] == ["from"] and doc["frames"][-1]["phase"] == "to"
    for frame in doc["frames"][::3]:
        face = client.get(frame["url"])
        assert face.status_code == 200 and face.headers["etag"] == f'"{frame["key"]}"'
    assert doc["frames"][0]["action_units"] and doc["frames"][-1]["emotion"] == "surprise"


def test_transition_frames_keep_working_and_say_their_time(client: TestClient) -> None:
    old = client.get("/v1/transitions?from=anger&to=happiness&steps=9&seed=5").json()
    new = client.get(f"{A}?from=anger&to=happiness&seed=5&easing=linear&fps=4&format=json").json()
    assert [f["time"] for f in old["frames"]] == [f["time"] for f in new["frames"]] == [i / 4 for i in range(9)]
    assert [f["key"] for f in old["frames"]] == [f["key"] for f in new["frames"]]


def test_a_series_drives_the_face(client: TestClient) -> None:
    rows = [{"t": i / 30, "aus": {12: 5 * i / 30, 45: 2.0}} for i in range(31)]
    body = openface_csv(rows)
    r = client.post(f"{A}?format=gif&size=64&fps=10", content=body, headers={"Content-Type": "text/csv"})
    assert r.status_code == 200 and r.headers["content-type"] == "image/gif"
    assert r.headers["facestim-ignored-units"] == "AU14,AU17,AU28,AU45" and r.headers["cache-control"] == "no-store"
    assert Image.open(io.BytesIO(r.content)).n_frames == 11
    for header in (r.headers["etag"], "*", f'"x", W/{r.headers["etag"]}'):
        again = client.post(f"{A}?format=gif&size=64&fps=10", content=body,
                            headers={"If-None-Match": header, "Content-Type": "text/csv"})
        assert again.status_code == 412 and again.json()["type"].endswith("/precondition-failed")
        assert again.headers["etag"] == r.headers["etag"]
    other = client.post(f"{A}?format=gif&size=64&fps=10", content=body,
                        headers={"If-None-Match": '"x"', "Content-Type": "text/csv"})
    assert other.status_code == 200 and other.content == r.content
    doc = client.post(f"{A}?format=json&fps=10", content=body, headers={"Content-Type": "text/csv"}).json()
    assert doc["series"]["source"] == "openface" and doc["series"]["ignored_units"] == ["AU14", "AU17", "AU28", "AU45"]
    assert [f["action_units"].get("12", 0) for f in doc["frames"]] == pytest.approx([10.0 * k for k in range(11)])


def test_the_same_motion_gives_the_same_key_whatever_the_file(client: TestClient) -> None:
    long_form = json.dumps([{"time": t / 10, "au": 12, "intensity": t / 10} for t in range(11)])
    csv_form = "time,au,intensity\n" + "".join(f"{t / 10},AU12,{t / 10}\n" for t in range(11))
    a = client.post(f"{A}?format=svg&fps=10", content=long_form, headers={"Content-Type": "application/json"})
    b = client.post(f"{A}?format=svg&fps=10", content=csv_form, headers={"Content-Type": "text/csv"})
    assert a.status_code == b.status_code == 200 and a.content == b.content
    pyfeat = pyfeat_csv([{"frame": f, "score": 0.9, "aus": {12: f / 30}} for f in range(31)])
    c = client.post(f"{A}?format=gif&fps=10&source_fps=30&size=64", content=pyfeat, headers={"Content-Type": "text/csv"})
    assert c.status_code == 200 and "facestim-ignored-units" in c.headers


BAD_GET = [
    ("emotion=rage2", 400, "emotion"),
    ("emotion=anger&intensty=5", 400, "intensty"),
    ("emotion=anger&smoothing=2", 400, "smoothing"),  # a POST parameter: the problem says so
    ("fps=0", 400, "fps"),
    ("fps=2.5", 400, "fps"),
    ("duration=-1", 400, "duration"),
    ("duration=nan", 400, "duration"),
    ("duration=1e400", 400, "duration"),
    ("easing=bounce", 400, "easing"),
    ("hold=3", 400, "hold"),
    ("loop=maybe", 400, "loop"),
    ("format=mp4", 400, "format"),
    ("format=gif&fps=60", 400, "fps"),
    ("from=anger", 400, "to"),
    ("from=anger&to=joy&emotion=fear", 400, "emotion"),
    ("from=anger&to=joy&aus=12:50", 400, "aus"),
    ("fps=60&duration=30", 422, "fps"),
    ("format=apng&size=2048&duration=5", 422, "size"),
    ("emotion=anger&emotion=fear", 400, "emotion"),
    ("source=openface", 400, "source"),
]


@pytest.mark.parametrize(("query", "status", "parameter"), BAD_GET)
def test_bad_get_requests_are_problems(client: TestClient, query: str, status: int, parameter: str) -> None:
    r = client.get(f"{A}?{query}")
    assert r.status_code == status and r.headers["content-type"] == "application/problem+json"
    doc = r.json()
    assert doc["parameter"] == parameter and doc["allowed"] and doc["status"] == status


OVER_FORMAT_BOUND = [
    ("from=anger&to=happiness&fps=4&duration=8&size=1024&format=sheet", "MAX_SHEET_PIXELS"),
    ("from=anger&to=happiness&fps=4&duration=8&size=1024&format=atlas", "MAX_SHEET_PIXELS"),
    ("emotion=anger&fps=60&duration=8.5&size=250&format=webp", "MAX_WEBP_PIXELS"),
]


@pytest.mark.parametrize(("query", "limit"), OVER_FORMAT_BOUND)
def test_sheets_and_webp_have_their_own_pixel_bound(client: TestClient, query: str, limit: str) -> None:
    r = client.get(f"{A}?{query}")
    doc = r.json()
    assert r.status_code == 422 and doc["type"].endswith("animation-too-large") and doc["parameter"] == "size"
    assert limit in doc["detail"] and "16,777,216" in doc["allowed"]


@pytest.mark.parametrize(("query", "status"), [
    ("emotion=surprise&size=2048&fps=8&duration=1&background=transparent&format=apng", 422),  # 5 distinct, 80 MiB
    ("emotion=surprise&size=2048&fps=8&duration=1&stroke=%23f00&format=gif", 422),
    ("emotion=surprise&size=2048&fps=4&duration=1&background=transparent&format=apng", 200),  # 4 distinct, 64 MiB
    ("emotion=surprise&size=512&fps=25&duration=5&format=apng", 200),  # grey: 1 byte a pixel
])
def test_apng_and_gif_hold_a_bounded_number_of_frame_bytes(client: TestClient, query: str, status: int) -> None:
    """The encoder copies every distinct frame: their rasters may take at most MAX_HELD_BYTES."""
    r = client.get(f"{A}?{query}&seed=11")
    assert r.status_code == status
    if status == 422:
        doc = r.json()
        assert doc["type"].endswith("animation-too-large") and doc["parameter"] == "size"
        assert "MAX_HELD_BYTES" in doc["detail"] and "67,108,864" in doc["allowed"]


BAD_POST = [
    ("", b"time,au,intensity\n0,12,0.5\n1,12,0.5\n0.5,12,0\n", "text/csv", 422, "does not increase"),
    ("", b"time,au,intensity\n0,12,nan\n1,12,0\n", "text/csv", 422, "finite"),
    ("", b"", "text/csv", 422, "empty"),
    ("", b"[]", "application/json", 422, "empty"),
    ("", b'[{"time": 0, "au": 12, "intensity": NaN}]', "application/json", 422, "NaN"),
    ("", b"{not json", "application/json", 422, "not valid JSON"),
    ("", b'[{"time": 0, "au": 12, "au": 4, "intensity": 0}, {"time": 1, "au": 12, "intensity": 1}]',
     "application/json", 422, "item 0 gives the key 'au' twice"),
    ("", b'[{"time": 0, "au": 12, "intensity": 0}, {"time": 1, "au": 12, "intensity": 1, "intensity": 0}]',
     "application/json", 422, "item 1 gives the key 'intensity' twice"),
    ("", b"who,what\n1,2\n", "text/csv", 422, "cannot tell"),
    ("", b"\xff\xfe\xfa", "text/csv", 422, "UTF-8"),
    ("", b"time,au,intensity\n0,12,0.5\n900,12,0.5\n", "text/csv", 422, "at most"),
    ("", b"time,au,intensity\n" + b"".join(b"%d,12,0.5\n" % i for i in range(100_001)), "text/csv", 422,
     "rows"),
    ("source=py-feat", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 422, "unknown column"),
    ("source=openface", b'[{"time": 0, "au": 12, "intensity": 0.5}]', "application/json", 422, "long form"),
    ("emotion=anger", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 400, "unknown parameter"),
    ("duration=2", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 400, "applies to GET /v1/animations"),
    ("face_id=1", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 400, "face_id applies to OpenFace"),
    ("smoothing=9", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 400, "out of range"),
    ("format=gif&fps=55", b"time,au,intensity\n0,12,0.5\n1,12,0\n", "text/csv", 400, "GIF"),
]


@pytest.mark.parametrize(("query", "body", "media", "status", "message"), BAD_POST,
                         ids=[f"{i:02d}" for i in range(len(BAD_POST))])
def test_bad_series_are_problems_never_500(client: TestClient, query: str, body: bytes, media: str, status: int,
                                           message: str) -> None:
    r = client.post(f"{A}?{query}", content=body, headers={"Content-Type": media})
    assert r.status_code == status and r.headers["content-type"] == "application/problem+json"
    assert message in r.json()["detail"] and r.json()["allowed"]


def test_an_error_while_drawing_is_answered_as_itself(client: TestClient, monkeypatch) -> None:
    """The render runs in a task group; what it raises must reach the problem handlers unwrapped."""
    def refuse(*args: object) -> None:
        raise MotionError("refused while drawing", field="fps", value=3, allowed="anything else")

    monkeypatch.setattr(animation_routes, "compose", refuse)
    r = client.get(f"{A}?emotion=anger&fps=3&seed=1234567")
    assert r.status_code == 400 and r.json()["detail"] == "refused while drawing"


def test_no_request_here_was_a_server_error(client: TestClient, app) -> None:
    assert app.state.internal_errors == 0


def test_other_methods_are_refused_with_allow(client: TestClient) -> None:
    r = client.put(f"{A}?emotion=anger")
    assert r.status_code == 405 and set(r.headers["allow"].replace(" ", "").split(",")) == {"GET", "HEAD", "POST"}


def test_documented_parameters_are_the_parsed_ones() -> None:
    operations = document()["paths"][A]
    components = document()["components"]["parameters"]

    def parameters(method: str) -> list[dict]:
        return [components[p["$ref"].rsplit("/", 1)[1]] if "$ref" in p else p for p in operations[method]["parameters"]]

    assert [p["name"] for p in parameters("get")] == list(get_params())
    assert [p["name"] for p in parameters("post")] == list(post_params())
    assert not any(p["required"] for method in ("get", "post") for p in parameters(method))


def test_every_bad_parameter_is_reported_at_once_and_before_the_limits(client: TestClient) -> None:
    r = client.get(f"{A}?emotion=rage2&fps=0&easing=bounce&duration=60&size=9")
    assert r.status_code == 400
    assert {e["parameter"] for e in r.json()["errors"]} == {"emotion", "fps", "easing", "duration", "size"}
    over = client.get(f"{A}?fps=60&duration=30&emotion=rage2")  # over the frame limit, and a bad emotion
    assert over.status_code == 400 and over.json()["parameter"] == "emotion"
    body = b"time,au,intensity\n0,12,nan\n1,12,0\n"
    assert client.post(f"{A}?fps=0", content=body, headers={"Content-Type": "text/csv"}).json()["parameter"] == "fps"  # before the body
    problem = client.post(A, content=body, headers={"Content-Type": "text/csv"}).json()
    assert problem["status"] == 422 and problem["type"].endswith("/invalid-series") and problem["parameter"] == "body"


def test_reading_a_series_waits_for_a_render_slot(monkeypatch) -> None:
    import threading

    import anyio
    running, most = [0], [0]
    lock = threading.Lock()

    def parse(raw: bytes, body: bytes, json_body: bool | None) -> bytes:
        with lock:
            running[0] += 1
            most[0] = max(most[0], running[0])
        threading.Event().wait(0.02)  # long enough for the others to start, were they let in
        with lock:
            running[0] -= 1
        return body

    monkeypatch.setattr(animation_routes, "parse_series_animation", parse)
    animator = animation_routes.Animator(slots=1)

    async def four() -> None:
        async with anyio.create_task_group() as group:
            for k in range(4):
                group.start_soon(animator.parse, b"", bytes([k]), False)

    anyio.run(four)
    assert most[0] == 1


@pytest.mark.parametrize("digits", [400, 5000])
def test_a_huge_integer_in_a_json_series_is_a_422_naming_the_item(client: TestClient, digits: int) -> None:
    body = '[{"time":0,"au":12,"intensity":0},{"time":1%s,"au":12,"intensity":1}]' % ("0" * digits)
    r = client.post(f"{A}?format=json", content=body, headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and r.json()["type"].endswith("/invalid-series")
    assert r.json()["detail"].startswith("item 1, time:")


@pytest.mark.parametrize(("body", "content_type"), [
    (openface_csv([{"t": 0.0}, {"t": 0.1}]), "text/csv"),
    (b"time,au,intensity\n0,12,0\n1,12,1\n", "text/csv"),
    (b'[{"time": 0, "au": 12, "intensity": 0}, {"time": 1, "au": 12, "intensity": 1}]', "application/json"),
])
def test_source_fps_is_refused_where_it_changes_nothing(client: TestClient, body: bytes, content_type: str) -> None:
    r = client.post(f"{A}?source_fps=30&format=json", content=body, headers={"Content-Type": content_type})
    assert r.status_code == 400 and r.json()["parameter"] == "source_fps" and r.json()["value"] == "30.0"
    assert client.post(f"{A}?format=json", content=body, headers={"Content-Type": content_type}).status_code == 200


def test_a_page_on_another_origin_can_read_the_ignored_units(client: TestClient) -> None:
    body = openface_csv([{"t": i / 10, "aus": {12: 1.0, 45: 2.0}} for i in range(11)])
    r = client.post(f"{A}?format=gif&size=64&fps=5", content=body,
                    headers={"Content-Type": "text/csv", "Origin": "https://lab.example"})
    assert r.status_code == 200 and r.headers["facestim-ignored-units"]
    exposed = {h.strip().lower() for h in r.headers["access-control-expose-headers"].split(",")}
    assert "facestim-ignored-units" in exposed


def test_ten_seconds_at_sixty_fps_is_within_the_frame_limit(client: TestClient) -> None:
    ok = client.get(f"{A}?from=anger&to=happiness&fps=60&duration=10&format=json")
    assert ok.status_code == 200 and len(ok.json()["frames"]) == 601
    over = client.get(f"{A}?from=anger&to=happiness&fps=60&duration=10.1&format=json").json()
    assert over["status"] == 422 and "606" in over["detail"] and over["allowed"].startswith("duration x fps at most 600")
