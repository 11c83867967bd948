"""Reading respondents' answers and checking each row against the form set.

Answers come as CSV text or as a list of dicts, one row per respondent and item, with
columns respondent, age, sex, version, position or item_id, and answer. Headers are matched
ignoring case, surrounding space and '-'/' ' versus '_', and a few common aliases
(participant, gender, response...). CSV may be comma-, semicolon- or tab-separated.

Nothing is dropped silently: a row that cannot be used is counted by its kind of reason,
and the first LISTED_REJECTED_ROWS of them are returned in `rejected` with their row number,
values and the reason. An empty answer is kept as a missing answer.
"""

from __future__ import annotations

import csv
import io
import math
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from pydantic import BaseModel

from app.errors import InputError
from app.forms.design import FormItem, FormSet
from app.forms.vocabulary import ANSWER_CHOICES, normalize_answer

_ALIASES: dict[str, tuple[str, ...]] = {
    "respondent": ("respondent", "respondent_id", "participant", "participant_id", "subject", "subject_id"),
    "age": ("age",),
    "sex": ("sex", "gender"),
    "version": ("version", "form", "form_version"),
    "position": ("position", "item_position", "trial"),
    "item_id": ("item_id", "item"),
    "answer": ("answer", "response", "choice"),
}
_COLUMN = {alias: name for name, aliases in _ALIASES.items() for alias in aliases}
AGE_RANGE = (0, 130)
# Rejected rows listed in full; the rest are counted by reason. A file of the wrong layout would
# otherwise be answered with every row of it, larger than the file itself.
LISTED_REJECTED_ROWS = 100
UNSPECIFIED = "unspecified"
# "unspecified" is a participant's "prefer not to say" (the study export writes it so); it reads as a
# blank cell does. Any other text is "other".
_SEXES = {"f": "female", "female": "female", "woman": "female", "feminino": "female", "mulher": "female",
          "m": "male", "male": "male", "man": "male", "masculino": "male", "homem": "male",
          "other": "other", UNSPECIFIED: UNSPECIFIED, "prefer not to say": UNSPECIFIED}


class AnswerFormatError(InputError):
    """The answers as a whole cannot be read (not a single row can be checked)."""

    def __init__(self, message: str) -> None:
        super().__init__(message, field="answers", allowed="a CSV text or a list of rows with the columns "
                         "respondent, answer and item_id (or version and position)")


class RejectedRow(BaseModel):
    row: int  # 1-based among the data rows (the CSV header is not counted)
    line: int | None  # the CSV line the row starts on; None for dict input
    reason: str
    values: dict[str, str]


@dataclass(frozen=True)
class Respondent:
    id: str
    age: float | None
    sex: str  # "female", "male", "other" or "unspecified"
    version: int


@dataclass(frozen=True)
class Answer:
    respondent: str
    item: FormItem
    answer: str | None  # None: left empty
    row: int


@dataclass
class ParsedAnswers:
    respondents: dict[str, Respondent] = field(default_factory=dict)
    answers: list[Answer] = field(default_factory=list)
    rejected: list[RejectedRow] = field(default_factory=list)  # the first LISTED_REJECTED_ROWS
    rejected_count: int = 0
    rejected_by_reason: Counter[str] = field(default_factory=Counter)


class _Reject(Exception):
    def __init__(self, kind: str, message: str) -> None:
        super().__init__(message)
        self.kind = kind  # the reason without the row's values, to count rejections by


def _header(name: object) -> str:
    text = "_".join(str(name).strip().lower().replace("-", " ").split())
    return _COLUMN.get(text, text)


def _records(answers: str | bytes | Iterable[Mapping]) -> Iterable[tuple[int | None, dict[str, str]]]:
    if isinstance(answers, bytes):
        answers = answers.decode("utf-8-sig")
    if isinstance(answers, str):
        yield from _csv_records(answers.lstrip("\ufeff"))
        return
    for index, record in enumerate(answers):
        if not isinstance(record, Mapping):
            raise AnswerFormatError(f"answer rows must be dicts, got {type(record).__name__}")
        cleaned = {_header(k): "" if v is None else str(v).strip() for k, v in record.items()}
        if len(cleaned) != len(record):
            _refuse_repeated(list(record), f"answer row {index + 1}")
        if index == 0:
            _require_columns(set(cleaned))
        yield None, cleaned


