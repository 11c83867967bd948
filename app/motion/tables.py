"""A CSV body read strictly into a header and the columns a reader uses, with bounded work.

Tools write CSV their own way: OpenFace puts a space after every comma, pandas writes its
index as an unnamed first column and NaN as an empty field. All of that is read as
written; anything else wrong is a `SeriesError` that names the line and the column: text
that is not UTF-8, a row with more or fewer fields than the header, a number that does not
parse, NaN or infinity where a number is required, too many rows or columns.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable, Collection, Iterator
from dataclasses import dataclass

import numpy as np

from app.motion.limits import MAX_SERIES_COLUMNS, MAX_SERIES_ROWS, SeriesError, TooMuchWork

MAX_FIELD_CHARS = 64  # a number as any of the tools writes it is far shorter


def decode(body: bytes) -> str:
    if not body.strip():
        raise SeriesError("the body is empty", "an OpenFace or py-feat CSV, or a time,au,intensity CSV or JSON")
    try:
        return body.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise SeriesError(f"the body is not UTF-8 text (byte {exc.start})", "UTF-8 CSV or JSON") from None


@dataclass(frozen=True)
class Table:
    """A CSV's header (names stripped of surrounding spaces) and, as text, the fields of the
    columns read: a tool's file has hundreds of columns of which a reader uses a few, and a
    Python string per field would cost tens of bytes for every one of them."""

    header: tuple[str, ...]
    fields: dict[int, list[str]]  # header position -> that column's fields, for the columns read
    lines: list[int]  # the file line of each row, for messages

    @property
    def size(self) -> int:
        return len(self.lines)

    def index(self, name: str) -> int:
        return self.header.index(name)

    def column(self, position: int) -> list[str]:
        return self.fields[position]

    def text(self, name: str) -> list[str]:
        return self.column(self.index(name))

    def numbers(self, name: str, empty_is_nan: bool = False) -> np.ndarray:
        """A column as float64; NaN only for empty fields when `empty_is_nan` (pandas' NaN)."""
        texts = self.text(name)
        out = np.empty(len(texts))
        for k, text in enumerate(texts):
            if not text and empty_is_nan:
                out[k] = math.nan
                continue
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise SeriesError(f"line {self.lines[k]}, column {name}: {text[:MAX_FIELD_CHARS]!r} is not a "
                                  "finite number", "a decimal number (NaN and infinity are not allowed)")
            out[k] = value
        return out

    def rows(self, keep: list[int]) -> Table:
        """The table of the rows at `keep`."""
        return Table(self.header, {i: [f[k] for k in keep] for i, f in self.fields.items()},
                     [self.lines[k] for k in keep])

    def without_first_column(self) -> Table:
        return Table(self.header[1:], {i - 1: f for i, f in self.fields.items() if i > 0}, self.lines)


# A line and its ending (\n, \r\n or \r, as io's newline="" splits them), or the last line without one.
_LINE = re.compile(r"[^\r\n]*(?:\r\n|\r|\n)|[^\r\n]+\Z")


def _lines(text: str) -> Iterator[str]:
    """The lines of `text` one at a time: a StringIO would hold a copy of four bytes a character."""
    return (m.group() for m in _LINE.finditer(text))


ColumnChoice = Callable[[tuple[str, ...]], Collection[int]]


def every_column(header: tuple[str, ...]) -> range:
    return range(len(header))


def read_csv(text: str, choose: ColumnChoice = every_column) -> Table:
    """The CSV's header and the columns `choose` picks from it (by position); every row is
    checked to have one field per header column all the same."""
    reader = csv.reader(_lines(text), skipinitialspace=True, strict=True)
    header: tuple[str, ...] | None = None
    fields: dict[int, list[str]] = {}
    lines: list[int] = []
    try:
        for row in reader:
            if not row or (len(row) == 1 and not row[0].strip()):
                continue  # blank lines
            if header is None:
                header = tuple(f.strip() for f in row)
                if len(header) > MAX_SERIES_COLUMNS:
                    raise TooMuchWork(f"the CSV has {len(header)} columns; at most {MAX_SERIES_COLUMNS}",
                                      field="body", allowed=f"at most {MAX_SERIES_COLUMNS} columns")
                fields = {i: [] for i in sorted(set(choose(header)))}
                continue
            if len(row) != len(header):
                raise SeriesError(f"line {reader.line_num} has {len(row)} fields; the header has {len(header)}",
                                  "one field per header column on every line")
            if len(lines) == MAX_SERIES_ROWS:
                raise TooMuchWork(f"the series has more than {MAX_SERIES_ROWS} rows", field="body",
                                  allowed=f"at most {MAX_SERIES_ROWS} rows")
            for i, column in fields.items():
                column.append(row[i].strip())
            lines.append(reader.line_num)
    except csv.Error as exc:
        raise SeriesError(f"line {reader.line_num}: not valid CSV ({exc})", "comma-separated values") from None
    if header is None:
        raise SeriesError("the CSV has no header line", "a header line naming the columns, then one row per frame")
    if not lines:
        raise SeriesError("the CSV has a header but no rows", "at least two rows")
    return Table(header, fields, lines)


def duplicates(header: tuple[str, ...]) -> list[str]:
    seen: set[str] = set()
    return sorted({h for h in header if h in seen or seen.add(h)})  # type: ignore[func-returns-value]
