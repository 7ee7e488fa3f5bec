"""One schema rule for every process (issue 13 item 9, rolling upgrades): a database at an
older revision this build ships is refused with "run `seakeep migrate`"; a revision this build
does not know (a newer release migrated it) is accepted with a log line. ``seakeep worker``,
``seakeep keys``, ``seakeep serve`` and ``/readyz`` all apply ``api.db.migrate.check_schema``,
on SQLite and on PostgreSQL. Before, an older worker and ``seakeep keys`` refused the newer
database ("not at the current schema revision"; on SQLite a traceback) while serve accepted it.
"""
from __future__ import annotations

import logging

import pytest
from fastapi.testclient import TestClient

from api import server
from api.app import create_app
from api.auth import keys_cli
from api.db import migrate
from api.db.session import dispose_engines
from api.settings import reset_settings
from test_api_health import _at_revision as at_revision  # 0001, then stamped as a newer build's
from worker import cli as worker_cli

pytestmark = pytest.mark.integration

NEWER = "9999_from_a_newer_build"


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request, tmp_path, monkeypatch):
    """An empty database of each kind, and the environment of the CLIs pointing at it."""
    url = (f"sqlite:///{tmp_path}/seakeep.db" if request.param == "sqlite"
           else request.getfixturevalue("empty_pg_url"))
    for name in [n for n in __import__("os").environ if n.startswith("SEAKEEP_")]:
        monkeypatch.delenv(name)
    monkeypatch.setenv("SEAKEEP_HOME", str(tmp_path))
    monkeypatch.setenv("SEAKEEP_DATABASE_URL", url)
    monkeypatch.setenv("SEAKEEP_BROKER_URL", f"sqla+sqlite:///{tmp_path}/broker.db")
    reset_settings()
    yield url
    reset_settings()
    dispose_engines()


def test_a_revision_from_a_newer_release_is_accepted_everywhere_with_a_log_line(db_url, capsys, caplog):
    at_revision(db_url, NEWER)
    caplog.set_level(logging.INFO, logger="api.db.migrate")
    assert migrate.schema_ready("seakeep worker", db_url, doing="running jobs")
    assert keys_cli.main(["create", "--scopes", "admin"]) == 0  # the SQLite traceback is gone
    err = capsys.readouterr().err
    assert f"at revision {NEWER}, newer than this build's {migrate.head()}" in err
    assert "running jobs" in err and "managing keys" in err
    assert NEWER in server.check_migrations(server.get_settings()) and NEWER in caplog.text
    with TestClient(create_app(server.get_settings())) as client:
        ready = client.get("/readyz").json()
    assert NEWER in ready["checks"]["database"] and ready["checks"]["database"].startswith("ok")
    assert migrate.current(db_url) == NEWER  # nobody tried to "upgrade" it


def test_a_known_older_revision_is_refused_naming_seakeep_migrate(db_url, capsys):
    at_revision(db_url, "0001")
    with TestClient(create_app(server.get_settings())) as client:
        r = client.get("/readyz")
    assert r.status_code == 503 and "run `seakeep migrate`" in r.json()["checks"]["database"]
    if db_url.startswith("sqlite"):
        # the embedded database is migrated on the spot by the programs that use it
        assert keys_cli.main(["list"]) == 0 and migrate.current(db_url) == migrate.head()
        return
    assert worker_cli.worker_main([]) == worker_cli.EXIT_FAILED  # refused before Celery starts
    assert keys_cli.main(["list"]) == 1
    with pytest.raises(server.NotMigrated, match="run `seakeep migrate`"):
        server.check_migrations(server.get_settings())
    err = capsys.readouterr().err
    assert err.count("older than this build's") == 2 and err.count("run `seakeep migrate`") == 2
    assert "Traceback" not in err and "postgresql" not in err  # one line, no URL
    assert migrate.current(db_url) == "0001"  # never migrated behind the operator's back
