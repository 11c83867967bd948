"""Hundreds of random requests draw the bytes recorded for them (scripts/make_request_digests.py).

The golden files pin a few faces whole; this table pins the SHA-256 of the SVG, the manifest
and (for every tenth) the PNG of 400 requests drawn at random over everything a request can
say, so that a change to how a face is computed that is not meant to change the drawing shows
on any of them.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import make_request_digests

from app import pipeline

ROWS = json.loads(make_request_digests.TABLE.read_text(encoding="utf-8"))
IDS = [f"row{k}" for k in range(len(ROWS))]


def test_the_table_holds_the_requests_the_script_draws() -> None:
    assert [row["params"] for row in ROWS] == make_request_digests.requests()


@pytest.mark.parametrize("row", ROWS, ids=IDS)
@pytest.mark.parametrize("fmt", ["svg", "json"])
def test_every_request_draws_its_recorded_bytes(row: dict, fmt: str) -> None:
    data = pipeline.render(make_request_digests.face_request(row["params"], fmt))
    assert hashlib.sha256(data).hexdigest() == row[fmt], (
        f"{fmt} of {row['params']} changed; if the change is intended run "
        "scripts/make_request_digests.py --write together with scripts/make_golden.py --write")


PNG_ROWS = [row for row in ROWS if "png" in row]


@pytest.mark.parametrize("row", PNG_ROWS, ids=[f"png{k}" for k in range(len(PNG_ROWS))])
def test_rasters_draw_their_recorded_bytes(row: dict) -> None:
    data = pipeline.render(make_request_digests.face_request(row["params"], "png"))
    assert hashlib.sha256(data).hexdigest() == row["png"]
