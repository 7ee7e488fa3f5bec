"""Dashboard sessions (table admin_sessions) and rendered plots (table plot_cache).

Revision ID: 0005
Revises: 0003
Create Date: 2026-12-22

``admin_sessions``: one row per dashboard login (api.admin.web_session); only the sha256 of the
cookie's token is stored; the row goes with logout, expiry or its key (ON DELETE CASCADE), and a
revoked key's sessions are refused at once (the look-up joins the key). ``plot_cache``: the SVG
of each plot of a succeeded job, zlib-compressed, keyed by job, plot name and solver version
(api.plots.cache); a job's result never changes, so rows are never invalidated, only deleted
with their job.

Reversible: downgrade drops both tables (sessions end, plots are rendered again on demand).
"""
from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0005"
down_revision = "0003"
branch_labels = None
depends_on = None


def _ts(name: str) -> sa.Column:
    return sa.Column(name, sa.DateTime(timezone=True), nullable=False)


def upgrade() -> None:
    op.create_table(
        "admin_sessions",
        sa.Column("token_hash", sa.String(64), nullable=False),
        sa.Column("key_id", sa.String(36), nullable=False),
        sa.Column("csrf_token", sa.String(64), nullable=False),
        _ts("created_at"),
        _ts("expires_at"),
        sa.PrimaryKeyConstraint("token_hash", name="pk_admin_sessions"),
        sa.ForeignKeyConstraint(["key_id"], ["api_keys.id"], name="fk_admin_sessions_key_id_api_keys",
                                ondelete="CASCADE"),
    )
    op.create_index("ix_admin_sessions_expires_at", "admin_sessions", ["expires_at"])
    op.create_table(
        "plot_cache",
        sa.Column("job_id", sa.String(36), nullable=False),
        sa.Column("name", sa.String(300), nullable=False),
        sa.Column("solver_version", sa.String(40), nullable=False),
        sa.Column("svg_zlib", sa.LargeBinary(), nullable=False),
        sa.Column("render_s", sa.Float(), nullable=False),
        _ts("created_at"),
        sa.PrimaryKeyConstraint("job_id", "name", "solver_version", name="pk_plot_cache"),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], name="fk_plot_cache_job_id_jobs", ondelete="CASCADE"),
    )


def downgrade() -> None:
    op.drop_table("plot_cache")
    op.drop_index("ix_admin_sessions_expires_at", table_name="admin_sessions")
    op.drop_table("admin_sessions")
