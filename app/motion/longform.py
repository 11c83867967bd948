"""The plain long form of an action-unit series: one (time, au, intensity) per row.

    time,au,intensity            [{"time": 0, "au": 12, "intensity": 0},
    0,12,0                        {"time": 0.5, "au": "AU12", "intensity": 0.8},
    0.5,12,0.8                    {"time": 0.5, "au": 6, "intensity": 0.6}]
    0.5,6,0.6

`time` in seconds (the series starts at its first time), `au` a unit number or "AU12",
`intensity` 0..1. Each unit moves linearly between its own rows and keeps its first and
last values before and after them, so units may be sampled at different times. Rows come
in order of time; a unit given twice at one time is an error, as is any other column or key.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from typing import Any

import numpy as np

from app.motion.limits import MAX_SERIES_ROWS, SeriesError, TooMuchWork
from app.motion.recorded import Recorded, split_units
from app.motion.tables import Table

COLUMNS = ("time", "au", "intensity")
_UNIT = re.compile(r"(?:AU|au)?0*([1-9][0-9]?)")
ALLOWED = "rows of time (seconds), au (a unit number or AU12) and intensity (0..1)"
# A float holds no integer of more digits (1.8e308), and Python refuses to parse an integer of
# more than 4300: a longer integer is kept as its text, so the item that holds it is named.
MAX_INTEGER_CHARS = 310


def looks_like(header: tuple[str, ...]) -> bool:
    return set(header) == set(COLUMNS)


def read_table(table: Table) -> Recorded:
    unknown = [h for h in table.header if h not in COLUMNS]
    missing = [c for c in COLUMNS if c not in table.header]
    if unknown or missing or len(table.header) != len(COLUMNS):
        raise SeriesError(f"the long form has the columns {', '.join(map(repr, table.header))}; it needs exactly "
                          "the columns time, au, intensity", "exactly the columns time, au, intensity")
    times, intensities = table.numbers("time"), table.numbers("intensity")
    units = [_unit(text, f"line {line}") for text, line in zip(table.text("au"), table.lines)]
    return _recorded(times, units, intensities, [f"line {n}" for n in table.lines])


def _unique_keys() -> Callable[[list[tuple[str, Any]]], dict[str, Any]]:
    """An object_pairs_hook refusing a key given twice (json keeps the last, silently dropping
    the first): objects complete in order, so in an array of flat items the k-th is item k."""
    count = 0

    def hook(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        nonlocal count
        out, count = dict(pairs), count + 1
        if len(out) != len(pairs):
            seen: set[str] = set()
            key = next(k for k, _ in pairs if k in seen or seen.add(k))  # type: ignore[func-returns-value]
            raise SeriesError(f"item {count - 1} gives the key {key!r} twice", "each key once per item")
        return out

    return hook


def read_json(text: str) -> Recorded:
    try:
        doc = json.loads(text, parse_constant=_no_constant, parse_int=_integer, object_pairs_hook=_unique_keys())
    except (json.JSONDecodeError, RecursionError) as exc:
        raise SeriesError(f"the body is not valid JSON ({exc})", "a JSON array of {time, au, intensity}") from None
    if not isinstance(doc, list):
        raise SeriesError(f"the JSON body is {type(doc).__name__ if doc is not None else 'null'}, not an array",
                          "a JSON array of {time, au, intensity}")
    if not doc:
        raise SeriesError("the JSON array is empty", "at least two rows")
    if len(doc) > MAX_SERIES_ROWS:
        raise TooMuchWork(f"the series has {len(doc)} rows; at most {MAX_SERIES_ROWS}", field="body",
                          allowed=f"at most {MAX_SERIES_ROWS} rows")
    times, units, intensities = [], [], []
    for k, row in enumerate(doc):
        where = f"item {k}"
        if not isinstance(row, dict) or set(row) != set(COLUMNS):
            got = f"has the keys {', '.join(map(repr, row))}" if isinstance(row, dict) else \
                f"is a {type(row).__name__}"
            raise SeriesError(f"{where} {got}; each item needs exactly the keys time, au, intensity",
                              "an object with exactly the keys time, au, intensity")
        times.append(_number(row["time"], f"{where}, time"))
        intensities.append(_number(row["intensity"], f"{where}, intensity"))
        au = row["au"]
        units.append(_unit(str(au) if isinstance(au, int) and not isinstance(au, bool) else au, where))
    return _recorded(np.array(times), units, np.array(intensities), [f"item {k}" for k in range(len(doc))])


def _no_constant(name: str) -> Any:
    raise SeriesError(f"the JSON holds {name}", "finite numbers (NaN and Infinity are not JSON)")


def _integer(text: str) -> int | str:
    return int(text) if len(text) <= MAX_INTEGER_CHARS else text


def _number(value: Any, where: str) -> float:
    number = math.nan
    if isinstance(value, int | float) and not isinstance(value, bool):
        try:
            number = float(value)
        except OverflowError:  # an integer beyond any float
            pass
    if not math.isfinite(number):
        raise SeriesError(f"{where}: {str(value)[:40]!r} is not a finite number", "a number")
    return number


def _unit(text: Any, where: str) -> int:
    m = _UNIT.fullmatch(text.strip()) if isinstance(text, str) else None
    if m is None:
        raise SeriesError(f"{where}: {str(text)[:40]!r} is not an action unit", "a unit number 1..99, or AU12")
    return int(m.group(1))


def _recorded(times: np.ndarray, units: list[int], intensities: np.ndarray, where: list[str]) -> Recorded:
    steps = np.flatnonzero(np.diff(times) < 0)
    if steps.size:
        k = int(steps[0])
        raise SeriesError(f"time does not increase: {where[k + 1]} has {times[k + 1]:g} after {times[k]:g}",
                          "rows in order of time")
    bad = np.flatnonzero((intensities < 0) | (intensities > 1))
    if bad.size:
        k = int(bad[0])
        raise SeriesError(f"{where[k]}: intensity {intensities[k]:g} is out of range", "0..1")
    seen: dict[tuple[float, int], int] = {}
    for k, key in enumerate(zip(times.tolist(), units)):
        if key in seen:
            raise SeriesError(f"{where[k]} gives AU{key[1]} at time {key[0]:g} again ({where[seen[key]]})",
                              "each unit once per time")
        seen[key] = k
    grid, row = np.unique(times, return_inverse=True)
    drawn, ignored = split_units(units)
    values = np.full((grid.size, len(drawn)), np.nan)
    column = {u: j for j, u in enumerate(drawn)}
    for r, u, v in zip(row.tolist(), units, intensities.tolist()):
        if u in column:
            values[r, column[u]] = v
    return Recorded("long", grid, drawn, values, np.ones(grid.size, dtype=bool), ignored)
