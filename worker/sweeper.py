"""Rescue jobs that a lost worker or a lost message left behind.

``sweep(settings)`` makes one pass (``seakeep sweep`` runs it once; every worker main
process runs it every ``sweep_interval_s`` in a thread, so the embedded single-process
setup needs no Celery beat):

- a **running** job whose heartbeat is older than ``heartbeat_stale_s`` lost its worker:
  it goes back to ``queued`` (attempts kept; the next claim counts the new attempt) and is
  sent again, or becomes ``failed`` ("attempted N times and the worker was lost each
  time") once it has had ``max_attempts``, or ``cancelled`` if cancellation was asked;
- a **running** job with a fresh heartbeat but started longer ago than the hard time
  limit (+ the staleness margin) is hung (pools without a hard limit: solo, threads):
  it becomes ``failed`` with the time-limit error;
- a **queued** job that was never sent (``enqueued_at`` null: the API could not reach the
  broker) is sent as soon as it is ``NEVER_SENT_GRACE_S`` old; one enqueued longer ago than
  ``requeue_queued_after_s`` and still queued may have been lost by the broker: it is sent
  again. Either way its ``enqueued_at`` becomes now. How often depends on the broker
  (:func:`resend_due`): kombu's SQL transport (the embedded ``sqla+`` broker) never
  redelivers the message of a killed worker, so there it is re-sent every
  ``requeue_queued_after_s``; Redis with ``acks_late`` loses nothing, so a job that is merely
  waiting in a backlog is re-sent with an exponential back-off (each interval as long as
  the job had been queued at its last send, capped at ``MAX_RESEND_INTERVAL_S``), so a
  backlog of N jobs does not grow by N messages on every pass.
- a Redis broker that was **reset** (restarted without persistence, or restarted at all:
  ``worker.broker_reset``) lost the messages of queued jobs: every queued job is re-sent in
  the same pass (counted in ``resent_queued``).

How fast a lost worker's job runs again (defaults: heartbeat every 2 s, stale after 12 s,
a pass every 3 s): at most stale + one pass + the pickup, about 15 s, with an idle worker
(docs/OPERATIONS.md). When the *pool child* dies but the worker's main process lives, the
main process re-queues the job at once (``worker.lifecycle.release_lost``).

After a pass that could not reach the database, the stale rule waits ``heartbeat_stale_s``
of reachable passes (:class:`SweeperThread`): during a database outage every worker's
heartbeat fails too, and a job whose worker is alive (retrying its final write) must not be
taken for lost the moment the database is back.

Every change is a conditional UPDATE on the values just read, so concurrent sweepers (one
per worker) change each row once; sending happens after the commit. A message sent twice
is harmless: ``claim`` runs a job only once.

Each pass also deletes the ``Idempotency-Key`` rows older than ``idempotency_ttl_s``, this
process's setting (so the API and the workers must share it), oldest first, in batches of
``DELETE_BATCH`` rows, each in its own short transaction after the jobs' one, at most
``DELETE_BATCHES_PER_PASS`` batches a pass (``api.jobs.idempotency.delete_expired``: a backlog
is worked off over several passes); they are not jobs, so the counts returned are the jobs'
alone (the deletions are logged).
"""
from __future__ import annotations

import logging
import threading
import time
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import or_, select, update

from api.db.models import Job, utcnow
from api.db.session import session_scope
from api.jobs.idempotency import delete_expired as delete_expired_idempotency_keys
from api.settings import Settings
from worker import broker_reset
from worker.celery_app import RUN_JOB_TASK
from worker.lifecycle import lost_error
from worker.lookup_sweep import fanned_out, sweep_chunks
from worker.runner import time_limit_error

log = logging.getLogger(__name__)

#: Most rows one pass changes per rule (a backlog is worked off over a few passes).
BATCH = 500

#: Age (s) of a never-sent queued job before the sweeper sends it: leaves the API the time
#: between committing the row and recording its own send.
NEVER_SENT_GRACE_S = 2.0

#: Longest interval between two re-sends of a still-queued job on a broker that does not
#: lose messages (Redis), s: the back-off doubles up to this.
MAX_RESEND_INTERVAL_S = 3600.0


def requeue_queued_after_s(settings: Settings) -> float:
    """Age of ``enqueued_at`` after which a still-queued job is sent again, s:
    ``Settings.requeue_queued_after_s``, or max(5 heartbeat_stale_s, 300 s) when unset (well
    past any normal queue wait, so a job is not sent twice while it is merely waiting)."""
    if settings.requeue_queued_after_s is not None:
        return float(settings.requeue_queued_after_s)
    return max(5.0 * settings.heartbeat_stale_s, 300.0)


