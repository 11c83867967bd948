"""The shape of an analysis, and its JSON and CSV forms.

Percentages are of the answers given (missing answers excluded), rounded to 4 decimals,
and null where there is nothing to divide by.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from pydantic import BaseModel

from app.forms.answers import RejectedRow
from app.forms.csv_cells import write_csv

# Table 4.2's bins of the share f of a respondent's repeated pairs answered alike:
# f < 25 %; 25 % <= f <= 50 %; 50 % < f <= 75 %; f > 75 % (labels as printed in the study).
CONSISTENCY_BINS = ("<25%", "26-50%", "51-75%", ">75%")
CONSISTENCY_EDGES = "f < 0.25 | 0.25 <= f <= 0.50 | 0.50 < f <= 0.75 | f > 0.75"


def percent(part: int, whole: int) -> float | None:
    return round(100.0 * part / whole, 4) if whole else None


class Counts(BaseModel):
    respondents: int
    answers: int  # answers given to test items (practice excluded)
    missing: int  # test-item rows whose answer was left empty
    absent: int  # test items of a respondent's version with no row at all
    practice_excluded: int  # rows answering practice items, not analysed
    rejected_rows: int


class Confusion(BaseModel):
    """Table 4.1: true emotion (rows) x answered emotion (columns)."""

    true_emotions: list[str]
    answers: list[str]
    counts: list[list[int]]
    row_totals: list[int]
    row_percent: list[list[float | None]]


class RecognitionCell(BaseModel):
    """Figure 4.2: share of correct answers for one emotion at one intensity."""

    emotion: str
    intensity: int
    n: int
    correct: int
    percent: float | None


class GroupCell(BaseModel):
    """Figures 4.3/4.4: share correct for one emotion ("all": every emotion) in one group."""

    group: str
    emotion: str
    n: int
    correct: int
    percent: float | None


class Distribution(BaseModel):
    respondents: int
    counts: dict[str, int]
    percent: dict[str, float | None]


class Consistency(BaseModel):
    """Table 4.2: how respondents spread over the bins of answering repeated pairs alike."""

    bins: list[str]
    edges: str
    pairs_per_version: int
    overall: Distribution
    by_sex: dict[str, Distribution]
    by_age: dict[str, Distribution]
    without_pairs: int  # respondents with no repeated pair answered twice


class Analysis(BaseModel):
    set_key: str
    choices: list[str]
    include_repeats: bool
    sexes: list[str]
    age_groups: list[str]
    counts: Counts
    confusion: Confusion
    recognition: list[RecognitionCell]
    by_sex: list[GroupCell]
    by_age: list[GroupCell]
    consistency: Consistency
    rejected_by_reason: dict[str, int]  # every rejected row, by kind of reason
    rejected_rows: list[RejectedRow]  # the first LISTED_REJECTED_ROWS of them (counts.rejected_rows: all)

    def to_dict(self) -> dict[str, Any]:
        return self.model_dump(mode="json")

    def to_csv(self) -> dict[str, str]:
        """Tidy tables, one row per observation, keyed by file name."""
        return {
            "counts.csv": _table(("measure", "value"), self.counts.model_dump().items()),
            "confusion.csv": _table(("true_emotion", "answer", "count", "row_percent"), self._confusion_rows()),
            "recognition.csv": _table(("emotion", "intensity", "n", "correct", "percent"),
                                      ((c.emotion, c.intensity, c.n, c.correct, c.percent)
                                       for c in self.recognition)),
            "recognition_by_group.csv": _table(("dimension", "group", "emotion", "n", "correct", "percent"),
                                               self._group_rows()),
            "consistency.csv": _table(("dimension", "group", "bin", "respondents", "percent"),
                                      self._consistency_rows()),
            "rejected_rows.csv": _table(("row", "line", "reason"),
                                        ((r.row, r.line, r.reason) for r in self.rejected_rows)),
        }

    def _confusion_rows(self) -> Iterable[Sequence[object]]:
        c = self.confusion
        for i, truth in enumerate(c.true_emotions):
            for j, answer in enumerate(c.answers):
                yield truth, answer, c.counts[i][j], c.row_percent[i][j]

    def _group_rows(self) -> Iterable[Sequence[object]]:
        for dimension, cells in (("sex", self.by_sex), ("age", self.by_age)):
            for cell in cells:
                yield dimension, cell.group, cell.emotion, cell.n, cell.correct, cell.percent

    def _consistency_rows(self) -> Iterable[Sequence[object]]:
        c = self.consistency
        groups = [("overall", "all", c.overall), *(("sex", g, d) for g, d in c.by_sex.items()),
                  *(("age", g, d) for g, d in c.by_age.items())]
        for dimension, group, dist in groups:
            for label in c.bins:
                yield dimension, group, label, dist.counts[label], dist.percent[label]


def _table(columns: Sequence[str], rows: Iterable[Sequence[object]]) -> str:
    return write_csv(columns, rows)
