"""The service's address as the client reached it, for the absolute URLs of exports.

FACESTIM_PUBLIC_URL wins when it is set (a deployment behind a proxy or a CDN should set
it). Otherwise the address is the request's own: its scheme, its Host header and the ASGI
root path. `Forwarded` (RFC 7239) and the X-Forwarded-Proto/-Host/-Prefix headers are read
only when FACESTIM_TRUST_PROXY says a proxy in front overwrites them; a client could
otherwise make an export's URLs point anywhere. A Host that is not a host name, an IPv4 or
a bracketed IPv6 address with an optional port 1..65535 is refused.
"""

from __future__ import annotations

import re

from starlette.requests import Request

from app.api.problems import Issue, Problem

_HOST = re.compile(r"([A-Za-z0-9.-]{1,253}|\[[0-9A-Fa-f:.]{2,45}\])(:(?P<port>[0-9]{1,5}))?")
PORTS = range(1, 65536)
_PREFIX = re.compile(r"(/[A-Za-z0-9._~%!$&'()*+,;=:@-]+)*")
_FORWARDED_PAIR = re.compile(r'\s*(proto|host)\s*=\s*"?([^";,]*)"?', re.I)


def _bad(header: str, value: str) -> Problem:
    return Problem(400, "invalid-header", "Invalid request header",
                   (Issue(header, f"{header} {value[:80]!r} is not a host name with an optional port", value[:80],
                          "a host name, an IPv4 address or a bracketed IPv6 address, with an optional :port "
                          "1..65535"),))


def _forwarded(request: Request) -> tuple[str | None, str | None, str]:
    proto = host = None
    forwarded = request.headers.get("forwarded")
    if forwarded:
        first = forwarded.split(",", 1)[0]
        for key, value in _FORWARDED_PAIR.findall(first):
            if key.lower() == "proto":
                proto = value.strip().lower()
            else:
                host = value.strip()
    proto = proto or request.headers.get("x-forwarded-proto", "").split(",", 1)[0].strip().lower() or None
    host = host or request.headers.get("x-forwarded-host", "").split(",", 1)[0].strip() or None
    prefix = request.headers.get("x-forwarded-prefix", "").split(",", 1)[0].strip().rstrip("/")
    return proto, host, prefix if _PREFIX.fullmatch(prefix) else ""


def public_root(request: Request, public_url: str | None, trust_proxy: bool) -> str:
    """scheme://host[:port][/prefix], without a trailing slash."""
    if public_url:
        return public_url
    scheme, host, prefix = request.url.scheme, request.headers.get("host", ""), ""
    if trust_proxy:
        proto, forwarded_host, prefix = _forwarded(request)
        scheme = proto if proto in ("http", "https") else scheme
        host = forwarded_host or host
    if not host:
        server = request.scope.get("server") or ("localhost", None)
        host = server[0] if server[1] in (None, 80, 443) else f"{server[0]}:{server[1]}"
    form = _HOST.fullmatch(host)
    if form is None or (form.group("port") is not None and int(form.group("port")) not in PORTS):
        raise _bad("host", host)
    return f"{scheme}://{host}{prefix}{request.scope.get('root_path', '').rstrip('/')}"
