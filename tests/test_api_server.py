"""The server process as a client and an operator meet it: deadlines, size bounds, one instance per port,
no orphans, a broken data file that stops the start, readiness, and client aborts that are not errors."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.conftest import ROOT, TEST_SECRET

pytestmark = pytest.mark.slow  # real server processes


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Server:
    process: subprocess.Popen
    port: int
    log: Path

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()


def start(tmp: Path, *, workers: int = 1, port: int | None = None, cwd: Path = ROOT, wait: bool = True,
          **env: str) -> Server:
    port = port or free_port()
    log = tmp / f"server-{port}-{time.monotonic_ns()}.log"
    environ = {**os.environ, "FACESTIM_PORT": str(port), "FACESTIM_HOST": "127.0.0.1", "FACESTIM_SECRET": TEST_SECRET,
               "FACESTIM_WORKERS": str(workers), "FACESTIM_LOG_LEVEL": "info", "FACESTIM_DATA_DIR": str(tmp / "data"),
               "PYTHONPATH": str(cwd), **env}
    with open(log, "wb") as out:
        process = subprocess.Popen([sys.executable, "-m", "app", "serve"], cwd=cwd, env=environ, stdout=out,
                                   stderr=subprocess.STDOUT)
    server = Server(process, port, log)
    if wait:
        for _ in range(600):
            try:
                urllib.request.urlopen(f"{server.url}/readyz", timeout=1)
                return server
            except OSError:
                if process.poll() is not None:
                    raise AssertionError(f"the server exited: {log.read_text()}") from None
                time.sleep(0.1)
        raise AssertionError("the server did not start")
    return server


@pytest.fixture
def server(tmp_path: Path) -> Iterator[Server]:
    s = start(tmp_path, FACESTIM_HEADER_TIMEOUT_S="1", FACESTIM_BODY_TIMEOUT_S="1", FACESTIM_KEEP_ALIVE_S="1")
    yield s
    s.stop()


def raw(port: int, *parts: bytes, pause: float = 0.0, read_timeout: float = 10.0) -> bytes:
    """Send parts (with a pause between them) and read until the server closes the connection."""
    with socket.create_connection(("127.0.0.1", port), timeout=read_timeout) as sock:
        try:
            for part in parts:
                sock.sendall(part)
                time.sleep(pause)
        except (BrokenPipeError, ConnectionResetError):
            pass
        chunks = []
        try:
            while chunk := sock.recv(65536):
                chunks.append(chunk)
        except (ConnectionResetError, TimeoutError):
            pass
    return b"".join(chunks)


def status_and_problem(response: bytes) -> tuple[int, dict]:
    head, _, body = response.partition(b"\r\n\r\n")
    assert b"content-type: application/problem+json" in head.lower(), response[:300]
    return int(head.split()[1]), json.loads(body)


def test_slow_headers_are_a_408(server: Server) -> None:
    start_time = time.monotonic()
    response = raw(server.port, b"GET /healthz HTTP/1.1\r\n", b"Host: x\r\n", b"X-A: 1\r\n", pause=0.7)
    status, problem = status_and_problem(response)
    assert status == 408 and problem["type"].endswith("header-timeout")
    assert time.monotonic() - start_time < 5


def test_a_connection_that_sends_nothing_is_closed(server: Server) -> None:
    start_time = time.monotonic()
    raw(server.port)
    assert time.monotonic() - start_time < 5


def test_a_huge_header_is_a_431(server: Server) -> None:
    response = raw(server.port, b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 200_000 + b"\r\n\r\n")
    status, problem = status_and_problem(response)
    assert status == 431 and problem["type"].endswith("headers-too-large")


@pytest.mark.parametrize("body_bytes", [16_500, 200_000, 1_000_000])
def test_a_body_sent_with_its_headers_is_not_counted_as_headers(server: Server, body_bytes: int) -> None:
    """curl and urllib write a small upload's headers and body at once: only the head counts toward 431."""
    body = b'{"versions":2' + b" " * (body_bytes - 14) + b"}"
    head = (b"POST /v1/forms?format=answer-key HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Connection: close\r\nContent-Length: " + str(len(body)).encode() + b"\r\n\r\n")
    response = raw(server.port, head + body)
    assert response.startswith(b"HTTP/1.1 200 "), response[:400]
    assert json.loads(response.partition(b"\r\n\r\n")[2])["spec"]["versions"] == 2


