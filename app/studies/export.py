"""A study's answers as the CSV `/v1/analysis` reads, and the study's analysis.

One row per answered item, in arrival order of the participants and position order within
each: `respondent` (a pseudonym, P0001 for the first to arrive), `age`, `sex`, `version`,
`position`, `item_id`, `answer`, then what the analysis ignores: `status` (answered,
dont_know or timeout), `response_ms` (from the face shown to the click, measured in the
browser), `answered_at` (UTC, ISO 8601), `facestim_version` and `model_key` (what drew the
faces: the study's model, which the service refuses to draw its items without; empty for a
study created before studies kept it), and one `q_<id>` column per other demographic
question. "Don't know" and a timed-out item leave `answer` empty, which `/v1/analysis`
counts as a missing answer. Items not reached have no row (the analysis counts them as absent).

Cells that a spreadsheet would run as a formula (starting with =, +, -, @, tab or CR, the
OWASP CSV-injection rule) are prefixed with a quote; only the free-text answers to other
demographic questions could hold one, since everything else is a number or a fixed word.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Iterator
from datetime import UTC, datetime
from typing import Any

from app.forms import Analysis, FormSet, analyse
from app.studies.model import DONT_KNOW, TIMEOUT, StudySettings
from app.studies.store import Answer, Session

BASE_COLUMNS = ("respondent", "age", "sex", "version", "position", "item_id", "answer", "status",
                "response_ms", "answered_at", "set_key", "facestim_version", "model_key")
_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def columns(settings: StudySettings) -> list[str]:
    return [*BASE_COLUMNS, *(f"q_{q.id}" for q in settings.demographics.questions)]


def safe_cell(value: object) -> str:
    if value is None:
        return ""
    text = str(value)
    return "'" + text if text.startswith(_FORMULA_START) else text


def _iso(ms: int) -> str:
    return datetime.fromtimestamp(ms / 1000, UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def answer_rows(settings: StudySettings, given: Iterable[tuple[Session, list[Answer]]]) -> Iterator[dict[str, Any]]:
    """One dict per answer, with the export's columns."""
    questions = [q.id for q in settings.demographics.questions]
    for session, answers in given:
        demographics = session.demographics or {}
        # "unspecified" is the participant's "prefer not to say", kept apart from a skipped question (blank).
        person = {"respondent": session.respondent, "age": demographics.get("age"),
                  "sex": demographics.get("sex"), "version": session.version,
                  **{f"q_{q}": demographics.get(q) for q in questions}}
        for a in answers:
            status = a.answer if a.answer in (DONT_KNOW, TIMEOUT) else "answered"
            yield {**person, "position": a.position, "item_id": a.item_id,
                   "answer": None if status != "answered" else a.answer, "status": status,
                   "response_ms": a.response_ms, "answered_at": _iso(a.answered_at)}


def csv_chunks(settings: StudySettings, drawn_by: dict[str, Any] | None,
               given: Iterable[tuple[Session, list[Answer]]], set_key: str | None = None) -> Iterator[bytes]:
    """The export as CSV, streamed a few hundred rows at a time (UTF-8, CRLF line ends);
    `drawn_by` is the study's model document (None: not recorded), `set_key` its form set's key:
    POST /v1/analysis refuses the rows under a spec that gives another form set (the spec without
    the seed the study drew, say), where item ids alone would match other faces' answers."""
    names = columns(settings)
    model = {"set_key": set_key, "facestim_version": None if drawn_by is None else drawn_by["package"],
             "model_key": None if drawn_by is None else drawn_by["model_key"]}
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\r\n")
    writer.writerow(names)
    for n, row in enumerate(answer_rows(settings, given), start=1):
        row |= model
        writer.writerow([safe_cell(row.get(c)) for c in names])
        if n % 500 == 0:
            yield out.getvalue().encode("utf-8")
            out.seek(0)
            out.truncate()
    yield out.getvalue().encode("utf-8")


def analysis(settings: StudySettings, form_set: FormSet, given: Iterable[tuple[Session, list[Answer]]],
             include_repeats: bool = True) -> Analysis:
    """The source study's tables and figures (Tables 4.1 and 4.2, Figures 4.2-4.4) for these answers."""
    rows = [{"respondent": r["respondent"], "age": r["age"], "sex": r["sex"], "version": r["version"],
             "item_id": r["item_id"], "answer": r["answer"]} for r in answer_rows(settings, given)]
    if not rows:  # analyse() reads the columns from the first row; an empty study has none
        rows_or_header: str | list[dict[str, Any]] = "respondent,version,item_id,answer\n"
    else:
        rows_or_header = rows
    return analyse(rows_or_header, form_set, settings.age_bins, include_repeats=include_repeats)
