"""The HTTP service as a client sees it: every endpoint, its options, caching headers, CORS."""

from __future__ import annotations

import io
import json

import pytest
from fastapi.testclient import TestClient
from PIL import Image

from app.api.app import create_app
from app.api.responses import IMMUTABLE
from app.config import Settings
from tests.conftest import TEST_SECRET

FACE_PATHS = ["/v1/faces", "/v1/faces.svg", "/v1/faces.png", "/v1/faces.json",
              "/faces", "/faces.svg", "/faces.png", "/faces.json"]
MEDIA = {"svg": "image/svg+xml", "png": "image/png", "json": "application/json"}


def fmt_of(path: str) -> str:
    return path.rsplit(".", 1)[1] if "." in path else "svg"


@pytest.mark.parametrize("path", FACE_PATHS)
def test_face_paths(client: TestClient, path: str) -> None:
    r = client.get(path, params={"emotion": "happy", "intensity": 40, "seed": 5})
    assert r.status_code == 200
    assert r.headers["content-type"] == MEDIA[fmt_of(path)]
    assert r.headers["etag"].startswith('"') and len(r.headers["etag"]) == 34
    versioned = path.startswith("/v1/")
    assert (r.headers["cache-control"] == IMMUTABLE) is versioned
    if not versioned:
        assert r.headers["cache-control"] == "public, max-age=3600"


@pytest.mark.parametrize("fmt", ["svg", "png", "json"])
def test_format_parameter_equals_suffix(client: TestClient, fmt: str) -> None:
    a = client.get("/v1/faces", params={"emotion": "fear", "format": fmt})
    b = client.get(f"/v1/faces.{fmt}", params={"emotion": "fear"})
    c = client.get(f"/v1/faces.{fmt}", params={"emotion": "fear", "format": fmt})
    assert a.content == b.content == c.content and a.headers["etag"] == b.headers["etag"] == c.headers["etag"]


def test_versioned_and_unversioned_faces_are_the_same_bytes(client: TestClient) -> None:
    a = client.get("/v1/faces.png?emotion=sad&seed=2")
    b = client.get("/faces.png?emotion=sad&seed=2")
    assert a.content == b.content and a.headers["etag"] == b.headers["etag"]


@pytest.mark.parametrize("size", [32, 100, 512, 2048])
def test_png_size(client: TestClient, size: int) -> None:
    r = client.get("/v1/faces.png", params={"emotion": "surprise", "size": size})
    image = Image.open(io.BytesIO(r.content))
    assert image.size == (size, size) and image.mode == "L"


def test_svg_size_and_drawing_options(client: TestClient) -> None:
    svg = client.get("/v1/faces.svg", params={"size": 300, "stroke": "navy", "background": "#eee",
                                              "line_width": 2, "padding": 0.1}).text
    assert 'width="300" height="300"' in svg and 'stroke="#000080"' in svg and 'fill="#eeeeee"' in svg
    plain = client.get("/v1/faces.svg", params={"size": 300}).text
    assert plain != svg


def test_transparent_background_gives_rgba(client: TestClient) -> None:
    r = client.get("/v1/faces.png", params={"background": "transparent", "size": 64})
    image = Image.open(io.BytesIO(r.content))
    assert image.mode == "RGBA" and image.getpixel((0, 0))[3] == 0
    assert "<rect" not in client.get("/v1/faces.svg?background=transparent").text


def test_crop_face_is_tighter_than_head(client: TestClient) -> None:
    head = client.get("/v1/faces.json?crop=head").json()["view_box"]
    face = client.get("/v1/faces.json?crop=face").json()["view_box"]
    assert face["width"] < head["width"]


