"""The HTTP service as an ASGI application.

    python -m app serve        (or: uvicorn --factory app.api.app:create_app)

`create_app` wires the settings, the secret, the service's cache and the routes together;
nothing happens at import. The schema served at /openapi.json and /openapi.yaml is
`app.api.openapi.document()`, which openapi.yaml at the repository root copies (a test
keeps the two equal and checks that every route is in it).
"""

from __future__ import annotations

import gc
from pathlib import Path

from fastapi import FastAPI

from app import __version__
from app.api import observe
from app.api.access_log import AccessLog
from app.api.animation_routes import IGNORED_UNITS, add_animation_routes
from app.api.cors import ProblemCORSMiddleware
from app.api.endpoints import Service
from app.api.limits import Limits
from app.api.metrics import Metrics
from app.api.openapi import document
from app.api.operations import add_operation_routes
from app.api.problems import install
from app.api.routes import add_routes
from app.config import Settings
from app.config import settings as env_settings
from app.grammar.frame import frame_of
from app.grammar.identity import identity_of
from app.readiness import check_model
from app.request import FaceRequest
from app.secret import load_secret
from app.stimuli import Tokens
from app.studies import studies_router
from app.web import install as install_web

TELEMETRY_OFF = {"tracing": False, "metrics": False, "logs": False, "operation_spans": False}
IDENTITY_BYTES = 6 * 1024  # an identity and its frame in memory (measured: about 5 kB)


def split_budget(budget: int) -> tuple[int, int]:
    """(identities kept, bytes left for bodies and form sets) of the one memory budget: a
    sixteenth goes to identities and their frames (64 to 4,096 of them), the rest to bodies."""
    identities = max(64, min(4096, budget // 16 // IDENTITY_BYTES))
    return identities, max(0, budget - identities * IDENTITY_BYTES)


def create_app(config: Settings | None = None) -> FastAPI:
    config = config or env_settings()
    check_model()  # a broken data file stops the service here, naming the file and the row
    identities, body_bytes = split_budget(config.cache_bytes)
    identity_of.resize(identities)
    frame_of.resize(identities)
    tokens = Tokens(load_secret(config.secret, Path(config.data_dir)))
    service = Service(body_bytes, tokens, config.max_zip_images, max_export_pixels=config.max_export_pixels,
                      exports_per_worker=config.exports_per_worker, max_form_items=config.max_form_items,
                      max_analysis_cells=config.max_analysis_cells, max_answer_rows=config.max_answer_rows)
    service.cache = observe.ObservedLRU(service.cache.max_bytes)  # notes hits and misses for the log
    metrics = Metrics()
    service.on_render = metrics.rendered
    # /docs is served offline by app.web. FastAPI's own OpenTelemetry instrumentation is off: the
    # service reports through Prometheus (app.api.metrics) and JSON logs (app.api.observe), and
    # the instrumentation's per-request checks took about 5 us of a cached face's 65 (in-process).
    app = FastAPI(title="facestim", version=__version__, docs_url=None, redoc_url=None,
                  openapi_url="/openapi.json", telemetry=TELEMETRY_OFF)
    app.openapi = document  # type: ignore[method-assign]
    # Starlette would answer /v1/faces/ with a redirect whose Location it builds from the Host
    # header, which a client controls; a path that does not exist is a 404 problem instead.
    app.router.redirect_slashes = False
    app.state.service, app.state.settings, app.state.internal_errors = service, config, 0
    app.state.metrics = metrics
    install(app)
    add_routes(app, service, config)
    add_animation_routes(app, service.cache)
    app.include_router(studies_router(config, lambda params: service.stimulus_path(FaceRequest.of(**params)),
                                      service.face_key))
    install_web(app, service)  # pages, offline /docs, the game API
    add_operation_routes(app, metrics)  # /metrics, /version
    app.add_middleware(Limits, max_query_bytes=config.max_query_bytes, max_body_bytes=config.max_body_bytes)
    if config.cors_origins:
        app.add_middleware(ProblemCORSMiddleware, allow_origins=list(config.cors_origins), allow_methods=["GET", "HEAD", "POST"],
                           allow_headers=["Content-Type", "If-None-Match", "X-Request-ID"],
                           expose_headers=["ETag", "Content-Disposition", "Content-Length", "X-Request-ID",
                                           IGNORED_UNITS],
                           max_age=86400)
    observe.install(app, metrics, AccessLog(config.access_log), service.cache)  # outermost: sees every response
    # Everything built so far (the model, its caches, the app) lives as long as the process:
    # keep it out of the collector's way, so that full collections stay short as caches fill.
    gc.collect()
    gc.freeze()
    return app
