"""The routes: each parses its input once, calls one function, and sets the headers.

Every GET route also answers HEAD. Domain errors raised below are answered as problems by
`app.api.problems`; nothing here catches them.
"""

from __future__ import annotations

from collections.abc import Callable

import anyio
import anyio.to_thread
from fastapi import FastAPI, Request
from starlette.concurrency import run_in_threadpool
from starlette.responses import Response, StreamingResponse

from app.api.cache import Body, alias_of
from app.api.endpoints import Service, Stream, document, health
from app.api.face_params import parse_face, parse_transition
from app.api.form_params import analysis_query, analysis_request, form_spec, forms_query
from app.api.openapi import yaml_text
from app.api.plain_routes import Handler, add_route, route
from app.api.problems import Issue, Problem, bad_request, problem_response
from app.api.public_url import public_root
from app.api.responses import (
    DOCUMENT,
    IMMUTABLE,
    JSON,
    NO_STORE,
    STIMULUS,
    YAML,
    not_modified,
    not_modified_response,
    send,
    send_document,
)
from app.config import Settings
from app.model_docs import DOCUMENTS
from app.readiness import ModelNotReady, check_model
from app.stimuli import InvalidToken

POST = ("POST",)
FACE_SUFFIXES = (None, "svg", "png", "json")


def _no_query(request: Request) -> None:
    if request.scope["query_string"]:
        raise bad_request([Issue("query", f"{request.url.path} takes no query parameters",
                                 request.scope["query_string"].decode("latin-1")[:80], "no parameters",
                                 code="unknown-parameter")])


class RenderSlots:
    """At most `n` cold renders at once per process, in worker threads.

    Rendering holds the GIL most of the time: more threads than this add switching, not
    throughput, and would let a burst of cold requests delay the cache hits behind them.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        self._limiter: anyio.CapacityLimiter | None = None

    async def run(self, fn: Callable[..., Body], *args: object) -> Body:
        if self._limiter is None:  # created in the event loop that uses it
            self._limiter = anyio.CapacityLimiter(self.n)
        return await anyio.to_thread.run_sync(fn, *args, limiter=self._limiter)


def _face_handler(service: Service, suffix: str | None, cache_control: str, slots: RenderSlots) -> Handler:
    prefix = suffix or ""

    async def faces(request: Request) -> Response:
        raw = request.scope["query_string"]
        alias = alias_of(prefix, raw)
        body = service.cached(alias)
        if body is None:
            face = parse_face(raw, suffix)
            etag = f'"{face.key}"'
            if not_modified(request, etag):
                return not_modified_response(etag, cache_control)
            # An SVG or a manifest takes a fraction of a millisecond: drawing it here costs less
            # than the hop to a thread. A PNG takes milliseconds, mostly without the GIL: a thread.
            body = service.face(face, alias) if face.format != "png" else await slots.run(service.face, face, alias)
        return send(request, body, cache_control)

    return faces


def _document_handler(name: str) -> Handler:
    async def document_route(request: Request) -> Response:
        _no_query(request)
        return send_document(request, document(name), DOCUMENT)

    return document_route


def _download(result: Body | Stream) -> Response:
    if isinstance(result, Stream):
        return StreamingResponse(result.chunks, media_type=result.media_type,
                                 headers={"Content-Disposition": f'attachment; filename="{result.filename}"',
                                          "Cache-Control": NO_STORE})
    return Response(result.content, media_type=result.media_type, headers={"Cache-Control": NO_STORE})


def add_routes(app: FastAPI, service: Service, config: Settings) -> None:
    unversioned = f"public, max-age={config.unversioned_max_age}"
    slots = RenderSlots(config.render_threads)
    for versioned in (True, False):
        for suffix in FACE_SUFFIXES:
            path = f"{'/v1' if versioned else ''}/faces{'.' + suffix if suffix else ''}"
            handler = _face_handler(service, suffix, IMMUTABLE if versioned else unversioned, slots)
            add_route(app, path, handler)
    for name in DOCUMENTS:
        add_route(app, f"/v1/{name}", _document_handler(name))

    @route(app, "/v1/stimuli/{name}")
    async def stimuli(request: Request) -> Response:
        _no_query(request)
        token, dot, suffix = request.path_params["name"].rpartition(".")
        if not dot:  # said without the name: it is a token, which a problem never echoes
            raise InvalidToken("the stimulus URL has no suffix; stimuli are <token>.png or <token>.svg")
        return send(request, await slots.run(service.stimulus, token, suffix), STIMULUS)

    @route(app, "/v1/transitions")
    async def transitions(request: Request) -> Response:
        return send(request, service.transition(parse_transition(request.scope["query_string"])), IMMUTABLE)

    @route(app, "/healthz")
    async def healthz(request: Request) -> Response:
        """Alive: the process answers."""
        return Response(health().content, media_type=JSON, headers={"Cache-Control": NO_STORE})

    @route(app, "/readyz")
    async def readyz(request: Request) -> Response:
        """Ready: every data file loaded and checked, and a face drawn in every format."""
        try:
            check_model()
        except ModelNotReady as exc:
            return problem_response(Problem(503, "not-ready", "Not ready", detail=str(exc)), request.url.path)
        return Response(b'{"status":"ready"}', media_type=JSON, headers={"Cache-Control": NO_STORE})

    @route(app, "/openapi.yaml")
    async def openapi_yaml(request: Request) -> Response:
        _no_query(request)
        return Response(yaml_text(), media_type=YAML, headers={"Cache-Control": DOCUMENT})

    @route(app, "/v1/forms", POST)
    async def forms(request: Request) -> Response:
        query = forms_query(request.scope["query_string"])
        spec = form_spec(await request.body())
        root = public_root(request, config.public_url, config.trust_proxy)
        return _download(await run_in_threadpool(service.forms, spec, query, root))

    @route(app, "/v1/analysis", POST)
    async def analysis(request: Request) -> Response:
        query = analysis_query(request.scope["query_string"])
        body = analysis_request(await request.body())
        return _download(await run_in_threadpool(service.analysis, body, query))