@pytest.mark.parametrize(("query", "face_type"), [
    ("emotion=angry", "anger"), ("blend=anger:70,disgust:30", "anger"), ("blend=disgust:80,fear:20", "disgust"),
    ("aus=1:60,4:80,15:E", "neutral"), ("emotion=sadness&aus=12:50", "sadness"), ("emotion=fear&variant=random", "fear"),
    ("emotion=anger&ruleset=paper", "anger"), ("emotion=happiness&population=naw-18-25-female", "happiness"),
])
def test_expressions(client: TestClient, query: str, face_type: str) -> None:
    manifest = client.get(f"/v1/faces.json?{query}").json()
    assert manifest["face_type"] == face_type
    assert client.get(f"/v1/faces.svg?{query}").status_code == 200


def test_intensity_changes_the_face_and_zero_is_neutral(client: TestClient) -> None:
    neutral = client.get("/v1/faces.svg?seed=4").content
    zero = client.get("/v1/faces.svg?emotion=anger&intensity=0&seed=4").content
    half = client.get("/v1/faces.svg?emotion=anger&intensity=50&seed=4").content
    assert zero == neutral and half != neutral


def test_seed_is_the_identity(client: TestClient) -> None:
    a = client.get("/v1/faces.json?seed=1").json()["identity"]
    b = client.get("/v1/faces.json?seed=2").json()["identity"]
    assert a["seed"] == 1 and a != b
    named = client.get("/v1/faces.json?seed=participant-7").json()["identity"]["seed"]
    assert client.get(f"/v1/faces.json?seed={named}").json()["identity"]["seed"] == named


def test_manifest_contents(client: TestClient) -> None:
    m = client.get("/v1/faces.json?emotion=anger&intensity=70&seed=11").json()
    assert m["params"]["emotion"] == "anger" and m["params"]["intensity"] == 70 and m["params"]["seed"] == 11
    assert m["versions"]["model"]["rulesets"] == {"paper": "2", "refined": "2"}
    assert set(m["versions"]["libraries"]) >= {"numpy", "scipy", "skia-python", "pillow", "zlib"}
    assert {a["au"] for a in m["action_units"]} >= {4, 7} and all(0 < a["intensity_percent"] <= 100
                                                                  for a in m["action_units"])
    assert m["applied_units"] and m["identity"]["population"]["id"] == "naw-18-25"
    assert m["identity"]["sex"] in ("female", "male") and m["measurements_mm"]
    assert set(m["landmarks"]["neutral"]) == set(m["landmarks"]["expressed"])
    assert all(len(seg) == 4 for c in m["curves"] for seg in c["bezier"])
    assert {p["name"] for p in m["pupils"]} == {"pupil_l", "pupil_r"}
    assert m["parse_graph"]["root"] == "face"
    svg = client.get(m["images"]["svg"]["url"])
    assert svg.headers["etag"] == f'"{m["images"]["svg"]["key"]}"'


def test_manifest_is_deterministic_json(client: TestClient) -> None:
    text = client.get("/v1/faces.json?emotion=fear&seed=3").content
    doc = json.loads(text)
    assert text == json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False).encode()


def test_etag_and_304(client: TestClient) -> None:
    r = client.get("/v1/faces.png?emotion=happy&seed=77")
    etag = r.headers["etag"]
    for header in (etag, f"W/{etag}", f'"other", {etag}', "*"):
        again = client.get("/v1/faces.png?emotion=happy&seed=77", headers={"If-None-Match": header})
        assert again.status_code == 304 and again.content == b""
        assert again.headers["etag"] == etag and again.headers["cache-control"] == IMMUTABLE
    assert client.get("/v1/faces.png?emotion=happy&seed=77", headers={"If-None-Match": '"x"'}).status_code == 200


@pytest.mark.parametrize("path", ["/v1/faces.png?emotion=happy&seed=77", "/v1/emotions",
                                  "/v1/animations?emotion=happiness&seed=4&size=64&fps=5&format=gif"])
def test_if_none_match_on_several_lines_is_read_whole(client: TestClient, path: str) -> None:
    etag = client.get(path).headers["etag"]
    again = client.get(path, headers=[("If-None-Match", '"other"'), ("If-None-Match", f"W/{etag}")])
    assert again.status_code == 304 and again.headers["etag"] == etag


