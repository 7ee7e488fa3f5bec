"""Jobs built across the workers: fan-out into chunks, chunk runs, assembly once (any job kind).

A job kind whose work splits into independent blocks (a lookup table's speeds, a flare study's
time-domain runs) registers a :class:`FanoutKind` (``FANOUT`` of the module named in
:data:`KIND_MODULES`): ``blocks(spec)`` -> the (start, stop) of each chunk along its first
dimension, ``run_chunk(spec, start, stop, progress)`` -> ``{"arrays": {name: ndarray}}``,
``dims(name)`` -> the named dimensions of a chunk array, ``assemble(session, job, chunks, now)``
-> adds the job's result (and any rows of its own) to the session. Each chunk is a Celery task
``seakeep.run_chunk(job_id, chunk)`` on the queue of the jobs (``Settings.queue_name``):

1. **fan-out** (:func:`start`): ``seakeep.run_job`` claims the parent job as usual, then writes
   one ``lookup_chunks`` row per chunk (the table serves every kind: it names the job, and
   ``speed_start``/``speed_stop`` are the block's start and stop) once (a re-run of the parent
   finds them) and sends the chunks not done; the parent row stays ``running`` and the parent
   task ends, so the workers are free to run the chunks.
2. **chunk** (:func:`execute_chunk`): the chunk row is claimed like a job (queued, or running
   with a stale heartbeat -> running, ``attempts += 1``: the chunk run's fencing token), its
   heartbeat thread keeps the chunk (and the parent) alive, ``run_chunk`` runs through
   :func:`worker.runner.run_spec` (time limit, error mapping, finite check); its arrays are stored
   as chunk ``chunk`` of the job's ``result_arrays`` (:func:`api.results.store.write_arrays`: a
   chunk run twice replaces its own rows) in the transaction that marks the chunk ``done``,
   fenced by its attempt; the parent's progress counts the chunks done.
3. **assembly** (:func:`assemble`): whoever sees the last chunk done (the chunk run, or the
   sweeper if that worker died just then: :mod:`worker.lookup_sweep`) locks the parent row and,
   if it is still running with every chunk done, writes the result and the status in one
   transaction: exactly once.

A chunk whose worker died is redone (at once when a pool child died: :class:`ChunkRequest`;
else the sweeper requeues it after ``heartbeat_stale_s``); a chunk that fails on the case (a
SolverError) fails the job with that error; ``max_attempts`` lost runs of one chunk fail the job.
"""
from __future__ import annotations

import importlib
import logging
import socket
import time
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any, Callable

import numpy as np
from billiard.exceptions import WorkerLostError
from celery import Task, shared_task
from celery.worker.request import Request
from sqlalchemy import func, select, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from api.db.models import Job, LookupChunk, utcnow
from api.db.session import session_scope
from api.results.arrays import StoredArray
from api.results.store import write_arrays
from api.settings import Settings, get_settings
from worker import lifecycle
from worker.runner import Outcome, run_spec

log = logging.getLogger(__name__)

CHUNK_TASK = "seakeep.run_chunk"
#: The name chunk tasks had when only lookup tables fanned out: still served (messages in flight).
LEGACY_CHUNK_TASK = "seakeep.run_lookup_chunk"
#: Job kinds that fan out, and the module whose ``FANOUT`` describes each.
KIND_MODULES = {"lookup_table": "worker.lookup_chunks", "flare_study": "worker.flare_chunks"}
FANOUT_KINDS = tuple(KIND_MODULES)


@dataclass(frozen=True)
class FanoutKind:
    """What the fan-out needs to know of one job kind (module docstring)."""

    what: str  #: how messages name the job's work ("the lookup table")
    blocks: Callable[[dict[str, Any]], list[tuple[int, int]]]
    run_chunk: Callable[[dict[str, Any], int, int, Callable[[float, str], None]], dict[str, Any]]
    dims: Callable[[str], tuple[str, ...]]
    assemble: Callable[[Session, Job, list[LookupChunk], datetime], str]


def fanout_kind(kind: str) -> FanoutKind:
    """The :class:`FanoutKind` of job kind ``kind`` (KeyError when it does not fan out)."""
    return importlib.import_module(KIND_MODULES[kind]).FANOUT


