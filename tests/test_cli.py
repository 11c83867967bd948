"""The command line: face, forms, analyse, openapi and serve, as a user runs them."""

from __future__ import annotations

import csv
import io
import json
import os
import socket
import subprocess
import sys
import time
import urllib.request
import zipfile
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.__main__ import Progress, main
from tests.conftest import ROOT


def run(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "app", *args], capture_output=True, cwd=ROOT, timeout=300,
                          env={**os.environ, **(env or {})}, check=False)


def test_face_to_a_file_is_the_http_body(tmp_path: Path, client: TestClient) -> None:
    out = tmp_path / "anger.png"
    assert main(["face", "--emotion", "angry", "--intensity", "60", "--seed", "7", "--line-width", "1.5",
                 "-o", str(out)]) == 0
    http = client.get("/v1/faces.png?emotion=anger&intensity=60&seed=7&line_width=1.5").content
    assert out.read_bytes() == http


@pytest.mark.slow
def test_face_to_stdout() -> None:
    done = run("face", "--emotion", "fear", "--format", "svg")
    assert done.returncode == 0 and done.stdout.startswith(b"<svg")


def test_face_manifest_by_extension(tmp_path: Path) -> None:
    out = tmp_path / "m.json"
    assert main(["face", "--blend", "anger:70,disgust:30", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["face_type"] == "anger"


def test_face_errors_name_the_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["face", "--emotion", "joyous", "-o", str(tmp_path / "x.svg")]) == 2
    assert "emotion" in capsys.readouterr().err
    assert main(["face", "--format", "png", "-o", str(tmp_path / "x.svg")]) == 2
    assert "format" in capsys.readouterr().err


@pytest.mark.slow
def test_forms_to_a_zip_with_progress(tmp_path: Path) -> None:
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"versions": 2, "image_format": "svg"}))
    out = tmp_path / "forms.zip"
    done = run("forms", str(spec), "-o", str(out))
    assert done.returncode == 0, done.stderr
    assert b"25/25" in done.stderr and b"100%" in done.stderr  # 24 faces + neutral; repeats share images
    names = zipfile.ZipFile(out).namelist()
    assert "researcher/manifest.json" in names and sum(n.startswith("experiment/images/svg/") for n in names) == 25


def test_forms_to_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "forms"
    assert main(["forms", "-o", str(out)]) == 0  # the study's design
    assert (out / "researcher" / "formset.json").exists()
    assert (out / "experiment" / "jspsych" / "version_10.json").exists()
    assert len(list((out / "experiment" / "images" / "png").iterdir())) == 25
    assert "images" in capsys.readouterr().err


def test_progress_bar() -> None:
    stream = io.StringIO()
    bar = Progress(4, stream=stream, width=8)
    for _ in range(4):
        bar.step()
    bar.close()
    assert stream.getvalue().endswith("\rimages     4/4 [########] 100%\n")