def test_304_before_rendering(app, client: TestClient) -> None:
    key = app.state.service.face_key({"emotion": "disgust", "seed": 123456, "format": "png"})
    r = client.get("/v1/faces.png?emotion=disgust&seed=123456", headers={"If-None-Match": f'"{key}"'})
    assert r.status_code == 304 and app.state.service.cache.get(key) is None


@pytest.mark.parametrize("path", ["/v1/faces.png?seed=8", "/faces.svg", "/v1/faces.json", "/v1/emotions",
                                  "/v1/action-units", "/v1/rulesets", "/v1/populations", "/v1/grammar",
                                  "/v1/transitions?from=anger&to=fear", "/healthz", "/openapi.json",
                                  "/openapi.yaml"])
def test_head_works_on_every_get_route(client: TestClient, path: str) -> None:
    get, head = client.get(path), client.head(path)
    assert head.status_code == get.status_code == 200
    assert head.content == b""
    assert head.headers["content-length"] == get.headers["content-length"]
    assert head.headers.get("etag") == get.headers.get("etag")


def test_cors_is_open_for_get(client: TestClient) -> None:
    r = client.get("/v1/faces.svg", headers={"Origin": "https://game.example"})
    assert r.headers["access-control-allow-origin"] == "*"
    assert "etag" in r.headers["access-control-expose-headers"].lower()
    pre = client.options("/v1/faces.png", headers={"Origin": "https://game.example",
                                                   "Access-Control-Request-Method": "GET"})
    assert pre.status_code == 200 and pre.headers["access-control-allow-origin"] == "*"
    bad = client.get("/v1/faces.svg?size=1", headers={"Origin": "https://game.example"})
    assert bad.status_code == 400 and bad.headers["access-control-allow-origin"] == "*"


def test_cors_origins_are_configurable() -> None:
    c = TestClient(create_app(Settings(cors_origins=("https://lab.example",), secret=TEST_SECRET)))
    assert c.get("/healthz", headers={"Origin": "https://lab.example"}).headers[
        "access-control-allow-origin"] == "https://lab.example"
    assert "access-control-allow-origin" not in c.get("/healthz", headers={"Origin": "https://evil.example"}).headers
    off = TestClient(create_app(Settings(cors_origins=(), secret=TEST_SECRET)))
    assert "access-control-allow-origin" not in off.get("/healthz", headers={"Origin": "https://a.example"}).headers


def test_nosniff(client: TestClient) -> None:
    for path in ("/v1/faces.svg", "/nope", "/v1/faces?size=1"):
        assert client.get(path).headers["x-content-type-options"] == "nosniff"


def test_transitions(client: TestClient) -> None:
    doc = client.get("/v1/transitions?from=anger&to=happiness&steps=9&seed=5").json()
    frames = doc["frames"]
    assert [f["emotion"] for f in frames] == ["anger"] * 4 + ["neutral"] + ["happiness"] * 4
    assert [f["intensity"] for f in frames] == [100, 75, 50, 25, 0, 25, 50, 75, 100]
    assert frames[4]["phase"] == "from" and frames[5]["phase"] == "to"
    assert [f["time"] for f in frames] == [i / 4 for i in range(9)]  # seconds, played over 2 s
    neutral = client.get("/v1/faces.svg?seed=5").content
    assert client.get(frames[4]["url"]).content == neutral
    for frame in frames:
        r = client.get(frame["url"])
        assert r.status_code == 200 and r.headers["etag"] == f'"{frame["key"]}"'
    assert doc["key"] == client.get("/v1/transitions?to=happy&from=angry&seed=5").json()["key"]


