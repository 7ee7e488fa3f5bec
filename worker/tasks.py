"""The Celery task ``seakeep.run_job`` and the worker-process hooks around it.

``run_job(job_id)`` is safe to deliver any number of times (DESIGN.md section 1):

1. claim the row (``worker.lifecycle.claim``): a finished job, or one another live worker
   holds, is left alone and the delivery is simply acknowledged;
2. run the spec through ``worker.runner.run_spec`` while a :class:`JobReporter` keeps the
   row alive: a background thread beats every ``heartbeat_interval_s``, and the pipeline's
   progress checkpoints write progress (throttled) and stop the run when cancellation was
   requested;
3. store the outcome (result + status in one transaction), fenced by the attempt number;
   while the database is unreachable the write is retried with back-off for up to
   ``Settings.final_write_retry_s`` (:func:`retry_while_unavailable`), so a finished run's
   result survives a database restart;
4. once succeeded, draw the job's plots into the plot cache (:func:`prerender_plots`; a
   failure there is only logged), so its job page opens without drawing.

The attempt number is the run's fencing token: a run that lost its claim (its heartbeats
were late by more than ``heartbeat_stale_s`` and the sweeper gave the job to another worker)
learns it at its next heartbeat, stops at its next checkpoint, and its result write is
refused. A beat later than one period is logged with how late it was (a long step holding
the GIL, a slow database), so the staleness can be sized against what was seen.

Hooks: each worker main process runs the sweeper in a thread (``worker_ready``); each
forked pool child drops the database connections inherited from its parent; when a pool
child dies mid-job, the main process re-queues its job at once (:class:`JobRequest`).
"""
from __future__ import annotations

import logging
import os
import socket
import threading
import time
from typing import Any

from billiard.exceptions import WorkerLostError
from celery import Task, shared_task, signals
from celery.worker.request import Request

from api.db.session import is_unavailable
from api.results.limits import ResultTooLarge, check_result_size
from api.settings import Settings, get_settings
from worker import fanout, lifecycle  # fanout registers seakeep.run_chunk
from worker.celery_app import RUN_JOB_TASK
from worker.runner import Outcome, internal_error, run_spec, time_limit_error

log = logging.getLogger(__name__)

#: Least time between two progress writes from checkpoints, s (the heartbeat thread
#: writes the latest progress anyway; this only bounds the write rate of fast loops).
PROGRESS_WRITE_INTERVAL_S = 0.5

#: First and longest pause between two tries of the final write while the database is down, s.
RETRY_FIRST_S, RETRY_MAX_S = 0.5, 5.0


def worker_name() -> str:
    """``host/pid`` of this process: what ``jobs.worker`` records."""
    return f"{socket.gethostname()}/{os.getpid()}"