# ------------------------------------------------------------------------------ fan-out
def _sender(settings: Settings) -> Callable[[str, int], None]:
    from worker.celery_app import app_for

    app = app_for(settings)
    return lambda job_id, chunk: app.send_task(CHUNK_TASK, args=[job_id, chunk], queue=settings.queue_name)


def send_chunks(job_id: str, chunks: list[int], settings: Settings,
                send: Callable[[str, int], None] | None = None) -> int:
    """Send chunk tasks; returns how many could not be sent (the sweeper re-sends them)."""
    sender = send or _sender(settings)
    unsent = 0
    for chunk in chunks:
        try:
            sender(job_id, chunk)
        except Exception:  # noqa: BLE001 - enqueued_at gets old: the sweeper sends it again
            unsent += 1
            log.warning("job %s: chunk %d could not be sent to the broker", job_id, chunk, exc_info=True)
    return unsent


def start(job_id: str, attempt: int, kind: str, spec: dict[str, Any], settings: Settings,
          send: Callable[[str, int], None] | None = None) -> str:
    """The parent job's run (after ``seakeep.run_job`` claimed it): chunk rows written once, the
    chunks not done sent; assembles at once when all are done already. Returns ``"running"``
    (or the final status)."""
    from worker.runner import outcome_for_exception

    try:
        blocks = fanout_kind(kind).blocks(spec)
    except Exception as exc:  # noqa: BLE001 - the submission validated it; a bad stored spec fails clearly
        outcome = outcome_for_exception(exc)
        lifecycle.fail(job_id, outcome.error or {}, attempt=attempt, settings=settings)
        return "failed"
    now = utcnow()
    with session_scope(settings) as session:
        have = {c.chunk: c for c in session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id))}
        if not have:
            for i, (a, b) in enumerate(blocks):
                session.add(LookupChunk(job_id=job_id, chunk=i, speed_start=a, speed_stop=b, status="queued",
                                        attempts=0, enqueued_at=now))
            due = list(range(len(blocks)))
        else:
            stale = now - timedelta(seconds=settings.heartbeat_stale_s)
            due = [c.chunk for c in have.values() if c.status == "queued"
                   or (c.status == "running" and (c.heartbeat_at is None or c.heartbeat_at < stale))]
            if due:
                session.execute(update(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk.in_(due),
                                                          LookupChunk.status.in_(("queued", "running")))
                                .values(status="queued", enqueued_at=now))
        done = sum(1 for c in have.values() if c.status == "done")
        n = len(blocks)
        session.execute(update(Job).where(Job.id == job_id, Job.status == "running", Job.attempts == attempt)
                        .values(heartbeat_at=now, progress=done / n,
                                progress_message=f"{done} of {n} chunks done; {len(due)} sent"))
    try:
        unsent = send_chunks(job_id, due, settings, send)
    except Exception:  # noqa: BLE001 - no broker at all: the sweeper re-sends the queued chunks
        unsent = len(due)
    log.info("job %s: %s in %d chunks, %d sent (%d could not be)", job_id, kind, n, len(due), unsent)
    if not due and assemble(job_id, settings):
        return "succeeded"
    return "running"


# ------------------------------------------------------------------------------ chunk runs
def _chunk_owned(job_id: str, chunk: int, attempt: int) -> tuple[Any, ...]:
    return (LookupChunk.job_id == job_id, LookupChunk.chunk == chunk, LookupChunk.status == "running",
            LookupChunk.attempts == attempt)


def _lost(job: Job, chunk: int, attempts: int) -> dict[str, Any]:
    lost = lifecycle.lost_error(attempts)
    return lost | {"detail": f"chunk {chunk} of {fanout_kind(job.kind).what}: {lost['detail']}"}