def resend_due(settings: Settings, now: datetime, enqueued_at: datetime,
               queued_since: datetime) -> bool:
    """Whether a still-queued job last sent at ``enqueued_at`` is sent again at ``now``.

    Embedded SQL broker (``sqla+``): once ``enqueued_at`` is ``requeue_queued_after_s`` old
    (the message may be gone for good). Any other broker: once it is
    max(requeue_queued_after_s, enqueued_at - queued_since) old, capped at
    ``MAX_RESEND_INTERVAL_S``: as each re-send renews ``enqueued_at``, the intervals double.
    ``queued_since`` is when the job last became queued as far as the row tells:
    ``started_at`` of a job re-queued after its worker was lost, else ``created_at`` (an
    operator retry clears ``started_at``, so it backs off from the creation time).
    """
    base = requeue_queued_after_s(settings)
    interval = base
    if not settings.is_embedded_broker:
        interval = min(max(base, (enqueued_at - queued_since).total_seconds()),
                       max(base, MAX_RESEND_INTERVAL_S))
    return (now - enqueued_at).total_seconds() > interval  # strict, as the query's age cut


def sweep_interval_s(settings: Settings) -> float:
    """Period of the sweeper thread in a worker, s: ``Settings.sweep_interval_s``, or
    min(heartbeat_stale_s / 4, 30 s) when unset (a lost job is seen within 1.25 staleness)."""
    if settings.sweep_interval_s is not None:
        return float(settings.sweep_interval_s)
    return min(settings.heartbeat_stale_s / 4.0, 30.0)


def sweep(settings: Settings, send: Any | None = None, *, stale_rule: bool = True) -> dict[str, int]:
    """One pass over the jobs table; returns how many jobs each rule changed.

    ``send(job_id)`` enqueues a job (default: ``seakeep.run_job`` on the settings' broker).
    ``stale_rule=False`` leaves running jobs alone (just after a database outage).
    """
    now = utcnow()
    stale_before = now - timedelta(seconds=settings.heartbeat_stale_s)
    hung_before = now - timedelta(seconds=settings.job_hard_time_limit_s
                                  + settings.heartbeat_stale_s)
    queued_before = now - timedelta(seconds=requeue_queued_after_s(settings))
    unsent_before = now - timedelta(seconds=NEVER_SENT_GRACE_S)
    counts = {"requeued_stale": 0, "failed_lost": 0, "cancelled": 0,
              "failed_time_limit": 0, "resent_queued": 0}
    to_send: list[str] = []
    reset = broker_reset.check(settings)

    with session_scope(settings) as session:
        lost = [] if not stale_rule else session.execute(
            select(Job).where(Job.status == "running",
                              or_(Job.heartbeat_at < stale_before, Job.heartbeat_at.is_(None)),
                              ~fanned_out())  # a lookup table's chunks have rules of their own
            .limit(BATCH).with_for_update(skip_locked=True)
        ).scalars().all()
        for job in lost:
            seen = (Job.id == job.id, Job.status == "running", Job.attempts == job.attempts,
                    or_(Job.heartbeat_at < stale_before, Job.heartbeat_at.is_(None)))
            if job.cancel_requested:
                rule, values = "cancelled", {"status": "cancelled", "finished_at": now,
                                             "progress_message": "cancelled (worker lost)"}
            elif job.attempts >= job.max_attempts:
                rule, values = "failed_lost", {"status": "failed", "finished_at": now,
                                               "error": lost_error(job.attempts)}
            else:
                rule, values = "requeued_stale", {
                    "status": "queued", "enqueued_at": now,
                    "progress_message": f"worker {job.worker} lost; queued again"}
            if _cas(session, seen, values):
                counts[rule] += 1
                log.warning("job %s: heartbeat stale (worker %s, attempt %d): %s",
                            job.id, job.worker, job.attempts, rule)
                if rule == "requeued_stale":
                    to_send.append(job.id)

        hung = session.execute(
            select(Job).where(Job.status == "running", Job.started_at < hung_before,
                              Job.heartbeat_at >= stale_before, ~fanned_out())
            .limit(BATCH).with_for_update(skip_locked=True)
        ).scalars().all()
        for job in hung:
            seen = (Job.id == job.id, Job.status == "running", Job.attempts == job.attempts)
            if _cas(session, seen, {"status": "failed", "finished_at": now,
                                    "error": time_limit_error(settings.job_time_limit_s)}):
                counts["failed_time_limit"] += 1
                log.warning("job %s: still running past the hard time limit: failed", job.id)

        # Columns only, no lock (every change below is a compare-and-set on enqueued_at), and
        # the back-off is applied before the BATCH cut, so jobs still backing off cannot
        # crowd out the ones that are due.
        waiting = session.execute(
            select(Job.id, Job.enqueued_at, Job.created_at, Job.started_at, Job.attempts,
                   Job.cancel_requested)
            .where(Job.status == "queued",
                   or_(Job.enqueued_at < queued_before,
                       Job.enqueued_at.is_(None) & (Job.created_at < unsent_before)))
        ).all()
        if reset is not None:  # every queued job: its message may be gone with the broker's data
            waiting = session.execute(
                select(Job.id, Job.enqueued_at, Job.created_at, Job.started_at, Job.attempts,
                       Job.cancel_requested)
                .where(Job.status == "queued", Job.enqueued_at.is_not(None))
            ).all() + [job for job in waiting if job.enqueued_at is None]
        due = [job for job in waiting
               if job.enqueued_at is None or job.cancel_requested or reset is not None
               or resend_due(settings, now, job.enqueued_at, job.started_at or job.created_at)]
        for job in due if reset is not None else due[:BATCH]:
            seen = (Job.id == job.id, Job.status == "queued", Job.attempts == job.attempts,
                    Job.enqueued_at == job.enqueued_at if job.enqueued_at is not None
                    else Job.enqueued_at.is_(None))
            if job.cancel_requested:
                if _cas(session, seen, {"status": "cancelled", "finished_at": now}):
                    counts["cancelled"] += 1
            elif _cas(session, seen, {"enqueued_at": now}):
                counts["resent_queued"] += 1
                to_send.append(job.id)
                log.warning("job %s: %s: sent", job.id, "never sent" if job.enqueued_at is None
                            else "broker reset" if reset is not None
                            else f"queued since {job.enqueued_at} and not picked up")

    sender = send or _broker_sender(settings)
    unsent = 0
    for job_id in to_send:
        try:
            sender(job_id)
        except Exception:  # noqa: BLE001 - the next pass re-sends (enqueued_at is old again)
            unsent += 1
            log.warning("job %s: could not be sent to the broker", job_id, exc_info=True)
    chunk_counts = sweep_chunks(settings, now, broker_was_reset=reset is not None, stale_rule=stale_rule)
    if any(chunk_counts.values()):
        log.info("sweep: lookup chunks %s", chunk_counts)
    if reset is not None and not unsent:
        reset.done()  # else the lock expires and a later pass re-sends them all again
    expired = delete_expired_idempotency_keys(settings, now)
    if expired:
        log.info("deleted %d idempotency key(s) older than %g s", expired, settings.idempotency_ttl_s)
    return counts


