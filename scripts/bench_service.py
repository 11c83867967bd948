"""HTTP benchmark of the service on loopback: requests/s and latency per kind of request.

    python scripts/bench_service.py [--duration 5] [--runs 3] [--connections 32] [--workers 1,2]
                                    [--client auto|wrk|python] [--no-dicebear] [--baseline DIR]

For each worker count it starts `python -m app serve` on 127.0.0.1 (access log off), then
measures, one after the other:

    ceiling   GET /healthz: a fixed 15-byte body, the framework's own cost per request
    hit       a PNG face already in the cache
    304       the same face with If-None-Match: its ETag
    cold svg  SVG faces never asked before (a new seed per request: every one a miss)
    cold png  PNG faces never asked before

and prints one Markdown table, each rate also as a ratio to the ceiling of the same worker
count and, for two workers, to one. The load generator is wrk when installed (a Lua script
gives every request of the cold runs its own seed), else a Python asyncio + httpx client,
which is slower than the service and so measures itself more than the server; the table
says which was used.

Each run also measures a cold SVG one at a time, in a second table against a peer measured
in the same run: DiceBear 9 avataaars in Node (`createAvatar(avataaars, {seed}).toString()`,
a new seed each time; installed with npm into a scratch folder outside the repository, see
scripts/bench_latency.py), facestim's own pipeline in-process (`app.pipeline.render` of a
FaceRequest, a new seed each time), and GET /v1/faces.svg over one connection to one worker.
With --runs N the whole sequence runs N times and two last tables give each value's range.

--baseline DIR names a checkout of an earlier version (`git worktree add DIR <commit>`, with
its own `.venv` if its dependencies differ): each run then also starts that version and this one
side by side, one worker each, and measures their ceiling, cold SVG and cold PNG rows in
alternating slices (this, baseline, baseline, this, ...: --slices per version, each half
--duration long), so that the ratios this version / baseline come from the same minutes, not
from numbers taken on another day, nor minutes apart on a machine whose speed drifts.

Traffic goes to the loopback address only. Every measurement lasts --duration seconds (plus
a discarded second of warm-up per row), so a run takes about 20 x duration + 40 s (with
--baseline, 3 x --slices x duration + 20 s more).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from dataclasses import dataclass
from pathlib import Path

from bench_latency import DEFAULT_SCRATCH, Latency, dicebear_latency, facestim_latency

ROOT = Path(__file__).resolve().parent.parent
HIT = "/v1/faces.png?emotion=happiness&intensity=50&seed=1"
SCENARIOS = ("ceiling", "hit", "304", "cold svg", "cold png")
SERIAL = "cold svg, 1 connection"  # the latency of one face over HTTP, for the per-image table

WRK_SCRIPT = """
local counter = 0
local path = os.getenv("BENCH_PATH")
local cold = os.getenv("BENCH_COLD")
local etag = os.getenv("BENCH_ETAG")
local threads = {}
function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end
function init(args)
  if etag ~= nil and etag ~= "" then wrk.headers["If-None-Match"] = etag end
end
function request()
  if cold ~= nil and cold ~= "" then
    counter = counter + 1
    return wrk.format("GET", cold .. (id * 100000000 + counter + tonumber(os.getenv("BENCH_BASE"))))
  end
  return wrk.format("GET", path)
end
function done(summary, latency, requests)
  local errors = summary.errors.connect + summary.errors.read + summary.errors.write
    + summary.errors.status + summary.errors.timeout
  io.write(string.format('{"requests": %d, "seconds": %f, "p50": %f, "p99": %f, "errors": %d}\\n',
    summary.requests, summary.duration / 1e6, latency:percentile(50) / 1e3, latency:percentile(99) / 1e3,
    errors))
end
"""


@dataclass
class Result:
    scenario: str
    workers: int
    rate: float
    p50_ms: float
    p99_ms: float
    errors: int


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def python_of(root: Path) -> str:
    """The checkout's own interpreter when it has a virtual environment, else this one."""
    own = root / ".venv" / "bin" / "python"
    return str(own) if own != ROOT / ".venv" / "bin" / "python" and own.exists() else sys.executable


def start(workers: int, port: int, root: Path = ROOT) -> subprocess.Popen:
    env = {**os.environ, "FACESTIM_HOST": "127.0.0.1", "FACESTIM_PORT": str(port),
           "FACESTIM_WORKERS": str(workers), "FACESTIM_LOG_LEVEL": "warning"}
    server = subprocess.Popen([python_of(root), "-m", "app", "serve"], cwd=root, env=env)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/healthz", timeout=1)
            return server
        except OSError:
            time.sleep(0.1)
    server.kill()
    raise RuntimeError("the service did not start within 60 s")


