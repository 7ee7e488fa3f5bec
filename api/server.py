"""``seakeep serve [--host 127.0.0.1] [--port 8000] [--no-worker] [--workers N] [--access-log]``: run the HTTP API.

Before uvicorn starts:

1. **Migrations.** On the embedded default (SQLite under ``SEAKEEP_HOME``) the database is
   migrated automatically, so a newcomer's first ``seakeep serve`` just works. Any other
   database must not be behind the head revision; otherwise serve refuses to start and says
   to run ``seakeep migrate`` (a revision newer than this build's is served, as in a rolling
   upgrade).
2. **First admin key.** On the embedded default, when the database has no API key yet, an
   admin key is created, printed once and written to ``{home}/admin.key`` (mode 0600).
   Production creates keys with ``seakeep keys create``.
3. **Embedded worker.** With the embedded broker (``sqla+sqlite``) and ``embedded_worker`` on
   (and no ``--no-worker``), ONE child process ``python -m seakeep.cli worker --pool solo
   --concurrency 1`` is started; it is terminated when serve exits.

Then uvicorn runs the factory ``api.app:create_served_app`` (``create_app``, then ``gc.freeze()``; uvloop and httptools, which
``uvicorn[standard]`` brings, are picked by uvicorn's ``auto``), in ``--workers`` processes
(``SEAKEEP_API_WORKERS``, default 1). One API process is one Python interpreter: the CPU work
of requests (JSON, validation, SQLAlchemy) runs one at a time under its GIL, so a production host
with cores to spare runs several (docs/BENCHMARKS.md has the figures). The embedded SQLite mode
stays one process (its submissions are serialised by a lock of that process). The access log
(one line per request) is off unless ``--access-log`` (``SEAKEEP_ACCESS_LOG=true``): the request
latency histogram of ``/metrics`` counts the requests instead.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
from pathlib import Path

from sqlalchemy import func, select

from api.settings import Settings, get_settings

WORKER_STOP_TIMEOUT_S = 15.0


class NotMigrated(RuntimeError):
    pass


def check_migrations(settings: Settings) -> str | None:
    """Migrate the embedded database; for any other, raise :class:`NotMigrated` when it is behind
    this build (``api.db.migrate.needs_migration``: a revision newer than this build's is served).

    Returns a line to print when it migrated or the database is newer, else None.
    """
    from api.db.migrate import SchemaBehind, check_schema

    try:  # the one rule of every process (api.db.migrate.check_schema)
        note = check_schema(settings.database_url, migrate_embedded=True, doing="serving")
    except SchemaBehind as exc:
        raise NotMigrated(str(exc)) from exc
    return None if note is None else f"seakeep: {note}"


def safe_url(url: str) -> str:
    """``url`` with its password masked (for messages)."""
    from sqlalchemy.engine import make_url

    try:
        return make_url(url).render_as_string(hide_password=True)
    except Exception:  # noqa: BLE001 - unparsable: say only the scheme
        return url.split(":", 1)[0] + "://..."


def ensure_admin_key(settings: Settings) -> str | None:
    """On the embedded default with no key yet: create an admin key, write {home}/admin.key (0600).

    Returns the plaintext key when one was created (the caller prints it once), else None.
    """
    from api.auth.keys import create_key
    from api.db.models import ApiKey
    from api.db.session import session_scope

    if not settings.is_embedded_database:
        return None
    with session_scope(settings) as session:
        if session.scalar(select(func.count()).select_from(ApiKey)):
            return None
        key = create_key(session, owner="admin", scopes=["admin"], name="first start of seakeep serve")
    path = settings.ensure_home() / "admin.key"
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as fh:
        fh.write(key + "\n")
    os.chmod(path, 0o600)  # also when the file existed with wider permissions
    return key


def worker_command() -> list[str]:
    return [sys.executable, "-m", "seakeep.cli", "worker", "--pool", "solo", "--concurrency", "1"]


def start_embedded_worker(settings: Settings) -> subprocess.Popen[bytes]:
    """The one local worker process of the embedded mode (same settings through the env)."""
    env = dict(os.environ)
    env.update({"SEAKEEP_HOME": str(Path(settings.home).resolve()),
                "SEAKEEP_DATABASE_URL": settings.database_url, "SEAKEEP_BROKER_URL": settings.broker_url,
                "SEAKEEP_QUEUE_NAME": settings.queue_name})
    return subprocess.Popen(worker_command(), env=env)


def stop_worker(proc: subprocess.Popen[bytes]) -> None:
    """Terminate the worker (warm shutdown on SIGTERM), kill it if it does not stop in time."""
    if proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=WORKER_STOP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def env_flag(name: str) -> bool:
    """A boolean environment variable (true/1/yes/on), false when unset."""
    return os.environ.get(name, "").strip().lower() in ("1", "true", "yes", "on")


def api_workers(given: int | None, settings: Settings) -> int:
    """The number of API processes: ``given``, else ``SEAKEEP_API_WORKERS``, else 1; ValueError
    for one below 1, or above 1 on the embedded SQLite database (one process)."""
    raw = given if given is not None else os.environ.get("SEAKEEP_API_WORKERS", "1")
    try:
        n = int(raw)
    except ValueError:
        raise ValueError(f"SEAKEEP_API_WORKERS must be a whole number of processes (got {raw!r})") from None
    if n < 1:
        raise ValueError(f"the number of API processes must be at least 1 (got {n})")
    if n > 1 and settings.is_embedded_database:
        raise ValueError(f"the embedded SQLite database is served by one API process (asked for {n}); "
                         "use PostgreSQL (SEAKEEP_DATABASE_URL) for several")
    return n


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="seakeep serve",
        description="Run the HTTP API. On the embedded default (SQLite under SEAKEEP_HOME) the first "
        "start migrates the database, creates an admin key ({home}/admin.key) and starts one local worker.")
    parser.add_argument("--host", default="127.0.0.1", help="bind address (default %(default)s)")
    parser.add_argument("--port", type=int, default=8000, help="port (default %(default)s)")
    parser.add_argument("--no-worker", action="store_true", help="do not start the embedded worker")
    parser.add_argument("--workers", type=int, default=None,
                        help="API processes (default SEAKEEP_API_WORKERS or 1; the embedded SQLite mode runs one)")
    parser.add_argument("--access-log", action="store_true", default=None,
                        help="log one line per request (default SEAKEEP_ACCESS_LOG or off)")
    args = parser.parse_args(argv)

    try:
        settings = get_settings()
    except Exception as exc:  # noqa: BLE001 - invalid settings: say which, no traceback
        print(f"seakeep serve: invalid settings: {exc}", file=sys.stderr)
        return 2
    try:
        note = check_migrations(settings)
    except NotMigrated as exc:
        print(f"seakeep serve: refusing to start: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - unreachable / nonexistent database: one line, no traceback
        print(f"seakeep serve: refusing to start: cannot use the database {safe_url(settings.database_url)} "
              f"({type(exc).__name__}); check SEAKEEP_DATABASE_URL and that the server is up",
              file=sys.stderr)
        return 1
    try:
        workers = api_workers(args.workers, settings)
    except ValueError as exc:
        print(f"seakeep serve: {exc}", file=sys.stderr)
        return 2
    access_log = args.access_log if args.access_log is not None else env_flag("SEAKEEP_ACCESS_LOG")
    if note:
        print(note, flush=True)
    key = ensure_admin_key(settings)
    if key:
        print(f"seakeep: created the first admin API key (also written to {settings.home / 'admin.key'}, "
              "mode 0600); it is shown only this once:", flush=True)
        print(key, flush=True)

    worker = None
    if settings.is_embedded_broker and settings.embedded_worker and not args.no_worker:
        worker = start_embedded_worker(settings)
        print(f"seakeep: started the embedded worker (pid {worker.pid})", flush=True)
    # uvicorn re-raises the signal that stopped it once it has shut down; with the default
    # SIGTERM disposition that kills this process before the worker below is stopped, so make
    # SIGTERM an ordinary exit that runs the ``finally`` clause.
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    try:
        import uvicorn

        uvicorn.run("api.app:create_served_app", factory=True, host=args.host, port=args.port,
                    log_level=settings.log_level, workers=workers, access_log=access_log,
                    timeout_keep_alive=settings.keep_alive_s)
    finally:
        if worker is not None:
            stop_worker(worker)
    return 0