def test_transition_frames_follow_the_drawing_options(client: TestClient) -> None:
    doc = client.get("/v1/transitions?from=fear&to=surprise&steps=3&format=png&size=128&stroke=navy").json()
    assert all(f["url"].startswith("/v1/faces.png?") and "size=128" in f["url"] for f in doc["frames"])
    image = Image.open(io.BytesIO(client.get(doc["frames"][0]["url"]).content))
    assert image.size == (128, 128) and image.mode == "RGBA"


def test_emotions(client: TestClient) -> None:
    doc = client.get("/v1/emotions").json()
    ids = [e["id"] for e in doc["emotions"]]
    assert ids == ["neutral", "happiness", "sadness", "anger", "disgust", "fear", "surprise"]
    anger = doc["emotions"][3]
    assert "angry" in anger["synonyms"] and anger["prototype"] == {"paper": "table-2.2", "refined": "refined"}
    assert all(v["source"] and "aus" in v for v in anger["variants"])


def test_action_units(client: TestClient) -> None:
    doc = client.get("/v1/action-units").json()
    au4 = next(a for a in doc["action_units"] if a["number"] == 4)
    assert au4["name"] == "Brow Lowerer" and au4["description"]
    rule = au4["rules"]["paper"][0]
    assert set(rule) == {"unit", "target", "axis", "alpha", "span", "form", "row", "note"}


def test_rulesets_populations_grammar(client: TestClient) -> None:
    rs = client.get("/v1/rulesets").json()
    assert rs["default"] == "refined" and {r["id"] for r in rs["rulesets"]} == {"paper", "refined"}
    pops = client.get("/v1/populations").json()
    female = next(p for p in pops["populations"] if p["id"] == "naw-18-25-female")
    assert female["caution"] and female["profiles"][0]["provenance"]["measured"] == 19
    profile = next(p for p in pops["profiles"] if p["id"] == female["profiles"][0]["id"])
    assert {"status", "source", "source_row", "basis", "mean_mm", "sd_mm"} <= set(profile["norms"][0])
    grammar = client.get("/v1/grammar").json()
    assert grammar["root"] == "face" and grammar["nodes"]["face"]["type"] == "or"


@pytest.mark.parametrize("path", ["/v1/emotions", "/v1/grammar"])
def test_catalogues_revalidate(client: TestClient, path: str) -> None:
    r = client.get(path)
    assert r.headers["cache-control"] == "public, max-age=3600"
    assert client.get(path, headers={"If-None-Match": r.headers["etag"]}).status_code == 304


def test_health(client: TestClient) -> None:
    r = client.get("/healthz")
    assert r.json() == {"status": "ok"} and r.headers["cache-control"] == "no-store"


def test_openapi_routes(client: TestClient) -> None:
    import yaml

    assert client.get("/openapi.json").json() == yaml.safe_load(client.get("/openapi.yaml").text)
    assert client.get("/openapi.yaml").headers["content-type"] == "application/yaml"
    assert client.get("/docs").status_code == 200


def test_cache_fills_and_hits(app, client: TestClient) -> None:
    cache = app.state.service.cache
    client.get("/v1/faces.svg?seed=424242&emotion=fear")
    hits = cache.hits
    client.get("/v1/faces.svg?emotion=fear&seed=424242")  # same parameters in another order
    assert cache.hits == hits + 1


def test_asymmetry_draws_another_face_of_the_same_person(client: TestClient) -> None:
    sym = client.get("/v1/faces.svg?seed=4")
    asym = client.get("/v1/faces.svg?seed=4&asymmetry=0.5")
    assert asym.status_code == 200 and asym.content != sym.content
    assert asym.headers["etag"] != sym.headers["etag"]
    manifest = client.get("/v1/faces.json?seed=4&asymmetry=0.5").json()
    assert manifest["identity"]["asymmetry"] == 0.5
    assert manifest["measurements_mm"] == client.get("/v1/faces.json?seed=4").json()["measurements_mm"]