def warm(base: str, workers: int) -> str:
    """Fill every worker's cache with the hit face; return its ETag."""
    etag = ""
    for _ in range(20 * workers):
        with urllib.request.urlopen(base + HIT, timeout=30) as r:
            etag = r.headers["ETag"]
    for i in range(50 * workers):  # first renders compile caches in each worker
        urllib.request.urlopen(f"{base}/v1/faces.png?seed={10**12 + i}", timeout=30).read()
    return etag


def run_wrk(base: str, script: Path, env: dict[str, str], seconds: float, connections: int) -> dict:
    # One wrk thread: it can drive far more than the service serves, and leaves the cores to it.
    cmd = ["wrk", "-t1", f"-c{connections}", f"-d{max(1, round(seconds))}s", "--timeout", "10s", "-s", str(script), base]
    done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, **env},
                          timeout=seconds + 60, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


async def _python_load(base: str, path: str | None, cold: str | None, etag: str, seconds: float,
                       connections: int, seed_base: int) -> dict:
    import httpx

    latencies: list[float] = []
    errors = 0
    counter = 0
    headers = {"If-None-Match": etag} if etag else {}
    limits = httpx.Limits(max_connections=connections, max_keepalive_connections=connections)
    async with httpx.AsyncClient(base_url=base, limits=limits, timeout=10) as client:
        stop = time.perf_counter() + seconds

        async def worker() -> None:
            nonlocal errors, counter
            while time.perf_counter() < stop:
                counter += 1
                url = f"{cold}{seed_base + counter}" if cold else path
                t0 = time.perf_counter()
                r = await client.get(url, headers=headers)
                latencies.append(time.perf_counter() - t0)
                errors += r.status_code >= 400

        t0 = time.perf_counter()
        await asyncio.gather(*(worker() for _ in range(connections)))
        elapsed = time.perf_counter() - t0
    q = statistics.quantiles(latencies, n=100)
    return {"requests": len(latencies), "seconds": elapsed, "p50": q[49] * 1e3, "p99": q[98] * 1e3,
            "errors": errors}


def measure(client: str, base: str, script: Path | None, scenario: str, etag: str, seconds: float,
            connections: int, seed_base: int) -> dict:
    path = {"ceiling": "/healthz", "hit": HIT, "304": HIT}.get(scenario)
    cold = {"cold svg": "/v1/faces.svg?emotion=anger&intensity=70&seed=",
            "cold png": "/v1/faces.png?emotion=anger&intensity=70&seed="}.get(scenario)
    tag = etag if scenario == "304" else ""
    if client == "wrk":
        env = {"BENCH_PATH": path or "", "BENCH_COLD": cold or "", "BENCH_ETAG": tag, "BENCH_BASE": str(seed_base)}
        return run_wrk(base, script, env, seconds, connections)  # type: ignore[arg-type]
    return asyncio.run(_python_load(base, path, cold, tag, seconds, connections, seed_base))


def bench(workers: int, client: str, seconds: float, connections: int, script: Path | None,
          run: int = 0) -> list[Result]:
    port = free_port()
    server = start(workers, port)
    base = f"http://127.0.0.1:{port}"
    try:
        etag = warm(base, workers)
        out = []
        for n, scenario in enumerate(SCENARIOS):
            # A discarded second first, so that no row pays for the one before it; cold rows
            # warm up on seeds of their own.
            seeds = (run * 100 + workers * 10 + n) * 10**10
            measure(client, base, script, scenario, etag, 1, connections, seed_base=seeds + 5 * 10**9)
            stats = measure(client, base, script, scenario, etag, seconds, connections, seed_base=seeds)
            out.append(Result(scenario, workers, stats["requests"] / stats["seconds"], stats["p50"], stats["p99"],
                              stats["errors"]))
        if workers == 1:
            stats = measure(client, base, script, "cold svg", etag, seconds, 1, seed_base=(run * 100 + 99) * 10**10)
            out.append(Result(SERIAL, 1, stats["requests"] / stats["seconds"], stats["p50"], stats["p99"],
                              stats["errors"]))
        return out
    finally:
        server.terminate()
        server.wait(timeout=30)