def _cas(session: Any, where: tuple[Any, ...], values: dict[str, Any]) -> bool:
    """Compare-and-set: apply ``values`` only if the row still matches ``where``."""
    return session.execute(
        update(Job).where(*where).values(**values).execution_options(synchronize_session=False)
    ).rowcount == 1


def _broker_sender(settings: Settings) -> Any:
    from worker.celery_app import app_for

    app = app_for(settings)

    def send(job_id: str) -> None:
        app.send_task(RUN_JOB_TASK, args=[job_id], queue=settings.queue_name)

    return send


class SweeperThread(threading.Thread):
    """Runs :func:`sweep` every ``interval_s`` until :meth:`stop`."""

    def __init__(self, settings: Settings, interval_s: float | None = None) -> None:
        super().__init__(name="seakeep-sweeper", daemon=True)
        self.settings = settings
        self.interval_s = interval_s or sweep_interval_s(settings)
        self._stop_event = threading.Event()

    def run(self) -> None:
        reachable_since: float | None = float("-inf")  # monotonic: since the database answers
        while not self._stop_event.wait(self.interval_s):
            started = time.monotonic()
            if reachable_since is None:
                reachable_since = started
            # after an outage, give the live workers' heartbeats a staleness period to resume
            stale_rule = started - reachable_since >= self.settings.heartbeat_stale_s
            try:
                counts = sweep(self.settings, stale_rule=stale_rule)
                if any(counts.values()):
                    log.info("sweep: %s", counts)
            except Exception as exc:  # noqa: BLE001 - keep sweeping; the database may come back
                reachable_since = None
                log.warning("sweep failed (%s); the stale rule waits %g s once it passes again",
                            type(exc).__name__, self.settings.heartbeat_stale_s, exc_info=True)

    def stop(self) -> None:
        self._stop_event.set()


_thread: SweeperThread | None = None


def start_sweeper_thread(settings: Settings) -> SweeperThread:
    """Start this process's sweeper thread (once)."""
    global _thread
    if _thread is None or not _thread.is_alive():
        _thread = SweeperThread(settings)
        _thread.start()
        log.info("sweeper running every %.1f s", _thread.interval_s)
    return _thread
