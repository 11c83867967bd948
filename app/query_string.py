"""Query strings as urllib.parse.urlencode writes them, without its cost for plain values.

A form set of thousands of items writes two queries per item; urlencode quotes every name
and value through quote_plus, a third of the cost of building the set. Nearly every value
(an emotion, a number, a population id) is of the characters quote_plus leaves as they are,
so those are written as they are and only the others quoted: the same text either way.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from urllib.parse import quote_plus

_UNQUOTED = re.compile(r"[A-Za-z0-9_.~-]*")  # what quote_plus(text, safe="") returns unchanged


def _quoted(value: object) -> str:
    text = str(value)
    return text if _UNQUOTED.fullmatch(text) else quote_plus(text)


def urlencode(pairs: Iterable[tuple[str, object]]) -> str:
    """urllib.parse.urlencode(pairs) for names and values that are text or numbers."""
    return "&".join(f"{_quoted(name)}={_quoted(value)}" for name, value in pairs)
