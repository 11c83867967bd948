"""Golden SVGs: a few faces compared byte for byte (regenerate on purpose: scripts/make_golden.py --write)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import make_golden

CASES = make_golden.cases()


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_svg_bytes_match_the_golden_file(case: dict) -> None:
    golden = (make_golden.GOLDEN / f"{case['name']}.svg").read_bytes()
    assert make_golden.render(case) == golden, (
        f"{case['name']}.svg changed; if the change is intended run scripts/make_golden.py --write "
        "and look at the faces before committing")
