"""Query strings: the text urllib's urlencode writes, for every kind of value a face has."""

from __future__ import annotations

from urllib.parse import urlencode as urllib_urlencode

import pytest

from app.query_string import urlencode

PAIRS = [
    [("emotion", "happiness"), ("intensity", 75), ("seed", 7758371099044149196), ("size", 64)],
    [("population", "naw-18-25"), ("line_width", 1.5), ("padding", 0.04), ("x", "a_b.c~d")],
    [("stroke", "#ff0000"), ("background", "none"), ("aus", "12:50,6:30"), ("blend", "happiness:50 fear:50")],
    [("seed", "ümlaut/é"), ("q", "a+b&c=d"), ("empty", ""), ("neg", -3)],
]


@pytest.mark.parametrize("pairs", PAIRS)
def test_the_query_is_urllibs(pairs: list[tuple[str, object]]) -> None:
    assert urlencode(pairs) == urllib_urlencode(pairs)
