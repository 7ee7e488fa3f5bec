"""jobs.spec_hash re-computed in the canonical form of api.jsonutil.spec_json (orjson, sorted keys).

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-24

Submission encodes a case's spec with orjson instead of ``json.dumps(sort_keys=True)`` (0.06
against 0.99 ms a POST; issue 13 item 10). The two texts differ for floats with an exponent and
non-ASCII text, so a spec hashed before would not be found by the reuse check of an identical
case: the hash of every job is re-computed here from its stored spec, in batches. Hashes
recorded elsewhere (result provenance, ``lookup_tables.spec_hash``) are records of their time
and stay as they are. (On PostgreSQL the spec is JSONB: a float of 1e16 or more comes back as
an integer and would hash differently, in either form; a case has none, its lengths and masses
are bounded far below.)

The two canonical forms are written out here (not imported), so that this migration keeps
doing what it did when the application code moves on.

Reversible: downgrade re-computes the hashes in the ``json.dumps`` form.
"""
from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from typing import Any

import orjson
import sqlalchemy as sa
from alembic import op

revision = "0007"
down_revision = "0006"
branch_labels = None
depends_on = None

BATCH = 500


def _orjson_text(spec: dict[str, Any]) -> str:
    return orjson.dumps(spec, option=orjson.OPT_SORT_KEYS).decode()


def _json_text(spec: dict[str, Any]) -> str:
    return json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _rehash(text_of: Callable[[dict[str, Any]], str]) -> None:
    bind = op.get_bind()
    jobs = sa.table("jobs", sa.column("id", sa.String), sa.column("spec", sa.JSON), sa.column("spec_hash", sa.String))
    last = ""
    while True:
        rows = bind.execute(sa.select(jobs.c.id, jobs.c.spec).where(jobs.c.id > last)
                            .order_by(jobs.c.id).limit(BATCH)).all()
        if not rows:
            return
        changes = []
        for job_id, spec in rows:
            spec = json.loads(spec) if isinstance(spec, str) else spec
            canonical = {k: v for k, v in spec.items() if k != "force"}
            changes.append({"job_id": job_id, "digest": hashlib.sha256(text_of(canonical).encode()).hexdigest()})
        bind.execute(jobs.update().where(jobs.c.id == sa.bindparam("job_id"))
                     .values(spec_hash=sa.bindparam("digest")), changes)
        last = rows[-1][0]


def upgrade() -> None:
    _rehash(_orjson_text)


def downgrade() -> None:
    _rehash(_json_text)
