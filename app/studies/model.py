"""What a researcher sets up a study with, and what a participant may answer, validated once.

A study is a FormSpec (the versions of the form, `app.forms`) plus how to run it: its title
and consent text, the demographic questions (age and sex as in the source study's section
3.5, and optional others), how versions are handed out, time limits, and whether it is open.
Every text is bounded in length and free of control characters, every number in range, so
what is stored and shown back is what was validated here.
"""

from __future__ import annotations

import re
import unicodedata
from itertools import pairwise
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from app.errors import InputError
from app.forms import ANSWER_CHOICES, FormSpec
from app.grammar.expression import ruleset
from app.grammar.identity import population

Assignment = Literal["round-robin", "balanced-random"]
QuestionKind = Literal["choice", "number", "text"]

DONT_KNOW = "dont_know"
TIMEOUT = "timeout"
# What a participant's answer to an item may be: an emotion, "don't know", or the item's time ran out.
ANSWERS = (*ANSWER_CHOICES, DONT_KNOW, TIMEOUT)
SEXES = ("female", "male", "other", "unspecified")
AGE_RANGE = (0, 130)  # as app.forms.answers reads ages
MAX_QUESTIONS = 10
MAX_OPTIONS = 20
MAX_PARTICIPANTS = 5000
MAX_ITEM_SECONDS = 600
MAX_SESSION_MINUTES = 24 * 60
MAX_RESPONSE_MS = 24 * 3600 * 1000
_QUESTION_ID = re.compile(r"^[a-z][a-z0-9_]{0,31}$")
_CODE = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
RESERVED_IDS = frozenset({"age", "sex"})


def clean_text(field: str, value: Any, max_length: int, *, multiline: bool = False) -> str:
    """Text stripped of surrounding space, 1..max_length characters, no control characters."""
    if not isinstance(value, str):
        raise ValueError(f"{field} must be text")  # noqa: TRY004 - pydantic reports ValueError only
    text = value.replace("\r\n", "\n").strip()
    allowed = "\n" if multiline else ""
    bad = [c for c in text if unicodedata.category(c) in ("Cc", "Cf", "Cs", "Co") and c not in allowed]
    if bad:
        raise ValueError(f"{field} holds the control character {bad[0]!r}; allowed: printable text"
                         + (" and line breaks" if multiline else ""))
    if not 1 <= len(text) <= max_length:
        raise ValueError(f"{field} is {len(text)} characters long; allowed: 1..{max_length}")
    return text


class Question(BaseModel):
    """A demographic question besides age and sex: a choice, a number or a short text."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    id: str
    label: str
    kind: QuestionKind = "choice"
    options: list[str] = Field(default_factory=list)
    min: int | None = None
    max: int | None = None
    required: bool = False

    @field_validator("id", mode="before")
    @classmethod
    def _check_id(cls, value: Any) -> str:
        if not isinstance(value, str) or not _QUESTION_ID.match(value) or value in RESERVED_IDS:
            raise ValueError(f"question id {value!r}; allowed: 1-32 lower-case letters, digits or '_', "
                             "starting with a letter, other than 'age' and 'sex'")
        return value

    @field_validator("label", mode="before")
    @classmethod
    def _check_label(cls, value: Any) -> str:
        return clean_text("label", value, 200)

    @field_validator("options", mode="before")
    @classmethod
    def _check_options(cls, value: Any) -> list[str]:
        if not isinstance(value, list) or len(value) > MAX_OPTIONS:
            raise ValueError(f"options must be a list of at most {MAX_OPTIONS} texts")
        options = [clean_text("option", v, 80) for v in value]
        if len(set(options)) != len(options):
            raise ValueError("options must differ from each other")
        return options

    @model_validator(mode="after")
    def _check_kind(self) -> Question:
        if self.kind == "choice" and len(self.options) < 2:
            raise InputError(f"question {self.id!r} is a choice and needs at least 2 options", field="options",
                             value=self.options, allowed="at least 2 options")
        if self.kind != "choice" and self.options:
            raise InputError(f"question {self.id!r} is a {self.kind} and takes no options", field="options",
                             value=self.options, allowed="no options, or kind choice")
        if self.kind != "number" and (self.min is not None or self.max is not None):
            bound = "min" if self.min is not None else "max"
            raise InputError(f"question {self.id!r} is a {self.kind}; only number questions take min and max",
                             field=bound, value=getattr(self, bound), allowed="no min or max, or kind number")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise InputError(f"question {self.id!r} has min {self.min} above max {self.max}", field="min",
                             value=self.min, allowed=f"min <= max ({self.max})")
        return self

    def _low(self) -> int:
        return -(10**9) if self.min is None else self.min

    def _high(self) -> int:
        return 10**9 if self.max is None else self.max

    def _allowed(self) -> str:
        if self.kind == "choice":
            return "one of " + ", ".join(self.options)
        if self.kind == "number":
            return f"a whole number {self._low()}..{self._high()}"
        return "a text of at most 200 characters"

    def check(self, value: Any) -> str | int | None:
        """A participant's answer to this question, or ValueError naming what is allowed."""
        where = f"answers.{self.id}"
        if value is None or value == "":
            if self.required:
                raise InputError(f"{self.id} is required", field=where, value=value, allowed=self._allowed())
            return None
        if self.kind == "choice":
            if value not in self.options:
                raise InputError(f"{self.id}={value!r}; allowed: {', '.join(self.options)}", field=where, value=value,
                                 allowed=self._allowed())
            return value
        if self.kind == "number":
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"{self.id}={value!r} is not a whole number", field=where, value=value,
                                 allowed=self._allowed())
            if not self._low() <= value <= self._high():
                raise InputError(f"{self.id}={value} is out of range; allowed: {self._low()}..{self._high()}",
                                 field=where, value=value, allowed=self._allowed())
            return value
        try:
            return clean_text(self.id, value, 200)
        except ValueError as exc:  # named as the answer it is; the text is not echoed back
            raise InputError(str(exc), field=where, allowed=self._allowed()) from None


