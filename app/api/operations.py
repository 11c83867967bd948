"""The operator's routes: /metrics (Prometheus text format) and /version.

Both answer `Cache-Control: no-store`: behind a caching proxy each instance must speak for
itself (a rolling upgrade runs two versions at once, and a cached scrape is no scrape).
/version is what a researcher cites with a stimulus set and an operator checks after a
deploy: the package, the model (rule sets, the hash of every data file), the libraries
whose output shapes the bytes, and the model key that every face key includes, so two
instances that answer the same model key answer the same bytes.
"""

from __future__ import annotations

from functools import cache
from importlib import metadata
from typing import Any

from fastapi import FastAPI, Request
from starlette.responses import Response

from app.api.metrics import CONTENT_TYPE, Metrics
from app.api.plain_routes import route
from app.api.problems import Issue, bad_request
from app.api.responses import JSON, NO_STORE
from app.manifest import deterministic_json
from app.versions import model_document

SERVING = ("fastapi", "starlette", "uvicorn", "prometheus-client")  # shape the exchange, not the bytes


@cache
def version_document() -> dict[str, Any]:
    return {**model_document(), "serving": {name: metadata.version(name) for name in SERVING}}


_STR = {"type": "string"}
_VERSIONS = {"type": "object", "additionalProperties": _STR}
VERSION_SCHEMA: dict[str, Any] = {
    "type": "object", "required": ["package", "model_key", "model", "libraries", "serving"],
    "properties": {
        "package": _STR,
        "model_key": {"type": "string", "pattern": "^[0-9a-f]{64}$",
                      "description": "hash of the model and library versions; part of every face key"},
        "model": {"type": "object", "required": ["package", "rulesets", "default_ruleset", "data_sha256"],
                  "properties": {"package": _STR, "rulesets": _VERSIONS, "default_ruleset": _STR,
                                 "data_sha256": _STR}},
        "libraries": {**_VERSIONS, "description": "the libraries whose output shapes the bytes"},
        "serving": {**_VERSIONS, "description": "the libraries that serve the requests"},
    },
}


def operation_paths() -> dict[str, Any]:
    """The OpenAPI paths of /metrics and /version."""
    no_store = {"Cache-Control": {"$ref": "#/components/headers/CacheControl"}}
    problem = {"400": {"$ref": "#/components/responses/Problem400"}}
    return {
        "/metrics": {"get": {
            "operationId": "metrics", "summary": "Prometheus metrics", "tags": ["meta"],
            "description": "Requests by route template and status, latency histograms, the body cache, renders "
                           "by format and exports in flight, in Prometheus' text format 0.0.4. With several "
                           "workers, the sum over all of them, whichever answers.",
            "responses": {"200": {"description": "The metrics", "headers": no_store,
                                  "content": {"text/plain": {"schema": _STR}}}, **problem}}},
        "/version": {"get": {
            "operationId": "version", "summary": "The package, model and library versions", "tags": ["meta"],
            "responses": {"200": {"description": "The versions", "headers": no_store,
                                  "content": {"application/json": {"schema": {
                                      "$ref": "#/components/schemas/Version"}}}}, **problem}}},
    }


def _no_query(request: Request) -> None:
    raw = request.scope["query_string"]
    if raw:
        raise bad_request([Issue("query", f"{request.url.path} takes no query parameters",
                                 raw.decode("latin-1")[:80], "no parameters", code="unknown-parameter")])


def add_operation_routes(app: FastAPI, metrics: Metrics) -> None:
    version_body = deterministic_json(version_document())

    @route(app, "/metrics")
    async def metrics_route(request: Request) -> Response:
        _no_query(request)
        return Response(metrics.exposition(), media_type=CONTENT_TYPE, headers={"Cache-Control": NO_STORE})

    @route(app, "/version")
    async def version_route(request: Request) -> Response:
        _no_query(request)
        return Response(version_body, media_type=JSON, headers={"Cache-Control": NO_STORE})
