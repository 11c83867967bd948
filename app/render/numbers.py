"""Numbers as the SVG writer spells them: face millimetres to 0.01 mm, shortest-form, in one pass.

"12.3", "-0.05", "7": no trailing zeros or bare point, never "-0". A face has ~1,000
coordinates, and formatting them one by one in Python would cost more than the rest of the
pipeline. They are rounded to integers and spelled by NumPy in one pass instead: a table
lookup gives each number an 8-byte row of characters with 0 bytes where nothing is written,
one bytes.translate deletes them, and each number is preceded by a one-byte prefix the
caller chooses (a separator, a path command, or a marker it later replaces with markup). `fixed` is the scalar twin, for the
few numbers written one at a time. `spell_runs` spells several runs of numbers, each with its
own prefixes, in the same single pass: a document's strokes, clip outlines and circles.
"""

from __future__ import annotations

import numpy as np

LIMIT_MM = 999.99  # coordinates are spelled with at most 3 integer digits
# Between two runs: a 0 after the prefix 0x03, spelled b"\x030" (no run's prefix is 0x03, and
# no number spells it).
_CUT_VALUE, _CUT_PREFIX, _CUT = np.zeros(1), np.full(1, 3, dtype=np.uint8), b"\x03"


def _digit_table() -> np.ndarray:
    """For every q = 0..99999 (a magnitude in 0.01 mm): its digits as an 8-byte row, packed into
    one uint64 so that a single table lookup per number fills a whole row.

    A row is [prefix, sign, "ddd.dd"]: the prefix and sign bytes are 0, for the caller to fill
    in, and so are the digits not written - leading zeros (the units digit stays), and the point
    and decimals when they are zero - so that deleting every 0 byte leaves the number.
    """
    k = np.arange(10**5)
    digits = (k[:, None] // 10 ** np.arange(4, -1, -1)) % 10 + ord("0")
    chars = np.zeros((k.size, 8), dtype=np.uint8)
    chars[:, 2:] = np.insert(digits, 3, ord("."), axis=1)
    cents, tenths = k % 100 != 0, k % 10 != 0
    on = np.ones_like(cents)
    keep = np.stack([on, on, k >= 10**4, k >= 10**3, on, cents, cents, tenths], axis=1)
    chars[~keep] = 0
    rows = chars.view(np.uint64).ravel()
    rows.setflags(write=False)
    return rows


def _byte(position: int, value: int) -> np.uint64:
    """The uint64 whose bytes in memory are `value` at `position` and 0 elsewhere (either endianness)."""
    row = np.zeros(8, dtype=np.uint8)
    row[position] = value
    return row.view(np.uint64)[0]


def _signed_table(rows: np.ndarray) -> np.ndarray:
    """`rows` for q = 0..99999 and, at index 2 * 10**5 - k, q = -k with its minus sign: indexed by q
    itself (take reads a negative index from the end), one lookup spells magnitude and sign."""
    table = np.zeros(2 * 10**5, dtype=np.uint64)
    table[:10**5] = rows
    table[10**5 + 1:] = rows[:0:-1] | _MINUS  # index 2e5 - k holds -k, k = 99999..1
    table.setflags(write=False)
    return table


_PREFIX, _MINUS = _byte(0, 1), _byte(1, ord("-"))
_DIGITS = _digit_table()
_SIGNED = _signed_table(_DIGITS)


def fixed(q: int, decimals: int) -> str:
    """An integer count of 10**-decimals units, written shortest-form ("0.04", "2", "-1.5")."""
    sign = "-" if q < 0 else ""
    whole, frac = divmod(abs(q), 10**decimals)
    if frac == 0:
        return f"{sign}{whole}"
    return f"{sign}{whole}.{frac:0{decimals}d}".rstrip("0")


# ".05", ".1", ... for 1..99 hundredths, b"" for none: `fixed(q, 2)` as bytes without its string work.
_CENTS = (b"", *((b".%02d" % f).rstrip(b"0") for f in range(1, 100)))


def fixed_cents(q: int) -> bytes:
    """`fixed(q, 2)` as bytes (the view box's numbers, three per document)."""
    if q < 0:
        whole, frac = divmod(-q, 100)
        return b"-%d%s" % (whole, _CENTS[frac])
    whole, frac = divmod(q, 100)
    return b"%d%s" % (whole, _CENTS[frac])


def fixed_mm(value: float) -> str:
    """One coordinate as written in the SVG (the scalar twin of `spell`)."""
    return fixed(round(value * 100), 2)


def prefix_bits(prefix: np.ndarray) -> np.ndarray:
    """One-byte prefixes as the rows `spell` ORs them into (worth keeping where a plan repeats)."""
    bits = prefix.astype(np.uint64) * _PREFIX
    bits.setflags(write=False)
    return bits


def spell(values: np.ndarray, prefix: np.ndarray) -> bytes:
    """Each value in mm written to 0.01 mm shortest-form, after its one-byte prefix (never NUL):
    `prefix` as bytes (uint8) or as `prefix_bits`."""
    if values.size and not np.abs(values).max() <= LIMIT_MM:  # also catches NaN
        raise ValueError(f"stroke coordinates must be finite and within +-{LIMIT_MM:g} mm")
    # One 8-byte row per number: prefix, sign, "ddd.dd", the bytes not written 0. q is an
    # integer, so never "-0".
    rows = _SIGNED.take(np.rint(values * 100).astype(np.intp))
    rows |= prefix if prefix.dtype == np.uint64 else prefix_bits(prefix)
    return rows.tobytes().translate(None, b"\0")


def runs_prefix(prefixes: list[np.ndarray]) -> np.ndarray:
    """The prefixes of several runs of numbers as `spell_runs` spells them, each run's end marked,
    as `prefix_bits` (worth keeping: a document's runs have the same prefixes face after face)."""
    return prefix_bits(np.concatenate([part for p in prefixes for part in (p, _CUT_PREFIX)]))


def spell_runs(values: list[np.ndarray], prefix: np.ndarray) -> list[bytes]:
    """Each run of values spelled as `spell` does, all in one pass; `prefix` from `runs_prefix`
    (no run's prefix may be 0x03)."""
    return spell_laid_out(np.concatenate([part for v in values for part in (v, _CUT_VALUE)]), prefix)


def runs_slices(sizes: tuple[int, ...]) -> tuple[int, tuple[slice, ...]]:
    """Where runs of these sizes lie in one array laid out for `spell_laid_out` (each run followed
    by one 0 that marks its end), and the array's length: a writer fills a zeroed array in place
    instead of concatenating its runs."""
    slices, start = [], 0
    for size in sizes:
        slices.append(slice(start, start + size))
        start += size + 1
    return start, tuple(slices)


def spell_laid_out(values: np.ndarray, prefix: np.ndarray) -> list[bytes]:
    """`spell_runs` of runs already laid out as `runs_slices` places them (the 0s between them included)."""
    # Split on the cut's one-byte prefix (a search for two bytes costs more than the whole split),
    # then drop the 0 it leaves at the start of every run but the first.
    runs = spell(values, prefix).split(_CUT)
    return [runs[0], *(run[1:] for run in runs[1:-1])] if len(runs) > 1 else []