def claim_chunk(job_id: str, chunk: int, worker: str, settings: Settings) -> tuple[int, str, dict[str, Any], int, int] | None:
    """Take chunk ``chunk`` of job ``job_id``: (attempt, kind, spec, start, stop), or None when
    there is nothing to run (done, held by a live run, its job not running). A chunk that has
    had ``max_attempts`` fails its job."""
    now = utcnow()
    stale = now - timedelta(seconds=settings.heartbeat_stale_s)
    with session_scope(settings) as session:
        row = session.execute(select(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk == chunk)
                              .with_for_update()).scalar_one_or_none()
        job = session.get(Job, job_id)
        if row is None or job is None or job.status != "running" or job.cancel_requested:
            return None
        live = row.status == "running" and row.heartbeat_at is not None and row.heartbeat_at >= stale
        if row.status not in ("queued", "running") or live:
            return None
        if row.attempts >= job.max_attempts:
            fail_chunk(session, job_id, chunk, row.attempts, _lost(job, chunk, row.attempts), now, status=row.status)
            return None
        changed = session.execute(
            update(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk == chunk,
                                      LookupChunk.status == row.status, LookupChunk.attempts == row.attempts)
            .values(status="running", attempts=row.attempts + 1, worker=worker, started_at=now, heartbeat_at=now,
                    error=None).execution_options(synchronize_session=False)).rowcount
        if changed != 1:
            return None
        return row.attempts + 1, job.kind, job.spec, row.speed_start, row.speed_stop


def fail_chunk(session: Any, job_id: str, chunk: int, attempt: int, error: dict[str, Any], now: Any,
               status: str = "running") -> None:
    """Chunk failed (fenced on its attempt) and its job failed with ``error``, in ``session``."""
    changed = session.execute(
        update(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk == chunk,
                                  LookupChunk.status == status, LookupChunk.attempts == attempt)
        .values(status="failed", finished_at=now, error=error).execution_options(synchronize_session=False)).rowcount
    if changed == 1:
        session.execute(update(Job).where(Job.id == job_id, Job.status == "running")
                        .values(status="failed", finished_at=now, heartbeat_at=now, error=error)
                        .execution_options(synchronize_session=False))
        log.warning("job %s: chunk %d failed: %s", job_id, chunk, error.get("detail"))


def chunk_heartbeat(job_id: str, chunk: int, attempt: int, settings: Settings) -> bool:
    """The chunk run is alive (its parent too); True when it should stop (the chunk is no longer
    this run's, or the job is not running or is being cancelled)."""
    now = utcnow()
    with session_scope(settings) as session:
        owned = session.execute(update(LookupChunk).where(*_chunk_owned(job_id, chunk, attempt))
                                .values(heartbeat_at=now).execution_options(synchronize_session=False)).rowcount
        job = session.execute(update(Job).where(Job.id == job_id, Job.status == "running")
                              .values(heartbeat_at=now).returning(Job.cancel_requested)
                              .execution_options(synchronize_session=False)).first()
    return owned != 1 or job is None or bool(job[0])


def _reporter(job_id: str, chunk: int, attempt: int, settings: Settings) -> Any:
    from worker.tasks import JobReporter

    class ChunkReporter(JobReporter):
        """The job reporter's heartbeat thread and checkpoints, beating the chunk row."""

        def _write(self, fraction: float | None, message: str | None) -> None:
            try:
                stop = chunk_heartbeat(job_id, chunk, attempt, settings)
            except Exception:  # noqa: BLE001 - a lost beat is retried; staleness is the sweeper's call
                log.warning("job %s chunk %d: heartbeat failed", job_id, chunk, exc_info=True)
                return
            if stop:
                self.stop_requested.set()

    return ChunkReporter(job_id, attempt, settings)


def execute_chunk(job_id: str, chunk: int, settings: Settings | None = None, name: str | None = None) -> str:
    """Claim, run and record chunk ``chunk`` of job ``job_id``; then assemble if it was the last.
    Returns the chunk's status, or ``"skipped"``. The body of ``seakeep.run_chunk``."""
    from worker.tasks import retry_while_unavailable, worker_name

    settings = settings or get_settings()
    who = name or worker_name()
    claimed = claim_chunk(job_id, chunk, who, settings)
    if claimed is None:
        assemble(job_id, settings)  # a redelivery after the last chunk's worker died before assembling
        return "skipped"
    attempt, kind, spec, a, b = claimed
    k = fanout_kind(kind)
    n_chunks = len(k.blocks(spec))
    started = time.monotonic()
    with _reporter(job_id, chunk, attempt, settings) as reporter:
        outcome = run_spec(spec, reporter, time_limit_s=settings.job_time_limit_s,
                           run_case=lambda case, progress: k.run_chunk(case, a, b, progress))
    elapsed = time.monotonic() - started
    status = retry_while_unavailable(lambda: _record_chunk(job_id, chunk, attempt, a, n_chunks, k, outcome,
                                                           elapsed, settings),
                                     settings, f"job {job_id}: chunk {chunk}: final write")
    log.info("job %s: chunk %d (%s %d-%d) attempt %d on %s: %s in %.2f s", job_id, chunk, kind, a, b - 1, attempt,
             who, status, elapsed)
    if status == "done":
        assemble(job_id, settings)
    return status


