"""Errors as RFC 9457 problem details (application/problem+json), and the domain's errors mapped to them.

Every error the service answers has the same shape: `type`, `title`, `status`, `detail`,
`instance` (the path asked for), and for a bad input the `parameter` it concerns, the
`value` given (shortened) and what is `allowed`; `errors` lists every problem found, so a
request with three bad parameters is told about all three at once.

The model raises its own errors (`app.errors`): an `InputError` names the field and value at
fault and what is allowed, and becomes a 4xx problem here (`DOMAIN_PROBLEMS` says which); a
`DataError` is a fault in the service's own data and becomes a logged 500, never the
client's fault.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from dataclasses import dataclass, field
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.requests import ClientDisconnect
from starlette.responses import Response

from app.api.schema_allowed import allowed_at, is_tag
from app.errors import DataError, InputError
from app.forms.answers import AnswerFormatError
from app.forms.shuffle import ConstraintError
from app.motion.limits import SeriesError, TooMuchWork
from app.stimuli import InvalidToken

PROBLEM_MEDIA_TYPE = "application/problem+json"
TYPE_BASE = "tag:facestim,2026:problems/"
MAX_SHOWN_VALUE = 80

log = logging.getLogger("facestim")


@dataclass(frozen=True)
class Issue:
    """One thing wrong with a request."""

    parameter: str | None
    detail: str
    value: str | None = None
    allowed: str | None = None
    code: str = "invalid-parameter"  # the problem type this issue alone would have

    def to_dict(self) -> dict[str, Any]:
        return {"parameter": self.parameter, "detail": self.detail, "value": self.value, "allowed": self.allowed,
                "code": self.code}


@dataclass(eq=False)
class Problem(Exception):
    """An error answered as a problem document; raise it from anywhere below the routes."""

    status: int
    kind: str  # the last part of the type URI, e.g. "invalid-parameter"
    title: str
    issues: Sequence[Issue] = field(default_factory=tuple)
    detail: str | None = None
    headers: dict[str, str] = field(default_factory=dict)

    def __str__(self) -> str:
        return self.detail or "; ".join(i.detail for i in self.issues) or self.title

    def body(self, instance: str) -> dict[str, Any]:
        first = self.issues[0] if self.issues else None
        return {
            "type": TYPE_BASE + self.kind if self.kind != "about:blank" else "about:blank",
            "title": self.title,
            "status": self.status,
            "detail": str(self),
            "instance": instance,
            "parameter": first.parameter if first else None,
            "value": first.value if first else None,
            "allowed": first.allowed if first else None,
            "errors": [i.to_dict() for i in self.issues],
        }


def shown(value: object) -> str:
    """A value as echoed in a problem: a string, cut to a readable length."""
    text = value if isinstance(value, str) else repr(value)
    return text if len(text) <= MAX_SHOWN_VALUE else text[:MAX_SHOWN_VALUE] + "..."


TITLES = {
    "invalid-parameter": "Invalid request parameter",
    "unknown-parameter": "Unknown query parameter",
    "repeated-parameter": "Repeated query parameter",
    "conflicting-parameters": "Conflicting request parameters",
    "too-many-parameters": "Too many query parameters",
}


def bad_request(issues: Sequence[Issue]) -> Problem:
    """A 400 whose type is the issues' common code (or invalid-parameter when they differ)."""
    codes = {i.code for i in issues}
    kind = codes.pop() if len(codes) == 1 else "invalid-parameter"
    return Problem(400, kind, TITLES.get(kind, TITLES["invalid-parameter"]), tuple(issues))


# Domain error -> (status, problem type, title); the first class in an error's MRO wins.
DOMAIN_PROBLEMS: dict[type[InputError], tuple[int, str, str]] = {
    ConstraintError: (422, "unsatisfiable-design", "The form design cannot be ordered"),
    AnswerFormatError: (422, "unreadable-answers", "The answers cannot be read"),
    InvalidToken: (404, "unknown-stimulus", "No such stimulus"),
    SeriesError: (422, "invalid-series", "The action-unit series cannot be used"),
    TooMuchWork: (422, "animation-too-large", "The animation is larger than the limits"),
    InputError: (400, "invalid-parameter", "Invalid request parameter"),
}


def issue_of(exc: InputError, parameter: str | None = None) -> Issue:
    """An input error as an issue naming its parameter (the error's own field by default)."""
    value = None if exc.value is None else shown(exc.value)
    return Issue(parameter or exc.field, str(exc), value, exc.allowed)


def domain_problem(exc: InputError) -> Problem:
    status, kind, title = next(DOMAIN_PROBLEMS[c] for c in type(exc).__mro__ if c in DOMAIN_PROBLEMS)
    return Problem(status, kind, title, (issue_of(exc),))