def _csv_records(text: str) -> Iterable[tuple[int | None, dict[str, str]]]:
    try:
        yield from _csv_rows(text)
    except csv.Error as exc:
        raise AnswerFormatError(f"the answers CSV cannot be read: {exc}") from None


def _csv_rows(text: str) -> Iterable[tuple[int | None, dict[str, str]]]:
    first = text.replace("\r\n", "\n").replace("\r", "\n").split("\n", 1)[0]
    delimiter = max(",;\t", key=first.count)
    # newline="" lets the csv module read any line ending, bare CR (old Mac Excel) included.
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)
    header = next(reader, None)
    if header is None:
        raise AnswerFormatError("the answers CSV is empty; expected a header row")
    names = [_header(h) for h in header]
    _refuse_repeated(header, "the answers CSV header")
    _require_columns(set(names))
    start = reader.line_num + 1
    for cells in reader:
        if any(c.strip() for c in cells):
            record = {n: c.strip() for n, c in zip(names, cells)}
            if len(cells) > len(names):
                record["__extra__"] = str(len(cells) - len(names))
            yield start, record
        start = reader.line_num + 1


def _refuse_repeated(given: list, where: str) -> None:
    """Two headers naming one column (`answer,answer`, or the aliases `answer,response`): reading
    one would drop the other unseen."""
    by_column: dict[str, list[str]] = {}
    for name in given:
        by_column.setdefault(_header(name), []).append(str(name).strip())
    repeated = next(((c, names) for c, names in by_column.items() if len(names) > 1), None)
    if repeated is not None:
        column, names = repeated
        raise AnswerFormatError(f"{where} gives the column {column!r} {len(names)} times "
                                f"({', '.join(map(repr, names))}); give each column once")


def _require_columns(columns: set[str]) -> None:
    missing = [c for c in ("respondent", "answer") if c not in columns]
    if "item_id" not in columns and not {"version", "position"} <= columns:
        missing.append("item_id (or version and position)")
    if missing:
        raise AnswerFormatError(
            f"the answers lack column(s) {', '.join(missing)}; found: {', '.join(sorted(columns)) or 'none'}"
        )


def _int(value: str, what: str) -> int:
    text = value.lower().removeprefix("v") if what == "version" else value
    try:
        number = float(text)
    except ValueError:
        raise _Reject("not-a-number", f"{what} {value!r} is not a number") from None
    if not math.isfinite(number) or number != int(number):
        raise _Reject("not-a-whole-number", f"{what} {value!r} is not a whole number")
    return int(number)


