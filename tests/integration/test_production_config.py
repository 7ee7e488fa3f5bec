"""Production files against the real services: the worker's health check pings a live worker
(and fails once it is gone); a PostgreSQL password with ``@ : / # %`` given by parts
(``SEAKEEP_DATABASE_*``, as docker-compose.yml does) connects and migrates."""
from __future__ import annotations

import base64
import hashlib
import hmac
import os
import socket
import subprocess
import sys
import time
import uuid

import psycopg
import pytest
from sqlalchemy import text

from api.db.migrate import current, head, upgrade
from api.db.session import make_engine
from api.settings import Settings
from tests.integration.conftest import PG_SERVER, _admin_connection
from tests.integration.worker_support import PROJECT_ROOT, Workers, service_env

pytestmark = pytest.mark.integration

#: every character that breaks a password pasted into a URL, and a space
NASTY_PASSWORD = "p@ss:w/rd#1%2? &=+x"


@pytest.fixture
def workers(settings_pg, tmp_path):
    pool = Workers(service_env(settings_pg, tmp_path), tmp_path)
    yield pool
    pool.close()


def health(settings_pg, *args: str) -> tuple[int, str, float]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
    env.update(SEAKEEP_DATABASE_URL=settings_pg.database_url, SEAKEEP_BROKER_URL=settings_pg.broker_url,
               SEAKEEP_QUEUE_NAME=settings_pg.queue_name)
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "worker.health", *args], cwd=PROJECT_ROOT, env=env,
                          capture_output=True, text=True, timeout=60)
    return done.returncode, done.stdout + done.stderr, time.monotonic() - start


def test_worker_health_check_answers_for_a_live_worker_and_fails_once_it_is_gone(settings_pg, workers):
    worker = workers.start()
    # the node of this very worker: other suites' workers on the same Redis share the host name
    node = f"seakeep-{worker.proc.pid}@{socket.gethostname()}"
    rc, out, took = health(settings_pg, "--node", node, "--timeout", "5")
    print(f"health check of a live worker: exit {rc} in {took:.2f} s: {out.strip()}")
    assert rc == 0 and node in out
    worker.kill()
    rc, out, took = health(settings_pg, "--node", node, "--timeout", "1")
    print(f"health check after SIGKILL: exit {rc} in {took:.2f} s: {out.strip()}")
    assert rc == 1 and "no worker" in out


def scram_matches(verifier: str, password: str) -> bool:
    """Whether ``password`` is the one PostgreSQL stored as ``verifier`` (pg_authid.rolpassword,
    ``SCRAM-SHA-256$<iterations>:<salt>$<StoredKey>:<ServerKey>``, RFC 5802/7677): the server
    here trusts loopback, so the test checks the password the client sends against the role's."""
    method, rest = verifier.split("$", 1)
    assert method == "SCRAM-SHA-256", method
    params, keys = rest.split("$")
    iterations, salt = params.split(":")
    stored_key = keys.split(":")[0]
    salted = hashlib.pbkdf2_hmac("sha256", password.encode(), base64.b64decode(salt), int(iterations))
    client_key = hmac.new(salted, b"Client Key", hashlib.sha256).digest()
    return hmac.compare_digest(hashlib.sha256(client_key).digest(), base64.b64decode(stored_key))


@pytest.fixture
def role_with_nasty_password():
    """A login role with NASTY_PASSWORD owning a fresh database (both dropped after the test)."""
    conn, _ = _admin_connection()
    name = f"seakeep_pw_{uuid.uuid4().hex[:10]}"
    with conn:
        conn.execute("SET password_encryption = 'scram-sha-256'")
        conn.execute(psycopg.sql.SQL("CREATE ROLE {} LOGIN PASSWORD {}").format(
            psycopg.sql.Identifier(name), psycopg.sql.Literal(NASTY_PASSWORD)))
        conn.execute(psycopg.sql.SQL("CREATE DATABASE {} OWNER {}").format(
            psycopg.sql.Identifier(name), psycopg.sql.Identifier(name)))
        verifier = conn.execute("SELECT rolpassword FROM pg_authid WHERE rolname = %s", (name,)).fetchone()[0]
    try:
        yield name, verifier
    finally:
        conn, _ = _admin_connection()
        with conn:
            conn.execute(psycopg.sql.SQL("DROP DATABASE IF EXISTS {} WITH (FORCE)").format(psycopg.sql.Identifier(name)))
            conn.execute(psycopg.sql.SQL("DROP ROLE IF EXISTS {}").format(psycopg.sql.Identifier(name)))


def test_a_password_with_url_characters_given_by_parts_connects_and_migrates(role_with_nasty_password, monkeypatch):
    name, verifier = role_with_nasty_password
    host, port = PG_SERVER.rsplit(":", 1)
    for key in list(os.environ):
        if key.startswith("SEAKEEP_"):
            monkeypatch.delenv(key)
    # the variables docker-compose.yml sets, the password as it is
    monkeypatch.setenv("SEAKEEP_ENVIRONMENT", "production")
    monkeypatch.setenv("SEAKEEP_BROKER_URL", "redis://127.0.0.1:6379/15")
    for part, value in (("HOST", host), ("PORT", port), ("USER", name), ("PASSWORD", NASTY_PASSWORD), ("NAME", name)):
        monkeypatch.setenv(f"SEAKEEP_DATABASE_{part}", value)
    settings = Settings()
    assert NASTY_PASSWORD not in settings.database_url  # URL-quoted, not pasted
    engine = make_engine(settings.database_url)
    try:
        with engine.connect() as conn:
            assert conn.execute(text("SELECT current_user, current_database()")).one() == (name, name)
            sent = conn.connection.dbapi_connection.info.password
        assert sent == NASTY_PASSWORD and scram_matches(verifier, sent)
        assert not scram_matches(verifier, "p")  # the check can fail
        upgrade(settings.database_url)  # alembic too (no '%' interpolation of the URL)
        assert current(settings.database_url) == head()
    finally:
        engine.dispose()


def test_the_url_and_the_parts_together_are_refused_unless_they_agree() -> None:
    parts = {"database_host": "db", "database_user": "u", "database_password": "a@b", "database_name": "x"}
    with pytest.raises(ValueError, match="not both"):
        Settings(database_url="postgresql+psycopg://other@db/x", **parts)
    built = Settings(**parts).database_url
    assert built == "postgresql+psycopg://u:a%40b@db:5432/x"
    assert Settings(database_url=built, **parts).database_url == built  # serve -> embedded worker
