"""Each study keeps the model its faces are drawn with.

A face is drawn from its parameters on every request, so the parameters a study stores
show its participants the same drawings only while the service runs the same model. The
model document (`app.versions.model_document`) is stored when the study is created; studies
created before this revision have none (null: not recorded).

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-22
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    with op.batch_alter_table("studies") as batch:
        batch.add_column(sa.Column("drawn_by", sa.Text(), nullable=True))


def downgrade() -> None:
    with op.batch_alter_table("studies") as batch:
        batch.drop_column("drawn_by")
