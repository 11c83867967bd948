"""Reading a raw query string strictly: every name known, none repeated, every value bounded.

A typo must not pass unnoticed: `intensty=50` would otherwise return a full-intensity face
that looks like an answer. So unknown names are errors (with the nearest known name as a
hint), as are repeated names (which value would win?), values longer than their bound,
undecodable percent-escapes and control or invisible formatting characters. All problems
of a request are collected and reported together.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import unquote_to_bytes

from app.api.problems import Issue, bad_request, shown
from app.errors import InputError

MAX_FIELDS = 32
# C0/C1 controls, zero-width and bidirectional formatting characters, BOM: never part of a
# name, number or colour, and invisible in logs and error messages.
_INVISIBLE = re.compile("[\x00-\x1f\x7f-\x9f\u200b-\u200f\u202a-\u202e\u2060-\u2069\ufeff]")


_NUMBER = re.compile(r"[+-]?([0-9]{1,20}(\.[0-9]{0,20})?|\.[0-9]{1,20})([eE][+-]?[0-9]{1,3})?")
_INTEGER = re.compile(r"[0-9]{1,12}")
_SIGNED_INTEGER = re.compile(r"-?[0-9]{1,40}")  # ASCII only: int() also reads other scripts' digits


class ParamError(InputError):
    """A value's text is not what its parameter takes; `allowed` says what would be."""

    def __init__(self, message: str, allowed: str | None = None) -> None:
        super().__init__(message, allowed=allowed)


@dataclass(frozen=True)
class Param:
    """One query parameter: its bound, what it allows, how its text reads, and its OpenAPI schema."""

    name: str
    max_length: int
    allowed: str  # shown in errors and in the API description
    parse: Callable[[str], Any]  # text -> the value handed to the domain (which validates it)
    schema: dict[str, Any] = field(default_factory=dict)  # JSON schema for the OpenAPI document


def decimal(text: str) -> float:
    """A decimal number written in ASCII ("50", "33.3", "1e2"); its range is the domain's to check."""
    if not _NUMBER.fullmatch(text):
        raise ParamError(f"{text!r} is not a decimal number")
    value = float(text)
    if not math.isfinite(value):
        raise ParamError(f"{text} is not a finite number")
    return value


def integer(text: str) -> int:
    """A whole number written in ASCII digits."""
    if not _INTEGER.fullmatch(text):
        raise ParamError(f"{text!r} is not a whole number")
    return int(text)


def integer_or_text(text: str) -> int | str:
    """ASCII digits (with an optional minus) as an int, any other text as it is (seeds)."""
    return int(text) if _SIGNED_INTEGER.fullmatch(text) else text


def choice(allowed: tuple[str, ...]) -> Callable[[str], str]:
    """A parser that takes exactly one of `allowed`."""
    def parse(text: str) -> str:
        if text not in allowed:
            raise ParamError(f"{text!r} is not one of {', '.join(allowed)}")
        return text
    return parse


def _decode(part: bytes) -> str:
    return unquote_to_bytes(part.replace(b"+", b" ")).decode("utf-8")


def decode_query(raw: bytes | str) -> list[tuple[str, str]]:
    """(name, value) pairs in order; blank segments ("a=1&&b=2") are skipped."""
    data = raw.encode("utf-8") if isinstance(raw, str) else raw
    segments = [s for s in data.split(b"&") if s]
    if len(segments) > MAX_FIELDS:
        raise bad_request([Issue("query", f"the query has {len(segments)} parameters; at most {MAX_FIELDS}",
                                 code="too-many-parameters")])
    pairs = []
    issues = []
    for segment in segments:
        name, _, value = segment.partition(b"=")
        try:
            pairs.append((_decode(name), _decode(value)))
        except UnicodeDecodeError:
            label = shown(name.decode("latin-1"))
            issues.append(Issue(label, f"parameter {label!r} is not valid UTF-8 after percent-decoding",
                                shown(segment.decode("latin-1")), "UTF-8 text"))
    if issues:
        raise bad_request(issues)
    return pairs


def _unknown(name: str, known: Iterable[str], elsewhere: Mapping[str, str]) -> Issue:
    names = sorted(known)
    if name in elsewhere:  # a parameter of the route's other form: say where it belongs, not a near name
        hint = f": {name} {elsewhere[name]}"
    else:
        near = difflib.get_close_matches(name.lower(), names, n=1, cutoff=0.6)
        hint = f"; did you mean {near[0]!r}?" if near else ""
    return Issue(shown(name), f"unknown parameter {shown(name)!r}{hint}", None, ", ".join(names),
                 code="unknown-parameter")


def _check_value(spec: Param, value: str) -> Issue | None:
    name = spec.name
    if len(value) > spec.max_length:
        return Issue(name, f"{name} is {len(value)} characters long; at most {spec.max_length}",
                     shown(value), spec.allowed)
    if _INVISIBLE.search(value):
        return Issue(name, f"{name} contains a control or invisible formatting character", shown(value),
                     spec.allowed)
    if not value.strip():
        return Issue(name, f"{name} is empty; leave it out for the default", shown(value), spec.allowed)
    return None


def checked_values(pairs: list[tuple[str, str]], params: Mapping[str, Param],
                   elsewhere: Mapping[str, str] | None = None) -> tuple[dict[str, str], list[Issue]]:
    """Raw values by name, and the issues with names, repetitions, lengths and characters;
    `elsewhere` says where a parameter unknown here applies instead (name -> "applies to ...")."""
    counts: dict[str, int] = {}
    for name, _ in pairs:
        counts[name] = counts.get(name, 0) + 1
    issues: list[Issue] = []
    values: dict[str, str] = {}
    reported: set[str] = set()
    for name, value in pairs:
        if name in reported:
            continue
        if name not in params:
            issues.append(_unknown(name, params, elsewhere or {}))
            reported.add(name)
        elif counts[name] > 1:
            issues.append(Issue(name, f"parameter {name!r} is given {counts[name]} times; give it once",
                                shown(value), "one value", code="repeated-parameter"))
            reported.add(name)
        elif (issue := _check_value(params[name], value)) is not None:
            issues.append(issue)
        else:
            values[name] = value
    return values, issues


def parse_values(values: Mapping[str, str], params: Mapping[str, Param], issues: list[Issue]) -> dict[str, Any]:
    """Each given value parsed by its Param; a failure becomes an issue naming the parameter."""
    out: dict[str, Any] = {}
    for name, value in values.items():
        spec = params[name]
        try:
            out[name] = spec.parse(value)
        except InputError as exc:  # ParamError, or the domain's own (ExpressionError, ...)
            issues.append(Issue(name, str(exc), shown(value), exc.allowed or spec.allowed))
    return out


def raise_if(issues: list[Issue]) -> None:
    if issues:
        raise bad_request(issues)


def read_pairs(pairs: list[tuple[str, str]], params: Mapping[str, Param]) -> tuple[dict[str, Any], list[Issue]]:
    """Decoded (name, text) pairs read strictly: the parsed values by name, and every issue found."""
    values, issues = checked_values(pairs, params)
    return parse_values(values, params, issues), issues


def read(raw: bytes | str, params: Mapping[str, Param]) -> tuple[dict[str, Any], list[Issue]]:
    """A raw query read strictly (see `read_pairs`)."""
    return read_pairs(decode_query(raw), params)
