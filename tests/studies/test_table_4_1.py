"""The source study's Table 4.1, reproduced by running its study through the service.

237 volunteers (chapter 4: 54 % men; 77 aged up to 25, 145 aged 26-55, 15 older) each
take one of the 10 versions of the default form (31 faces: six emotions at four
intensities, the 75 % faces twice, one neutral face), one answer at a time through the
participant API. Their answers are dealt so that each emotion's row holds the table's
shares: 237 x 5 = 1185 answers per emotion (the repeated 75 % faces included, as the
report averaged them in) and 237 for the neutral face. The study's own analysis must then
give the table's row percentages exactly, rounded as printed.

The 7,800 requests go through an in-process ASGI client in one event loop: the thread hop
of Starlette's TestClient per request would make this test minutes long on a busy machine.
The SQLite file lives in memory-backed /dev/shm where there is one: each answer is a commit
and each commit an fsync, which here would test the disk's latency 7,800 times over;
durability is the fault test's subject (tests/studies/test_fault.py), on a real disk.
"""

from __future__ import annotations

import csv
import random
import shutil
import tempfile
from collections.abc import Iterator
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

import httpx
import pytest

from app.api.app import create_app
from app.config import Settings
from app.forms import ANSWER_CHOICES
from tests.conftest import TEST_SECRET
from tests.studies.flows import bearer

TABLE = Path(__file__).resolve().parents[1] / "data" / "paper_table_4_1.csv"
SHM = "/dev/shm"
VOLUNTEERS, MEN = 237, 128  # 54 % of 237
AGE_GROUPS = [(77, 13, 25), (145, 26, 55), (15, 56, 77)]  # (volunteers, youngest, oldest)


def paper_table() -> dict[str, dict[str, int]]:
    with TABLE.open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    table = {r["shown"]: {a: int(r[a]) for a in ANSWER_CHOICES} for r in rows}
    assert set(table) == set(ANSWER_CHOICES) and all(sum(row.values()) == 100 for row in table.values())
    return table


def printed(share: float) -> int:
    """A percentage as the report prints it: a whole number, halves rounded up."""
    return int(Decimal(str(share)).quantize(Decimal(1), rounding=ROUND_HALF_UP))


def counts_for(percents: dict[str, int], total: int) -> dict[str, int]:
    """Whole counts summing to `total` whose shares print as `percents` (largest remainders)."""
    exact = {a: p * total / 100 for a, p in percents.items()}
    counts = {a: int(x) for a, x in exact.items()}
    for a in sorted(exact, key=lambda a: exact[a] - counts[a], reverse=True)[: total - sum(counts.values())]:
        counts[a] += 1
    assert sum(counts.values()) == total
    assert {a: printed(100 * c / total) for a, c in counts.items()} == percents
    return counts


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


async def _volunteer(client: httpx.AsyncClient, study_id: str, age: int, sex: str, items: list[dict],
                     decks: dict[str, list[str]]) -> None:
    base = f"/v1/studies/{study_id}"
    r = await client.post(base + "/sessions", json={"consent": True})
    assert r.status_code == 201, r.text
    auth = bearer(r.json()["token"])
    r = await client.post(base + "/session/demographics", json={"age": age, "sex": sex}, headers=auth)
    current = r.json()
    while current["stage"] == "items":
        position = current["item"]["position"]
        body = {"position": position, "answer": decks[items[position - 1]["emotion"]].pop(), "response_ms": 2000}
        r = await client.post(base + "/session/answers", json=body, headers=auth)
        assert r.status_code == 200, r.text
        current = r.json()
    assert current["stage"] == "done"


@pytest.fixture
def fast_database_url(database_url: str) -> Iterator[str]:
    if not database_url.startswith("sqlite") or not Path(SHM).is_dir():
        yield database_url
        return
    folder = tempfile.mkdtemp(prefix="facestim-table-", dir=SHM)
    yield f"sqlite:///{folder}/studies.db"
    shutil.rmtree(folder, ignore_errors=True)


@pytest.mark.anyio
async def test_the_study_reproduces_table_4_1(fast_database_url: str, tmp_path: Path) -> None:
    database_url = fast_database_url
    app = create_app(Settings(secret=TEST_SECRET, data_dir=str(tmp_path), database_url=database_url))
    async with app.router.lifespan_context(app), httpx.AsyncClient(
            transport=httpx.ASGITransport(app=app), base_url="http://study.test") as client:
        await _run(client)


async def _run(client: httpx.AsyncClient) -> None:
    table = paper_table()
    # The default form is the report's; round robin: the n-th volunteer takes version n mod 10 + 1.
    r = await client.post("/v1/studies", json={"title": "Table 4.1", "assignment": "round-robin",
                                               "sessions_per_minute": 600})
    study = r.json()
    # The researcher's answer key of the study's FormSpec: the report's defaults, with the seed the
    # study drew for itself (its summary shows it to the researcher alone).
    summary = (await client.get(f"/v1/studies/{study['id']}/summary", headers=bearer(study["admin_token"]))).json()
    forms = (await client.post("/v1/forms", json=summary["settings"]["spec"])).json()
    rng = random.Random(2013)
    per_participant = {e: sum(i["emotion"] == e for i in forms["versions"][0]["items"]) for e in ANSWER_CHOICES}
    decks = {}
    for emotion in ANSWER_CHOICES:
        deck = [a for a, n in counts_for(table[emotion], per_participant[emotion] * VOLUNTEERS).items()
                for _ in range(n)]
        rng.shuffle(deck)
        decks[emotion] = deck
    ages = [rng.randint(low, high) for n, low, high in AGE_GROUPS for _ in range(n)]
    sexes = ["male"] * MEN + ["female"] * (VOLUNTEERS - MEN)
    rng.shuffle(ages), rng.shuffle(sexes)
    for n in range(VOLUNTEERS):
        await _volunteer(client, study["id"], ages[n], sexes[n], forms["versions"][n % 10]["items"], decks)
    assert not any(decks.values())

    r = await client.get(f"/v1/studies/{study['id']}/analysis", headers=bearer(study["admin_token"]))
    analysis = r.json()
    confusion = analysis["confusion"]
    got = {shown: {a: printed(p) for a, p in zip(confusion["answers"], row)}
           for shown, row in zip(confusion["true_emotions"], confusion["row_percent"])}
    assert got == table
    assert analysis["counts"]["respondents"] == VOLUNTEERS and analysis["counts"]["absent"] == 0
    by_sex = {c["group"]: c["n"] for c in analysis["by_sex"] if c["emotion"] == "all"}
    assert (by_sex["male"], by_sex["female"]) == (MEN * 31, (VOLUNTEERS - MEN) * 31)