def table(results: list[Result], client: str, seconds: float, connections: int) -> str:
    ceiling = {r.workers: r.rate for r in results if r.scenario == "ceiling"}
    one = {r.scenario: r.rate for r in results if r.workers == 1}
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    lines = [(f"load generator: {client}; {connections} connections, {seconds:g} s per row, loopback, "
              f"{os.cpu_count()} CPUs shared by server and load generator; load average now {load}"),
             "",
             "| request | workers | req/s | p50 ms | p99 ms | / ceiling | / 1 worker | errors |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in results:
        if r.scenario == SERIAL:
            continue
        scale = f"{r.rate / one[r.scenario]:.2f}x" if r.workers != 1 and r.scenario in one else ""
        lines.append(f"| {r.scenario} | {r.workers} | {r.rate:,.0f} | {r.p50_ms:.2f} | {r.p99_ms:.2f} | "
                     f"{r.rate / ceiling[r.workers]:.0%} | {scale} | {r.errors} |")
    return "\n".join(lines)


def latency_rows(peer: Latency | None, ours: Latency, http: Result | None) -> list[tuple[str, float, float, float]]:
    """(label, p50 us, mean us, p99 us) of the per-image table."""
    rows = [(r.label, r.p50_us, r.mean_us, r.p99_us) for r in (peer, ours) if r is not None]
    if http is not None:
        rows.append(("facestim GET /v1/faces.svg over HTTP, 1 connection, 1 worker", http.p50_ms * 1000,
                     1e6 / http.rate, http.p99_ms * 1000))
    return rows


def latency_table(rows: list[tuple[str, float, float, float]], has_peer: bool) -> str:
    lines = ["| cold SVG, one at a time, new seed each | p50 us | mean us | p99 us | p50 / DiceBear |",
             "|---|---:|---:|---:|---:|"]
    for label, p50, mean, p99 in rows:
        ratio = f"{p50 / rows[0][1]:.1f}x" if has_peer else ""
        lines.append(f"| {label} | {p50:,.0f} | {mean:,.0f} | {p99:,.0f} | {ratio} |")
    return "\n".join(lines)


def _span(values: list[float], fmt: str = "{:,.0f}", suffix: str = "") -> str:
    low, high = min(values), max(values)
    a, b = fmt.format(low), fmt.format(high)
    return f"{a}{suffix}" if a == b else f"{a}-{b}{suffix}"


def range_tables(runs: list[tuple[list[Result], list[tuple[str, float, float, float]]]], has_peer: bool) -> str:
    lines = [f"ranges over {len(runs)} runs", "",
             "| request | 1 worker, req/s | share of the ceiling | 2 workers, req/s | 2 workers / 1 |",
             "|---|---:|---:|---:|---:|"]
    for scenario in SCENARIOS:
        one, two, share, scale = [], [], [], []
        for results, _ in runs:
            rate = {(r.scenario, r.workers): r.rate for r in results}
            if (scenario, 1) in rate:
                one.append(rate[scenario, 1])
                share.append(rate[scenario, 1] / rate["ceiling", 1])
            if (scenario, 2) in rate:
                two.append(rate[scenario, 2])
            if (scenario, 1) in rate and (scenario, 2) in rate:
                scale.append(rate[scenario, 2] / rate[scenario, 1])
        lines.append(f"| {scenario} | {_span(one) if one else ''} | {_span([100 * x for x in share], suffix='%') if share else ''} "
                     f"| {_span(two) if two else ''} | {_span(scale, '{:.2f}', 'x') if scale else ''} |")
    lines += ["", "| cold SVG, one at a time, new seed each | p50 us | mean us | p99 us | p50 / DiceBear |",
              "|---|---:|---:|---:|---:|"]
    for i, (label, *_rest) in enumerate(runs[0][1]):
        col = [[rows[i][k] for _, rows in runs] for k in (1, 2, 3)]
        ratio = _span([rows[i][1] / rows[0][1] for _, rows in runs], "{:.1f}", "x") if has_peer else ""
        lines.append(f"| {label} | {_span(col[0])} | {_span(col[1])} | {_span(col[2])} | {ratio} |")
    return "\n".join(lines)


BASELINE_SCENARIOS = ("ceiling", "cold svg", "cold png")


def _slices_rate(client: str, base: str, script: Path | None, scenario: str, seconds: float,
                 connections: int, seed_base: int) -> tuple[int, float]:
    stats = measure(client, base, script, scenario, "", seconds, connections, seed_base)
    if stats["errors"]:
        raise RuntimeError(f"{scenario} at {base}: {stats['errors']} errors")
    return stats["requests"], stats["seconds"]


def paired(client: str, seconds: float, slices: int, connections: int, script: Path | None, run: int,
           baseline: Path) -> tuple[list[Result], list[Result]]:
    """(this version, the baseline): one worker each, both running, each request kind measured in
    alternating slices (A B B A A B ...), each version's rate its requests over its seconds."""
    ports = free_port(), free_port()
    servers = [start(1, ports[0])]
    try:
        servers.append(start(1, ports[1], baseline))
        bases = [f"http://127.0.0.1:{port}" for port in ports]
        for base in bases:
            warm(base, 1)
        half = max(1.0, seconds / 2)
        out: tuple[list[Result], list[Result]] = ([], [])
        for n, scenario in enumerate(BASELINE_SCENARIOS):
            seeds = (run * 100 + 50 + n) * 10**10
            for side, base in enumerate(bases):  # a discarded second each, on seeds of its own
                measure(client, base, script, scenario, "", 1, connections, seeds + (5 + side) * 10**9)
            totals = [[0, 0.0], [0, 0.0]]
            for k in range(2 * slices):
                side = (k + 1) // 2 % 2  # 0 1 1 0 0 1 1 0 ...
                done, took = _slices_rate(client, bases[side], script, scenario, half, connections,
                                          seeds + k * 10**8)
                totals[side][0] += done
                totals[side][1] += took
            for side in (0, 1):
                out[side].append(Result(scenario, 1, totals[side][0] / totals[side][1], 0.0, 0.0, 0))
        return out
    finally:
        for server in servers:
            server.terminate()
            server.wait(timeout=30)


def baseline_table(ours: list[Result], theirs: list[Result]) -> str:
    lines = ["| request, 1 worker | this version, req/s | baseline, req/s | this / baseline |",
             "|---|---:|---:|---:|"]
    for a, b in zip(ours, theirs):
        lines.append(f"| {a.scenario} | {a.rate:,.0f} | {b.rate:,.0f} | {a.rate / b.rate:.2f}x |")
    return "\n".join(lines)


def baseline_ranges(pairs: list[tuple[list[Result], list[Result]]]) -> str:
    lines = [f"against the baseline, ranges over {len(pairs)} runs", "",
             "| request, 1 worker | this version, req/s | baseline, req/s | this / baseline |",
             "|---|---:|---:|---:|"]
    for scenario in BASELINE_SCENARIOS:
        ours = [next(r.rate for r in o if r.scenario == scenario) for o, _ in pairs]
        theirs = [next(r.rate for r in t if r.scenario == scenario) for _, t in pairs]
        lines.append(f"| {scenario} | {_span(ours)} | {_span(theirs)} | "
                     f"{_span([a / b for a, b in zip(ours, theirs)], '{:.2f}', 'x')} |")
    return "\n".join(lines)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--duration", type=float, default=5.0, help="seconds per measurement")
    p.add_argument("--runs", type=int, default=1, help="repeat everything; print each value's range at the end")
    p.add_argument("--connections", type=int, default=32)
    p.add_argument("--workers", default="1,2", help="worker counts to run, e.g. 1,2")
    p.add_argument("--client", choices=("auto", "wrk", "python"), default="auto")
    p.add_argument("--no-dicebear", action="store_true", help="skip the DiceBear baseline (no node/npm)")
    p.add_argument("--scratch", type=Path, default=DEFAULT_SCRATCH, help="where npm installs DiceBear")
    p.add_argument("--baseline", type=Path, default=None,
                   help="a checkout of an earlier version to measure with 1 worker in the same runs")
    p.add_argument("--slices", type=int, default=4,
                   help="with --baseline: alternating slices per version and request (each half --duration)")
    args = p.parse_args()
    if args.baseline is not None and not (args.baseline / "app" / "__main__.py").exists():
        p.error(f"--baseline {args.baseline}: not a checkout of this project (no app/__main__.py)")
    if args.slices < 1:
        p.error("--slices must be at least 1")
    client = args.client if args.client != "auto" else ("wrk" if shutil.which("wrk") else "python")
    runs = []
    pairs: list[tuple[list[Result], list[Result]]] = []
    with tempfile.TemporaryDirectory() as tmp:
        script = Path(tmp) / "bench.lua"
        script.write_text(WRK_SCRIPT)
        for run in range(args.runs):
            peer = None if args.no_dicebear else dicebear_latency(args.duration, args.scratch)
            ours = facestim_latency(args.duration, first_seed=(run + 5) * 10**11)
            results = []
            for workers in (int(w) for w in args.workers.split(",")):
                results += bench(workers, client, args.duration, args.connections, script, run)
            serial = next((r for r in results if r.scenario == SERIAL), None)
            rows = latency_rows(peer, ours, serial)
            runs.append((results, rows))
            print(f"## run {run + 1} of {args.runs}\n")
            print(table(results, client, args.duration, args.connections))
            print()
            print(latency_table(rows, peer is not None))
            print(flush=True)
            if args.baseline is not None:
                pair = paired(client, args.duration, args.slices, args.connections, script, run,
                              args.baseline.resolve())
                pairs.append(pair)
                print(f"baseline {args.baseline}, {args.slices} alternating slices per version\n")
                print(baseline_table(*pair))
                print(flush=True)
    if args.runs > 1:
        print(range_tables(runs, not args.no_dicebear))
        if pairs:
            print()
            print(baseline_ranges(pairs))
    return 0


if __name__ == "__main__":
    sys.exit(main())
