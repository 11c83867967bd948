"""Connections with deadlines: the HTTP protocol uvicorn runs, with header and body timeouts and a 431.

uvicorn times out an idle keep-alive connection, and nothing else: a client that sends its
headers one byte a second, or declares a body and never finishes it, holds a connection (and
its memory) for as long as it likes, and a 200 kB header is dropped without an answer. This
subclass of uvicorn's httptools protocol adds what a service facing the open internet needs:

* headers must be complete within `header_timeout` seconds of the request's first byte (or
  of the connection's opening): else 408;
* their total size (request line and headers) must stay under `max_header_bytes`: else 431;
* a body must arrive within `body_timeout` seconds of the headers: else 408, and the
  application sees the client as gone, so its work stops;
* a request the parser cannot read is a 400.

Each of these answers is an RFC 9457 problem like every other error of the service, sent
with `Connection: close`.
"""

from __future__ import annotations

import json
from asyncio import TimerHandle
from typing import Any

from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol

from app.api.problems import PROBLEM_MEDIA_TYPE, TYPE_BASE

_REASONS = {400: "Bad Request", 408: "Request Timeout", 431: "Request Header Fields Too Large"}


def problem_bytes(status: int, kind: str, detail: str, parameter: str, allowed: str) -> bytes:
    """A whole HTTP/1.1 response carrying a problem document, closing the connection."""
    body = json.dumps({"type": TYPE_BASE + kind, "title": _REASONS[status], "status": status, "detail": detail,
                       "instance": None, "parameter": parameter, "value": None, "allowed": allowed,
                       "errors": [{"parameter": parameter, "detail": detail, "value": None, "allowed": allowed,
                                   "code": kind}]}, separators=(",", ":")).encode()
    head = (f"HTTP/1.1 {status} {_REASONS[status]}\r\ncontent-type: {PROBLEM_MEDIA_TYPE}\r\n"
            f"content-length: {len(body)}\r\ncache-control: no-store\r\nconnection: close\r\n\r\n")
    return head.encode("ascii") + body


class GuardedProtocol(HttpToolsProtocol):
    """uvicorn's httptools protocol with header and body deadlines and a header size bound."""

    header_timeout: float = 10.0
    body_timeout: float = 30.0
    max_header_bytes: int = 16 * 1024

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._header_timer: TimerHandle | None = None
        self._body_timer: TimerHandle | None = None
        self._header_bytes = 0
        self._tail = b""
        self._in_headers = False

    # -- the deadlines ---------------------------------------------------------------------

    def _arm_headers(self) -> None:
        if self._header_timer is None:
            self._header_timer = self.loop.call_later(self.header_timeout, self._headers_late)

    def _disarm(self) -> None:
        for timer in (self._header_timer, self._body_timer):
            if timer is not None:
                timer.cancel()
        self._header_timer = self._body_timer = None

    def _refuse(self, status: int, kind: str, detail: str, parameter: str, allowed: str) -> None:
        self._disarm()
        if self.cycle is not None:  # the application, if it is waiting for the body, sees the client go
            self.cycle.disconnected = True
            self.cycle.message_event.set()
        if not self.transport.is_closing():
            if self.cycle is None or not self.cycle.response_started:
                self.transport.write(problem_bytes(status, kind, detail, parameter, allowed))
            self.transport.close()

    def _headers_late(self) -> None:
        self._header_timer = None
        if self._in_headers or self.cycle is None:
            self._refuse(408, "header-timeout", f"the request's headers took more than {self.header_timeout:g} s",
                         "headers", f"the whole request head within {self.header_timeout:g} s")

    def _body_late(self) -> None:
        self._body_timer = None
        if self.cycle is not None and self.cycle.more_body:
            self._refuse(408, "body-timeout", f"the request's body took more than {self.body_timeout:g} s",
                         "body", f"the whole body within {self.body_timeout:g} s of the headers")

    # -- uvicorn's hooks ---------------------------------------------------------------------

    def connection_made(self, transport: Any) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._in_headers = True
        self._arm_headers()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def data_received(self, data: bytes) -> None:
        if self._in_headers:
            self._header_bytes += self._head_part(data)
            if self._header_bytes > self.max_header_bytes:
                self._refuse(431, "headers-too-large", f"the request's head is larger than {self.max_header_bytes} "
                             "bytes", "headers", f"at most {self.max_header_bytes} bytes of request line and headers")
                return
        super().data_received(data)

    def _head_part(self, data: bytes) -> int:
        """How many of `data`'s bytes belong to the request's head: a client may send its body in the
        same write as its headers (curl and urllib do for small uploads), and those bytes are the
        body's, bounded by the body's own limit. The blank line ending the head may straddle reads,
        so the last three bytes read are kept to find it."""
        seen = self._tail + data
        end = seen.find(b"\r\n\r\n")
        self._tail = seen[-3:]
        return len(data) if end < 0 else max(0, end + 4 - (len(seen) - len(data)))

    def on_message_begin(self) -> None:
        # The count is not reset here: the read that begins a message was counted before the
        # parser saw it (a fresh connection's first head sent in one read is bounded so).
        super().on_message_begin()
        self._in_headers = True
        self._arm_headers()

    def on_headers_complete(self) -> None:
        self._in_headers = False
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None
        super().on_headers_complete()
        if self.cycle is not None and self.cycle.more_body and self._declares_body():
            self._body_timer = self.loop.call_later(self.body_timeout, self._body_late)

    def on_message_complete(self) -> None:
        if self._body_timer is not None:
            self._body_timer.cancel()
            self._body_timer = None
        # What the connection sends next is the next request's head.
        self._in_headers, self._header_bytes, self._tail = True, 0, b""
        super().on_message_complete()

    def send_400_response(self, msg: str) -> None:
        self._refuse(400, "invalid-http", msg, "request", "an HTTP/1.1 request")

    def _declares_body(self) -> bool:
        for name, value in self.headers:
            if name == b"content-length":
                return value.strip() not in (b"0", b"")
            if name == b"transfer-encoding":
                return True
        return False


def guarded_protocol(header_timeout: float, body_timeout: float, max_header_bytes: int) -> type[GuardedProtocol]:
    """The protocol class with these limits (uvicorn instantiates it once per connection)."""
    return type("FacestimProtocol", (GuardedProtocol,), {"header_timeout": header_timeout,
                                                         "body_timeout": body_timeout,
                                                         "max_header_bytes": max_header_bytes})
