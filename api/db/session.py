"""Engines and sessions shared by the API (one session per request) and the worker.

``session_scope()`` commits on success and rolls back on an exception. SQLite (the embedded
default) runs in WAL mode with a busy timeout, because the API process and the worker process
write the same file.
"""
from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from sqlalchemy import Connection, Engine, create_engine, event, exc as sa_exc
from sqlalchemy.engine import make_url
from sqlalchemy.orm import Session, sessionmaker

from api.settings import Settings, get_settings

#: Milliseconds a SQLite writer waits for the other process's lock before failing.
SQLITE_BUSY_TIMEOUT_MS = 15_000
#: Connections of one engine (SQLAlchemy's defaults, stated because ``api.db.admission`` admits
#: at most ``POOL_SIZE + POOL_MAX_OVERFLOW`` requests at once to the routes that use the database).
POOL_SIZE = 5
POOL_MAX_OVERFLOW = 10
#: Execution options of a connection whose statements each commit by themselves (no BEGIN and
#: COMMIT round trips: ``session.connection(execution_options=AUTOCOMMIT)`` at the start of a
#: transaction); the pool resets the connection's isolation level when it is returned.
AUTOCOMMIT = {"isolation_level": "AUTOCOMMIT"}
#: Seconds to wait for a PostgreSQL connection (unless the URL sets ``connect_timeout``).
PG_CONNECT_TIMEOUT_S = 5


class EncodedJSON(dict):  # type: ignore[type-arg]
    """A JSON object that carries its JSON text: a JSON column stores that text as it is.

    A job's 13 kB spec is encoded once, for its hash (``api.jsonutil.canonical_json``), and the
    INSERT sends the same text instead of encoding the object a second time. The text must be
    the encoding of the object (build it with :meth:`of`)."""

    __slots__ = ("text",)

    @classmethod
    def of(cls, value: dict[str, Any], text: str) -> "EncodedJSON":
        out = cls(value)
        out.text = text
        return out


def _json_serializer(value: Any) -> str:
    """The engines' JSON encoder: an :class:`EncodedJSON` as its text, anything else by ``json.dumps``."""
    return value.text if type(value) is EncodedJSON else json.dumps(value)


def _sqlite_pragmas(dbapi_conn: Any, _record: Any) -> None:
    cursor = dbapi_conn.cursor()
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.execute(f"PRAGMA busy_timeout={SQLITE_BUSY_TIMEOUT_MS}")
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.close()


def make_engine(url: str) -> Engine:
    """An engine for ``url``; SQLite gets WAL + busy timeout + foreign keys, and its folder."""
    parsed = make_url(url)
    if parsed.get_backend_name() == "sqlite":
        if parsed.database and parsed.database != ":memory:":
            Path(parsed.database).parent.mkdir(parents=True, exist_ok=True)
        engine = create_engine(
            url, connect_args={"timeout": SQLITE_BUSY_TIMEOUT_MS / 1000, "check_same_thread": False},
            json_serializer=_json_serializer,
        )  # a file database gets QueuePool(POOL_SIZE, POOL_MAX_OVERFLOW) by default; :memory: a singleton
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    connect_args: dict[str, Any] = {}
    if parsed.get_backend_name() == "postgresql" and "connect_timeout" not in parsed.query:
        # a database host that vanished (no RST) must not hang a request or a worker for minutes
        connect_args["connect_timeout"] = PG_CONNECT_TIMEOUT_S
    return create_engine(url, pool_pre_ping=True, connect_args=connect_args, pool_size=POOL_SIZE,
                         max_overflow=POOL_MAX_OVERFLOW, json_serializer=_json_serializer)


_ENGINES: dict[str, Engine] = {}
_ENGINES_LOCK = threading.Lock()


def get_engine(url: str) -> Engine:
    """One engine per URL per process (cached until ``dispose_engines()``)."""
    with _ENGINES_LOCK:
        engine = _ENGINES.get(url)
        if engine is None:
            engine = _ENGINES[url] = make_engine(url)
        return engine


def get_sessionmaker(settings: Settings | None = None) -> sessionmaker[Session]:
    """A session factory of the configured database (objects stay usable after commit)."""
    settings = settings or get_settings()
    return sessionmaker(bind=get_engine(settings.database_url), expire_on_commit=False)


class RequestSession(Session):
    """A session that checks out ONE connection at its first statement and keeps it until
    :meth:`close`, across its commits.

    A session bound to the engine hands its connection back to the pool at each commit and
    checks one out again (with a ``pool_pre_ping`` round trip) for the next statement: a
    ``POST /v1/jobs`` did that twice. Bound to its own connection, a request pings once, and
    it can never wait for a second connection while it holds one (``api.db.admission`` admits
    as many requests as the pool has connections). Each commit still commits on the server.
    """

    _connection: Connection | None = None

    def get_bind(self, *args: Any, **kwargs: Any) -> Any:
        if self._connection is None:
            self._connection = super().get_bind(*args, **kwargs).connect()
        return self._connection

    def close(self) -> None:
        try:
            super().close()
        finally:
            connection, self._connection = self._connection, None
            if connection is not None:
                connection.close()


def request_session(make_session: sessionmaker[Session]) -> RequestSession:
    """A :class:`RequestSession` configured as ``make_session`` (its engine, ``expire_on_commit``...)."""
    return RequestSession(**make_session.kw)


@contextmanager
def transaction(make_session: Callable[[], Session]) -> Iterator[Session]:
    """A session from ``make_session`` that commits when the block succeeds and rolls back
    when it raises: the one unit of work of API requests and of the worker alike."""
    session = make_session()
    try:
        yield session
        session.commit()
    except BaseException:
        session.rollback()
        raise
    finally:
        session.close()


@contextmanager
def session_scope(settings: Settings | None = None) -> Iterator[Session]:
    """A session on the settings' database, committed on success, rolled back on error."""
    with transaction(get_sessionmaker(settings)) as session:
        yield session


def is_unavailable(exc: BaseException) -> bool:
    """True when ``exc`` says the database cannot be reached or used right now (server down or
    restarting, connection dropped, pool exhausted, SQLite locked), not that the statement is
    wrong: the cases that are answered 503 by the API and retried by the worker."""
    if isinstance(exc, sa_exc.TimeoutError):  # no pooled connection within pool_timeout
        return True
    if isinstance(exc, sa_exc.DBAPIError):
        return exc.connection_invalidated or isinstance(
            exc, (sa_exc.OperationalError, sa_exc.InterfaceError))
    return False


def dispose_engines(close: bool = True) -> None:
    """Dispose of and forget every cached engine of this process.

    ``close=True`` closes the pooled connections (tests that drop a database). A forked
    child (a Celery prefork pool process) passes ``close=False``: the connections belong to
    the parent, so the child only forgets them instead of closing the parent's sockets
    (SQLAlchemy docs, "Using Connection Pools with Multiprocessing or os.fork()").
    """
    with _ENGINES_LOCK:
        for engine in _ENGINES.values():
            engine.dispose(close=close)
        _ENGINES.clear()
