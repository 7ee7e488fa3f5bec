"""Migrations build the schema of the models from an empty database and take it away again."""
from __future__ import annotations

import pytest
from alembic.autogenerate import compare_metadata
from alembic.runtime.migration import MigrationContext
from sqlalchemy import inspect

from api.db import migrate
from api.db.models import Base
from api.db.session import make_engine

pytestmark = pytest.mark.integration

TABLES = {"api_keys", "hulls", "jobs", "results", "result_arrays", "idempotency_keys", "admin_sessions",
          "plot_cache", "lookup_chunks", "lookup_tables"}


def _tables_and_diff(url: str) -> tuple[set[str], list]:
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            tables = set(inspect(conn).get_table_names()) - {"alembic_version"}
            diff = compare_metadata(MigrationContext.configure(conn, opts={"compare_type": True}), Base.metadata)
        return tables, diff
    finally:
        engine.dispose()


def _roundtrip(url: str) -> None:
    assert migrate.current(url) is None and not migrate.is_up_to_date(url)
    migrate.upgrade(url)
    assert migrate.current(url) == migrate.head() and migrate.is_up_to_date(url)
    tables, diff = _tables_and_diff(url)
    assert tables == TABLES
    assert diff == [], f"models and migrations disagree: {diff}"
    migrate.downgrade(url, "base")
    assert migrate.current(url) is None
    assert _tables_and_diff(url)[0] == set()
    migrate.upgrade(url)  # and up again: downgrade left nothing behind that blocks it
    assert migrate.is_up_to_date(url)


def test_postgresql_upgrade_to_head_and_back_to_base(empty_pg_url):
    _roundtrip(empty_pg_url)


def test_sqlite_upgrade_to_head_and_back_to_base(tmp_path):
    _roundtrip(f"sqlite:///{tmp_path}/seakeep.db")


def test_migrate_cli_reports_the_revision(tmp_path, capsys):
    url = f"sqlite:///{tmp_path}/cli.db"
    assert migrate.main(["--database-url", url]) == 0
    assert migrate.head() in capsys.readouterr().out
    assert migrate.main(["--database-url", url, "--downgrade", "base"]) == 0
    assert migrate.current(url) is None


def _job_with_old_hash(url: str, spec: dict) -> str:
    """A job stored at 0006 with its spec hashed in the json.dumps form of that release."""
    from api.db.models import new_id, utcnow
    from api.jsonutil import sha256_of

    migrate.upgrade(url, "0006")
    job_id = new_id()
    engine = make_engine(url)
    try:
        with engine.begin() as conn:
            conn.execute(Base.metadata.tables["jobs"].insert().values(
                id=job_id, owner="alice", kind="frequency_domain", status="succeeded", progress=1.0,
                progress_message="", attempts=1, max_attempts=3, cancel_requested=False, spec=spec,
                spec_hash=sha256_of(spec), created_at=utcnow()))
    finally:
        engine.dispose()
    return job_id


def _stored_hash(url: str, job_id: str) -> str:
    engine = make_engine(url)
    try:
        with engine.connect() as conn:
            table = Base.metadata.tables["jobs"]
            return conn.execute(table.select().with_only_columns(table.c.spec_hash)
                                .where(table.c.id == job_id)).scalar_one()
    finally:
        engine.dispose()


@pytest.mark.parametrize("backend", ["postgresql", "sqlite"])
def test_0007_rehashes_stored_specs_in_the_submission_form_and_back(backend, empty_pg_url, tmp_path):
    # a float with an exponent and non-ASCII text: the two canonical forms differ on both
    from api.jsonutil import sha256_of, spec_hash

    url = empty_pg_url if backend == "postgresql" else f"sqlite:///{tmp_path}/seakeep.db"
    spec = {"hull": {"name": "Wigley \u00e9", "offsets": [[1e-07, 0.5], [2.5e-05, 1.0]]}, "mass": {"kg": 1234.5}}
    assert spec_hash(spec) != sha256_of(spec)
    job_id = _job_with_old_hash(url, spec)
    migrate.upgrade(url)
    assert _stored_hash(url, job_id) == spec_hash(spec)  # an identical case submitted now finds it
    migrate.downgrade(url, "0006")
    assert _stored_hash(url, job_id) == sha256_of(spec)
