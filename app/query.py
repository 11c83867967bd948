"""Reading a raw query string strictly: every name known, none repeated, every value bounded.

A typo must not pass unnoticed: `intensty=50` would otherwise return a full-intensity face
that looks like an answer. So unknown names are errors (with the nearest known name as a
hint), as are repeated names (which value would win?), values longer than their bound,
undecodable percent-escapes and control or invisible formatting characters. All problems
of a request are collected and reported together.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any
from urllib.parse import unquote_to_bytes

from app.problems import Issue, bad_request, shown

MAX_FIELDS = 32
# C0/C1 controls, zero-width and bidirectional formatting characters, BOM: never part of a
# name, number or colour, and invisible in logs and error messages.
_INVISIBLE = re.compile("[\x00-\x1f\x7f-\x9f\u200b-\u200f\u202a-\u202e\u2060-\u2069\ufeff]")


class ParamError(ValueError):
    """A value is wrong; `allowed` says what would be right."""

    def __init__(self, message: str, allowed: str | None = None) -> None:
        super().__init__(message)
        self.allowed = allowed


@dataclass(frozen=True)
class Param:
    name: str
    max_length: int
    allowed: str  # shown in errors and in the API description
    parse: Callable[[str], Any]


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


def _unknown(name: str, known: Iterable[str]) -> Issue:
    names = sorted(known)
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


def checked_values(pairs: list[tuple[str, str]], params: Mapping[str, Param]) -> tuple[dict[str, str], list[Issue]]:
    """Raw values by name, and the issues with names, repetitions, lengths and characters."""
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
            issues.append(_unknown(name, params))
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
        except ParamError as exc:
            issues.append(Issue(name, str(exc), shown(value), exc.allowed or spec.allowed))
        except ValueError as exc:  # the domain's own errors: ExpressionError, SeedError, ...
            issues.append(Issue(name, str(exc), shown(value), spec.allowed))
    return out


def raise_if(issues: list[Issue]) -> None:
    if issues:
        raise bad_request(issues)
