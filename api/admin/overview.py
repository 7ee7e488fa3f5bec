"""Figures of the dashboard's overview: jobs by status, queue depth, workers, failure rate,
queue-wait and run-time percentiles, lookup tables being built, the database revision."""
from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import timedelta
from typing import Any

import numpy as np
from sqlalchemy import create_engine, func, inspect, select, text
from sqlalchemy.orm import Session

from api.db.models import JOB_STATUSES, Job, utcnow
from api.settings import Settings

log = logging.getLogger(__name__)

#: Workers whose last heartbeat on a job is younger than this are listed as seen recently, s.
WORKERS_SEEN_S = 3600
#: Most finished jobs a window's percentiles are taken over (the newest ones).
WINDOW_ROWS = 20_000
TIMEOUT_S = 2.0
#: kombu's Redis transport keeps priorities 3, 6, 9 in lists named ``<queue>\x06\x16<n>``.
REDIS_PRIORITY_SUFFIXES = ("", "\x06\x163", "\x06\x166", "\x06\x169")


@dataclass(frozen=True)
class Window:
    """Jobs finished in the last ``label`` (an hour, a day)."""

    label: str
    finished: int
    failed: int
    queue_wait_p50_s: float | None
    queue_wait_p95_s: float | None
    run_p50_s: float | None
    run_p95_s: float | None

    @property
    def failure_rate(self) -> float | None:
        return None if self.finished == 0 else self.failed / self.finished


def jobs_by_status(session: Session) -> dict[str, int]:
    counts = dict(session.execute(select(Job.status, func.count()).group_by(Job.status)).all())
    return {s: int(counts.get(s, 0)) for s in JOB_STATUSES}


def _percentiles(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    p50, p95 = np.percentile(np.asarray(values, dtype=float), [50.0, 95.0])
    return float(p50), float(p95)


def window(session: Session, label: str, seconds: float) -> Window:
    """Failure rate (failed / finished, cancelled excluded) and p50/p95 of queue wait
    (started - created) and run time (finished - started) of jobs finished in the window."""
    since = utcnow() - timedelta(seconds=seconds)
    rows = session.execute(
        select(Job.status, Job.created_at, Job.started_at, Job.finished_at)
        .where(Job.finished_at >= since, Job.status.in_(("succeeded", "failed")))
        .order_by(Job.finished_at.desc()).limit(WINDOW_ROWS)).all()
    waits = [(s - c).total_seconds() for _, c, s, _ in rows if s is not None]
    runs = [(f - s).total_seconds() for _, _, s, f in rows if s is not None and f is not None]
    failed = sum(1 for status, *_ in rows if status == "failed")
    return Window(label, len(rows), failed, *_percentiles(waits), *_percentiles(runs))


def workers(session: Session) -> list[dict[str, Any]]:
    """Workers with a job heartbeat in the last :data:`WORKERS_SEEN_S`, newest first, each with
    its last job (the one it beat on last)."""
    since = utcnow() - timedelta(seconds=WORKERS_SEEN_S)
    latest = (select(Job.worker, func.max(Job.heartbeat_at).label("seen"))
              .where(Job.worker.is_not(None), Job.heartbeat_at >= since).group_by(Job.worker).subquery())
    rows = session.execute(
        select(latest.c.worker, latest.c.seen, Job.id, Job.status)
        .join(Job, (Job.worker == latest.c.worker) & (Job.heartbeat_at == latest.c.seen))
        .order_by(latest.c.seen.desc())).all()
    out: dict[str, dict[str, Any]] = {}
    for worker, seen, job_id, status in rows:
        out.setdefault(worker, {"worker": worker, "seen_at": seen, "job_id": job_id, "job_status": status})
    return list(out.values())


def lookup_tables_building(session: Session) -> list[Job]:
    return list(session.scalars(select(Job).where(Job.kind == "lookup_table",
                                                  Job.status.in_(("queued", "running"))).limit(50)))


def database_revision(session: Session) -> str | None:
    from alembic.runtime.migration import MigrationContext

    return MigrationContext.configure(session.connection()).get_current_revision()


_sql_brokers: dict[str, Any] = {}


def queue_depth(settings: Settings) -> int | None:
    """Messages waiting in the broker's queue (None when the broker does not answer): Redis
    ``LLEN`` of the queue's lists, or the visible rows of the embedded SQL broker."""
    url = settings.broker_url
    try:
        if url.startswith(("redis://", "rediss://")):
            import redis

            client = redis.Redis.from_url(url, socket_connect_timeout=TIMEOUT_S, socket_timeout=TIMEOUT_S)
            try:
                return int(sum(client.llen(settings.queue_name + s) for s in REDIS_PRIORITY_SUFFIXES))
            finally:
                client.close()
        if url.startswith(("sqla+", "sqlalchemy+")):
            engine = _sql_brokers.get(url)
            if engine is None:
                engine = _sql_brokers[url] = create_engine(url.split("+", 1)[1])
            with engine.connect() as conn:
                if not inspect(conn).has_table("kombu_message"):
                    return 0  # kombu makes its tables when the first worker or message arrives
                return int(conn.execute(text(
                    "SELECT count(*) FROM kombu_message m JOIN kombu_queue q ON m.queue_id = q.id "
                    "WHERE q.name = :name AND m.visible"), {"name": settings.queue_name}).scalar_one())
    except Exception:  # noqa: BLE001 - the page shows "unavailable"; the details (hosts) go to the log
        log.warning("overview: queue depth unavailable", exc_info=True)
    return None


def overview(session: Session, settings: Settings) -> dict[str, Any]:
    """Everything the overview page shows."""
    return {"by_status": jobs_by_status(session), "queue_depth": queue_depth(settings),
            "workers": workers(session), "windows": [window(session, "last hour", 3600),
                                                      window(session, "last day", 86400)],
            "lookup_tables": lookup_tables_building(session), "revision": database_revision(session)}
