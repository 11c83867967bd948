"""A JSON request body read into its pydantic model, or the problem that says what is wrong with it.

Every POST route that takes JSON reads it here, so an empty body, malformed JSON and JSON that
is not a valid request are answered alike everywhere: 400 `invalid-json` for the first two,
422 `invalid-body` naming each field by its path (`spec.versions`) for the last. A key given
twice in one object is a 422 naming it: a JSON parser keeps one of the two silently (RFC 8259
4: names SHOULD be unique; pydantic keeps the last), so the other would be dropped unseen.
The media type is checked before any route runs (app.api.limits: a 415).
"""

from __future__ import annotations

import json
from collections import deque
from functools import cache
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from app.api.problems import Issue, Problem, validation_issues

M = TypeVar("M", bound=BaseModel)


def read_model(model: type[M], raw: bytes, *, empty_is: bytes | None = None, expected: str | None = None) -> M:
    """The body as `model`; an empty body is `empty_is` when given (a route's defaults), else a 400."""
    if not raw.strip():
        if empty_is is None:
            raise Problem(400, "invalid-json", "Malformed JSON body",
                          (Issue("body", "the body is empty", None, expected or f"a JSON {model.__name__} object"),))
        raw = empty_is
    try:
        found = model.model_validate_json(raw)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        if any(e.get("type") == "json_invalid" for e in errors):
            detail = "; ".join(str(e.get("msg")) for e in errors if e.get("type") == "json_invalid")
            raise Problem(400, "invalid-json", "Malformed JSON body",
                          (Issue("body", detail, None, "a JSON object"),)) from None
        _refuse_duplicates(raw)  # the value the model judged may not be the one the client meant
        raise Problem(422, "invalid-body", "Invalid request body",
                      tuple(validation_issues(errors, _schema(model)))) from None
    _refuse_duplicates(raw)
    return found


@cache
def _schema(model: type[BaseModel]) -> dict[str, Any]:
    return model.model_json_schema()


def _refuse_duplicates(raw: bytes) -> None:
    repeated = duplicate_key(raw)
    if repeated is not None:
        path, key = repeated
        raise Problem(422, "invalid-body", "Invalid request body",
                      (Issue(path, f"the key {key!r} is given twice in one object", key, "each key once per object"),))


class _Pairs(dict):
    """A JSON object as parsed, remembering the first key it was given twice."""

    repeated: str | None = None


def duplicate_key(raw: bytes) -> tuple[str, str] | None:
    """(the path of the object, the key) of the first key given twice in one object of a body
    pydantic has read as JSON; None when every object's keys are unique.

    Parsing counts the repeats as it goes; only a body that has one is walked for its path (a
    walk of every node would cost seconds for an analysis of tens of thousands of rows)."""
    repeats = 0

    def pairs(items: list[tuple[str, Any]]) -> _Pairs:
        nonlocal repeats
        out = _Pairs(items)
        if len(out) != len(items):
            seen: set[str] = set()
            out.repeated = next(k for k, _ in items if k in seen or seen.add(k))  # type: ignore[func-returns-value]
            repeats += 1
        return out

    try:
        doc = json.loads(raw, object_pairs_hook=pairs, parse_int=str, parse_float=str, parse_constant=str)
    except (ValueError, RecursionError):  # read by pydantic, which is the judge of what is JSON
        return None
    if not repeats:
        return None
    queue: deque[tuple[str, Any]] = deque([("", doc)])
    while queue:
        path, node = queue.popleft()
        if isinstance(node, _Pairs):
            if node.repeated is not None:
                return (f"{path}.{node.repeated}" if path else node.repeated), node.repeated
            queue.extend((f"{path}.{k}" if path else k, v) for k, v in node.items())
        elif isinstance(node, list):
            queue.extend((f"{path}.{i}" if path else str(i), v) for i, v in enumerate(node))
    return None
