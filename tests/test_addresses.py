"""Stimuli that do not give the answer away: every participant-facing export of the default form set,
opaque URLs that serve exactly the readable face, absolute URLs that work from another origin, and
CSV cells that cannot run."""

from __future__ import annotations

import base64
import csv
import io
import json
import os
import re
import subprocess
import sys
import zipfile

import pytest
from fastapi.testclient import TestClient

from app.addresses import OpaqueAddresses, ReadableAddresses
from app.api.app import create_app
from app.config import Settings
from app.forms import FormSpec, build_form_set, gorilla_csv, psychopy_csv
from app.forms.csv_cells import cell, write_csv
from app.forms.tables import answer_key_csv
from app.grammar.emotions import emotion_catalogue
from app.padding import unpadded
from app.pipeline import image_key
from app.stimuli import Tokens
from tests.conftest import ROOT, TEST_SECRET

HOST = "http://testserver"
OPAQUE_URL = re.compile(rf"{HOST}/v1/stimuli/(?P<token>[A-Za-z0-9_-]+)\.(png|svg)")
OPAQUE_FILE = re.compile(r"images/(png|svg)/[0-9a-f]{24}\.(png|svg)")
INJECTIONS = ("=1+1", "@SUM(1)", "-1+2", "+1", "\t=1", "\r=1", "=HYPERLINK(\"http://x\")")


def answer_words() -> set[str]:
    """Every word that names an emotion: ids, labels, synonyms, and the parameter names."""
    words = {"emotion", "intensity", "seed", "variant", "blend"}
    for e in emotion_catalogue().emotions.values():
        words |= {e.id, e.label, *e.synonyms}
    # "none" is a synonym of neutral, and the SVG keyword of fill="none": a structure word, not an answer.
    return {w.lower() for w in words if len(w) >= 3} - {"none"}


WORDS = answer_words()


def _forms(client: TestClient, query: str, spec: dict | None = None):
    r = client.post(f"/v1/forms?{query}", content=json.dumps(spec or {}), headers={"Content-Type": "application/json"})
    assert r.status_code == 200, r.text
    return r


@pytest.fixture(scope="module")
def key(client: TestClient) -> dict:
    return _forms(client, "format=answer-key").json()


def _assert_says_nothing(text: str, key: dict, where: str) -> None:
    lowered = text.lower()
    # Tokens are random-looking: look for words outside them, and make sure none decodes to text.
    for token in {m.group("token") for m in OPAQUE_URL.finditer(text)}:
        lowered = lowered.replace(token.lower(), "")
        raw = base64.urlsafe_b64decode(token + "=" * (-len(token) % 4))
        assert not any(w.encode() in raw for w in ("emotion", "intensity", "seed")), where
    found = {w for w in WORDS if re.search(rf"(?<![a-z]){re.escape(w)}(?![a-z])", lowered)}
    assert not found, f"{where} names {found}"
    for item in key["items"]:
        # outside the tokens: base64 text may spell a number by chance
        assert str(item["seed"]) not in lowered, f"{where} holds seed {item['seed']}"


def test_the_answer_key_holds_the_answers(key: dict) -> None:
    assert len(key["items"]) == 310 and key["spec"]["versions"] == 10
    for item in key["items"]:
        assert item["emotion"] and item["seed"] is not None and "intensity" in item
        assert OPAQUE_URL.fullmatch(item["stimulus_url"]) and OPAQUE_FILE.fullmatch(item["stimulus_file"])
        assert "emotion=" in item["readable_url"] or item["emotion"] == "neutral"


@pytest.mark.parametrize("query", [
    "format=jspsych", "format=jspsych&version=3",
    *[f"format=psychopy&version={v}" for v in (1, 10)], *[f"format=gorilla&version={v}" for v in (1, 10)]])
def test_participant_exports_say_nothing(client: TestClient, key: dict, query: str) -> None:
    r = _forms(client, query)
    text = r.text
    if "jspsych" in query:  # the answer buttons name every emotion, the same for every item
        doc = r.json()
        for d in [doc, *doc.get("versions", [])]:
            assert d.pop("choices") == ["happiness", "sadness", "surprise", "anger", "disgust", "fear", "neutral"]
        text = json.dumps(doc)
    _assert_says_nothing(text, key, query)
    _assert_says_nothing(" ".join(f"{k}: {v}" for k, v in r.headers.items()), key, f"{query} headers")


