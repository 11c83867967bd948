"""The studies database's tables (SQLAlchemy Core), as the migrations leave them.

The migrations in `app/studies/migrations/versions` create and change the tables; this
module describes the result for the queries, and a test checks the two agree (Alembic's
autogenerate comparison finds nothing to do after `upgrade head`).

Times are integer milliseconds since the Unix epoch, UTC: the same in SQLite and PostgreSQL
and compared without time-zone conversions. Nothing identifies a person: no IP address, no
user agent, no name; a participant is a random token (stored hashed) and an arrival number.
"""

from __future__ import annotations

from sqlalchemy import (
    BigInteger,
    Boolean,
    Column,
    ForeignKey,
    Index,
    Integer,
    MetaData,
    String,
    Table,
    Text,
    UniqueConstraint,
)

NAMING = {
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}
metadata = MetaData(naming_convention=NAMING)

studies = Table(
    "studies", metadata,
    Column("id", String(32), primary_key=True),  # secrets.token_urlsafe(16): 128 random bits
    Column("admin_token_hash", String(64), nullable=False),  # SHA-256 hex of the admin token
    Column("settings", Text, nullable=False),  # StudySettings as JSON
    Column("spec_key", String(64), nullable=False),  # app.forms.spec_key of its FormSpec
    Column("assignment_seed", BigInteger, nullable=False),  # permuted blocks (app.studies.assign)
    Column("is_open", Boolean, nullable=False),
    Column("sessions_started", Integer, nullable=False),  # arrival counter: the next number - 1
    Column("created_at", BigInteger, nullable=False),
    # app.versions.model_document as JSON when the study was created; null for studies created
    # before the model was kept (revision 0002).
    Column("drawn_by", Text, nullable=True),
)

sessions = Table(
    "sessions", metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("study_id", String(32), ForeignKey("studies.id", ondelete="CASCADE"), nullable=False),
    Column("token_hash", String(64), nullable=False),  # SHA-256 hex of the participant's token
    Column("number", Integer, nullable=False),  # arrival order within the study: respondent P0001...
    Column("version", Integer, nullable=False),
    Column("created_at", BigInteger, nullable=False),
    Column("demographics", Text, nullable=True),  # JSON of the checked answers; null until given
    Column("completed_at", BigInteger, nullable=True),
    UniqueConstraint("token_hash"),
    UniqueConstraint("study_id", "number"),
    Index(None, "study_id", "created_at"),  # the per-study rate limit counts recent sessions
)

answers = Table(
    "answers", metadata,
    Column("session_id", Integer, ForeignKey("sessions.id", ondelete="CASCADE"), primary_key=True),
    Column("position", Integer, primary_key=True),  # 1-based, as in the version's items
    Column("item_id", String(16), nullable=False),
    Column("answer", String(16), nullable=False),  # an emotion, dont_know or timeout
    Column("response_ms", Integer, nullable=False),  # from the face shown to the click, in the browser
    Column("answered_at", BigInteger, nullable=False),
)
