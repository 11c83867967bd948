"""The service's own web pages: home, playground, game and API docs, with their assets.

Every byte a page needs is in the package (app/web/static, and app/web/vendor for the
libraries copied from npm by scripts/vendor_web.py), so the pages work on a machine with no
network and load nothing from another host. The Content-Security-Policy says so to the
browser too: a page that tried to fetch from elsewhere would be stopped and the attempt
logged, which the browser tests look for.

Pages and assets are answered `no-cache`: a browser keeps them but asks again (and gets a
304 while the file is unchanged), so a new version of the service is seen on the next load.
"""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

from fastapi import FastAPI, Request
from starlette.responses import Response
from starlette.staticfiles import StaticFiles
from starlette.types import Scope

from app.api.plain_routes import add_route

HERE = Path(__file__).resolve().parent
STATIC = HERE / "static"
VENDOR = HERE / "vendor"
PAGES = {"/": "index.html", "/play": "play.html", "/game": "game.html", "/docs": "docs.html"}
REVALIDATE = "no-cache"
# 'unsafe-inline' for styles only: Swagger UI and jsPsych set style attributes from script.
CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; "
       "connect-src 'self'; font-src 'self' data:; object-src 'none'; base-uri 'self'; form-action 'self'; "
       "frame-ancestors 'self'")
PAGE_HEADERS = {"Cache-Control": REVALIDATE, "Content-Security-Policy": CSP, "Referrer-Policy": "no-referrer"}


class Assets(StaticFiles):
    """StaticFiles whose answers are kept by browsers but revalidated on each use."""

    def file_response(self, full_path: str | os.PathLike[str], stat_result: os.stat_result, scope: Scope,
                      status_code: int = 200) -> Response:
        response = super().file_response(full_path, stat_result, scope, status_code)
        response.headers["Cache-Control"] = REVALIDATE
        return response


@cache
def page_bytes(name: str) -> bytes:
    return (STATIC / name).read_bytes()


def _page_handler(name: str):
    async def page(request: Request) -> Response:
        # A page's own query string is its state (the playground's controls), read by its script.
        return Response(page_bytes(name), media_type="text/html; charset=utf-8", headers=PAGE_HEADERS)

    return page


def add_pages(app: FastAPI) -> None:
    for path, name in PAGES.items():
        add_route(app, path, _page_handler(name))
    app.mount("/static", Assets(directory=STATIC), name="static")
    app.mount("/vendor", Assets(directory=VENDOR), name="vendor")