def test_the_zip_keeps_participants_files_apart(client: TestClient, key: dict) -> None:
    archive = zipfile.ZipFile(io.BytesIO(_forms(client, "format=zip&images=png,svg", {"versions": 2}).content))
    experiment = [n for n in archive.namelist() if n.startswith("experiment/")]
    assert experiment and all(n.startswith(("experiment/", "researcher/")) or n == "README.txt"
                              for n in archive.namelist())
    for name in experiment:
        _assert_says_nothing(name, key, name)
        data = archive.read(name)
        if name.startswith("experiment/runtime/"):
            continue  # jsPsych's own code, the same in every bundle
        if name.endswith(".html"):  # the page's text is the same for every version; its data are the trials
            config = re.search(r'<script id="facestim-config" type="application/json">(.*?)</script>',
                               data.decode("utf-8"), re.S).group(1)
            doc = json.loads(config)
            doc.pop("choices")
            _assert_says_nothing(json.dumps(doc), key, name)
        elif name.endswith((".json", ".csv", ".svg")):
            text = data.decode("utf-8")
            if name.endswith(".json"):
                doc = json.loads(text)
                doc.pop("choices")
                text = json.dumps(doc)
            _assert_says_nothing(text, key, name)
        else:
            assert data.startswith(b"\x89PNG") and b"tEXt" not in data and b"iTXt" not in data
    researcher = archive.read("researcher/answer_key.csv").decode()
    assert "happiness" in researcher and "intensity" in researcher


def test_opaque_images_and_headers_say_nothing(client: TestClient, key: dict) -> None:
    seen, lengths = set(), set()
    for item in key["items"][:40]:
        url = item["stimulus_url"]
        if url in seen:
            continue
        seen.add(url)
        r = client.get(url)
        assert r.status_code == 200
        _assert_says_nothing(" ".join(f"{k}: {v}" for k, v in r.headers.items()), key, f"{url} headers")
        assert r.headers["etag"].strip('"') != item["image_key"]
        assert unpadded(r.content, "png") == client.get(item["readable_url"]).content  # the face, padded
        lengths.add(len(r.content))
    assert len(seen) > 7 and len(lengths) == 1  # no Content-Length tells one face from another


@pytest.mark.parametrize("intensity", [5, 25, 37, 50, 75, 90])
def test_no_svg_number_is_the_intensity(client: TestClient, intensity: int) -> None:
    """Wrinkles fade in eased, so no stroke width is the intensity (intensity=37 once wrote 0.37)."""
    svg = client.get(f"/v1/faces.svg?emotion=surprise&intensity={intensity}&seed=4").text
    widths = set(re.findall(r'stroke-width="([^"]+)"', svg))
    assert len(widths) > 1
    assert str(intensity) not in widths and f"{intensity / 100:g}" not in widths


def test_every_url_is_absolute_and_answers_across_origins(client: TestClient) -> None:
    doc = _forms(client, "format=jspsych&version=1").json()
    assert doc["preload"] and all(OPAQUE_URL.fullmatch(u) for u in doc["preload"])
    for url in doc["preload"][:10]:
        r = client.get(url, headers={"Origin": "https://experiments.example.org"})
        assert r.status_code == 200 and r.headers["access-control-allow-origin"] == "*"


def test_public_url_and_trusted_proxy_headers() -> None:
    configured = TestClient(create_app(Settings(secret=TEST_SECRET, public_url="https://faces.example.org/lab")))
    doc = _forms(configured, "format=jspsych&version=1").json()
    assert all(u.startswith("https://faces.example.org/lab/v1/stimuli/") for u in doc["preload"])
    forwarded = {"X-Forwarded-Proto": "https", "X-Forwarded-Host": "proxy.example", "Content-Type": "application/json"}
    untrusted = TestClient(create_app(Settings(secret=TEST_SECRET)))
    url = untrusted.post("/v1/forms?format=jspsych&version=1", content="{}", headers=forwarded).json()["preload"][0]
    assert url.startswith("http://testserver/")  # headers a client made up are not believed
    trusted = TestClient(create_app(Settings(secret=TEST_SECRET, trust_proxy=True)))
    url = trusted.post("/v1/forms?format=jspsych&version=1", content="{}", headers=forwarded).json()["preload"][0]
    assert url.startswith("https://proxy.example/v1/stimuli/")


@pytest.mark.parametrize("host", ["evil.example/x", "a b", "<script>", "x" * 300, "evil.example:99999",
                                  "evil.example:0", "evil.example:65536", "[::1]:70000"])