def _record_chunk(job_id: str, chunk: int, attempt: int, start_row: int, n_chunks: int, k: FanoutKind,
                  outcome: Outcome, elapsed: float, settings: Settings) -> str:
    now = utcnow()
    with session_scope(settings) as session:
        if outcome.status == "succeeded":
            assert outcome.document is not None
            changed = session.execute(
                update(LookupChunk).where(*_chunk_owned(job_id, chunk, attempt))
                .values(status="done", finished_at=now, heartbeat_at=now, elapsed_s=round(elapsed, 4))
                .execution_options(synchronize_session=False)).rowcount
            if changed != 1:
                session.rollback()
                return "skipped"
            arrays = outcome.document["arrays"]
            write_arrays(session, job_id, [StoredArray(name, k.dims(name), np.asarray(data))
                                           for name, data in arrays.items()], chunk=chunk, start=start_row)
            done = session.scalar(select(func.count()).select_from(LookupChunk)
                                  .where(LookupChunk.job_id == job_id, LookupChunk.status == "done"))
            session.execute(update(Job).where(Job.id == job_id, Job.status == "running")
                            .values(progress=min(1.0, done / n_chunks), heartbeat_at=now,
                                    progress_message=f"{done} of {n_chunks} chunks done")
                            .execution_options(synchronize_session=False))
            return "done"
        if outcome.status == "cancelled":
            session.execute(update(LookupChunk).where(*_chunk_owned(job_id, chunk, attempt))
                            .values(status="cancelled", finished_at=now).execution_options(synchronize_session=False))
            session.execute(update(Job).where(Job.id == job_id, Job.status == "running", Job.cancel_requested.is_(True))
                            .values(status="cancelled", finished_at=now, progress_message="cancelled")
                            .execution_options(synchronize_session=False))
            return "cancelled"
        fail_chunk(session, job_id, chunk, attempt, outcome.error or {}, now)
        return "failed"


# ------------------------------------------------------------------------------ assembly
def chunks_provenance(chunks: list[LookupChunk], block: str = "block") -> list[dict[str, Any]]:
    """Who ran each chunk (its ``block`` = [start, stop]), how often and how long: the
    ``provenance.chunks`` of a fanned-out result."""
    return [{"chunk": c.chunk, block: [c.speed_start, c.speed_stop], "worker": c.worker, "attempts": c.attempts,
             "elapsed_s": c.elapsed_s} for c in sorted(chunks, key=lambda c: c.chunk)]


def assemble(job_id: str, settings: Settings | None = None) -> bool:
    """Write the result of job ``job_id`` once every chunk is done; True if this call did (the
    parent row is locked: a second caller finds it succeeded and does nothing). A result that
    cannot be assembled from its chunks (a SolverError, say) fails the job with that error."""
    from worker.runner import outcome_for_exception

    settings = settings or get_settings()
    now = utcnow()
    try:
        with session_scope(settings) as session:
            job = session.execute(select(Job).where(Job.id == job_id).with_for_update()).scalar_one_or_none()
            if job is None or job.status != "running":
                return False
            chunks = list(session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id)).all())
            if not chunks or any(c.status != "done" for c in chunks):
                return False
            changed = session.execute(
                update(Job).where(Job.id == job_id, Job.status == "running", Job.attempts == job.attempts)
                .values(status="succeeded", finished_at=now, heartbeat_at=now, progress=1.0, progress_message="done",
                        error=None).execution_options(synchronize_session=False)).rowcount
            if changed != 1:
                session.rollback()
                return False
            try:
                what = fanout_kind(job.kind).assemble(session, job, chunks, now)
            except Exception as exc:  # noqa: BLE001 - not the chunks' fault: the job fails, clearly
                session.rollback()
                error = outcome_for_exception(exc).error or {}
                lifecycle.fail(job_id, error, attempt=job.attempts, settings=settings)
                log.warning("job %s: assembly failed: %s", job_id, error.get("detail"))
                return False
    except IntegrityError:  # SQLite: a concurrent assembler committed the result first
        return False
    log.info("job %s: %s assembled from %d chunks", job_id, what, len(chunks))
    return True