def problem_response(problem: Problem, instance: str) -> Response:
    body = json.dumps(problem.body(instance), ensure_ascii=False, separators=(",", ":")).encode("utf-8")
    headers = {"Cache-Control": "no-store", **problem.headers}
    return Response(body, status_code=problem.status, media_type=PROBLEM_MEDIA_TYPE, headers=headers)


def _http_problem(status: int, detail: str | None, headers: dict[str, str] | None) -> Problem:
    phrase = HTTPStatus(status).phrase if status in HTTPStatus._value2member_map_ else "Error"
    issues: tuple[Issue, ...] = ()
    if status == 404:
        detail = "no such resource; see /openapi.yaml or /docs for the endpoints"
    elif status == 405:
        given = _header(headers, "allow")
        allowed = _allow(given) if given else ""
        headers = {k: v for k, v in (headers or {}).items() if k.lower() != "allow"}
        if allowed:
            headers["Allow"] = allowed
        detail = f"method not allowed here; allowed: {allowed}" if allowed else "method not allowed here"
        issues = (Issue("method", detail, allowed=allowed or None),)
    return Problem(status, "about:blank", phrase, issues, detail, dict(headers or {}))


_METHODS = ("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS")


def _header(headers: dict[str, str] | None, name: str) -> str | None:
    return next((v for k, v in (headers or {}).items() if k.lower() == name), None)


def _allow(value: str) -> str:
    """A 405's methods in one order: Starlette joins a route's methods from a set, whose order
    changes from process to process with string hashing, so one answer would vary between workers."""
    methods = {m.strip().upper() for m in value.split(",") if m.strip()}
    return ", ".join(sorted(methods, key=lambda m: (_METHODS.index(m) if m in _METHODS else len(_METHODS), m)))


def _location(loc: Sequence[Any]) -> str:
    parts = [str(p) for p in loc if p not in ("body", "query", "path") and not is_tag(p)]
    return ".".join(parts) or "body"


def validation_issues(errors: Sequence[dict[str, Any]], schema: dict[str, Any] | None = None) -> list[Issue]:
    """pydantic / FastAPI validation errors as issues naming the field (spec.versions, ...), with
    what the field allows: what a validator said after "allowed:", else the field's constraints
    in the model's JSON `schema`."""
    out = []
    for e in errors:
        message = str(e.get("msg", "invalid value")).removeprefix("Value error, ")
        # A missing field's "input" is the object it is missing from: no value of its own.
        value = None if e.get("type") == "missing" else e.get("input")
        loc = tuple(e.get("loc", ()))
        error = (e.get("ctx") or {}).get("error")
        domain = error if isinstance(error, InputError) else None
        if domain is not None and domain.field:
            # A check across fields (a model validator) names the field it judged, and its value,
            # not the whole object it was given.
            loc, value = (*loc, *domain.field.split(".")), domain.value
        said = (domain and domain.allowed) or message.partition("allowed: ")[2].strip() or None
        allowed = said or (allowed_at(schema, loc) if schema is not None else None)
        out.append(Issue(_location(loc), message, None if value is None else shown(value), allowed))
    return out


def install(app: FastAPI) -> None:
    """Answer every error - ours, the router's, FastAPI's and unexpected ones - as a problem."""

    async def on_problem(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, Problem)
        return problem_response(exc, request.url.path)

    async def on_http(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, StarletteHTTPException)
        return problem_response(_http_problem(exc.status_code, exc.detail, exc.headers), request.url.path)

    async def on_validation(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, RequestValidationError)
        problem = Problem(422, "invalid-body", "Invalid request", validation_issues(exc.errors()))
        return problem_response(problem, request.url.path)

    async def on_input(request: Request, exc: Exception) -> Response:
        assert isinstance(exc, InputError)
        return problem_response(domain_problem(exc), request.url.path)

    async def on_client_gone(request: Request, exc: Exception) -> Response:
        # The client closed the connection before its body arrived: nobody will read an answer.
        log.info("client went away before sending the whole body of %s %s", request.method, request.url.path)
        problem = Problem(400, "client-disconnected", "Client disconnected", detail="the body never arrived")
        return problem_response(problem, request.url.path)

    async def on_unexpected(request: Request, exc: Exception) -> Response:
        app.state.internal_errors = getattr(app.state, "internal_errors", 0) + 1
        if isinstance(exc, DataError):  # the service's own data, never the client's fault
            log.error("model data fault answering %s %s: %s", request.method, request.url.path, exc)
        else:
            log.exception("unexpected error answering %s %s", request.method, request.url.path)
        problem = Problem(500, "internal-error", "Internal Server Error",
                          detail="the service failed to answer this request; the error has been logged")
        return problem_response(problem, request.url.path)

    app.add_exception_handler(Problem, on_problem)
    app.add_exception_handler(InputError, on_input)
    app.add_exception_handler(ClientDisconnect, on_client_gone)
    app.add_exception_handler(StarletteHTTPException, on_http)
    app.add_exception_handler(RequestValidationError, on_validation)
    app.add_exception_handler(Exception, on_unexpected)
