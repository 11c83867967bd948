"""The store under concurrency: many participants at once, double submissions racing, bursts of starts."""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest

from app.studies.database import connect, database_url, migrate
from app.studies.errors import StudyError, TooManySessions
from app.studies.model import StudySettings
from app.studies.store import Answer, Session, Store
from app.versions import model_document

ITEMS = 12


@pytest.fixture
def store(database_url: str) -> Iterator[Store]:
    engine = connect(database_url_(database_url))
    migrate(engine)
    yield Store(engine)
    engine.dispose()


def database_url_(url: str) -> str:
    return database_url(url, ".")


def _make(position: int, choice: str):
    def make(session: Session) -> tuple[Answer, int]:
        return Answer(position, f"v{session.version:02d}-p{position:02d}", choice, 1000, 1), ITEMS
    return make


def _in_threads(work: list) -> list:
    results: list = [None] * len(work)
    barrier = threading.Barrier(len(work))

    def run(k: int) -> None:
        barrier.wait()
        try:
            results[k] = work[k]()
        except Exception as exc:  # noqa: BLE001 - the test looks at what each thread got
            results[k] = exc

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(work))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


def _study(store: Store, **settings) -> tuple:
    study, _ = store.create_study(StudySettings(title="t", **settings), "key", 0, drawn_by=model_document())
    return study


def test_participants_answering_at_once_lose_nothing(store: Store) -> None:
    study = _study(store, sessions_per_minute=100)
    tokens = [store.start_session(study, 1000 + k, {})[1] for k in range(6)]

    def participant(token: str):
        return lambda: [store.add_answer(study.id, token, _make(p, "fear")).answered for p in range(1, ITEMS + 1)]

    results = _in_threads([participant(t) for t in tokens])
    assert results == [list(range(1, ITEMS + 1))] * 6
    given = {s.number: [a.position for a in answers] for s, answers in store.export(study.id)}
    assert given == {n: list(range(1, ITEMS + 1)) for n in range(1, 7)}
    assert all(s.completed_at is not None for s, _ in store.export(study.id))


def test_the_same_answer_sent_twice_at_once_is_stored_once(store: Store) -> None:
    study = _study(store)
    _, token = store.start_session(study, 1000, {})
    for position in range(1, ITEMS + 1):
        results = _in_threads([lambda p=position: store.add_answer(study.id, token, _make(p, "anger"))] * 4)
        assert [r.answered for r in results] == [position] * 4, results
    [(_, answers)] = list(store.export(study.id))
    assert [(a.position, a.answer) for a in answers] == [(p, "anger") for p in range(1, ITEMS + 1)]


def test_two_different_answers_at_once_keep_the_first(store: Store) -> None:
    study = _study(store)
    _, token = store.start_session(study, 1000, {})
    results = _in_threads([lambda c=c: store.add_answer(study.id, token, _make(1, c)) for c in ("fear", "anger")])
    stored = [r for r in results if isinstance(r, Session)]
    refused = [r for r in results if isinstance(r, StudyError)]
    assert len(stored) == 1 and len(refused) == 1 and refused[0].code == "already-answered"


def test_a_burst_of_starts_is_held_to_the_limit(store: Store) -> None:
    study = _study(store, sessions_per_minute=5)
    results = _in_threads([lambda: store.start_session(study, 5000, None)] * 12)
    started = [r for r in results if isinstance(r, tuple)]
    assert len(started) == 5 and all(isinstance(r, TooManySessions) for r in results if r not in started)
    assert sorted(s.number for s, _ in started) == [1, 2, 3, 4, 5]
    later = store.start_session(study, 5000 + 61_000, None)  # the window has passed
    assert later[0].number == 6
