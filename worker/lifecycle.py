"""State transitions of a job row, as the worker makes them.

The ``jobs`` row is the source of truth (DESIGN.md section 1); every transition here is a
*conditional* UPDATE (compare-and-set on ``status`` and ``attempts``), which is atomic on
PostgreSQL and on SQLite alike, so two deliveries of the same message, a sweeper and a
worker, or two sweepers can race without running a job twice or recording two results:

- ``claim``: queued (or running with a stale heartbeat) -> running, ``attempts += 1``. The
  new ``attempts`` value is the *fencing token* of this run: ``heartbeat``, ``succeed``,
  ``fail`` and ``cancelled`` given ``attempt=`` change the row only while it still carries
  that token, so a worker that was presumed lost and comes back cannot overwrite the run
  that replaced it.
- ``succeed``: result row + status + ``finished_at`` in ONE transaction; ``results.job_id``
  is unique, so a second call can never add a second result.
- ``release_lost``: the worker's parent process saw the pool child running the job die
  (SIGKILL, out of memory, a crash in native code): the row goes back to ``queued`` at once
  (or ``failed`` after ``max_attempts``), fenced on the child's ``host/pid``, so the message
  Celery re-queues is claimed immediately instead of after the heartbeat goes stale.

Functions other than ``claim`` (which takes the caller's session, per the service
contract) open their own ``api.db.session.session_scope``.
"""
from __future__ import annotations

import logging
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from api.db.models import FINISHED_STATUSES, Job, utcnow
from api.db.session import session_scope
from api.problems import problem_type
from api.results.store import add_result
from api.settings import Settings, get_settings

log = logging.getLogger(__name__)


def lost_error(attempts: int) -> dict[str, Any]:
    """The error of a job whose worker was lost on every one of its ``attempts``."""
    return {
        "type": problem_type("worker-lost"),
        "title": "Worker lost",
        "detail": f"the worker running the job died on each of its {attempts} attempts (killed, out of "
                  "memory or crashed); it is not tried again",
    }


def _stale_before(settings: Settings, now: datetime) -> datetime:
    return now - timedelta(seconds=settings.heartbeat_stale_s)


def is_stale(job: Job, settings: Settings, now: datetime | None = None) -> bool:
    """True when a running job's heartbeat is older than ``heartbeat_stale_s``."""
    now = now or utcnow()
    beat = job.heartbeat_at or job.started_at
    return beat is None or beat < _stale_before(settings, now)


def _finish_values(status: str, now: datetime, **extra: Any) -> dict[str, Any]:
    return {"status": status, "finished_at": now, "heartbeat_at": now, **extra}


def claim(session: Session, job_id: str, worker_name: str,
          settings: Settings | None = None) -> Job | None:
    """Take job ``job_id`` for ``worker_name``: the row becomes ``running``, attempts += 1.

    Returns the claimed job (its ``attempts`` is this run's fencing token), or None when
    there is nothing to run: unknown id, a finished job (a redelivery), a job that another
    live worker holds (fresh heartbeat), a queued job whose cancellation was requested
    (it becomes cancelled and never runs) or a job already attempted ``max_attempts``
    times (it becomes failed, see :func:`lost_error`).
    """
    settings = settings or get_settings()
    now = utcnow()
    # Row lock on PostgreSQL; SQLite ignores FOR UPDATE and relies on the conditional UPDATE.
    job = session.execute(
        select(Job).where(Job.id == job_id).with_for_update()
    ).scalar_one_or_none()
    if job is None:
        log.warning("job %s: no such job, delivery ignored", job_id)
        return None
    if job.status in FINISHED_STATUSES:
        log.info("job %s: already %s, redelivery ignored", job_id, job.status)
        return None
    if job.status == "running" and not is_stale(job, settings, now):
        log.info("job %s: held by live worker %s, delivery ignored", job_id, job.worker)
        return None

    seen = (Job.id == job_id, Job.status == job.status, Job.attempts == job.attempts)
    if job.cancel_requested:
        values = _finish_values("cancelled", now, progress_message="cancelled before it ran")
    elif job.attempts >= job.max_attempts:
        values = _finish_values("failed", now, error=lost_error(job.attempts))
    else:
        values = {
            "status": "running", "attempts": Job.attempts + 1, "worker": worker_name,
            "started_at": now, "heartbeat_at": now, "finished_at": None,
            "progress": 0.0, "progress_message": "started", "error": None,
        }
    changed = session.execute(
        update(Job).where(*seen).values(**values).execution_options(synchronize_session=False)
    ).rowcount
    if changed != 1:
        log.info("job %s: claimed by someone else meanwhile, delivery ignored", job_id)
        return None
    session.refresh(job)
    if job.status != "running":
        log.info("job %s: %s at claim (%s)", job_id, job.status, job.progress_message or job.error)
        return None
    log.info("job %s: attempt %d/%d on %s", job_id, job.attempts, job.max_attempts, worker_name)
    return job


