"""Content coding for the model's documents: gzip when the client accepts it.

The documents are large and static (/v1/populations is about 1 MB of JSON, every profile's
norms with their sources; the playground reads it on every load), and JSON compresses about
twentyfold, so each is compressed once per process and served to any client whose
Accept-Encoding allows gzip (RFC 9110 section 12.5.3). Faces are not: PNG is compressed
already, and an SVG is cheaper to send than to compress per request.

The two codings of one document are two representations, so the gzip one has its own strong
ETag (the key with `-gzip` appended) and both answer `Vary: Accept-Encoding`, so that a shared
cache keeps them apart. The compression is deterministic (no name, mtime 0, fixed level), so
the same document gives the same bytes in every process of one deployment.
"""

from __future__ import annotations

import gzip
from functools import cache

from app.api.cache import Body

GZIP_LEVEL = 9  # once per document and process: the smallest body is worth the few milliseconds
VARY = "Accept-Encoding"


def _quality(params: list[str]) -> float:
    for param in params:
        name, _, value = param.strip().partition("=")
        if name.strip().lower() == "q":
            try:
                return float(value)
            except ValueError:
                return 0.0  # a malformed weight is no acceptance
    return 1.0


def accepts_gzip(header: str | None) -> bool:
    """Whether an Accept-Encoding value allows gzip: named (or `x-gzip`, or `*`) with q > 0."""
    if not header:
        return False
    named: float | None = None
    wildcard: float | None = None
    for item in header.split(","):
        coding, *params = item.split(";")
        coding = coding.strip().lower()
        if coding in ("gzip", "x-gzip"):
            named = max(named or 0.0, _quality(params))
        elif coding == "*":
            wildcard = _quality(params)
    if named is not None:
        return named > 0
    return wildcard is not None and wildcard > 0


@cache
def gzipped(body: Body) -> Body:
    """The document gzip-coded, under its own key: computed once per document and process."""
    return Body(gzip.compress(body.content, compresslevel=GZIP_LEVEL, mtime=0), body.media_type,
                f"{body.key}-gzip")
