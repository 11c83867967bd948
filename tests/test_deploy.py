"""deploy/: nginx as a caching reverse proxy in front of two real service instances, and the compose file.

The nginx test writes deploy/nginx/facestim.conf into a temporary folder with only its
addresses and paths replaced, starts Debian's nginx on loopback in front of two
`python -m app serve` processes that share one secret, and checks what a deployment relies
on: cache HITs, 304s, revalidation with the service's ETag, opaque stimulus URLs that open on
either instance, export URLs that point at the proxy, and an instance killed mid-burst costing
no failed request. Without nginx it is skipped, unless FACESTIM_CI is set (.ci/run installs it).
"""

from __future__ import annotations

import http.client
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml
from prometheus_client.parser import text_string_to_metric_families

from tests.conftest import IN_CI, ROOT, TEST_SECRET

DEPLOY = ROOT / "deploy"
RECIPE = DEPLOY / "nginx" / "facestim.conf"
COMPOSE = DEPLOY / "docker-compose.yml"
INSTANCES = ("facestim-a", "facestim-b")
RECIPE_PORT = 8000  # the instances' port in the recipe (and in the compose file)
PROXY_PORT = 8080


def nginx_binary() -> str:
    found = shutil.which("nginx") or next((p for p in ("/usr/sbin/nginx",) if Path(p).exists()), None)
    if found is None:
        message = "nginx is not installed (apt-get install nginx); the deploy recipe cannot be run"
        if IN_CI:
            pytest.fail(message)
        pytest.skip(message)
    return found


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _replace_once(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"the recipe must hold {old!r} exactly once"
    return text.replace(old, new)


def write_config(folder: Path, proxy_port: int, instance_ports: dict[str, int]) -> Path:
    """The recipe with loopback addresses and the temporary folder's paths, inside a minimal nginx.conf."""
    recipe = RECIPE.read_text(encoding="utf-8")
    for name, port in instance_ports.items():
        recipe = _replace_once(recipe, f"server {name}:{RECIPE_PORT} ", f"server 127.0.0.1:{port} ")
    recipe = _replace_once(recipe, f"listen {PROXY_PORT};", f"listen 127.0.0.1:{proxy_port};")
    recipe = _replace_once(recipe, "/var/cache/nginx/facestim", str(folder / "cache"))
    recipe = _replace_once(recipe, "/var/log/nginx/facestim.access.log", str(folder / "access.log"))
    (folder / "facestim.conf").write_text(recipe, encoding="utf-8")
    temp = "\n".join(f"    {kind}_temp_path {folder / kind};" for kind in ("client_body", "proxy", "fastcgi",
                                                                              "uwsgi", "scgi"))
    # Running as root, nginx's workers would switch to an unprivileged user that cannot
    # enter the test's private folder.
    user = "user root;\n" if os.geteuid() == 0 else ""
    main = (f"{user}worker_processes 2;\npid {folder / 'nginx.pid'};\nerror_log {folder / 'error.log'} warn;\n"
            f"events {{ worker_connections 512; }}\n"
            f"http {{\n    default_type application/octet-stream;\n    access_log off;\n{temp}\n"
            f"    include {folder / 'facestim.conf'};\n}}\n")
    (folder / "nginx.conf").write_text(main, encoding="utf-8")
    return folder / "nginx.conf"


def wait_until_up(url: str, process: subprocess.Popen, what: str, seconds: float = 90) -> None:
    deadline = time.monotonic() + seconds
    while True:
        try:
            urllib.request.urlopen(url, timeout=2).read()
            return
        except OSError:
            if process.poll() is not None:
                raise AssertionError(f"{what} exited with {process.returncode}: "
                                     f"{process.stderr.read() if process.stderr else ''}") from None
            assert time.monotonic() < deadline, f"{what} did not answer {url} within {seconds} s"
            time.sleep(0.1)


@dataclass
class Stack:
    folder: Path
    proxy_port: int
    instance_ports: dict[str, int]
    processes: dict[str, subprocess.Popen] = field(default_factory=dict)

    @property
    def proxy(self) -> str:
        return f"http://127.0.0.1:{self.proxy_port}"

    def instance(self, name: str) -> str:
        return f"http://127.0.0.1:{self.instance_ports[name]}"

    def start(self) -> None:
        for name, port in self.instance_ports.items():
            env = {**os.environ, "FACESTIM_HOST": "127.0.0.1", "FACESTIM_PORT": str(port), "FACESTIM_WORKERS": "1",
                   "FACESTIM_SECRET": TEST_SECRET, "FACESTIM_PUBLIC_URL": self.proxy, "FACESTIM_TRUST_PROXY": "1",
                   "FACESTIM_UNVERSIONED_MAX_AGE": "1", "FACESTIM_LOG_LEVEL": "warning",
                   "FACESTIM_DATA_DIR": str(self.folder / name)}
            env["FACESTIM_DATABASE_URL"] = f"sqlite:///{self.folder / 'studies.db'}"  # one store for both
            env.pop("PROMETHEUS_MULTIPROC_DIR", None)  # each instance counts for itself
            self.processes[name] = subprocess.Popen([sys.executable, "-m", "app", "serve"], cwd=ROOT, env=env,
                                                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        conf = write_config(self.folder, self.proxy_port, self.instance_ports)
        for kind in ("cache", "client_body", "proxy", "fastcgi", "uwsgi", "scgi"):
            (self.folder / kind).mkdir()
        self.processes["nginx"] = subprocess.Popen(
            [nginx_binary(), "-p", str(self.folder), "-c", str(conf), "-e", str(self.folder / "error.log"),
             "-g", "daemon off;"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for name in self.instance_ports:
            wait_until_up(self.instance(name) + "/healthz", self.processes[name], name)
        wait_until_up(self.proxy + "/healthz", self.processes["nginx"], "nginx")

    def stop(self) -> None:
        for process in self.processes.values():
            if process.poll() is None:
                process.terminate()
        for process in self.processes.values():
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()


def _stack(tmp_path_factory) -> Stack:
    nginx_binary()
    folder = tmp_path_factory.mktemp("deploy")
    return Stack(folder, free_port(), {name: free_port() for name in INSTANCES})


def _running(tmp_path_factory):
    s = _stack(tmp_path_factory)
    try:
        s.start()
        yield s
    finally:
        s.stop()


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    yield from _running(tmp_path_factory)


def get(url: str, headers: dict[str, str] | None = None) -> tuple[int, dict[str, str], bytes]:
    request = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=30) as r:
            return r.status, {k.lower(): v for k, v in r.headers.items()}, r.read()
    except urllib.error.HTTPError as e:
        return e.code, {k.lower(): v for k, v in e.headers.items()}, e.read()


def requests_counted(base: str, route: str, status: str | None = None) -> float:
    _, _, text = get(base + "/metrics")
    return sum(s.value for family in text_string_to_metric_families(text.decode())
               for s in family.samples
               if s.name == "facestim_http_requests_total" and s.labels["route"] == route
               and (status is None or s.labels["status"] == status))


# -- the recipe as written ---------------------------------------------------------------


def test_the_recipe_is_valid_nginx(tmp_path: Path) -> None:
    conf = write_config(tmp_path, free_port(), {name: free_port() for name in INSTANCES})
    done = subprocess.run([nginx_binary(), "-t", "-p", str(tmp_path), "-c", str(conf), "-e",
                           str(tmp_path / "error.log")], check=False, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


PURE_POSTS = {"/v1/forms", "/v1/analysis", "/v1/animations", "/v1/game/rounds", "/v1/game/answers"}


def _retried_posts(recipe: str) -> list[re.Pattern]:
    """The location patterns whose POSTs nginx may send to a second instance."""
    out = []
    for match in re.finditer(r"location (=|~) (\S+) \{([^}]*)\}", recipe):
        if "non_idempotent" in match.group(3):
            out.append(re.compile(re.escape(match.group(2)) + "$" if match.group(1) == "=" else match.group(2)))
    return out


def test_only_posts_that_store_nothing_are_retried(app) -> None:
    recipe = RECIPE.read_text(encoding="utf-8")
    outside = recipe[recipe.index("server {"):]
    outside = re.sub(r"location [^{]*\{[^}]*\}", "", outside)
    assert "non_idempotent" not in outside, "a retried POST must be named by its own location"
    patterns = _retried_posts(recipe)
    posts = {r.path for r in app.routes if "POST" in (getattr(r, "methods", None) or ())}
    posts |= {"/v1/studies", "/v1/studies/abc/sessions", "/v1/studies/abc/session/answers",
              "/v1/studies/abc/session/demographics"}  # the studies' router, which stores what it gets
    retried = {p for p in posts if any(pattern.match(p) for pattern in patterns)}
    assert retried == PURE_POSTS


# -- the recipe running ------------------------------------------------------------------


@pytest.mark.slow
def test_the_second_request_is_a_cache_hit_with_its_own_request_id(stack: Stack) -> None:
    url = stack.proxy + "/v1/faces.png?emotion=surprise&intensity=80&seed=9101"
    first = get(url, {"X-Request-ID": "first-1"})
    second = get(url, {"X-Request-ID": "second-2"})
    assert (first[0], first[1]["x-cache-status"]) == (200, "MISS")
    assert (second[0], second[1]["x-cache-status"]) == (200, "HIT")
    assert second[2] == first[2] and second[1]["etag"] == first[1]["etag"]
    assert (first[1]["x-request-id"], second[1]["x-request-id"]) == ("first-1", "second-2")
    assert re.fullmatch(r"[0-9a-f]{32}", get(url)[1]["x-request-id"])  # nginx's own id when none is given


@pytest.mark.slow
@pytest.mark.parametrize("cached_first", [True, False])
def test_if_none_match_gets_a_304(stack: Stack, cached_first: bool) -> None:
    path = f"/v1/faces.svg?emotion=disgust&seed={9200 + cached_first}"
    _, headers, _ = get(stack.instance("facestim-b") + path)  # the ETag, asked of an instance directly
    if cached_first:
        assert get(stack.proxy + path)[0] == 200
    status, proxied, body = get(stack.proxy + path, {"If-None-Match": headers["etag"]})
    assert (status, body) == (304, b"") and proxied["etag"] == headers["etag"]
    assert proxied["cache-control"] == "public, max-age=31536000, immutable"


@pytest.mark.slow
def test_an_expired_entry_is_revalidated_with_the_services_etag(stack: Stack) -> None:
    """/faces lives 1 s here (FACESTIM_UNVERSIONED_MAX_AGE=1): then nginx asks with If-None-Match."""
    url = stack.proxy + "/faces.svg?emotion=happiness&seed=9301"
    def answered(status: str) -> float:
        return sum(requests_counted(stack.instance(n), "/faces.svg", status) for n in INSTANCES)

    before = answered("200"), answered("304")
    first = get(url)
    assert first[1]["x-cache-status"] == "MISS"
    time.sleep(2.5)  # nginx counts whole seconds: an entry of max-age=1 is fresh until the second after next
    again = get(url)
    assert again[1]["x-cache-status"] == "REVALIDATED" and again[2] == first[2]
    # The instances sent the face once; nginx's conditional request was answered 304.
    assert answered("200") == before[0] + 1 and answered("304") == before[1] + 1


@pytest.mark.slow
def test_opaque_stimuli_open_on_either_instance_and_exports_point_at_the_proxy(stack: Stack) -> None:
    request = urllib.request.Request(stack.proxy + "/v1/forms?format=answer-key", data=b'{"versions": 1}',
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as r:
        text = r.read().decode()
        assert r.headers["X-Cache-Status"] is None  # a POST never goes through the cache
    urls = sorted(set(re.findall(r'"(https?://[^"]+/v1/stimuli/[^"]+)"', text)))
    assert urls and all(u.startswith(stack.proxy + "/v1/stimuli/") for u in urls)  # FACESTIM_PUBLIC_URL
    path = urls[0][len(stack.proxy):]
    answers = [get(stack.instance(name) + path) for name in INSTANCES] + [get(stack.proxy + path)]
    assert [a[0] for a in answers] == [200, 200, 200]
    assert len({a[2] for a in answers}) == 1 and len({a[1]["etag"] for a in answers}) == 1


@pytest.mark.slow
def test_opaque_svg_stimuli_keep_their_one_length_through_the_proxy(stack: Stack) -> None:
    """The proxy compresses SVG faces, but not opaque stimuli: compressed, their padding would be undone
    and their lengths would tell the emotions apart again."""
    request = urllib.request.Request(stack.proxy + "/v1/forms?format=answer-key",
                                     data=b'{"versions": 1, "image_format": "svg"}',
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as r:
        items = json.loads(r.read())["items"]
    gzip = {"Accept-Encoding": "gzip"}
    opaque = [get(stack.proxy + item["stimulus_url"][len(stack.proxy):], gzip) for item in items]
    assert all(code == 200 and "content-encoding" not in headers for code, headers, _ in opaque)
    assert len({len(body) for _, _, body in opaque}) == 1 and len({item["emotion"] for item in items}) == 7
    code, headers, _ = get(stack.proxy + items[0]["readable_url"], gzip)  # a path
    assert code == 200 and headers.get("content-encoding") == "gzip"  # the readable face is compressed


@pytest.mark.slow
def test_a_study_made_through_the_proxy_is_known_to_every_instance(stack: Stack) -> None:
    """Studies are the one thing the instances keep: in one database they all share."""
    request = urllib.request.Request(stack.proxy + "/v1/studies", data=b'{"title": "Scale-out"}',
                                     headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(request, timeout=60) as r:
        assert r.status == 201
        study = json.loads(r.read())
    answers = [get(stack.instance(name) + f"/v1/studies/{study['id']}") for name in INSTANCES]
    assert [a[0] for a in answers] == [200, 200]
    assert {json.loads(a[2])["title"] for a in answers} == {"Scale-out"}
    assert all(a[1]["cache-control"] == "no-store" for a in answers)


@pytest.mark.slow
@pytest.mark.parametrize(("path", "status", "problem"), [
    ("/metrics", 403, False),  # scraped from each instance, not through the proxy
    ("/v1/faces.svg?seed=" + "1" * 3000, 414, True),  # the service's own limit, as a problem
    ("/v1/faces.svg?seed=" + "1" * 9000, 414, False),  # far beyond: nginx refuses it alone
    ("/v1/faces.svg?sead=1", 400, True),
])
def test_limits_and_problems_pass_through_and_are_not_cached(stack: Stack, path: str, status: int,
                                                            problem: bool) -> None:
    for _ in range(2):
        code, headers, _ = get(stack.proxy + path)
        assert code == status
        assert (headers.get("content-type") == "application/problem+json") == problem
        assert headers.get("x-cache-status") in (None, "MISS", "BYPASS")


@pytest.fixture
def fresh_stack(tmp_path_factory):
    """A stack of its own, for a test that kills one of its instances."""
    yield from _running(tmp_path_factory)


@pytest.mark.slow
def test_killing_an_instance_costs_no_request(fresh_stack: Stack) -> None:
    stack, total, kill_after, threads = fresh_stack, 240, 80, 4
    results: list[int] = []
    lock = threading.Lock()
    killed = threading.Event()
    before_kill: dict[str, float] = {}

    def burst(offset: int) -> None:
        connection = http.client.HTTPConnection("127.0.0.1", stack.proxy_port, timeout=30)
        for n in range(offset, total, threads):
            try:
                connection.request("GET", f"/v1/faces.svg?emotion=anger&intensity=60&seed={700000 + n}")
                response = connection.getresponse()
                response.read()
                status = response.status
            except OSError:
                status = 0
                connection = http.client.HTTPConnection("127.0.0.1", stack.proxy_port, timeout=30)
            with lock:
                results.append(status)
                if len(results) == kill_after and not killed.is_set():
                    before_kill.update({n: requests_counted(stack.instance(n), "/v1/faces.svg") for n in INSTANCES})
                    stack.processes["facestim-a"].send_signal(signal.SIGKILL)
                    killed.set()
        connection.close()

    workers = [threading.Thread(target=burst, args=(i,)) for i in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(timeout=300)
    assert killed.is_set() and stack.processes["facestim-a"].wait(timeout=10) == -signal.SIGKILL
    assert len(results) == total and set(results) == {200}, {s: results.count(s) for s in set(results)}
    assert before_kill["facestim-a"] > 0 and before_kill["facestim-b"] > 0  # both served before the kill
    after = requests_counted(stack.instance("facestim-b"), "/v1/faces.svg")
    assert after >= total - before_kill["facestim-a"] - 1  # the survivor answered everything else


# -- the compose file --------------------------------------------------------------------


@pytest.fixture(scope="module")
def compose() -> dict:
    return yaml.safe_load(COMPOSE.read_text(encoding="utf-8"))


def _env(service: dict) -> dict[str, str]:
    env = service.get("environment", {})
    return dict(e.split("=", 1) for e in env) if isinstance(env, list) else {k: str(v) for k, v in env.items()}


def _env_file(path: Path) -> dict[str, str]:
    lines = [line.strip() for line in path.read_text(encoding="utf-8").splitlines()]
    return dict(line.split("=", 1) for line in lines if line and not line.startswith("#"))


def test_compose_runs_nginx_in_front_of_two_instances_of_the_project_image(compose: dict) -> None:
    assert set(compose["services"]) == {"nginx", "db", *INSTANCES}
    recipe = RECIPE.read_text(encoding="utf-8")
    upstreams = re.findall(r"^\s*server (\S+):(\d+) ", recipe, re.MULTILINE)
    assert sorted(upstreams) == sorted((name, str(RECIPE_PORT)) for name in INSTANCES)
    for name in INSTANCES:
        service = compose["services"][name]
        context = (DEPLOY / service["build"]["context"]).resolve()
        assert context == ROOT and (context / service["build"].get("dockerfile", "Dockerfile")).exists()
        assert "ports" not in service, "instances are reached through the proxy only"
        assert str(RECIPE_PORT) in [str(p) for p in service.get("expose", [])]
        env = _env(service)
        assert env["FACESTIM_PORT"] == str(RECIPE_PORT) and env["FACESTIM_HOST"] == "0.0.0.0"
        assert env["FACESTIM_TRUST_PROXY"] in ("1", "true")
        assert service["env_file"] == compose["services"][INSTANCES[0]]["env_file"]  # one secret for all
        health = service["healthcheck"]
        assert "/readyz" in " ".join(health["test"])  # ready (a face drawn), not just alive
        assert health["interval"] and health["retries"] >= 1


def test_compose_proxy_publishes_its_port_and_waits_for_healthy_instances(compose: dict) -> None:
    nginx = compose["services"]["nginx"]
    context = (DEPLOY / nginx["build"]["context"]).resolve()
    dockerfile = (context / nginx["build"].get("dockerfile", "Dockerfile")).read_text(encoding="utf-8")
    assert "apt-get install" in dockerfile and " nginx" in dockerfile and "debian:" in dockerfile
    assert "facestim.conf /etc/nginx/conf.d/facestim.conf" in dockerfile
    assert nginx["ports"] == [f"{PROXY_PORT}:{PROXY_PORT}"] and f"listen {PROXY_PORT};" in RECIPE.read_text()
    assert {name: dep["condition"] for name, dep in nginx["depends_on"].items()} == dict.fromkeys(
        INSTANCES, "service_healthy")
    assert f"127.0.0.1:{PROXY_PORT}/healthz" in " ".join(nginx["healthcheck"]["test"])


def test_compose_env_file_shares_a_secret_and_the_proxys_address(compose: dict) -> None:
    (env_file,) = {f if isinstance(f, str) else f["path"] for n in INSTANCES
                   for f in compose["services"][n]["env_file"]}
    example = _env_file(DEPLOY / (env_file + ".example"))
    assert set(example) >= {"FACESTIM_SECRET", "FACESTIM_PUBLIC_URL", "FACESTIM_DATABASE_URL"}
    assert example["FACESTIM_PUBLIC_URL"].endswith(f":{PROXY_PORT}")
    # Studies live in one PostgreSQL that every instance reaches (SQLite would be one per instance).
    database = example["FACESTIM_DATABASE_URL"]
    assert database.startswith("postgresql://") and "@db:5432/" in database
    db = compose["services"]["db"]
    assert example["POSTGRES_PASSWORD"] in database and db["env_file"] == compose["services"][INSTANCES[0]]["env_file"]
    assert "pg_isready" in " ".join(db["healthcheck"]["test"]) and "ports" not in db
    for name in INSTANCES:
        assert compose["services"][name]["depends_on"] == {"db": {"condition": "service_healthy"}}
    ignored = (ROOT / ".gitignore").read_text(encoding="utf-8").split()
    assert f"deploy/{env_file}" in ignored, "the real env file holds the secret: never commit it"


def test_the_image_holds_no_deployment_secret() -> None:
    ignored = (ROOT / ".dockerignore").read_text(encoding="utf-8").split()
    assert "deploy" in ignored and "data" in ignored  # the env file and a generated secret stay out