def _owned(job_id: str, attempt: int | None, worker: str | None = None) -> tuple[Any, ...]:
    """WHERE clause of a row this run still owns (running, and the same fencing token;
    or, for a caller that cannot know the token, the same ``worker`` name)."""
    clause: tuple[Any, ...] = (Job.id == job_id, Job.status == "running")
    if attempt is not None:
        clause += (Job.attempts == attempt,)
    if worker is not None:
        clause += (Job.worker == worker,)
    return clause


def heartbeat(job_id: str, progress: float | None = None, message: str | None = None, *,
              attempt: int | None = None, settings: Settings | None = None) -> bool:
    """Record that the run is alive (and, if given, its progress 0..1 and message).

    Returns True when the run should stop: cancellation was requested, or the row is no
    longer this run's (finished, cancelled, or re-claimed after this run was presumed lost).
    """
    values: dict[str, Any] = {"heartbeat_at": utcnow()}
    if progress is not None:
        values["progress"] = min(max(float(progress), 0.0), 1.0)
    if message is not None:
        values["progress_message"] = message
    with session_scope(settings) as session:
        row = session.execute(
            update(Job).where(*_owned(job_id, attempt)).values(**values)
            .returning(Job.cancel_requested)
            .execution_options(synchronize_session=False)
        ).first()
    if row is None:
        log.warning("job %s: no longer owned by this run (attempt %s): stopping", job_id, attempt)
        return True
    return bool(row[0])


def succeed(job_id: str, document: dict[str, Any], *, attempt: int | None = None,
            settings: Settings | None = None) -> bool:
    """Store ``document`` as the job's result and mark it succeeded, in ONE transaction
    (its numpy arrays become ``result_arrays`` rows: :func:`api.results.store.add_result`).

    Returns False (and stores nothing) when the row is no longer this run's.
    """
    now = utcnow()
    with session_scope(settings) as session:
        changed = session.execute(
            update(Job).where(*_owned(job_id, attempt))
            .values(**_finish_values("succeeded", now, progress=1.0, progress_message="done",
                                     error=None))
            .execution_options(synchronize_session=False)
        ).rowcount
        if changed != 1:
            log.warning("job %s: result of attempt %s discarded (row not owned)", job_id, attempt)
            return False
        add_result(session, job_id, document, now)  # skeleton + one row per array (api.results.store)
    return True


def fail(job_id: str, error: dict[str, Any], *, attempt: int | None = None,
         worker: str | None = None, settings: Settings | None = None) -> bool:
    """Mark the running job failed with ``error`` ({"type", "title", "detail", "pointer"?}).

    ``worker`` fences on ``jobs.worker`` instead of (or as well as) the attempt: the Celery
    parent process, which sees a hard time-limit kill, knows the child's pid, not its token.
    """
    return _finish(job_id, "failed", attempt, settings, worker=worker, error=error)


def cancelled(job_id: str, *, attempt: int | None = None,
              settings: Settings | None = None) -> bool:
    """Mark the running job cancelled (it stopped at a progress checkpoint; no result)."""
    return _finish(job_id, "cancelled", attempt, settings, progress_message="cancelled")


def _finish(job_id: str, status: str, attempt: int | None, settings: Settings | None,
            worker: str | None = None, **extra: Any) -> bool:
    with session_scope(settings) as session:
        changed = session.execute(
            update(Job).where(*_owned(job_id, attempt, worker))
            .values(**_finish_values(status, utcnow(), **extra))
            .execution_options(synchronize_session=False)
        ).rowcount
    if changed != 1:
        log.warning("job %s: not marked %s (row not owned by attempt %s)", job_id, status, attempt)
    return changed == 1


def release_lost(job_id: str, worker: str, settings: Settings | None = None) -> str | None:
    """The pool child ``worker`` (``host/pid``) died while running job ``job_id``: queue the
    job again now (``failed`` with :func:`lost_error` once it has had ``max_attempts``,
    ``cancelled`` if that was asked). Returns the new status, or None when the row is not
    that child's running job any more (it finished first, or another run holds it)."""
    now = utcnow()
    with session_scope(settings) as session:
        job = session.execute(
            select(Job).where(*_owned(job_id, None, worker)).with_for_update()
        ).scalar_one_or_none()
        if job is None:
            return None
        if job.cancel_requested:
            values = _finish_values("cancelled", now, progress_message="cancelled (worker lost)")
        elif job.attempts >= job.max_attempts:
            values = _finish_values("failed", now, error=lost_error(job.attempts))
        else:
            values = {"status": "queued", "enqueued_at": now,
                      "progress_message": f"worker {worker} died; queued again"}
        changed = session.execute(
            update(Job).where(*_owned(job_id, job.attempts, worker)).values(**values)
            .execution_options(synchronize_session=False)
        ).rowcount
    if changed != 1:
        return None
    log.warning("job %s: worker %s died at attempt %d: %s", job_id, worker, job.attempts,
                values["status"])
    return str(values["status"])