@pytest.mark.parametrize("pieces", [1, 2, 7, 40])
def test_a_head_over_the_bound_is_a_431_however_it_is_split(server: Server, pieces: int) -> None:
    """The head's end may straddle two reads; a head over the bound is refused in any number of reads."""
    request = b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 17_000 + b"\r\n\r\n"
    cut = [len(request) * k // pieces for k in range(pieces + 1)]
    status, problem = status_and_problem(raw(server.port, *(request[a:b] for a, b in zip(cut, cut[1:])),
                                             pause=0.01))
    assert status == 431 and problem["type"].endswith("headers-too-large")


def test_keep_alive_requests_each_get_the_whole_head_bound(server: Server) -> None:
    """Requests on one connection are bounded one by one: many small heads add up to no 431."""
    one = b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Pad: " + b"p" * 9_000 + b"\r\n\r\n"
    response = raw(server.port, one, one, one + b"", b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
                   pause=0.05)
    assert response.count(b"HTTP/1.1 200 ") == 4, response[:600]


def test_a_body_that_never_arrives_is_a_408(server: Server) -> None:
    head = (b"POST /v1/forms HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
            b"Content-Length: 1000\r\n\r\n{\"versions\":")
    start_time = time.monotonic()
    status, problem = status_and_problem(raw(server.port, head))
    assert status == 408 and problem["type"].endswith("body-timeout")
    assert time.monotonic() - start_time < 5


def test_bad_http_is_a_400_problem(server: Server) -> None:
    status, problem = status_and_problem(raw(server.port, b"NOT HTTP AT ALL\r\n\r\n"))
    assert status == 400 and problem["type"].endswith("invalid-http")


def test_readiness_and_liveness(server: Server) -> None:
    assert json.loads(urllib.request.urlopen(f"{server.url}/readyz").read()) == {"status": "ready"}
    assert json.loads(urllib.request.urlopen(f"{server.url}/healthz").read()) == {"status": "ok"}


def test_an_abandoned_upload_is_a_client_abort_not_an_error(server: Server) -> None:
    with socket.create_connection(("127.0.0.1", server.port)) as sock:
        sock.sendall(b"POST /v1/forms HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                     b"Content-Length: 5000\r\n\r\n{\"versions\": 2")
        time.sleep(0.3)
    time.sleep(1.0)
    log = server.log.read_text()
    assert "Traceback" not in log and "unexpected error" not in log


def test_a_second_instance_on_a_served_port_refuses_to_start(tmp_path: Path) -> None:
    first = start(tmp_path, workers=2)
    try:
        second = start(tmp_path, workers=2, port=first.port, wait=False)
        assert second.process.wait(timeout=120) != 0
        assert "already in use" in second.log.read_text()
    finally:
        first.stop()


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    status = Path(f"/proc/{pid}/status")
    return not (status.exists() and "State:\tZ" in status.read_text())


def test_workers_die_with_their_supervisor(tmp_path: Path) -> None:
    server = start(tmp_path, workers=2)
    workers = []
    for _ in range(100):
        workers = [p for p in _children(server.process.pid)
                   if "resource_tracker" not in Path(f"/proc/{p}/cmdline").read_text(errors="ignore")]
        if len(workers) >= 2:
            break
        time.sleep(0.1)
    assert len(workers) >= 2
    server.process.kill()  # SIGKILL: the supervisor cannot tell anyone
    server.process.wait()
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(_alive(p) for p in workers)
    with pytest.raises(OSError):
        urllib.request.urlopen(f"{server.url}/healthz", timeout=1)


@pytest.mark.parametrize(("file", "damage", "named"), [
    ("norms.csv", "delete", "norms.csv"),
    ("emotions.json", "truncate", "emotions.json"),
    ("landmarks.csv", "bad-row", "landmarks.csv"),
])
def test_a_broken_data_file_stops_the_start(tmp_path: Path, file: str, damage: str, named: str) -> None:
    copy = tmp_path / "project"
    shutil.copytree(ROOT / "app", copy / "app", ignore=shutil.ignore_patterns("__pycache__", "vendor"))
    path = copy / "app" / "grammar" / "data" / file
    if damage == "delete":
        path.unlink()
    elif damage == "truncate":
        path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])
    else:
        path.write_text(path.read_text(encoding="utf-8") + "zz,sideways,1,2\n", encoding="utf-8")
    server = start(tmp_path, cwd=copy, wait=False)
    assert server.process.wait(timeout=120) == 1
    log = server.log.read_text()
    assert named in log and "Traceback" not in log
