"""Bounded, rounded numbers: how every numeric value of a request is checked and normalized.

A request's numbers are rounded where they are constructed (intensities and weights to 2
decimals, drawing options and asymmetry to 3), so that two requests that differ only beyond
that precision draw the same face and share a key: the rounded value is what is drawn.
"""

from __future__ import annotations

import math
import numbers

from app.errors import InputError


def bounded(value: object, low: float, high: float, decimals: int, field: str, unit: str = "") -> float:
    """`value` as a float rounded to `decimals`, or an InputError naming `field` and the range."""
    if type(value) is not float and type(value) is not int and (  # plain numbers skip the ABC check
            isinstance(value, bool) or not isinstance(value, numbers.Real)):
        allowed = f"a number {low:g}..{high:g}{unit}"
        raise InputError(f"{field} must be a number, not {value!r}; allowed: {allowed}", field=field, value=value,
                         allowed=allowed)
    number = float(value)
    if not (math.isfinite(number) and low <= number <= high):
        allowed = f"a number {low:g}..{high:g}{unit}"
        raise InputError(f"{field} {value!r} is out of range; allowed: {allowed}", field=field, value=value,
                         allowed=allowed)
    return round(number, decimals) + 0.0  # + 0.0: never -0.0


def whole(value: object, low: int, high: int, field: str, unit: str = "") -> int:
    """`value` as an int in low..high, or an InputError naming `field` and the range."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        allowed = f"an integer {low}..{high}{unit}"
        raise InputError(f"{field} must be an integer, not {value!r}; allowed: {allowed}", field=field, value=value,
                         allowed=allowed)
    if not low <= int(value) <= high:
        allowed = f"an integer {low}..{high}{unit}"
        raise InputError(f"{field} {value!r} is out of range; allowed: {allowed}", field=field, value=value,
                         allowed=allowed)
    return int(value)


def plain(value: float) -> int | float:
    """A rounded number as a request's canonical form writes it: whole values as int (50.0 -> 50)."""
    return int(value) if value == int(value) else value


def percent_text(value: float) -> str:
    """A percentage in canonical text: "50", "33.33"."""
    return str(plain(round(value, 2) + 0.0))
