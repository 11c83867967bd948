"""A body problem's `allowed` says the field's whole constraint, from the model's schema."""

from __future__ import annotations

from typing import Annotated, Literal

import pytest
from fastapi.testclient import TestClient
from pydantic import BaseModel, ConfigDict, Field

from app.api.json_body import read_model
from app.api.problems import Problem


class Inner(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)

    low: int = Field(0, ge=0, le=100)


class Body(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)

    rounds: int = Field(10, ge=1, le=50)
    above: float = Field(1.0, gt=0)
    share: float = Field(0.5, gt=0, le=1)
    name: str = Field("a", min_length=1, max_length=8, pattern="^[a-z]+$")
    kind: Literal["png", "svg"] = "png"
    seconds: Annotated[int, Field(ge=1, le=60)] | None = None
    ms: int = Field(0, ge=0, le=24 * 3600 * 1000)
    tags: list[str] = Field(default_factory=list, max_length=3)
    inner: Inner = Inner()
    rows: list[Inner] = Field(default_factory=list)


@pytest.mark.parametrize(("body", "parameter", "allowed"), [
    ('{"rounds": 0}', "rounds", "an integer 1..50"),
    ('{"rounds": "3"}', "rounds", "an integer 1..50"),
    ('{"above": 0}', "above", "a number > 0"),
    ('{"share": 2}', "share", "a number > 0 and <= 1"),
    ('{"name": "ABC"}', "name", "text of 1..8 characters matching ^[a-z]+$"),
    ('{"name": ""}', "name", "text of 1..8 characters matching ^[a-z]+$"),
    ('{"kind": "gif"}', "kind", "one of: png, svg"),
    ('{"seconds": 0}', "seconds", "an integer 1..60 or null"),
    ('{"ms": -1}', "ms", "an integer 0..86400000"),  # as written, not 8.64e+07
    ('{"tags": ["a", "b", "c", "d"]}', "tags", "a list of at most 3 items"),
    ('{"inner": {"low": 101}}', "inner.low", "an integer 0..100"),
    ('{"rows": [{"low": 0}, {"low": -1}]}', "rows.1.low", "an integer 0..100"),
    ('{"colour": 1}', "colour", "the fields rounds, above, share, name, kind, seconds, ms, tags, inner, rows"),
])
def test_allowed_is_the_fields_constraint(body: str, parameter: str, allowed: str) -> None:
    with pytest.raises(Problem) as caught:
        read_model(Body, body.encode())
    [issue] = caught.value.issues
    assert (issue.parameter, issue.allowed) == (parameter, allowed)


@pytest.mark.parametrize(("path", "body", "parameter", "allowed"), [
    ("/v1/forms", {"versions": 0}, "versions", "an integer 1..200"),
    ("/v1/forms", {"size": 5}, "size", "an integer 32..2048"),
    ("/v1/forms", {"image_format": "gif"}, "image_format", "one of: png, svg"),
    ("/v1/game/rounds", {"rounds": 0}, "rounds", "an integer 1..50"),
    ("/v1/game/rounds", {"size": 5}, "size", "an integer 128..1024"),
])
def test_body_problems_say_what_is_allowed(client: TestClient, path: str, body: dict, parameter: str,
                                           allowed: str) -> None:
    problem = client.post(path, json=body).json()
    assert (problem["parameter"], problem["allowed"]) == (parameter, allowed)
