"""The animation routes: parse once, compose once, answer with the key as ETag.

    GET  /v1/animations   an expression's onset-apex-offset, or a transition through neutral,
                          of a face given by the /v1/faces parameters
    POST /v1/animations   a face driven by the action-unit series in the body (CSV or JSON)

GET answers are immutable and kept in the service's byte cache with the faces (one memory
budget), and a matching If-None-Match is answered 304 before anything is drawn. POST
answers carry their key as ETag but are not stored (like the other POST exports); a matching
If-None-Match on a POST is a 412, as RFC 9110 says of methods other than GET and HEAD. A render,
and the reading of a posted series, runs in a worker thread, at most RENDER_SLOTS at once,
and a render stops between faces when the client disconnects. Binary answers of a series list the units the model ignored in
`Facestim-Ignored-Units`; the frame list (format=json) holds them with the rest of the
series' report. Domain errors are answered as problems by `app.api.problems`.
"""

from __future__ import annotations

import threading

import anyio
import anyio.to_thread
from fastapi import FastAPI, Request
from starlette.responses import Response

from app.api.animation_params import parse_animation, parse_series_animation
from app.api.cache import Body, ByteLRU
from app.api.plain_routes import route
from app.api.responses import IMMUTABLE, NO_STORE, not_modified, not_modified_response, precondition_failed, send
from app.motion.compose import Animation, Cancelled, compose
from app.motion.request import AnimationRequest, SeriesMotion

PATH = "/v1/animations"
IGNORED_UNITS = "Facestim-Ignored-Units"  # a series' units the model does not draw
RENDER_SLOTS = 1  # animations are tens of faces each: one at a time leaves room for faces
DISCONNECT_POLL_SECONDS = 0.1
JSON_TYPES = ("application/json",)
CSV_TYPES = ("text/csv", "text/plain", "application/csv")
CLIENT_CLOSED = 499  # nginx's status for a request whose client left before the answer


class Animator:
    """Composes animations in worker threads, a few at a time, abandoning those nobody waits for."""

    def __init__(self, slots: int = RENDER_SLOTS) -> None:
        self.slots = slots
        self._limiter: anyio.CapacityLimiter | None = None

    def _slots(self) -> anyio.CapacityLimiter:
        if self._limiter is None:  # created in the event loop that uses it
            self._limiter = anyio.CapacityLimiter(self.slots)
        return self._limiter

    async def parse(self, raw: bytes, body: bytes, json_body: bool | None) -> AnimationRequest:
        """The series animation in `body`, read in a slot of the renders: reading a large table
        costs as much memory and time as drawing."""
        return await anyio.to_thread.run_sync(parse_series_animation, raw, body, json_body, limiter=self._slots())

    async def render(self, request: Request, animation: AnimationRequest) -> Animation | None:
        """The composed animation, or None when the client left while it was drawn."""
        limiter = self._slots()
        gone = threading.Event()
        result: list[Animation] = []
        failed: list[Exception] = []

        async def draw() -> None:
            try:
                result.append(await anyio.to_thread.run_sync(compose, animation, gone.is_set, limiter=limiter))
            except Cancelled:
                pass
            except Exception as exc:  # raised below, as itself, not inside the task group's ExceptionGroup
                failed.append(exc)
            finally:
                group.cancel_scope.cancel()

        async def watch() -> None:
            while not await request.is_disconnected():
                await anyio.sleep(DISCONNECT_POLL_SECONDS)
            gone.set()

        async with anyio.create_task_group() as group:
            group.start_soon(draw)
            group.start_soon(watch)
        if failed:
            raise failed[0]
        return result[0] if result else None


def _body_kind(request: Request) -> bool | None:
    """True for a JSON body, False for CSV, None when the Content-Type does not say."""
    content_type = request.headers.get("content-type", "").split(";")[0].strip().lower()
    return True if content_type in JSON_TYPES else False if content_type in CSV_TYPES else None


def add_animation_routes(app: FastAPI, cache: ByteLRU) -> None:
    animator = Animator()

    async def animation(request: Request) -> Response:
        query = parse_animation(request.scope["query_string"])
        etag = f'"{query.key}"'
        if not_modified(request, etag):
            return not_modified_response(etag, IMMUTABLE)
        body = cache.get(query.key)
        if body is None:
            drawn = await animator.render(request, query)
            if drawn is None:
                return Response(status_code=CLIENT_CLOSED)
            body = Body(drawn.content, drawn.media_type, drawn.key)
            cache.put(body)
        return send(request, body, IMMUTABLE)

    async def series_animation(request: Request) -> Response:
        payload = await request.body()
        query = await animator.parse(request.scope["query_string"], payload, _body_kind(request))
        etag = f'"{query.key}"'
        if not_modified(request, etag):
            raise precondition_failed(etag)
        drawn = await animator.render(request, query)
        if drawn is None:
            return Response(status_code=CLIENT_CLOSED)
        headers = {"ETag": etag, "Cache-Control": NO_STORE}
        assert isinstance(query.motion, SeriesMotion)
        ignored = query.motion.series.report["ignored_units"]
        if ignored and query.format != "json":
            headers[IGNORED_UNITS] = ",".join(ignored)
        return Response(drawn.content, media_type=drawn.media_type, headers=headers)

    # One route for both methods, so that a 405 names all of them in Allow.
    @route(app, PATH, ("GET", "HEAD", "POST"))
    async def animations(request: Request) -> Response:
        return await (series_animation(request) if request.method == "POST" else animation(request))