class Demographics(BaseModel):
    """Which demographic questions the study asks."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    age: bool = True
    sex: bool = True
    required: bool = False  # age and sex must be given (others say so each)
    questions: list[Question] = Field(default_factory=list, max_length=MAX_QUESTIONS)

    @field_validator("questions")
    @classmethod
    def _unique(cls, questions: list[Question]) -> list[Question]:
        ids = [q.id for q in questions]
        if len(set(ids)) != len(ids):
            raise ValueError("question ids must differ from each other")
        return questions


class StudySettings(BaseModel):
    """The body of POST /v1/studies."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    title: str
    consent: str = "Taking part is voluntary and anonymous. You may stop at any time."
    spec: FormSpec = Field(default_factory=FormSpec)
    demographics: Demographics = Field(default_factory=Demographics)
    assignment: Assignment = "balanced-random"
    dont_know: bool = False
    item_seconds: Annotated[int, Field(ge=1, le=MAX_ITEM_SECONDS)] | None = None
    session_minutes: Annotated[int, Field(ge=1, le=MAX_SESSION_MINUTES)] | None = None
    max_participants: Annotated[int, Field(ge=1, le=MAX_PARTICIPANTS)] = 1000
    sessions_per_minute: Annotated[int, Field(ge=1, le=600)] = 60
    completion_code: str | None = None
    age_bins: list[int] = Field(default_factory=lambda: [25, 55])
    open: bool = True

    @field_validator("title", mode="before")
    @classmethod
    def _check_title(cls, value: Any) -> str:
        return clean_text("title", value, 200)

    @field_validator("spec")
    @classmethod
    def _check_model(cls, spec: FormSpec) -> FormSpec:
        # The FormSpec checks the shape of a rule set or population id; the model knows which exist.
        ruleset(spec.ruleset)
        for k, name in enumerate(spec.populations):
            try:
                population(name)
            except InputError as exc:  # named where it was given: spec.populations.<k>
                raise InputError(str(exc), field=f"populations.{k}", value=name, allowed=exc.allowed) from None
        return spec

    @field_validator("consent", mode="before")
    @classmethod
    def _check_consent(cls, value: Any) -> str:
        return clean_text("consent", value, 20000, multiline=True)

    @field_validator("completion_code", mode="before")
    @classmethod
    def _check_code(cls, value: Any) -> str | None:
        if value is None or value == "":
            return None
        if not isinstance(value, str) or not _CODE.match(value):
            raise ValueError(f"completion_code={value!r}; allowed: 1-64 letters, digits, '_' or '-'")
        return value

    @field_validator("age_bins", mode="before")
    @classmethod
    def _check_age_bins(cls, value: Any) -> list[int]:
        if (not isinstance(value, list) or not 1 <= len(value) <= 10
                or any(isinstance(v, bool) or not isinstance(v, int) or not 0 < v < 130 for v in value)
                or any(a >= b for a, b in pairwise(value))):
            raise ValueError(f"age_bins={value!r}; allowed: 1-10 increasing whole upper edges 1..129, e.g. [25, 55]")
        return value


class Consent(BaseModel):
    """The body that starts a session: the participant agreed to the consent text."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    consent: Literal[True]


class DemographicAnswers(BaseModel):
    """What a participant gives on the demographics page (checked against the study's questions)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    age: Annotated[int, Field(ge=AGE_RANGE[0], le=AGE_RANGE[1])] | None = None
    sex: Literal[SEXES] | None = None  # type: ignore[valid-type]
    answers: dict[Annotated[str, Field(max_length=32)], str | int | None] = Field(default_factory=dict,
                                                                                  max_length=MAX_QUESTIONS)

    def checked(self, asked: Demographics) -> dict[str, Any]:
        """The answers as stored: only what was asked, each checked; ValueError otherwise."""
        out: dict[str, Any] = {}
        for name, wanted in (("age", asked.age), ("sex", asked.sex)):
            value = getattr(self, name)
            if value is not None and not wanted:
                raise InputError(f"the study does not ask for {name}", field=name, value=value,
                                 allowed=f"no {name}: the study does not ask for it")
            if wanted and value is None and asked.required:
                raise InputError(f"{name} is required", field=name, value=value,
                                 allowed="an age" if name == "age" else "one of " + ", ".join(SEXES))
            if wanted:
                out[name] = value
        known = {q.id: q for q in asked.questions}
        unknown = sorted(set(self.answers) - set(known))
        if unknown:
            raise InputError(f"the study asks no question {unknown[0]!r}; asked: {', '.join(known) or 'none'}",
                             field=f"answers.{unknown[0]}", value=self.answers[unknown[0]],
                             allowed=f"answers to {', '.join(known)}" if known else "no answers: the study asks none")
        for qid, question in known.items():
            out[qid] = question.check(self.answers.get(qid))
        return out


class ItemAnswer(BaseModel):
    """The body of one answer: which position it answers, the answer, and how long it took."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    position: Annotated[int, Field(ge=1, le=10000)]
    answer: Literal[ANSWERS]  # type: ignore[valid-type]
    response_ms: Annotated[int, Field(ge=0, le=MAX_RESPONSE_MS)]


class OpenState(BaseModel):
    """The body of PATCH /v1/studies/{id}: open or close the study to new participants."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    open: bool
