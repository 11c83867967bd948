"""Studies, sessions and answers in the database: every change one committed transaction.

An answer is committed before the participant is told it was saved, so a crash or restart
loses nothing already answered. Writes that depend on what is stored (the next arrival
number, whether a position is the one being shown) read and write in the same transaction;
the arrival counter is bumped first, which locks the study's row on PostgreSQL and takes the
write lock on SQLite, so concurrent starts are counted one at a time.

Tokens are never stored, only their SHA-256 (`app.studies.security`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import secrets
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any

from sqlalchemy import Connection, Engine, delete, func, insert, select, update
from sqlalchemy.exc import IntegrityError

from app.studies.assign import version_for
from app.studies.database import IMMEDIATE
from app.studies.errors import (
    AlreadyAnswered,
    NotAuthorized,
    OutOfTurn,
    StudyClosed,
    StudyFull,
    TooManySessions,
    TooManyStudies,
    UnknownStudy,
    WrongStage,
)
from app.studies.model import StudySettings
from app.studies.schema import answers, sessions, studies
from app.studies.security import new_study_id, new_token, same_hash, token_hash, valid_study_id

RATE_WINDOW_MS = 60_000
STUDIES_PER_MINUTE = 30  # service-wide: creating a study needs no token, so its rate is bounded
SETTINGS_CACHE = 1024
SEED_MAX = 2**63 - 1


@dataclass(frozen=True)
class Study:
    id: str
    settings: StudySettings
    spec_key: str
    assignment_seed: int
    is_open: bool
    sessions_started: int
    created_at: int
    drawn_by: dict[str, Any] | None  # the model document it was created under; None: not recorded


@dataclass(frozen=True)
class Fixed:
    """What never changes once a study is created: participants' requests read it from a cache."""

    settings: StudySettings
    drawn_by: dict[str, Any] | None


@dataclass(frozen=True)
class Session:
    id: int
    study_id: str
    number: int
    version: int
    created_at: int
    demographics: dict[str, Any] | None
    completed_at: int | None
    answered: int  # answers stored when the session was read

    @property
    def respondent(self) -> str:
        """The pseudonym in exports: arrival order, nothing else."""
        return f"P{self.number:04d}"


@dataclass(frozen=True)
class Answer:
    position: int
    item_id: str
    answer: str
    response_ms: int
    answered_at: int


@dataclass(frozen=True)
class Summary:
    started: int
    completed: int
    answers: int
    by_version: dict[int, tuple[int, int]]  # version -> (started, completed)


MakeAnswer = Callable[[Session], tuple[Answer, int]]


def _study(row: Any) -> Study:
    drawn_by = None if row.drawn_by is None else json.loads(row.drawn_by)
    return Study(row.id, StudySettings.model_validate_json(row.settings), row.spec_key, row.assignment_seed,
                 bool(row.is_open), row.sessions_started, row.created_at, drawn_by)


def _session(row: Any) -> Session:
    demographics = None if row.demographics is None else json.loads(row.demographics)
    return Session(row.id, row.study_id, row.number, row.version, row.created_at, demographics, row.completed_at,
                   row.answered)


def _with_count() -> Any:
    """Sessions with the number of their answers, in one statement (one round trip per request)."""
    answered = (select(func.count()).select_from(answers).where(answers.c.session_id == sessions.c.id)
                .scalar_subquery().label("answered"))
    return select(sessions, answered)


def _answer(row: Any) -> Answer:
    return Answer(row.position, row.item_id, row.answer, row.response_ms, row.answered_at)


