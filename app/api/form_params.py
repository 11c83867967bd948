"""POST inputs: form specs and analysis requests as JSON, and their query parameters.

Malformed JSON is a 400 (`invalid-json`); JSON that does not describe a valid spec is a
422 (`invalid-body`) whose errors name each field by its path (`spec.versions`). Unknown
rule sets and populations are checked here too, so that building the forms cannot fail
halfway through.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from app.api.json_body import read_model
from app.api.problems import Issue, Problem, bad_request, issue_of
from app.api.query import Param, ParamError, choice, raise_if, read
from app.errors import InputError
from app.forms import FormSpec, spec_key
from app.forms.analysis import check_bins
from app.grammar.expression import ruleset
from app.grammar.identity import population

FORM_FORMATS = ("json", "jspsych", "psychopy", "gorilla", "zip", "answer-key")
STIMULI = ("opaque", "readable")
MAX_AGE_BINS = 20
PER_VERSION = ("psychopy", "gorilla")
ANALYSIS_FORMATS = ("json", "csv", "svg")
CHARTS = ("recognition", "sex", "age", "confusion")
TABLES = ("counts", "confusion", "recognition", "recognition_by_group", "consistency", "rejected_rows")
IMAGE_FORMATS = ("png", "svg")


class AnswerKey(BaseModel):
    """An answer key as POST /v1/forms?format=answer-key (or the ZIP's researcher/answer_key.json)
    exported it: only its spec is needed, and its set key proves the spec was not edited."""

    model_config = ConfigDict(extra="ignore", frozen=True, strict=True)

    format: Literal["facestim.answer-key/1"]
    set_key: str
    spec: FormSpec

    @model_validator(mode="after")
    def _check_set_key(self) -> AnswerKey:
        if spec_key(self.spec) != self.set_key:
            raise InputError("the answer key's set_key does not match its spec: the key was edited, or was "
                             "exported by a version of the service that orders forms differently", field="set_key",
                             value=self.set_key, allowed=f"the set_key of its spec, {spec_key(self.spec)}")
        return self


class AnalysisRequest(BaseModel):
    """The body of POST /v1/analysis: the answers, and the spec or answer key of their forms."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    spec: FormSpec | None = None
    answer_key: AnswerKey | None = None
    answers: str | list[dict[str, str | int | float | None]]
    age_bins: list[int] = Field(default_factory=lambda: [25, 55])
    include_repeats: bool = True

    @field_validator("answers", mode="before")
    @classmethod
    def _scalar_cells(cls, value: Any) -> Any:
        # A cell is a number, text or null: a boolean (true is no version, position or age), a list or
        # an object is said once, naming its row and column, not as each type of the union it is not.
        for k, row in enumerate(value if isinstance(value, list) else ()):
            if not isinstance(row, dict):
                continue
            bad = next((c for c, v in row.items()
                        if isinstance(v, bool) or not isinstance(v, str | int | float | None)), None)
            if bad is not None:
                cell = row[bad]
                kind = "a boolean" if isinstance(cell, bool) else "an object" if isinstance(cell, dict) else "an array"
                raise InputError(f"answers row {k}: {bad} is {kind}; allowed: a number, text or null",
                                 field=f"{k}.{bad}", value=json.dumps(cell)[:80], allowed="a number, text or null")
        return value

    @model_validator(mode="after")
    def _one_design(self) -> AnalysisRequest:
        if (self.spec is None) == (self.answer_key is None):
            both = self.spec is not None
            raise InputError("give the forms' spec or their answer key (one of the two)",
                             field="answer_key" if both else "spec", value=None,
                             allowed="spec or answer_key, not both" if both else "a spec, or an answer_key")
        return self

    @property
    def form_spec(self) -> FormSpec:
        return self.spec if self.spec is not None else self.answer_key.spec  # type: ignore[union-attr]

    @field_validator("age_bins")
    @classmethod
    def _check_age_bins(cls, value: list[int]) -> list[int]:
        if len(value) > MAX_AGE_BINS:
            raise ValueError(f"age_bins has {len(value)} edges; allowed: at most {MAX_AGE_BINS}")
        try:
            return check_bins(value)
        except InputError as exc:
            raise ValueError(f"{exc}; allowed: {exc.allowed}") from None


def _check_domain(spec: FormSpec, prefix: str = "") -> None:
    """Rule set and populations must exist in the model, not only look like ids. (A broken data
    file is not the client's fault: its DataError is not an InputError and goes on to a 500.)"""
    issues = []
    where = f"{prefix}." if prefix else ""
    try:
        ruleset(spec.ruleset)
    except InputError as exc:
        issues.append(issue_of(exc, f"{where}ruleset"))
    for pop in spec.populations:
        try:
            population(pop)
        except InputError as exc:
            issues.append(issue_of(exc, f"{where}populations"))
    if issues:
        raise Problem(422, "invalid-body", "Invalid request body", tuple(issues))


def form_spec(body: bytes) -> FormSpec:
    spec = read_model(FormSpec, body, expected="a FormSpec JSON object ({} for the defaults)")
    _check_domain(spec)
    return spec


def analysis_request(body: bytes) -> AnalysisRequest:
    request = read_model(AnalysisRequest, body, expected='{"spec": {...}, "answers": ...}')
    _check_domain(request.form_spec, "spec" if request.spec is not None else "answer_key.spec")
    return request


def _version(text: str) -> int:
    if not (text.isascii() and text.isdigit()) or not 1 <= int(text) <= 1000:
        raise ParamError(f"{text!r} is not a version number")
    return int(text)


def _images(text: str) -> tuple[str, ...]:
    items = tuple(t.strip() for t in text.split(","))
    if not items or any(t not in IMAGE_FORMATS for t in items) or len(set(items)) != len(items):
        raise ParamError(f"{text!r} is not a list of image formats")
    return items


def _enum(values: tuple[str, ...], default: str | None = None) -> dict[str, Any]:
    return {"type": "string", "enum": list(values), **({"default": default} if default else {})}


FORM_QUERY = {p.name: p for p in (
    Param("format", 12, ", ".join(FORM_FORMATS), choice(FORM_FORMATS), _enum(FORM_FORMATS, "json")),
    Param("version", 4, "a version number 1..versions of the spec", _version,
          {"type": "integer", "minimum": 1, "maximum": 1000}),
    Param("images", 8, "png, svg, or png,svg (image formats in the ZIP; default: the spec's image_format)",
          _images, _enum(("png", "svg", "png,svg", "svg,png"))),
    Param("stimuli", 8, "opaque (images named by tokens that reveal nothing, no answer columns; the default) or "
          "readable (/v1/faces URLs with their parameters, answers in the sheets)", choice(STIMULI),
          _enum(STIMULI, "opaque")),
)}
ANALYSIS_QUERY = {p.name: p for p in (
    Param("format", 8, ", ".join(ANALYSIS_FORMATS), choice(ANALYSIS_FORMATS), _enum(ANALYSIS_FORMATS, "json")),
    Param("chart", 16, ", ".join(CHARTS), choice(CHARTS), _enum(CHARTS, "recognition")),
    Param("table", 24, ", ".join(TABLES), choice(TABLES), _enum(TABLES, "recognition")),
)}


@dataclass(frozen=True)
class FormsQuery:
    format: str = "json"
    version: int | None = None
    images: tuple[str, ...] | None = None
    stimuli: str = "opaque"

    def check(self, spec: FormSpec) -> None:
        if self.version is not None and self.format not in ("jspsych", *PER_VERSION):
            raise bad_request([Issue("version", f"version applies to jspsych, psychopy and gorilla, not to "
                                     f"format={self.format}", str(self.version), "leave version out",
                                     code="conflicting-parameters")])
        if self.images is not None and self.format != "zip":
            raise bad_request([Issue("images", f"images applies to format=zip, not to format={self.format}",
                                     ",".join(self.images), "format=zip", code="conflicting-parameters")])
        if self.version is not None and self.version > spec.versions:
            raise bad_request([Issue("version", f"version {self.version} does not exist; the spec has "
                                     f"{spec.versions}", str(self.version), f"1..{spec.versions}")])
        if self.format in PER_VERSION and self.version is None:
            raise bad_request([Issue("version", f"format={self.format} is one file per version; give version",
                                     None, f"1..{spec.versions}")])


@dataclass(frozen=True)
class AnalysisQuery:
    format: str = "json"
    chart: str = "recognition"
    table: str = "recognition"


def _analysis_conflicts(given: dict[str, Any]) -> None:
    fmt = given.get("format", "json")
    for name, needs in (("chart", "svg"), ("table", "csv")):
        if name in given and fmt != needs:
            raise bad_request([Issue(name, f"{name} applies to format={needs}, but format={fmt}", given[name],
                                     f"format={needs}", code="conflicting-parameters")])


def _parse(raw: bytes, params: dict[str, Param]) -> dict[str, Any]:
    given, issues = read(raw, params)
    raise_if(issues)
    return given


def forms_query(raw: bytes) -> FormsQuery:
    return FormsQuery(**_parse(raw, FORM_QUERY))


def analysis_query(raw: bytes) -> AnalysisQuery:
    given = _parse(raw, ANALYSIS_QUERY)
    _analysis_conflicts(given)
    return AnalysisQuery(**given)
