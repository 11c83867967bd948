"""The framework's share of a request, in-process: the ASGI app called directly, no socket, no client.

Usage: python scripts/bench_asgi.py [--runs 3000] [--rounds 3]

Rows (medians of --runs calls per round; the table gives each row's range over --rounds):

    FastAPI route, bare app        an empty FastAPI app answering one fixed body from an APIRoute
    Starlette route, bare app      the same app answering it from a plain Starlette route
    service /healthz               the service's whole middleware stack and a fixed body
    service cache hit              GET /v1/faces.svg of a face in the cache
    service cold SVG               GET /v1/faces.svg of a new seed (anger at 70%, as bench_service)
    parse + draw only              app.api.face_params.parse_face + app.pipeline.render of a new seed

The first two show what a FastAPI route's machinery costs over a plain route (the service's
routes are plain ones: app.api.plain_routes); cold SVG minus "parse + draw only" is what the
framework and the handler add to a drawing. Over a socket each request costs more again
(uvicorn's parsing, two syscalls): scripts/bench_service.py measures that.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Awaitable, Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import uvloop
from fastapi import FastAPI
from starlette.requests import Request
from starlette.responses import Response

COLD = "emotion=anger&intensity=70&seed={}"
App = Callable[..., Awaitable[None]]


async def _fixed(request: Request) -> Response:
    return Response(b'{"status":"ok"}', media_type="application/json")


def bare_apps() -> tuple[FastAPI, FastAPI]:
    """(an app with the body on an APIRoute, the same on a plain route)."""
    api, plain = FastAPI(), FastAPI()
    api.add_api_route("/healthz", _fixed, methods=["GET"])
    plain.add_route("/healthz", _fixed, methods=["GET"])
    return api, plain


async def call(app: App, path: str, query: bytes = b"") -> int:
    scope = {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": "GET",
             "scheme": "http", "path": path, "raw_path": path.encode(), "query_string": query,
             "root_path": "", "headers": [(b"host", b"127.0.0.1:8000")], "client": ("127.0.0.1", 50000),
             "server": ("127.0.0.1", 8000), "state": {}}
    status = []

    async def receive() -> dict:
        return {"type": "http.request", "body": b"", "more_body": False}

    async def send(message: dict) -> None:
        if message["type"] == "http.response.start":
            status.append(message["status"])

    await app(scope, receive, send)
    return status[0]


async def median_us(app: App, path: str, queries: Callable[[int], bytes], runs: int) -> float:
    times = []
    for i in range(runs):
        query = queries(i)
        t = time.perf_counter_ns()
        status = await call(app, path, query)
        times.append(time.perf_counter_ns() - t)
        if status != 200:
            raise SystemExit(f"{path}?{query.decode()} answered {status}")
    return statistics.median(times) / 1000


def draw_only_us(runs: int, start: int) -> float:
    from app import pipeline
    from app.api.face_params import parse_face

    times = []
    for i in range(runs):
        t = time.perf_counter_ns()
        pipeline.render(parse_face(COLD.format(start + i).encode(), "svg"))
        times.append(time.perf_counter_ns() - t)
    return statistics.median(times) / 1000


async def measure(runs: int, rounds: int) -> dict[str, list[float]]:
    os.environ.setdefault("FACESTIM_DATA_DIR", tempfile.mkdtemp(prefix="facestim-bench-"))
    from app.api.app import create_app

    service = create_app()
    api, plain = bare_apps()
    await call(service, "/v1/faces.svg", b"seed=1")
    rows: dict[str, list[float]] = {}
    for r in range(rounds):
        base = (r + 1) * 10**12
        results = {
            "FastAPI route, bare app": await median_us(api, "/healthz", lambda i: b"", runs),
            "Starlette route, bare app": await median_us(plain, "/healthz", lambda i: b"", runs),
            "service /healthz": await median_us(service, "/healthz", lambda i: b"", runs),
            "service cache hit": await median_us(service, "/v1/faces.svg", lambda i: b"seed=1", runs),
            "service cold SVG": await median_us(service, "/v1/faces.svg",
                                                lambda i, base=base: COLD.format(base + i).encode(), runs),
            "parse + draw only": draw_only_us(runs, base + 10**9),
        }
        for name, us in results.items():
            rows.setdefault(name, []).append(us)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3000)
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    rows = uvloop.run(measure(args.runs, args.rounds))
    print(f"in-process ASGI calls, median us per request over {args.runs} calls, range of {args.rounds} rounds, "
          f"Python {sys.version.split()[0]}")
    print("| request | median us |\n|---|---|")
    for name, values in rows.items():
        print(f"| {name} | {min(values):.0f}-{max(values):.0f} |")


if __name__ == "__main__":
    main()
