"""The example inputs in docs/examples go through the requests the README and docs/api.md show."""

from __future__ import annotations

import json
import re

import pytest

from tests.conftest import ROOT

EXAMPLES = ROOT / "docs" / "examples"
DOCS = [ROOT / "README.md", ROOT / "docs" / "api.md"]


def test_every_example_the_docs_name_exists_and_every_example_is_named() -> None:
    named = {m for doc in DOCS for m in re.findall(r"docs/examples/([\w.-]+)", doc.read_text(encoding="utf-8"))}
    shipped = {p.name for p in EXAMPLES.iterdir() if p.name != "README.md"}
    assert named - {"README.md"} == shipped


@pytest.mark.parametrize(("name", "query", "media_type", "ignored"), [
    ("openface.csv", "format=gif&fps=25&smoothing=0.08", "image/gif", "AU14,AU17,AU28,AU45"),
    ("pyfeat.csv", "format=webp&source_fps=30", "image/webp", "AU11,AU14,AU17,AU28,AU43"),
])
def test_a_tools_file_drives_a_face(client, name: str, query: str, media_type: str, ignored: str) -> None:
    r = client.post(f"/v1/animations?{query}", content=(EXAMPLES / name).read_bytes(),
                    headers={"Content-Type": "text/csv"})
    assert r.status_code == 200 and r.headers["content-type"] == media_type, r.text[:300]
    assert r.headers["facestim-ignored-units"] == ignored
    listed = client.post(f"/v1/animations?{re.sub(r'format=[a-z]+', 'format=json', query)}",
                         content=(EXAMPLES / name).read_bytes(), headers={"Content-Type": "text/csv"})
    assert listed.status_code == 200, listed.text[:300]
    smile = [f["action_units"].get("12", 0) for f in listed.json()["frames"]]
    assert max(smile) > 50 and smile[0] < 5 and smile[-1] < 5  # the smile rises and fades


def test_the_answers_read_against_their_design_with_none_rejected(client) -> None:
    body = {"spec": json.loads((EXAMPLES / "spec.json").read_text()), "answers": (EXAMPLES / "answers.csv").read_text()}
    r = client.post("/v1/analysis", json=body)
    assert r.status_code == 200, r.text[:300]
    counts = r.json()["counts"]
    assert counts["respondents"] == 3 and counts["rejected_rows"] == 0 and counts["answers"] > 0
    chart = client.post("/v1/analysis?format=svg&chart=confusion", json=body)
    assert chart.status_code == 200 and chart.headers["content-type"].startswith("image/svg+xml")
