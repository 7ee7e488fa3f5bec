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
