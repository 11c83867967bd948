"""The README's animated example is what the service answers for the query it names.

scripts/make_animation_example.py writes it; when the drawing changes, the test says so and the
picture is written again, so the README never shows faces the service no longer draws.
"""

from __future__ import annotations

import sys
from pathlib import Path

from fastapi.testclient import TestClient

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import make_animation_example  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_animation_is_the_services_answer(client: TestClient) -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert make_animation_example.QUERY in readme  # the README names the query it shows
    r = client.get(f"/v1/animations?{make_animation_example.QUERY}")
    assert r.status_code == 200 and r.headers["content-type"] == "image/gif"
    picture = ROOT / "docs" / "img" / "transition-anger-happiness.gif"
    assert r.content == picture.read_bytes(), "run python scripts/make_animation_example.py"
