"""The studies database: set up by the service itself, migrated to the newest schema, SQLite tuned."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import inspect, text

from app.config import ConfigError, load_settings
from app.studies.database import (
    DatabaseError,
    alembic_config,
    connect,
    current_revision,
    database_url,
    head_revision,
    migrate,
)
from app.studies.model import StudySettings
from app.studies.schema import metadata
from app.studies.store import Store
from app.versions import model_document
from tests.studies.postgres import free_port


def test_a_fresh_database_is_set_up_to_the_newest_schema(database_url: str) -> None:
    engine = connect(database_url_of(database_url))
    assert current_revision(engine) is None
    assert migrate(engine) == head_revision() == current_revision(engine)
    assert migrate(engine) == head_revision()  # a second start changes nothing
    with engine.connect() as connection:
        differences = compare_metadata(MigrationContext.configure(connection, opts={"compare_type": True}), metadata)
        assert set(inspect(connection).get_table_names()) == {"alembic_version", "studies", "sessions", "answers"}
    engine.dispose()
    assert differences == []  # the migrations build exactly what app/studies/schema.py describes


def test_migrations_go_down_and_up_again(database_url: str) -> None:
    engine = connect(database_url_of(database_url))
    migrate(engine)
    with engine.connect() as connection:
        command.downgrade(alembic_config(connection), "base")
        connection.commit()
        assert set(inspect(connection).get_table_names()) <= {"alembic_version"}
    assert migrate(engine) == head_revision()
    engine.dispose()


def test_a_study_made_before_studies_kept_their_model_survives_the_upgrade(database_url: str) -> None:
    engine = connect(database_url_of(database_url))
    with engine.connect() as connection:
        command.upgrade(alembic_config(connection), "0001")
        connection.commit()
        connection.execute(text(
            "INSERT INTO studies (id, admin_token_hash, settings, spec_key, assignment_seed, is_open, "
            "sessions_started, created_at) VALUES (:id, :h, :settings, :key, 1, :open, 0, 0)"),
            {"id": "A" * 22, "h": "0" * 64, "settings": StudySettings(title="t").model_dump_json(),
             "key": "k" * 64, "open": True})
        connection.commit()
    assert migrate(engine) == head_revision() == "0002"
    store = Store(engine)
    assert store.study("A" * 22).drawn_by is None and store.fixed("A" * 22).drawn_by is None
    made, _ = store.create_study(StudySettings(title="u"), "k" * 64, 1, drawn_by=model_document())
    assert store.study(made.id).drawn_by == model_document()
    with engine.connect() as connection:
        command.downgrade(alembic_config(connection), "0001")
        connection.commit()
        assert "drawn_by" not in {c["name"] for c in inspect(connection).get_columns("studies")}
        assert connection.execute(text("SELECT count(*) FROM studies")).scalar_one() == 2
    assert migrate(engine) == head_revision()
    engine.dispose()


def test_workers_starting_together_migrate_once(database_url: str) -> None:
    engines = [connect(database_url_of(database_url)) for _ in range(4)]
    results: list[object] = []
    threads = [threading.Thread(target=lambda e=e: results.append(_try(migrate, e))) for e in engines]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e in engines:
        e.dispose()
    assert results == [head_revision()] * 4


def _try(fn, *args):
    try:
        return fn(*args)
    except Exception as exc:  # noqa: BLE001 - reported as the result
        return exc


def database_url_of(url: str) -> str:
    return database_url(url, ".")


def test_sqlite_runs_in_wal_mode_with_foreign_keys_and_full_sync(tmp_path: Path) -> None:
    engine = connect(database_url(None, tmp_path))
    migrate(engine)
    with engine.connect() as c:
        pragmas = {p: c.exec_driver_sql(f"PRAGMA {p}").scalar() for p in
                   ("journal_mode", "foreign_keys", "synchronous", "busy_timeout")}
    engine.dispose()
    assert pragmas == {"journal_mode": "wal", "foreign_keys": 1, "synchronous": 2, "busy_timeout": 10000}
    assert (tmp_path / "studies.db").is_file()


@pytest.mark.parametrize(("configured", "expected"), [
    (None, "sqlite:///{dir}/studies.db"),
    ("sqlite:////srv/studies.db", "sqlite:////srv/studies.db"),
    ("postgresql://u:p@db:5432/s", "postgresql+psycopg://u:p@db:5432/s"),
    ("postgres://u@db/s", "postgresql+psycopg://u@db/s"),
    ("postgresql+psycopg://u@db/s", "postgresql+psycopg://u@db/s"),
])
def test_database_urls(tmp_path: Path, configured: str | None, expected: str) -> None:
    assert database_url(configured, tmp_path) == expected.format(dir=tmp_path.resolve())


@pytest.mark.parametrize("value", ["mysql://db/s", "studies.db", "http://db"])
def test_the_setting_names_itself(value: str) -> None:
    with pytest.raises(ConfigError, match="FACESTIM_DATABASE_URL"):
        load_settings({"FACESTIM_DATABASE_URL": value})
    assert load_settings({"FACESTIM_DATABASE_URL": "postgresql://u@h/d"}).database_url == "postgresql://u@h/d"


def test_a_database_that_cannot_be_reached_stops_the_start() -> None:
    engine = connect(database_url(f"postgresql://facestim:hunter2@127.0.0.1:{free_port()}/studies", "."))
    with pytest.raises(DatabaseError, match="cannot set up the studies database") as info:
        migrate(engine)
    assert "hunter2" not in str(info.value)


def test_a_service_with_an_unusable_database_does_not_start(tmp_path: Path) -> None:
    from fastapi.testclient import TestClient

    from app.api.app import create_app
    from app.config import Settings
    from tests.conftest import TEST_SECRET

    blocker = tmp_path / "not-a-folder"
    blocker.write_text("")
    app = create_app(Settings(secret=TEST_SECRET, data_dir=str(blocker)))
    with pytest.raises((DatabaseError, OSError)), TestClient(app):
        pass