def test_opaque_stimulus_is_the_readable_face(app, client: TestClient) -> None:
    from app.api.face_params import parse_face as face_from_query
    from app.padding import unpadded

    for fmt in ("png", "svg"):
        query = face_from_query("emotion=fear&intensity=75&seed=7&size=128", fmt)
        path = app.state.service.stimulus_path(query)
        assert "fear" not in path and "seed" not in path
        opaque, readable = client.get(path), client.get(query.url())
        # The same face, padded to a length it does not choose (app.padding), never re-coded on the way.
        assert opaque.status_code == 200 and unpadded(opaque.content, fmt) == readable.content != opaque.content
        assert "no-transform" in opaque.headers["cache-control"] and "content-encoding" not in opaque.headers
        assert opaque.headers["content-type"] == readable.headers["content-type"]
        assert opaque.headers["etag"] != readable.headers["etag"]
        assert client.get(path, headers={"If-None-Match": opaque.headers["etag"]}).status_code == 304


@pytest.mark.parametrize("mangle", [lambda p: p[:-8] + "A" + p[-7:], lambda p: p.replace(".png", ".gif"),
                                    lambda p: p + "?emotion=fear", lambda p: p.replace(".png", ""),
                                    lambda p: "/v1/stimuli/notatoken.png"])
def test_tampered_stimulus_is_a_404_problem(app, client: TestClient, mangle) -> None:
    from app.api.face_params import parse_face as face_from_query

    path = app.state.service.stimulus_path(face_from_query("emotion=anger&seed=3", "png"))
    r = client.get(mangle(path))
    assert r.status_code in (400, 404) and r.headers["content-type"] == "application/problem+json"


@pytest.mark.parametrize(("sealed", "asked"), [("png", "svg"), ("svg", "png")])
def test_a_stimulus_opens_only_in_the_format_it_was_sealed_for(app, client: TestClient, sealed: str,
                                                                asked: str) -> None:
    """An SVG's markup is readable (its paths alone sort most emotions apart): a participant who
    changes a PNG stimulus's suffix gets a 404, not the face's SVG."""
    from app.api.face_params import parse_face as face_from_query

    path = app.state.service.stimulus_path(face_from_query("emotion=happiness&seed=3", sealed))
    assert client.get(path).status_code == 200
    swapped = client.get(path.rsplit(".", 1)[0] + "." + asked)
    assert swapped.status_code == 404 and swapped.headers["content-type"] == "application/problem+json"
    assert "happiness" not in swapped.text and "<svg" not in swapped.text


@pytest.mark.parametrize(("mangle", "said"), [
    (lambda p: p.replace(".png", ""), "has no suffix"),
    (lambda p: p.replace(".png", ".gif"), "not .gif"),
    (lambda p: p.replace(".png", ".a-b"), "stimuli are .png or .svg"),
])
def test_a_stimulus_without_its_suffix_says_so_and_does_not_echo_the_token(app, client: TestClient, mangle,
                                                                            said: str) -> None:
    from app.api.face_params import parse_face as face_from_query

    path = mangle(app.state.service.stimulus_path(face_from_query("emotion=anger&seed=3", "png")))
    token = path.removeprefix("/v1/stimuli/").split(".")[0]
    problem = client.get(path).json()
    assert said in problem["detail"] and token not in json.dumps(problem).replace(problem["instance"], "")


@pytest.mark.parametrize("headers", [
    {"Origin": "https://evil.example", "Access-Control-Request-Method": "GET"},
    {"Origin": "https://lab.example", "Access-Control-Request-Method": "DELETE"},
    {"Origin": "https://lab.example", "Access-Control-Request-Method": "POST", "Access-Control-Request-Headers": "X-Evil"},
])
def test_a_refused_preflight_is_a_problem(headers: dict) -> None:
    c = TestClient(create_app(Settings(cors_origins=("https://lab.example",), secret=TEST_SECRET)))
    r = c.options("/v1/forms", headers=headers)
    assert r.status_code == 400 and r.headers["content-type"] == "application/problem+json"
    assert r.json()["type"].endswith("cors-refused")
