"""Results as arrays: table result_arrays (one row per named array chunk) and results.storage.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-21

Existing results keep their whole document in ``results.document`` and are marked
``storage = 'document'`` (served as before); new ones store a skeleton there
(``storage = 'arrays'``) and their arrays in ``result_arrays`` (api.results.store).

Reversible without loss: downgrade first writes every array back into its skeleton (the
whole document in ``results.document`` again), then drops the table and the column.
"""
from __future__ import annotations

import io
import zlib
from typing import Any

import sqlalchemy as sa
from alembic import op
from sqlalchemy.dialects import postgresql

revision = "0003"
down_revision = "0002"
branch_labels = None
depends_on = None

JSON = sa.JSON().with_variant(postgresql.JSONB(), "postgresql")


def upgrade() -> None:
    op.add_column("results", sa.Column("storage", sa.String(20), nullable=False, server_default="document"))
    op.create_table(
        "result_arrays",
        sa.Column("job_id", sa.String(36), nullable=False),
        sa.Column("name", sa.String(300), nullable=False),
        sa.Column("chunk", sa.Integer(), nullable=False),
        sa.Column("start", sa.Integer(), nullable=False),
        sa.Column("dims", JSON, nullable=False),
        sa.Column("shape", JSON, nullable=False),
        sa.Column("dtype", sa.String(20), nullable=False),
        sa.Column("codec", sa.String(20), nullable=False),
        sa.Column("data", sa.LargeBinary(), nullable=False),
        sa.PrimaryKeyConstraint("job_id", "name", "chunk", name="pk_result_arrays"),
        sa.ForeignKeyConstraint(["job_id"], ["jobs.id"], name="fk_result_arrays_job_id_jobs", ondelete="CASCADE"),
    )


def _decode(blob: bytes) -> list[Any]:
    """A ``npy+zlib`` array as nested lists (the codec of api.results.arrays at this revision)."""
    import numpy as np

    return np.lib.format.read_array(io.BytesIO(zlib.decompress(blob)), allow_pickle=False).tolist()


def _join(value: Any, arrays: dict[str, list[Any]]) -> Any:
    if isinstance(value, dict):
        if len(value) == 1 and "$array" in value:
            return arrays[value["$array"]]
        return {k: _join(v, arrays) for k, v in value.items()}
    if isinstance(value, list):
        return [_join(v, arrays) for v in value]
    return value


def downgrade() -> None:
    bind = op.get_bind()
    results = sa.table("results", sa.column("id", sa.String), sa.column("job_id", sa.String),
                       sa.column("document", JSON), sa.column("storage", sa.String))
    arrays = sa.table("result_arrays", sa.column("job_id", sa.String), sa.column("name", sa.String),
                      sa.column("chunk", sa.Integer), sa.column("data", sa.LargeBinary))
    rows = bind.execute(sa.select(results.c.id, results.c.job_id, results.c.document)
                        .where(results.c.storage == "arrays")).all()
    for result_id, job_id, skeleton in rows:  # one result at a time: memory of one document
        parts: dict[str, list[Any]] = {}
        for name, _, data in bind.execute(sa.select(arrays.c.name, arrays.c.chunk, arrays.c.data)
                                          .where(arrays.c.job_id == job_id).order_by(arrays.c.name, arrays.c.chunk)):
            parts.setdefault(name, []).extend(_decode(bytes(data)))
        bind.execute(results.update().where(results.c.id == result_id).values(document=_join(skeleton, parts)))
    op.drop_table("result_arrays")
    with op.batch_alter_table("results") as batch:  # SQLite drops a column by copying the table
        batch.drop_column("storage")
