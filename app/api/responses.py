"""Conditional responses: strong ETags, If-None-Match -> 304, and cache lifetimes.

An ETag is the body's key in quotes. If-None-Match uses the weak comparison (RFC 9110
section 13.1.2), so `W/"k"` from an intermediary matches `"k"`; `*` matches anything.
A header sent as several field lines is their comma-joined list (RFC 9110 section 5.3).
A 304 carries the ETag and Cache-Control a 200 would have, and no body; a POST that
matches is a 412 instead (`precondition_failed`).
"""

from __future__ import annotations

from starlette.requests import Request
from starlette.responses import Response

from app.api.cache import Body
from app.api.problems import Problem
from app.api.encoding import VARY, accepts_gzip, gzipped

IMMUTABLE = "public, max-age=31536000, immutable"
# Opaque stimuli are padded to one length (app.padding): a proxy that compressed them would undo it.
STIMULUS = IMMUTABLE + ", no-transform"
DOCUMENT = "public, max-age=3600"  # the model's documents: revalidated hourly (their ETag changes with the model)
NO_STORE = "no-store"

JSON = "application/json"
CSV = "text/csv; charset=utf-8"
SVG = "image/svg+xml"
PNG = "image/png"
YAML = "application/yaml"
ZIP = "application/zip"
MEDIA_TYPES = {"svg": SVG, "png": PNG, "json": JSON}  # a face's format -> its media type


def etag_matches(header: str, etag: str) -> bool:
    if header == etag:
        return True
    for tag in header.split(","):
        tag = tag.strip()
        if tag == "*" or tag.removeprefix("W/") == etag:
            return True
    return False


def not_modified(request: Request, etag: str) -> bool:
    lines = request.headers.getlist("if-none-match")
    return bool(lines) and etag_matches(", ".join(lines), etag)


def precondition_failed(etag: str) -> Problem:
    """A matching If-None-Match on a method other than GET or HEAD: RFC 9110 section 13.1.2 says
    the server "MUST respond with ... the 412 (Precondition Failed) status code for all other
    request methods" (a 304 is for GET and HEAD only)."""
    return Problem(412, "precondition-failed", "Precondition Failed",
                   detail=f"If-None-Match matches {etag}, the ETag of this request's answer; the body was not made",
                   headers={"ETag": etag})


def not_modified_response(etag: str, cache_control: str) -> Response:
    return Response(status_code=304, headers={"ETag": etag, "Cache-Control": cache_control})


def send(request: Request, body: Body, cache_control: str) -> Response:
    """The body, or a 304 when the client already holds it."""
    if not_modified(request, body.etag):
        return not_modified_response(body.etag, cache_control)
    return Response(body.content, media_type=body.media_type,
                    headers={"ETag": body.etag, "Cache-Control": cache_control})


def send_document(request: Request, body: Body, cache_control: str) -> Response:
    """A model document, gzip-coded when the client accepts it (see app.api.encoding)."""
    coded = accepts_gzip(request.headers.get("accept-encoding"))
    chosen = gzipped(body) if coded else body
    headers = {"ETag": chosen.etag, "Cache-Control": cache_control, "Vary": VARY}
    if not_modified(request, chosen.etag):
        return Response(status_code=304, headers=headers)
    if coded:
        headers["Content-Encoding"] = "gzip"
    return Response(chosen.content, media_type=chosen.media_type, headers=headers)