class JobReporter:
    """Progress callback + heartbeat thread of one run of one job.

    Calling the reporter (``reporter(fraction, message)``) is the pipeline's progress
    checkpoint: it raises ``worker.pipeline.Cancelled`` once a stop was requested (seen by
    this write or by the heartbeat thread) and writes progress at most every
    ``min_write_interval_s``. Use as a context manager to run the heartbeat thread.
    """

    def __init__(self, job_id: str, attempt: int, settings: Settings,
                 min_write_interval_s: float = PROGRESS_WRITE_INTERVAL_S) -> None:
        self.job_id = job_id
        self.attempt = attempt
        self.settings = settings
        self.min_write_interval_s = min_write_interval_s
        self.stop_requested = threading.Event()
        self._done = threading.Event()
        self._latest: tuple[float, str] = (0.0, "started")
        self._last_write = time.monotonic()
        self._thread: threading.Thread | None = None

    def __enter__(self) -> "JobReporter":
        self._thread = threading.Thread(target=self._beat, name=f"heartbeat-{self.job_id}",
                                        daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._done.set()
        if self._thread is not None:
            self._thread.join(timeout=self.settings.heartbeat_interval_s + 5.0)

    def _write(self, fraction: float | None, message: str | None) -> None:
        try:
            stop = lifecycle.heartbeat(self.job_id, fraction, message, attempt=self.attempt,
                                       settings=self.settings)
        except Exception as exc:  # noqa: BLE001 - a lost beat is retried; staleness is the sweeper's call
            if is_unavailable(exc):
                log.warning("job %s: heartbeat failed: the database is unreachable (%s)",
                            self.job_id, type(exc).__name__)
            else:
                log.exception("job %s: heartbeat failed", self.job_id)
            return
        if stop:
            self.stop_requested.set()

    def _beat(self) -> None:
        interval = self.settings.heartbeat_interval_s
        last = time.monotonic()
        while not self._done.wait(interval):
            self._write(*self._latest)
            now = time.monotonic()
            if now - last > 2 * interval:  # the GIL or the database held this beat back
                log.warning("job %s: heartbeat %.1f s late (stale after %g s)", self.job_id,
                            now - last - interval, self.settings.heartbeat_stale_s)
            last = now

    def __call__(self, fraction: float, message: str) -> None:
        from worker.pipeline import Cancelled

        self._latest = (fraction, message)
        if not self.stop_requested.is_set():
            now = time.monotonic()
            if now - self._last_write >= self.min_write_interval_s:
                self._last_write = now
                self._write(fraction, message)
        if self.stop_requested.is_set():
            raise Cancelled(f"job {self.job_id}: stop requested at {fraction:.0%} ({message})")


def execute_job(job_id: str, settings: Settings | None = None,
                name: str | None = None) -> str:
    """Claim, run and record job ``job_id``; returns the final status, or ``"skipped"``.

    The body of ``seakeep.run_job``; callable directly (tests, a second delivery).
    """
    from api.db.session import session_scope

    settings = settings or get_settings()
    with session_scope(settings) as session:
        job = lifecycle.claim(session, job_id, name or worker_name(), settings=settings)
        if job is None:
            return "skipped"
        attempt, spec, kind = job.attempts, job.spec, job.kind
    if kind in fanout.FANOUT_KINDS:  # fan-out into chunk tasks (worker.fanout)
        return fanout.start(job_id, attempt, kind, spec, settings)

    from worker import pipeline

    with JobReporter(job_id, attempt, settings) as reporter:  # arrays stay numpy: the store keeps them binary
        outcome = run_spec(spec, reporter, time_limit_s=settings.job_time_limit_s,
                           run_case=lambda case, progress: pipeline.run_case_arrays(case, progress))
    status = record(job_id, attempt, outcome, settings)
    if status == "succeeded" and settings.plot_prerender_s > 0:
        prerender_plots(job_id, settings)
    return status


def prerender_plots(job_id: str, settings: Settings) -> None:
    """Draw the succeeded job's plots into the plot cache (``api.plots.cache.prerender``, within
    ``settings.plot_prerender_s``), so its job page opens without drawing. The job is done: a failure here
    is logged and changes nothing (the API draws a missing plot on demand)."""
    from api.db.session import session_scope
    from api.plots import cache as plot_cache

    start = time.monotonic()
    try:
        with session_scope(settings) as session:
            drawn = plot_cache.prerender(session, job_id, budget_s=settings.plot_prerender_s)
    except Exception:  # noqa: BLE001 - see the docstring; a soft time limit lands here too
        log.warning("job %s: drawing its plots failed (they are drawn on demand)", job_id, exc_info=True)
        return
    log.info("job %s: %d plots drawn in %.1f s", job_id, drawn, time.monotonic() - start)


def retry_while_unavailable(write: Any, settings: Settings, what: str) -> Any:
    """``write()``, tried again while the database is unreachable (:func:`is_unavailable`):
    back-off from ``RETRY_FIRST_S`` doubling to ``RETRY_MAX_S``, for at most
    ``settings.final_write_retry_s``; then (or on any other error) the error is raised."""
    deadline = time.monotonic() + settings.final_write_retry_s
    pause = RETRY_FIRST_S
    tries = 1
    while True:
        try:
            result = write()
        except Exception as exc:
            if not is_unavailable(exc) or time.monotonic() + pause > deadline:
                raise
            log.warning("%s: the database is unreachable (%s); try %d again in %.1f s",
                        what, type(exc).__name__, tries + 1, pause)
            time.sleep(pause)
            pause = min(2 * pause, RETRY_MAX_S)
            tries += 1
            continue
        if tries > 1:
            log.info("%s: written at try %d", what, tries)
        return result


def record(job_id: str, attempt: int, outcome: Outcome, settings: Settings) -> str:
    """Store ``outcome`` in the job row (fenced by ``attempt``); returns the status.

    A database that is unreachable is waited for (:func:`retry_while_unavailable`). A result
    that cannot be stored otherwise (larger than ``Settings.max_result_bytes``, which the
    submission check estimates beforehand, or any error while
    storing it) fails the job with "the result could not be stored: ..." instead of leaving
    the row running (which the sweeper would retry and finally call "worker lost").
    """
    try:
        return retry_while_unavailable(lambda: _record_once(job_id, attempt, outcome, settings),
                                       settings, f"job {job_id}: attempt {attempt}: final write")
    except Exception as exc:  # noqa: BLE001 - any failure to store ends the job, clearly
        return _record_storage_failure(job_id, attempt, exc, settings)


def _record_once(job_id: str, attempt: int, outcome: Outcome, settings: Settings) -> str:
    """One try of :func:`record`'s write (``ResultTooLarge`` or a database error raise)."""
    if outcome.status == "succeeded":
        assert outcome.document is not None
        check_result_size(outcome.document, settings)
        stored = lifecycle.succeed(job_id, outcome.document, attempt=attempt, settings=settings)
    elif outcome.status == "cancelled":
        stored = lifecycle.cancelled(job_id, attempt=attempt, settings=settings)
    else:
        stored = lifecycle.fail(job_id, outcome.error or {}, attempt=attempt, settings=settings)
    log.info("job %s: attempt %d %s%s", job_id, attempt, outcome.status,
             "" if stored else " (not recorded: the row has moved on)")
    return outcome.status if stored else "skipped"


def _record_storage_failure(job_id: str, attempt: int, exc: Exception, settings: Settings) -> str:
    if is_unavailable(exc):  # still down after final_write_retry_s: the sweeper runs it again
        log.error("job %s: attempt %d: the database stayed unreachable for %g s; outcome lost, "
                  "the job runs again once its heartbeat is stale", job_id, attempt,
                  settings.final_write_retry_s)
        return "skipped"
    if isinstance(exc, ResultTooLarge):
        log.warning("job %s: attempt %d: %s", job_id, attempt, exc)
        detail = f"the result could not be stored: {exc}"
    else:  # the message may name database hosts: log it, tell the client only the class
        log.error("job %s: attempt %d: storing the outcome failed", job_id, attempt, exc_info=exc)
        detail = (f"the result could not be stored: internal error ({type(exc).__name__}); "
                  "the operators have the details")
    try:
        stored = lifecycle.fail(job_id, internal_error(detail), attempt=attempt, settings=settings)
    except Exception:  # noqa: BLE001 - the database is gone: the sweeper sees the stale row
        log.exception("job %s: could not be marked failed either", job_id)
        return "skipped"
    return "failed" if stored else "skipped"


def fail_after_hard_time_limit(job_id: str, pid: int | None, settings: Settings) -> bool:
    """Fail job ``job_id`` after the pool killed child ``pid`` at the hard time limit.

    Fenced on ``jobs.worker == host/pid`` (the name the killed child claimed the row with),
    so a row that was meanwhile re-claimed by another run is left to that run. Returns
    whether the row was failed.
    """
    if pid is None:  # never accepted by a pool child: it claimed nothing
        return False
    return lifecycle.fail(job_id, time_limit_error(settings.job_time_limit_s),
                          worker=f"{socket.gethostname()}/{pid}", settings=settings)


class JobRequest(Request):
    """Request class of ``seakeep.run_job``: a hard time limit (the prefork pool killed the
    child) still ends the job as failed, with the same clear error as the soft limit; a
    child that died mid-job (SIGKILL, out of memory, a native crash) has its job queued again
    at once (``lifecycle.release_lost``; ``failed`` after ``max_attempts``) before Celery
    re-queues the message (``task_reject_on_worker_lost``), which is then claimed at once
    rather than ignored until the heartbeat goes stale.

    Runs in the worker's parent process, which knows the killed child's pid
    (``worker_pid``) but not the attempt it claimed; hence the fence by worker name.
    """

    def on_failure(self, exc_info: Any, send_failed_event: bool = True,
                   return_ok: bool = False) -> None:
        exc = getattr(exc_info.exception, "exc", exc_info.exception)  # ExceptionWithTraceback
        if isinstance(exc, WorkerLostError) and self.args and self.worker_pid is not None:
            try:
                lifecycle.release_lost(str(self.args[0]), f"{socket.gethostname()}/{self.worker_pid}",
                                       get_settings())
            except Exception:  # noqa: BLE001 - the sweeper re-queues it later (stale heartbeat)
                log.exception("job %s: could not be re-queued after its worker died", self.args[0])
        super().on_failure(exc_info, send_failed_event=send_failed_event, return_ok=return_ok)

    def on_timeout(self, soft: bool, timeout: float) -> None:
        if not soft and self.args:
            try:
                fail_after_hard_time_limit(str(self.args[0]), self.worker_pid, get_settings())
            except Exception:  # noqa: BLE001 - the sweeper fails it later (stale heartbeat)
                log.exception("job %s: could not be failed after the hard time limit", self.args[0])
        super().on_timeout(soft, timeout)


class JobTask(Task):
    """Task class of ``seakeep.run_job`` (see :class:`JobRequest`)."""

    Request = JobRequest


@shared_task(name=RUN_JOB_TASK, base=JobTask, acks_late=True, reject_on_worker_lost=True)
def run_job(job_id: str) -> str:
    """Run job ``job_id`` (see the module docstring); returns its final status."""
    return execute_job(job_id)


# --- worker process hooks ---------------------------------------------------------------

@signals.worker_process_init.connect
def _forget_inherited_connections(**_: Any) -> None:
    """A forked pool child must not reuse its parent's pooled connections (SQLAlchemy docs,
    "Using Connection Pools with Multiprocessing"): drop them without closing them."""
    from api.db.session import dispose_engines

    dispose_engines(close=False)


@signals.worker_ready.connect
def _start_sweeper(**_: Any) -> None:
    from worker.sweeper import start_sweeper_thread

    start_sweeper_thread(get_settings())