def release_lost_chunk(job_id: str, chunk: int, worker: str, settings: Settings | None = None) -> str | None:
    """The pool child ``worker`` (``host/pid``) died while running chunk ``chunk``: queue the chunk
    again now (the job failed once the chunk has had ``max_attempts``), as
    :func:`worker.lifecycle.release_lost` does for jobs. Fenced on the chunk's worker and attempt;
    returns the chunk's new status, or None when the chunk is not that child's running one."""
    settings = settings or get_settings()
    now = utcnow()
    with session_scope(settings) as session:
        row = session.execute(select(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk == chunk,
                                                        LookupChunk.status == "running", LookupChunk.worker == worker)
                              .with_for_update()).scalar_one_or_none()
        job = session.get(Job, job_id)
        if row is None or job is None:
            return None
        if row.attempts >= job.max_attempts:
            fail_chunk(session, job_id, chunk, row.attempts, _lost(job, chunk, row.attempts), now)
            status = "failed"
        elif session.execute(update(LookupChunk).where(*_chunk_owned(job_id, chunk, row.attempts),
                                                       LookupChunk.worker == worker)
                             .values(status="queued", enqueued_at=now)
                             .execution_options(synchronize_session=False)).rowcount == 1:
            status = "queued"
        else:
            return None
    log.warning("job %s: chunk %d: worker %s died at attempt %d: %s", job_id, chunk, worker, row.attempts, status)
    return status


class ChunkRequest(Request):
    """Request class of ``seakeep.run_chunk``: a pool child that died mid-chunk (SIGKILL, out of
    memory) has its chunk queued again at once (:func:`release_lost_chunk`) before Celery
    re-queues the message (``task_reject_on_worker_lost``), so the redelivery is claimed at once
    instead of waiting for the chunk's heartbeat to go stale. Runs in the worker's main process,
    which knows the child's pid (as ``worker.tasks.JobRequest`` for jobs)."""

    def on_failure(self, exc_info: Any, send_failed_event: bool = True, return_ok: bool = False) -> None:
        exc = getattr(exc_info.exception, "exc", exc_info.exception)  # ExceptionWithTraceback
        if isinstance(exc, WorkerLostError) and len(self.args) >= 2 and self.worker_pid is not None:
            try:
                release_lost_chunk(str(self.args[0]), int(self.args[1]), f"{socket.gethostname()}/{self.worker_pid}")
            except Exception:  # noqa: BLE001 - the sweeper re-queues it later (stale heartbeat)
                log.exception("job %s: chunk %s could not be re-queued after its worker died", *self.args[:2])
        super().on_failure(exc_info, send_failed_event=send_failed_event, return_ok=return_ok)


class ChunkTask(Task):
    """Task class of ``seakeep.run_chunk`` (see :class:`ChunkRequest`)."""

    Request = ChunkRequest


@shared_task(name=CHUNK_TASK, base=ChunkTask, acks_late=True, reject_on_worker_lost=True)
def run_chunk(job_id: str, chunk: int) -> str:
    """Run chunk ``chunk`` of fanned-out job ``job_id`` (module docstring)."""
    return execute_chunk(job_id, int(chunk))


@shared_task(name=LEGACY_CHUNK_TASK, base=ChunkTask, acks_late=True, reject_on_worker_lost=True)
def run_lookup_chunk(job_id: str, chunk: int) -> str:
    """:func:`run_chunk` under its former name (messages sent before the rename)."""
    return execute_chunk(job_id, int(chunk))
