"""Added-resistance lookup tables (issue 11): tables lookup_chunks and lookup_tables.

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-23

``lookup_chunks``: one row per chunk (a block of speeds) of a ``lookup_table`` job, with the
job's own lifecycle columns (status, attempts as the fencing token, worker, heartbeat), so the
sweeper's rules apply to chunks too (worker.lookup_sweep); the chunk's arrays are
``result_arrays`` rows of its job (chunk = the chunk's index, start = its first speed).
``lookup_tables``: one row per assembled table (api.lookups), its grid, conventions and
provenance; the arrays stay those of the job. Versioned per owner and hull by ``version``, with
the spec hash and solver version.

Reversible: downgrade drops both tables (the jobs and their result arrays stay).
"""
from __future__ import annotations

import sqlalchemy as sa
from alembic import op
from sqlalchemy.dialects import postgresql

revision = "0006"
down_revision = "0005"
branch_labels = None
depends_on = None

JSON = sa.JSON().with_variant(postgresql.JSONB(), "postgresql")


def _ts(name: str, nullable: bool = True) -> sa.Column:
    return sa.Column(name, sa.DateTime(timezone=True), nullable=nullable)


def upgrade() -> None:
    op.create_table(
        "lookup_chunks",
        sa.Column("job_id", sa.String(36), nullable=False),
        sa.Column("chunk", sa.Integer(), nullable=False),
        sa.Column("speed_start", sa.Integer(), nullable=False),
        sa.Column("speed_stop", sa.Integer(), nullable=False),
        sa.Column("status", sa.String(20), nullable=False),
        sa.Column("attempts", sa.Integer(), nullable=False),
        sa.Column("worker", sa.String(200), nullable=True),
        _ts("heartbeat_at"),
        _ts("enqueued_at"),
        _ts("started_at"),
        _ts("finished_at"),
        sa.Column("elapsed_s", sa.Float(), nullable=True),
        sa.Column("error", JSON, nullable=True),
        sa.PrimaryKeyConstraint("job_id", "chunk", name="pk_lookup_chunks"),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], name="fk_lookup_chunks_job_id_jobs", ondelete="CASCADE"),
        sa.CheckConstraint("status IN ('queued', 'running', 'done', 'failed', 'cancelled')",
                           name="ck_lookup_chunks_status"),
    )
    op.create_index("ix_lookup_chunks_status", "lookup_chunks", ["status"])
    op.create_table(
        "lookup_tables",
        sa.Column("id", sa.String(36), nullable=False),
        sa.Column("job_id", sa.String(36), nullable=False),
        sa.Column("owner", sa.String(200), nullable=False),
        sa.Column("hull_id", sa.String(36), nullable=True),
        sa.Column("hull_name", sa.String(200), nullable=False),
        sa.Column("hull_hash", sa.String(64), nullable=False),
        sa.Column("spec_hash", sa.String(64), nullable=False),
        sa.Column("solver_version", sa.String(40), nullable=False),
        sa.Column("version", sa.Integer(), nullable=False),
        sa.Column("method", sa.String(40), nullable=False),
        sa.Column("description", JSON, nullable=False),
        _ts("created_at", nullable=False),
        sa.PrimaryKeyConstraint("id", name="pk_lookup_tables"),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], name="fk_lookup_tables_job_id_jobs", ondelete="CASCADE"),
        sa.UniqueConstraint("job_id", name="uq_lookup_tables_job_id"),
    )
    op.create_index("ix_lookup_tables_owner_created_at", "lookup_tables", ["owner", "created_at"])


def downgrade() -> None:
    op.drop_index("ix_lookup_tables_owner_created_at", table_name="lookup_tables")
    op.drop_table("lookup_tables")
    op.drop_index("ix_lookup_chunks_status", table_name="lookup_chunks")
    op.drop_table("lookup_chunks")