@pytest.mark.slow
def test_analyse(tmp_path: Path, client: TestClient) -> None:
    form_set = client.post("/v1/forms", json={}).json()
    answers = tmp_path / "answers.csv"
    with answers.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["participant", "gender", "age", "form", "trial", "response"])
        for item in form_set["versions"][0]["items"]:
            writer.writerow(["p1", "F", 22, 1, item["position"], item["correct_answer"]])
    out = tmp_path / "analysis.json"
    assert main(["analyse", "--answers", str(answers), "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["counts"]["respondents"] == 1 and doc["set_key"] == form_set["key"]
    tables = tmp_path / "tables"
    assert main(["analyse", "--answers", str(answers), "--format", "csv", "-o", str(tables)]) == 0
    assert (tables / "confusion.csv").exists() and (tables / "rejected_rows.csv").exists()
    done = run("analyse", "--answers", str(answers), "--format", "csv", "--table", "counts")
    assert done.returncode == 0 and done.stdout.startswith(b"measure,value")


def test_openapi_check(tmp_path: Path) -> None:
    assert main(["openapi", "--check", "-o", str(ROOT / "openapi.yaml")]) == 0
    stale = tmp_path / "openapi.yaml"
    stale.write_text("openapi: 3.1.0\n")
    assert main(["openapi", "--check", "-o", str(stale)]) == 1
    assert main(["openapi", "-o", str(stale)]) == 0 and main(["openapi", "--check", "-o", str(stale)]) == 0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_serve_answers_over_http(workers: int) -> None:
    port = free_port()
    env = {**os.environ, "FACESTIM_PORT": str(port), "FACESTIM_HOST": "127.0.0.1", "FACESTIM_LOG_LEVEL": "warning",
           "FACESTIM_WORKERS": str(workers)}
    server = subprocess.Popen([sys.executable, "-m", "app", "serve"], cwd=ROOT, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        base = f"http://127.0.0.1:{port}"
        for _ in range(200):
            try:
                urllib.request.urlopen(f"{base}/healthz", timeout=1)
                break
            except OSError:
                time.sleep(0.05)
        with urllib.request.urlopen(f"{base}/v1/faces.png?emotion=happy&seed=3", timeout=30) as r:
            body, etag = r.read(), r.headers["ETag"]
        assert body.startswith(b"\x89PNG") and etag
        head = urllib.request.Request(f"{base}/v1/faces.png?emotion=happy&seed=3", method="HEAD")
        with urllib.request.urlopen(head, timeout=30) as r:
            assert r.read() == b"" and int(r.headers["Content-Length"]) == len(body)
        again = urllib.request.Request(f"{base}/v1/faces.png?seed=3&emotion=happy", headers={"If-None-Match": etag})
        with pytest.raises(urllib.error.HTTPError) as info:
            urllib.request.urlopen(again, timeout=30)
        assert info.value.code == 304
    finally:
        server.terminate()
        server.wait(timeout=30)


@pytest.mark.parametrize(("argv", "said"), [
    (["face", "--emotion", "anger", "-o", "{tmp}/x.jpg"], "names none; allowed: .svg, .png, .json"),
    (["face", "--emotion", "anger", "-o", "{tmp}/noext"], "no extension names none"),
    (["animate", "--emotion", "happiness", "-o", "{tmp}/x.mp4"], "names none; allowed: .svg, .apng"),
    (["analyse", "--answers", "docs/examples/answers.csv", "--age-bins", "abc"], "--age-bins"),
    (["analyse", "--answers", "docs/examples/answers.csv", "--format", "csv", "--table", "confusoin"], "--table"),
    (["serve", "--port", "70000"], "--port: 70000 is out of range; allowed: 1..65535"),
    (["serve", "--workers", "0"], "--workers: 0 is out of range"),
    (["serve", "--log-level", "loud"], "--log-level"),
])
def test_a_mistaken_command_says_what_is_wrong_and_writes_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                                  argv: list[str], said: str) -> None:
    """A new user's usual mistakes: an unknown output extension (it was written as SVG under that
    name), a typo in a choice, an option out of range (it was a traceback, or silently the default)."""
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusal
        code = exc.code
    assert code == 2 and said in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_short_secret_stops_serve_with_the_message(tmp_path: Path) -> None:
    done = run("serve", "--port", "1", env={"FACESTIM_SECRET": "short", "FACESTIM_DATA_DIR": str(tmp_path)})
    assert done.returncode == 1 and b"Traceback" not in done.stderr
    assert b"FACESTIM_SECRET is 5 bytes long; allowed: at least 32" in done.stderr


def test_an_error_says_what_is_allowed_once(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["face", "--intensity", "150", "-o", str(tmp_path / "x.svg")]) == 2
    assert capsys.readouterr().err.count("allowed") == 1


@pytest.mark.parametrize(("command", "option", "said"), [
    ("face", "--intensity", "a number 0..100 (percent)"),
    ("face", "--crop", "head"),
    ("animate", "--hold", "seconds at the apex"),
    ("animate", "--smoothing", "seconds"),
])
def test_every_option_says_what_it_takes(capsys: pytest.CaptureFixture[str], command: str, option: str,
                                         said: str) -> None:
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps the help
    assert said in text[text.index(option + " "):]
