"""Readiness checks: the database answers (and is not behind this build's migrations), the broker answers."""
from __future__ import annotations

import logging
from typing import Any

from sqlalchemy import create_engine, text

from api.settings import Settings

log = logging.getLogger(__name__)

TIMEOUT_S = 3.0


def check_database(app: Any) -> tuple[bool, str]:
    """(ready, what to report): the database answers and is not behind this build's migrations.

    At the head revision: "ok". At an older revision this build ships (or none): not ready, run
    ``seakeep migrate``. At a revision this build does not know, a newer build migrated it during a
    rolling upgrade: still ready (this build's pods keep serving until they are replaced), and the
    report says the revision.
    """
    from alembic.runtime.migration import MigrationContext

    from api.db.migrate import schema_state

    try:
        with app.state.sessionmaker() as session:
            session.execute(text("SELECT 1"))
            revision = MigrationContext.configure(session.connection()).get_current_revision()
    except Exception:  # noqa: BLE001 - /readyz is public: the details (hosts, users) go to the log
        log.warning("readiness: database check failed", exc_info=True)
        return False, "database unreachable"
    state = schema_state(revision)  # the one rule of every process (api.db.migrate)
    return state.ready, state.report


def check_broker(settings: Settings) -> str | None:
    """None when the broker answers: Redis PING, or a connection to the embedded SQL broker."""
    url = settings.broker_url
    try:
        if url.startswith(("redis://", "rediss://")):
            import redis

            client = redis.Redis.from_url(url, socket_connect_timeout=TIMEOUT_S, socket_timeout=TIMEOUT_S)
            try:
                client.ping()
            finally:
                client.close()
        elif url.startswith(("sqla+", "sqlalchemy+")):
            engine = create_engine(url.split("+", 1)[1])
            try:
                with engine.connect() as conn:
                    conn.execute(text("SELECT 1"))
            finally:
                engine.dispose()
        else:
            return f"unsupported broker scheme in {url.split(':', 1)[0]!r}"
    except Exception:  # noqa: BLE001 - /readyz is public: the details (hosts, passwords) go to the log
        log.warning("readiness: broker check failed", exc_info=True)
        return "broker unreachable"
    return None