class Store:
    def __init__(self, engine: Engine) -> None:
        self.engine = engine
        # A study's settings and model never change once created: participants' requests read them here.
        self._fixed: dict[str, Fixed] = {}
        self._settings_lock = threading.Lock()

    @contextlib.contextmanager
    def _write(self) -> Iterator[Connection]:
        """A transaction that writes: on SQLite it takes the write lock at BEGIN (IMMEDIATE), so a
        read-then-write cannot fail halfway because another connection wrote in between."""
        with self.engine.connect().execution_options(**IMMEDIATE) as connection, connection.begin():
            yield connection

    # -- studies -----------------------------------------------------------------------------

    def create_study(self, settings: StudySettings, spec_key: str, now: int, *,
                     drawn_by: dict[str, Any]) -> tuple[Study, str]:
        """A new study and its admin token (shown once, stored hashed); `drawn_by` is the model
        document of the service creating it."""
        study_id, token = new_study_id(), new_token()
        values = {"id": study_id, "admin_token_hash": token_hash(token), "settings": settings.model_dump_json(),
                  "spec_key": spec_key, "assignment_seed": secrets.randbelow(SEED_MAX),
                  "is_open": settings.open, "sessions_started": 0, "created_at": now,
                  "drawn_by": json.dumps(drawn_by, sort_keys=True)}
        with self._write() as connection:
            recent = connection.execute(select(func.count()).select_from(studies)
                                        .where(studies.c.created_at > now - RATE_WINDOW_MS)).scalar_one()
            if recent >= STUDIES_PER_MINUTE:
                raise TooManyStudies(f"{recent} studies were created in the last minute; the service takes at most "
                                     f"{STUDIES_PER_MINUTE} a minute", retry_after=30)
            connection.execute(insert(studies).values(values))
        return self.study(study_id), token

    def _row(self, study_id: str) -> Any:
        """The study's row, or UnknownStudy (for an id that cannot be one, without asking)."""
        if not valid_study_id(study_id):
            raise UnknownStudy()
        with self.engine.connect() as connection:
            row = connection.execute(select(studies).where(studies.c.id == study_id)).first()
        if row is None:
            raise UnknownStudy()
        return row

    def study(self, study_id: str) -> Study:
        return _study(self._row(study_id))

    def fixed(self, study_id: str) -> Fixed:
        """A study's settings and model, read from the database once per process (a bounded cache)."""
        with self._settings_lock:
            found = self._fixed.get(study_id)
        if found is None:
            study = self.study(study_id)
            found = Fixed(study.settings, study.drawn_by)
            with self._settings_lock:
                while len(self._fixed) >= SETTINGS_CACHE:
                    self._fixed.pop(next(iter(self._fixed)))
                self._fixed[study_id] = found
        return found

    def settings(self, study_id: str) -> StudySettings:
        return self.fixed(study_id).settings

    def admin_study(self, study_id: str, token: str | None) -> Study:
        """The study, if `token` is its admin token."""
        row = self._row(study_id)
        if token is None or not same_hash(row.admin_token_hash, token_hash(token)):
            raise NotAuthorized("this study's admin pages need its admin token (Authorization: Bearer ...)",
                                allowed="the admin token given when the study was created")
        return _study(row)

    def set_open(self, study_id: str, is_open: bool) -> None:
        with self._write() as connection:
            connection.execute(update(studies).where(studies.c.id == study_id).values(is_open=is_open))

    def delete_study(self, study_id: str) -> None:
        """The study with every session and answer (the foreign keys cascade)."""
        with self._write() as connection:
            connection.execute(delete(studies).where(studies.c.id == study_id))
        with self._settings_lock:
            self._fixed.pop(study_id, None)

    # -- sessions ----------------------------------------------------------------------------

    def start_session(self, study: Study, now: int, demographics: dict[str, Any] | None) -> tuple[Session, str]:
        """A new participant: the next arrival number, its version, and the participant's token.

        `demographics` is stored at once when the study asks for none ({}), else None.
        """
        settings, token = study.settings, new_token()
        with self._write() as connection:
            row = connection.execute(
                update(studies).where(studies.c.id == study.id)
                .values(sessions_started=studies.c.sessions_started + 1)
                .returning(studies.c.sessions_started, studies.c.is_open)).first()
            if row is None:
                raise UnknownStudy()
            if not row.is_open:
                raise StudyClosed("the study is closed to new participants", allowed="a study that is open")
            number = row.sessions_started
            if number > settings.max_participants:
                raise StudyFull(f"the study has had its {settings.max_participants} participants")
            recent = connection.execute(
                select(func.count()).select_from(sessions)
                .where(sessions.c.study_id == study.id, sessions.c.created_at > now - RATE_WINDOW_MS)).scalar_one()
            if recent >= settings.sessions_per_minute:
                raise TooManySessions(f"{recent} participants started in the last minute; the study takes at most "
                                      f"{settings.sessions_per_minute} a minute", retry_after=10)
            version = version_for(number, settings.spec.versions, settings.assignment, study.assignment_seed)
            values = {"study_id": study.id, "token_hash": token_hash(token), "number": number, "version": version,
                      "created_at": now, "completed_at": None,
                      "demographics": None if demographics is None else json.dumps(demographics)}
            session_id = connection.execute(insert(sessions).values(values).returning(sessions.c.id)).scalar_one()
        return Session(session_id, study.id, number, version, now, demographics, None, 0), token

    def session(self, study_id: str, token: str | None) -> Session:
        """The session this participant token opens, in this study only."""
        with self.engine.connect() as connection:
            return self._session(connection, study_id, token)

    @staticmethod
    def _session(connection: Connection, study_id: str, token: str | None) -> Session:
        if token is None or not valid_study_id(study_id):
            raise NotAuthorized("answering needs the participant's token (Authorization: Bearer ...)",
                                allowed="the token given when the session started")
        row = connection.execute(_with_count().where(sessions.c.token_hash == token_hash(token))).first()
        if row is None or row.study_id != study_id:
            raise NotAuthorized("this token opens no session of this study",
                                allowed="the token given when the session started")
        return _session(row)

    def set_demographics(self, session: Session, values: dict[str, Any]) -> Session:
        """Stores the answers once; the same answers again are accepted, different ones refused."""
        text = json.dumps(values, sort_keys=True)
        with self._write() as connection:
            done = connection.execute(
                update(sessions).where(sessions.c.id == session.id, sessions.c.demographics.is_(None))
                .values(demographics=text)).rowcount
            if not done:
                stored = connection.execute(select(sessions.c.demographics)
                                            .where(sessions.c.id == session.id)).scalar_one()
                if json.loads(stored) != values:
                    raise WrongStage("the demographic answers were given already and cannot be changed")
        return dataclasses.replace(session, demographics=values)

    # -- answers -----------------------------------------------------------------------------

    def answers(self, session_id: int) -> list[Answer]:
        with self.engine.connect() as connection:
            rows = connection.execute(select(answers).where(answers.c.session_id == session_id)
                                      .order_by(answers.c.position)).all()
        return [_answer(r) for r in rows]

    def add_answer(self, study_id: str, token: str | None, make: MakeAnswer) -> Session:
        """Stores the answer `make(session)` builds for the token's session, in one transaction; the
        session as it is afterwards. A resubmission of a stored answer changes nothing.

        `make` returns the answer and the number of items of the session's form, or raises. Only
        the next position can be answered (no going back, no skipping ahead); the last one
        completes the session.
        """
        try:
            with self._write() as connection:
                session = self._session(connection, study_id, token)
                answer, total = make(session)
                given = session.answered
                if answer.position <= given:
                    self._same_as_stored(connection, session, answer)
                    return session
                if answer.position != given + 1:
                    raise OutOfTurn(f"position {answer.position} is not being shown",
                                    allowed=f"position {given + 1}, the item being shown")
                connection.execute(insert(answers).values(session_id=session.id, **dataclasses.asdict(answer)))
                completed = session.completed_at
                if answer.position == total:
                    completed = answer.answered_at
                    connection.execute(update(sessions).where(sessions.c.id == session.id)
                                       .values(completed_at=completed))
        except IntegrityError:  # the same position arrived twice at once (PostgreSQL): one was stored
            with self.engine.connect() as connection:
                session = self._session(connection, study_id, token)
                self._same_as_stored(connection, session, answer)
            return session
        return dataclasses.replace(session, answered=given + 1, completed_at=completed)

    @staticmethod
    def _same_as_stored(connection: Any, session: Session, answer: Answer) -> None:
        stored = connection.execute(select(answers.c.answer).where(
            answers.c.session_id == session.id, answers.c.position == answer.position)).scalar_one()
        if stored != answer.answer:
            raise AlreadyAnswered(f"position {answer.position} was answered {stored!r}; answers cannot be changed",
                                  allowed=f"{stored!r} again (a resubmission), or the item being shown")

    # -- the researcher's view ---------------------------------------------------------------

    def summary(self, study_id: str) -> Summary:
        with self.engine.connect() as connection:
            rows = connection.execute(
                select(sessions.c.version, func.count(), func.count(sessions.c.completed_at))
                .where(sessions.c.study_id == study_id).group_by(sessions.c.version)).all()
            given = connection.execute(
                select(func.count()).select_from(answers.join(sessions))
                .where(sessions.c.study_id == study_id)).scalar_one()
        by_version = {int(v): (int(n), int(c)) for v, n, c in rows}
        return Summary(sum(n for n, _ in by_version.values()), sum(c for _, c in by_version.values()), given,
                       by_version)

    def export(self, study_id: str, batch: int = 500) -> Iterator[tuple[Session, list[Answer]]]:
        """Every session in arrival order with its answers in position order, read in batches."""
        after = 0
        while True:
            with self.engine.connect() as connection:
                rows = connection.execute(
                    _with_count().where(sessions.c.study_id == study_id, sessions.c.number > after)
                    .order_by(sessions.c.number).limit(batch)).all()
                if not rows:
                    return
                ids = [r.id for r in rows]
                given: dict[int, list[Answer]] = {i: [] for i in ids}
                for r in connection.execute(select(answers).where(answers.c.session_id.in_(ids))
                                            .order_by(answers.c.session_id, answers.c.position)):
                    given[r.session_id].append(_answer(r))
            for r in rows:
                yield _session(r), given[r.id]
            after = rows[-1].number
