"""JSON request bodies: a key given twice in one object is refused, at any depth, on every route."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from pydantic import BaseModel

from app.api.json_body import duplicate_key, read_model
from app.api.problems import Problem


class Inner(BaseModel):
    a: int = 0


class Outer(BaseModel):
    versions: int = 1
    inner: Inner = Inner()
    items: list[Inner] = []


@pytest.mark.parametrize(("body", "path", "key"), [
    (b'{"versions": 10, "versions": 3}', "versions", "versions"),
    (b'{"versions": 3, "versions": 0}', "versions", "versions"),  # refused before the value is judged
    (b'{"inner": {"a": 1, "a": 2}}', "inner.a", "a"),
    (b'{"items": [{"a": 1}, {"a": 1, "a": 2}]}', "items.1.a", "a"),
    (b'{"versions": 1, "inner": {}, "inner": {}}', "inner", "inner"),
])
def test_a_key_given_twice_is_a_422_naming_it(body: bytes, path: str, key: str) -> None:
    with pytest.raises(Problem) as caught:
        read_model(Outer, body)
    problem = caught.value
    assert problem.status == 422
    [issue] = problem.issues
    assert (issue.parameter, issue.value) == (path, key) and key in issue.detail and issue.allowed


@pytest.mark.parametrize("body", [b'{"versions": 2, "inner": {"a": 1}, "items": [{"a": 1}, {"a": 2}]}', b"[1, 2]",
                                  b'{"a": {"b": 1}, "b": {"a": 1}}', b'{"x": 1' + b"0" * 5000 + b"}"])
def test_unique_keys_pass(body: bytes) -> None:
    assert duplicate_key(body) is None


@pytest.mark.parametrize(("method", "path", "body"), [
    ("post", "/v1/forms", b'{"versions": 10, "versions": 3}'),
    ("post", "/v1/game/rounds", b'{"rounds": 3, "rounds": 5}'),
    ("post", "/v1/analysis", b'{"spec": {"versions": 2, "versions": 3}, "answers": []}'),
])
def test_every_json_route_refuses_a_repeated_key(client: TestClient, method: str, path: str, body: bytes) -> None:
    r = getattr(client, method)(path, content=body, headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and r.headers["content-type"].startswith("application/problem+json")
    assert "twice" in r.json()["detail"]
