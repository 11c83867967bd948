"""The service's routes as plain Starlette routes: faces, stimuli, documents, animations,
operations, pages and the game (app.api, app.web).

Their handlers take the request alone and parse it themselves (app.api.*_params): none uses
FastAPI's dependency injection, body models or response validation, which the service
documents by hand (app.api.openapi). (The studies API, app.studies, keeps FastAPI's routes:
its handlers take the study's id as a parameter, and they serve people at a form's pace, not
load.) A FastAPI route still runs that machinery on
every request - solving an empty set of dependencies inside an exit stack: in a bare app a
fixed body costs 60-64 us from a FastAPI route and 26-28 us from a plain one (`python
scripts/bench_asgi.py`), and the service's /healthz went from about 110 to 65 us.
A Starlette route calls the handler directly; the app's middleware, exception handlers
(problems), HEAD for GET and 405 with Allow are the same for both kinds.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable, Sequence

from fastapi import FastAPI, Request
from starlette.responses import Response
from starlette.routing import Route

Handler = Callable[[Request], Awaitable[Response]]
GET = ("GET", "HEAD")


def add_route(app: FastAPI, path: str, handler: Handler, methods: Sequence[str] = GET) -> None:
    """`handler` at `path` for `methods` (a path's parameters are in request.path_params)."""

    async def endpoint(request: Request) -> Response:
        # FastAPI's router names the matched route on the scope for its own routes only; the
        # metrics and the access log read the template from there (app.api.observe).
        request.scope["route"] = registered
        return await handler(request)

    app.add_route(path, endpoint, methods=list(methods), include_in_schema=False)
    registered = app.router.routes[-1]
    assert isinstance(registered, Route) and registered.path == path


def route(app: FastAPI, path: str, methods: Sequence[str] = GET) -> Callable[[Handler], Handler]:
    """`add_route` as a decorator."""
    def register(handler: Handler) -> Handler:
        add_route(app, path, handler, methods)
        return handler

    return register