class _Checker:
    def __init__(self, form_set: FormSet) -> None:
        self.form_set = form_set
        self.by_id = {item.item_id: item for item in form_set.items()}
        self.parsed = ParsedAnswers()
        self.first_row: dict[tuple[str, str], int] = {}
        self.respondent_row: dict[str, int] = {}

    def item(self, record: dict[str, str]) -> FormItem:
        versions = len(self.form_set.versions)
        item_id, version_text = record.get("item_id", ""), record.get("version", "")
        position_text = record.get("position", "")
        version = _int(version_text, "version") if version_text else None
        if version is not None and not 1 <= version <= versions:
            raise _Reject("unknown-version", f"unknown version {version}; the set has versions 1..{versions}")
        if item_id:
            item = self.by_id.get(item_id.lower())
            if item is None:
                raise _Reject("unknown-item", f"unknown item_id {item_id!r}")
            if version is not None and version != item.version:
                raise _Reject("item-not-in-version", f"item_id {item_id} is in version {item.version}, not version {version}")
            if position_text and _int(position_text, "position") != item.position:
                raise _Reject("item-not-at-position", f"item_id {item_id} is at position {item.position}, not {position_text}")
            return item
        if version is None:
            raise _Reject("no-version", "version is empty and there is no item_id")
        if not position_text:
            raise _Reject("no-position", "position is empty and there is no item_id")
        items = self.form_set.version(version).items
        position = _int(position_text, "position")
        if not 1 <= position <= len(items):
            raise _Reject("position-out-of-range", f"position {position} is out of range; version {version} has positions 1..{len(items)}")
        return items[position - 1]

    def respondent(self, record: dict[str, str], item: FormItem) -> Respondent:
        rid = record.get("respondent", "")
        if not rid:
            raise _Reject("no-respondent", "respondent is empty")
        age = None
        if record.get("age"):
            age = _number(record["age"])
            if not AGE_RANGE[0] <= age <= AGE_RANGE[1]:
                raise _Reject("age-out-of-range", f"age {record['age']} is out of range {AGE_RANGE[0]}..{AGE_RANGE[1]}")
        sex_text = record.get("sex", "").casefold()
        sex = _SEXES.get(sex_text, "other" if sex_text else UNSPECIFIED)
        new = Respondent(rid, age, sex, item.version)
        known = self.parsed.respondents.get(rid)
        if known is None:
            return new
        # A later row may leave age or sex blank; only two different given values conflict.
        for what, blank in (("version", None), ("age", None), ("sex", UNSPECIFIED)):
            was, now = getattr(known, what), getattr(new, what)
            if blank not in (was, now) and was != now:
                raise _Reject(f"conflicting-{what}", f"{what} {_show(now)} differs from {_show(was)} given earlier for respondent "
                              f"{rid} (first row {self.respondent_row[rid]})")
        return Respondent(rid, known.age if known.age is not None else age,
                          known.sex if known.sex != UNSPECIFIED else sex, known.version)

    def check(self, row: int, line: int | None, record: dict[str, str]) -> None:
        try:
            if "__extra__" in record:
                raise _Reject("extra-fields", f"row has {record['__extra__']} more field(s) than the header")
            given_set = record.get("set_key", "").strip().lower()
            if given_set and given_set != self.form_set.key:
                # Item ids repeat from set to set: read under another set, they would score other faces.
                raise _Reject("other-form-set", f"set_key {given_set[:64]!r} is another form set's; this spec "
                              f"gives {self.form_set.key} (a study's spec is in its summary)")
            item = self.item(record)
            respondent = self.respondent(record, item)
            answer = _answer(record.get("answer", ""))
            first = self.first_row.get((respondent.id, item.item_id))
            if first is not None:
                raise _Reject("duplicate-answer", f"duplicate answer for respondent {respondent.id} and item {item.item_id} "
                              f"(first given at row {first})")
        except _Reject as reason:
            parsed = self.parsed
            parsed.rejected_count += 1
            parsed.rejected_by_reason[reason.kind] += 1
            if len(parsed.rejected) < LISTED_REJECTED_ROWS:
                values = {k: v for k, v in record.items() if k != "__extra__"}
                parsed.rejected.append(RejectedRow(row=row, line=line, reason=str(reason), values=values))
            return
        self.first_row[(respondent.id, item.item_id)] = row
        self.respondent_row.setdefault(respondent.id, row)
        self.parsed.respondents[respondent.id] = respondent
        self.parsed.answers.append(Answer(respondent.id, item, answer, row))


def _number(value: str) -> float:
    try:
        number = float(value.replace(",", "."))  # decimal commas, as in Brazilian spreadsheets
    except ValueError:
        raise _Reject("age-not-a-number", f"age {value!r} is not a number") from None
    if not math.isfinite(number):
        raise _Reject("age-not-a-number", f"age {value!r} is not a number")
    return number


def _show(value: object) -> str:
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return "none" if value is None else str(value)


def _answer(text: str) -> str | None:
    if not text:
        return None
    emotion = normalize_answer(text)
    if emotion is None:
        raise _Reject("unknown-answer", f"unknown answer {text!r}; allowed: {', '.join(ANSWER_CHOICES)} or a synonym")
    return emotion


def parse_answers(answers: str | bytes | Iterable[Mapping], form_set: FormSet) -> ParsedAnswers:
    """Every usable answer, every respondent (demographics from their first row), every rejection."""
    checker = _Checker(form_set)
    for row, (line, record) in enumerate(_records(answers), start=1):
        checker.check(row, line, record)
    return checker.parsed