def test_a_host_header_that_is_no_host_is_refused(client: TestClient, host: str) -> None:
    r = client.post("/v1/forms?format=jspsych&version=1", content="{}", headers={"Host": host, "Content-Type": "application/json"})
    assert r.status_code == 400 and r.json()["parameter"] == "host"


@pytest.mark.parametrize("host", ["faces.example:1", "faces.example:65535", "[::1]:8080", "10.0.0.1"])
def test_a_host_with_a_valid_port_is_kept(client: TestClient, host: str) -> None:
    headers = {"Host": host, "Content-Type": "application/json"}
    r = client.post("/v1/forms?format=jspsych&version=1", content="{}", headers=headers)
    assert r.status_code == 200 and r.json()["preload"][0].startswith(f"http://{host}/v1/stimuli/")


def test_readable_exports_keep_todays_urls(client: TestClient) -> None:
    doc = _forms(client, "format=jspsych&version=1&stimuli=readable").json()
    row = doc["timeline_variables"][0]
    assert row["stimulus"].startswith(f"{HOST}/v1/faces.png?emotion=") and row["correct_response"]


@pytest.mark.slow
def test_tokens_survive_a_restart_with_the_same_secret(client: TestClient, key: dict) -> None:
    """A fresh process with the same secret seals the same token and serves the same bytes."""
    item = key["items"][0]
    probe = ("import json, sys, warnings; warnings.filterwarnings('ignore')\n"
             "from fastapi.testclient import TestClient\n"
             "from app.api.app import create_app\nfrom app.config import load_settings\n"
             "c = TestClient(create_app(load_settings()))\n"
             "doc = c.post('/v1/forms?format=answer-key', json={}).json()\n"
             "r = c.get(doc['items'][0]['stimulus_url'])\n"
             "print(json.dumps([doc['items'][0]['stimulus_url'], r.status_code, r.content.hex()]))\n")
    env = {**os.environ, "FACESTIM_SECRET": TEST_SECRET}
    done = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=300, check=True)
    url, status, content = json.loads(done.stdout.strip().splitlines()[-1])
    assert url == item["stimulus_url"] and status == 200
    assert unpadded(bytes.fromhex(content), "png") == client.get(item["readable_url"]).content
    other = subprocess.run([sys.executable, "-c", probe],
                           cwd=ROOT, env={**env, "FACESTIM_SECRET": "another-secret-" + "x" * 32},
                           capture_output=True, text=True, timeout=300, check=True)
    assert json.loads(other.stdout.strip().splitlines()[-1])[0] != url  # another secret, another token


@pytest.mark.parametrize("text", INJECTIONS)
def test_formula_cells_are_neutralised(text: str) -> None:
    assert cell(text).startswith("'") and cell(text)[1:] == re.sub(r"[\t\r]", "", text)
    assert cell(text + "\x00\x07") == cell(text)
    assert cell(-3) == "-3"  # numbers stay numbers


@pytest.mark.parametrize("text", INJECTIONS)
def test_every_csv_export_neutralises_an_injected_url(text: str) -> None:
    """A base URL that validation would refuse, forced in, still comes out inert in every sheet."""
    spec = FormSpec.model_construct(**{**FormSpec(versions=1).model_dump(), "base_url": text})
    form_set = build_form_set(spec, image_key)
    readable = ReadableAddresses("http://h")
    opaque = OpaqueAddresses("http://h", Tokens(TEST_SECRET.encode()))
    sheets = [psychopy_csv(form_set, 1, readable), gorilla_csv(form_set, 1, readable),
              answer_key_csv(form_set, readable), answer_key_csv(form_set, opaque)]
    for sheet in sheets:
        for row in csv.reader(io.StringIO(sheet)):
            for value in row:
                assert not value.startswith(("=", "+", "@", "\t", "\r")) and "\x00" not in value
                assert not (value.startswith("-") and not re.fullmatch(r"-\d+(\.\d+)?", value))


@pytest.mark.parametrize("text", INJECTIONS)
def test_the_base_url_is_validated(client: TestClient, text: str) -> None:
    r = client.post("/v1/forms", content=json.dumps({"base_url": text}), headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and r.json()["parameter"] == "base_url"


def test_analysis_tables_are_neutralised() -> None:
    text = write_csv(("a", "b"), [("=1+1", "@x"), ("-1+2", 3)])
    assert text == "a,b\r\n'=1+1,'@x\r\n'-1+2,3\r\n"
