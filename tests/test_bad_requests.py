"""Bad requests: every one a 4xx problem document naming what was wrong; none reaches the 500 handler."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

import pytest
from fastapi.testclient import TestClient

LONG = "x" * 3000
F = "/v1/faces"

# (method, path with query, body or None, expected status, parameter the problem must name)
BAD: list[tuple[str, str, str | None, int, str]] = [
    # wrong types
    ("GET", f"{F}?intensity=abc", None, 400, "intensity"),
    ("GET", f"{F}?intensity=fifty", None, 400, "intensity"),
    ("GET", f"{F}?size=big", None, 400, "size"),
    ("GET", f"{F}?size=512.5", None, 400, "size"),
    ("GET", f"{F}?size=0x200", None, 400, "size"),
    ("GET", f"{F}?line_width=thick", None, 400, "line_width"),
    ("GET", f"{F}?padding=%5B%5D", None, 400, "padding"),
    ("GET", f"{F}?intensity=", None, 400, "intensity"),
    ("GET", f"{F}?emotion=", None, 400, "emotion"),
    ("GET", f"{F}?seed=", None, 400, "seed"),
    # out of range
    ("GET", f"{F}?intensity=101", None, 400, "intensity"),
    ("GET", f"{F}?intensity=-1", None, 400, "intensity"),
    ("GET", f"{F}?intensity=100.01", None, 400, "intensity"),
    ("GET", f"{F}?intensity=nan", None, 400, "intensity"),
    ("GET", f"{F}?intensity=inf", None, 400, "intensity"),
    ("GET", f"{F}?intensity=1e309", None, 400, "intensity"),
    ("GET", f"{F}?size=31", None, 400, "size"),
    ("GET", f"{F}?size=2049", None, 400, "size"),
    ("GET", f"{F}?size=99999999999", None, 400, "size"),
    ("GET", f"{F}?line_width=0.2", None, 400, "line_width"),
    ("GET", f"{F}?line_width=4.5", None, 400, "line_width"),
    ("GET", f"{F}?padding=0.6", None, 400, "padding"),
    ("GET", f"{F}?padding=-0.1", None, 400, "padding"),
    ("GET", f"{F}?seed=-1", None, 400, "seed"),
    ("GET", f"{F}?seed=9223372036854775808", None, 400, "seed"),
    ("GET", f"{F}?seed=99999999999999999999999999999999", None, 400, "seed"),
    ("GET", f"{F}?aus=1:150", None, 400, "aus"),
    ("GET", f"{F}?blend=anger:120", None, 400, "blend"),
    ("GET", "/v1/transitions?from=anger&to=fear&steps=1", None, 400, "steps"),
    ("GET", "/v1/transitions?from=anger&to=fear&steps=500", None, 400, "steps"),
    # unknown names and values
    ("GET", f"{F}?intensty=50", None, 400, "intensty"),
    ("GET", f"{F}?emotoin=anger", None, 400, "emotoin"),
    ("GET", f"{F}?Emotion=anger", None, 400, "Emotion"),
    ("GET", f"{F}?callback=alert", None, 400, "callback"),
    ("GET", f"{F}?emotion=joyous", None, 400, "emotion"),
    ("GET", f"{F}?emotion=contempt", None, 400, "emotion"),
    ("GET", f"{F}?format=gif", None, 400, "format"),
    ("GET", f"{F}?format=SVG", None, 400, "format"),
    ("GET", f"{F}?crop=torso", None, 400, "crop"),
    ("GET", f"{F}?ruleset=mine", None, 400, "ruleset"),
    ("GET", f"{F}?population=martians", None, 400, "population"),
    ("GET", f"{F}?stroke=rainbow", None, 400, "stroke"),
    ("GET", f"{F}?stroke=%2312345", None, 400, "stroke"),
    ("GET", f"{F}?background=rgb(0,0,0)", None, 400, "background"),
    ("GET", f"{F}?stroke=transparent", None, 400, "stroke"),
    ("GET", f"{F}?emotion=anger&variant=nope", None, 400, "variant"),
    ("GET", f"{F}?emotion=happiness&variant=10%2B23%2B25", None, 400, "variant"),
    ("GET", f"{F}?aus=99:50", None, 400, "aus"),
    ("GET", f"{F}?aus=1:50,1:60", None, 400, "aus"),
    ("GET", f"{F}?aus=1:", None, 400, "aus"),
    ("GET", f"{F}?aus=,,,", None, 400, "aus"),
    ("GET", f"{F}?aus=1:E:2", None, 400, "aus"),
    ("GET", f"{F}?blend=anger", None, 400, "blend"),
    ("GET", f"{F}?blend=anger:50,angry:20", None, 400, "blend"),
    ("GET", f"{F}?blend=joy:50,rage:x", None, 400, "blend"),
    ("GET", "/v1/transitions?from=anger", None, 400, "to"),
    ("GET", "/v1/transitions?from=rage2&to=fear", None, 400, "from"),
    ("GET", "/v1/transitions?from=anger&to=fear&emotion=fear", None, 400, "emotion"),
    ("GET", "/v1/emotions?lang=pt", None, 400, "query"),
    # huge values and very long queries
    ("GET", f"{F}?emotion={'a' * 40}", None, 400, "emotion"),
    ("GET", f"{F}?seed={'9' * 200}", None, 400, "seed"),
    ("GET", f"{F}?aus={'1:50,' * 60}1:50", None, 400, "aus"),
    ("GET", f"{F}?seed={LONG}", None, 414, "query"),
    ("GET", f"{F}.png?stroke=%23000&" + "&".join(f"p{i}=1" for i in range(40)), None, 400, "query"),
    # injection strings
    ("GET", f"{F}?emotion=%3Cscript%3Ealert(1)%3C%2Fscript%3E", None, 400, "emotion"),
    ("GET", f"{F}?emotion='%20OR%201=1--", None, 400, "emotion"),
    ("GET", f"{F}?population=..%2F..%2Fetc%2Fpasswd", None, 400, "population"),
    ("GET", f"{F}?ruleset=..%2F..%2Fetc%2Fpasswd", None, 400, "ruleset"),
    ("GET", f"{F}?variant=..%2F..%2Fetc%2Fpasswd&emotion=anger", None, 400, "variant"),
    ("GET", f"{F}?stroke=%22%3E%3Cscript%3E", None, 400, "stroke"),
    ("GET", f"{F}?size=512;DROP%20TABLE%20faces", None, 400, "size"),
    ("GET", f"{F}?emotion=$%7Bjndi:ldap://x%7D", None, 400, "emotion"),
    ("GET", f"{F}?%3Cscript%3E=1", None, 400, "<script>"),
    # odd unicode and NUL bytes
    ("GET", f"{F}?emotion=%EF%BD%88%EF%BD%81%EF%BD%90%EF%BD%90%EF%BD%99", None, 400, "emotion"),  # fullwidth
    ("GET", f"{F}?emotion=happ%E2%80%8By", None, 400, "emotion"),  # zero-width space
    ("GET", f"{F}?emotion=%E2%80%AEregna", None, 400, "emotion"),  # right-to-left override
    ("GET", f"{F}?emotion=anger%00", None, 400, "emotion"),
    ("GET", f"{F}?seed=abc%00def", None, 400, "seed"),
    ("GET", f"{F}?seed=%FF%FE", None, 400, "seed"),  # not UTF-8
    ("GET", f"{F}?intensity=%D9%A5%D9%A0", None, 400, "intensity"),  # Arabic-Indic digits
    ("GET", f"{F}?size=%EF%BC%95%EF%BC%91%EF%BC%92", None, 400, "size"),  # fullwidth digits
    ("GET", f"{F}?aus=%D9%A1:50", None, 400, "aus"),  # an Arabic-Indic unit number
    ("GET", f"{F}?aus=1:%D9%A5%D9%A0", None, 400, "aus"),  # Arabic-Indic digits as the intensity
    ("GET", f"{F}?blend=anger:%EF%BC%95%EF%BC%90", None, 400, "blend"),  # fullwidth weight
    ("GET", f"{F}?emotion=%F0%9F%98%80", None, 400, "emotion"),  # emoji
    # repeated parameters and conflicts
    ("GET", f"{F}?emotion=anger&emotion=fear", None, 400, "emotion"),
    ("GET", f"{F}?seed=1&seed=1", None, 400, "seed"),
    ("GET", f"{F}.svg?format=png", None, 400, "format"),
    ("GET", f"{F}.json?format=svg", None, 400, "format"),
    ("GET", f"{F}?emotion=anger&blend=anger:70,disgust:30", None, 400, "blend"),
    # forms and analysis
    ("POST", "/v1/forms", "{not json", 400, "body"),
    ("POST", "/v1/forms", "", 400, "body"),
    ("POST", "/v1/forms", '{"versions": 0}', 422, "versions"),
    ("POST", "/v1/forms", '{"versions": "ten"}', 422, "versions"),
    ("POST", "/v1/forms", '{"size": 4096}', 422, "size"),
    ("POST", "/v1/forms", '{"emotions": ["joy"]}', 422, "emotions"),
    ("POST", "/v1/forms", '{"colour": "red"}', 422, "colour"),
    ("POST", "/v1/forms", '{"ruleset": "mine"}', 422, "ruleset"),
    ("POST", "/v1/forms", '{"populations": ["martians"]}', 422, "populations"),
    ("POST", "/v1/forms", "[]", 422, "body"),
    # checks across fields name the field they judged
    ("POST", "/v1/forms", '{"intensities": [10, 20]}', 422, "repeat_intensity"),
    ("POST", "/v1/forms", '{"identity": "stratified"}', 422, "populations"),
    ("POST", "/v1/forms", '{"populations": ["naw-18-25", "3dfn-8"]}', 422, "identity"),
    ("POST", "/v1/analysis", '{"spec": {"intensities": [10, 20]}, "answers": []}', 422, "spec.repeat_intensity"),
    ("POST", "/v1/analysis", '{"answers": ""}', 422, "spec"),
    ("POST", "/v1/analysis", '{"answer_key": {"format": "facestim.answer-key/1", "set_key": "x", "spec": {}}, '
     '"answers": ""}', 422, "answer_key.set_key"),
    ("POST", "/v1/forms?format=pdf", "{}", 400, "format"),
    ("POST", "/v1/forms?format=psychopy", "{}", 400, "version"),
    ("POST", "/v1/forms?format=jspsych&version=11", "{}", 400, "version"),
    ("POST", "/v1/forms?format=zip&images=gif", "{}", 400, "images"),
    ("POST", "/v1/forms?format=zip", '{"versions": 200, "identity": "version", "size": 2048}', 422, "spec"),
    ("POST", "/v1/forms", '{"versions": 200, "intensities": [5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, '
     '70, 75, 80, 85, 90, 95, 100], "neutral_items": 50, "practice_items": 20}', 422, "spec"),
    ("POST", "/v1/forms", '{"base_url": "' + "x" * 1000 + '"}', 422, "base_url"),
    ("POST", "/v1/analysis", '{"spec": {}, "answers": [], "age_bins": [' + ",".join(map(str, range(1, 40))) + "]}",
     422, "age_bins"),
    ("POST", "/v1/forms?format=json&images=png", "{}", 400, "images"),
    ("POST", "/v1/analysis", '{"spec": {}}', 422, "answers"),
    ("POST", "/v1/analysis", '{"spec": {}, "answers": "a,b\\n1,2"}', 422, "answers"),
    ("POST", "/v1/analysis", '{"spec": {}, "answers": [], "age_bins": [55, 25]}', 422, "age_bins"),
    ("POST", "/v1/analysis", '{"spec": {"versions": -1}, "answers": []}', 422, "spec.versions"),
    ("POST", "/v1/analysis?chart=pie&format=svg", '{"spec": {}, "answers": []}', 400, "chart"),
    ("POST", "/v1/analysis?chart=sex", '{"spec": {}, "answers": []}', 400, "chart"),
    # methods and paths
    ("DELETE", f"{F}", None, 405, "method"),
    ("POST", f"{F}.png", None, 405, "method"),
    ("GET", "/v1/forms", None, 405, "method"),
    ("PUT", "/v1/analysis", "{}", 405, "method"),
]


@pytest.mark.parametrize(("method", "url", "body", "status", "parameter"), BAD,
                         ids=[f"{i:03d}-{b[1][:60]}" for i, b in enumerate(BAD)])
def test_bad_request_is_a_problem(client: TestClient, method: str, url: str, body: str | None, status: int,
                                  parameter: str) -> None:
    r = client.request(method, url, content=body, headers={"Content-Type": "application/json"} if body else {})
    assert r.status_code == status, r.text
    assert r.headers["content-type"] == "application/problem+json"
    problem = r.json()
    assert problem["status"] == status and problem["title"] and problem["type"] and problem["detail"]
    assert problem["instance"] == url.split("?")[0]
    named = {problem["parameter"], *(e["parameter"] for e in problem["errors"])}
    assert parameter in named, problem
    # A value is the one judged, never a Python repr of an object around it.
    assert not any(str(e["value"]).startswith(("{'", "[{")) for e in problem["errors"]), problem
    for error in problem["errors"]:
        assert error["detail"] and (error["allowed"] or error["code"] != "invalid-parameter" or status != 400)


def test_there_are_enough_bad_requests() -> None:
    assert len(BAD) >= 60


def test_body_too_large(client: TestClient, app) -> None:
    limit = app.state.settings.max_body_bytes
    r = client.post("/v1/forms", content=b"{" + b" " * limit + b"}", headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and r.json()["parameter"] == "body"


def test_chunked_body_too_large(client: TestClient, app) -> None:
    limit = app.state.settings.max_body_bytes

    def chunks():
        yield b"{"
        for _ in range(limit // 65536 + 2):
            yield b" " * 65536
        yield b"}"

    r = client.post("/v1/analysis", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and r.headers["content-type"] == "application/problem+json"


def test_unknown_path_is_a_problem(client: TestClient) -> None:
    for path in ("/nope", "/v1/faces.gif", "/v2/faces", "/../../etc/passwd", "/v1/faces/1"):
        r = client.get(path)
        assert r.status_code == 404 and r.headers["content-type"] == "application/problem+json"
        assert r.json()["status"] == 404


def test_405_says_what_is_allowed(client: TestClient) -> None:
    r = client.delete("/v1/faces")
    assert r.status_code == 405 and "GET" in r.headers["allow"] and "GET" in r.json()["allowed"]


def test_problem_values_are_data_not_markup(client: TestClient) -> None:
    r = client.get(f"{F}?emotion=%3Cscript%3Ealert(1)%3C%2Fscript%3E")
    assert r.headers["content-type"] == "application/problem+json"
    assert json.loads(r.text)["value"] == "<script>alert(1)</script>"


def test_no_bad_request_reached_the_500_handler(client: TestClient, app) -> None:
    for method, url, body, _, _ in BAD:
        client.request(method, url, content=body)
    assert app.state.internal_errors == 0


def test_unexpected_errors_become_a_500_problem(monkeypatch: pytest.MonkeyPatch) -> None:
    from app.api.app import create_app
    from app.config import Settings
    from tests.conftest import TEST_SECRET

    app = create_app(Settings(secret=TEST_SECRET))
    monkeypatch.setattr(app.state.service, "face", lambda *a, **k: 1 / 0)
    r = TestClient(app, raise_server_exceptions=False).get("/v1/faces.svg?seed=31337")
    assert r.status_code == 500 and r.headers["content-type"] == "application/problem+json"
    assert r.json()["type"].endswith("internal-error") and "ZeroDivision" not in r.text
    assert app.state.internal_errors == 1


def test_fastapi_validation_errors_are_problems() -> None:
    from app.api.app import create_app
    from app.config import Settings
    from tests.conftest import TEST_SECRET

    app = create_app(Settings(secret=TEST_SECRET))

    @app.get("/probe")
    def probe(n: int) -> dict:
        return {"n": n}

    r = TestClient(app).get("/probe?n=abc")
    assert r.status_code == 422 and r.headers["content-type"] == "application/problem+json"
    assert r.json()["parameter"] == "n" and r.json()["errors"][0]["value"] == "abc"


def test_unsatisfiable_design_is_a_problem(client: TestClient) -> None:
    spec = {"emotions": ["anger"], "intensities": [50, 100], "neutral_items": 0, "repeat_intensity": None}
    r = client.post("/v1/forms", content=json.dumps(spec), headers={"Content-Type": "application/json"})  # two anger items can never be apart
    assert r.status_code == 422 and r.json()["type"].endswith("unsatisfiable-design")
    assert "no_same_emotion_adjacent" in r.json()["detail"]


@pytest.mark.parametrize("seed", range(4))
def test_a_405_lists_its_methods_in_one_order_in_every_process(seed: int) -> None:
    # Starlette joins a route's methods from a set; its order follows the process's string hashing.
    code = ("from fastapi.testclient import TestClient; from app.api.app import create_app; "
            "r = TestClient(create_app()).delete('/v1/faces.svg'); "
            "print(r.headers['allow'] + '|' + r.json()['allowed'])")
    env = {**os.environ, "PYTHONHASHSEED": str(seed), "FACESTIM_DATA_DIR": tempfile.mkdtemp()}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert out.stdout.strip().splitlines()[-1] == "GET, HEAD|GET, HEAD"
