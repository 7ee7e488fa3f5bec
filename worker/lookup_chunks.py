"""Lookup-table jobs built across the workers: fan-out into chunks, chunk runs, assembly once.

A ``lookup_table`` job (issue 11) tabulates the mean added resistance per Hs^2 over speed x
heading x Tp (:mod:`solver.lookup`). The speeds are independent (strip theory and every
added-resistance method are evaluated per speed), so the build is split into chunks of
:data:`CHUNK_SPEEDS` speeds, each a Celery task ``seakeep.run_lookup_chunk(job_id, chunk)`` on
the queue of the jobs (``Settings.queue_name``):

1. **fan-out** (:func:`start`): ``seakeep.run_job`` claims the parent job as usual, then writes
   one ``lookup_chunks`` row per chunk (once; a re-run of the parent finds them) and sends the
   chunks not done; the parent row stays ``running`` and the parent task ends, so the workers
   are free to run the chunks.
2. **chunk** (:func:`execute_chunk`): the chunk row is claimed like a job (queued, or running
   with a stale heartbeat -> running, ``attempts += 1``: the chunk run's fencing token), its
   heartbeat thread keeps the chunk (and the parent) alive, the speeds of the chunk run through
   the pipeline's frequency-domain path (:func:`worker.pipeline.run_case_arrays`, the same
   calls as a direct run) and :func:`solver.lookup.table_per_hs2`; its arrays are stored as
   chunk ``chunk`` of the job's ``result_arrays`` (:func:`api.results.store.write_arrays`: a
   chunk run twice replaces its own rows) in the transaction that marks the chunk ``done``,
   fenced by its attempt; the parent's progress counts the chunks done.
3. **assembly** (:func:`assemble`): whoever sees the last chunk done (the chunk run, or the
   sweeper if that worker died just then: :mod:`worker.lookup_sweep`) locks the parent row and,
   if it is still running with every chunk done, writes the result skeleton, the
   ``lookup_tables`` row and the status in one transaction: exactly once.

A chunk whose worker died is redone (the sweeper requeues it after ``heartbeat_stale_s``); a
chunk that fails on the case (a SolverError) fails the job with that error; ``max_attempts``
lost runs of one chunk fail the job.
"""
from __future__ import annotations

import hashlib
import json
import logging
import socket
import time
from dataclasses import dataclass
from datetime import timedelta
from typing import Any, Callable

import numpy as np
from billiard.exceptions import WorkerLostError
from celery import Task, shared_task
from celery.worker.request import Request
from sqlalchemy import func, select, update
from sqlalchemy.exc import IntegrityError

from api.db.models import Job, LookupChunk, LookupTable, Result, ResultArray, new_id, utcnow
from api.db.session import session_scope
from api.results.arrays import PLACEHOLDER, StoredArray
from api.results.store import STORAGE_ARRAYS, write_arrays
from api.settings import Settings, get_settings
from seakeep import __version__
from worker import lifecycle
from worker.runner import Outcome, run_spec

log = logging.getLogger(__name__)

LOOKUP_CHUNK_TASK = "seakeep.run_lookup_chunk"
#: Speeds per chunk: one, so two workers share a 26-speed table evenly.
CHUNK_SPEEDS = 1
PREFIX = "lookup_table"


@dataclass(frozen=True)
class Plan:
    """The grid and sea of a lookup-table job (its options with the defaults filled in, SI)."""

    speeds: list[float]
    headings_deg: list[float]
    tp: list[float]
    omegas: list[float]
    methods: list[str]
    spectrum: str
    gamma: float
    spreading: dict[str, Any] | None
    calm_water: dict[str, Any] | None
    section_method: str

    @property
    def blocks(self) -> list[tuple[int, int]]:
        n = len(self.speeds)
        return [(i, min(i + CHUNK_SPEEDS, n)) for i in range(0, n, CHUNK_SPEEDS)]


def plan(spec: dict[str, Any]) -> Plan:
    """The :class:`Plan` of a stored lookup-table spec (validated at submission)."""
    from api.schemas.case import LookupTableOptions
    from solver.lookup import DEFAULT_HEADINGS_DEG, DEFAULT_TP, default_omegas

    opts = LookupTableOptions.model_validate((spec.get("analysis") or {}).get("options") or {})
    env = spec.get("environment") or {}
    tp = list(opts.tp or DEFAULT_TP)
    method = opts.method or "combined"
    methods = [method] if isinstance(method, str) else list(dict.fromkeys(method))
    omegas = opts.omegas or default_omegas(np.asarray(tp), float(spec["hull"]["lpp"]),
                                           float(env.get("g", 9.80665))).tolist()
    return Plan(speeds=opts.speeds_m_s(), headings_deg=list(opts.headings_deg or DEFAULT_HEADINGS_DEG), tp=tp,
                omegas=list(omegas), methods=methods, spectrum=opts.spectrum, gamma=float(opts.gamma),
                spreading=None if opts.spreading is None else opts.spreading.model_dump(exclude_none=True),
                calm_water=None if opts.calm_water is None else opts.calm_water.model_dump(),
                section_method=opts.section_method)


def array_names(method: str) -> tuple[str, str]:
    """Names of a method's table and its defined mask among the job's result arrays."""
    return f"{PREFIX}.r_aw_per_hs2.{method}", f"{PREFIX}.defined.{method}"


# ------------------------------------------------------------------------------ numerics of a chunk
def chunk_arrays(spec: dict[str, Any], p: Plan, start: int, stop: int,
                 progress: Callable[[float, str], None]) -> dict[str, Any]:
    """The table rows of speeds ``start:stop``: the regular-wave runs of the pipeline's
    frequency-domain path, then the spectral sums of :func:`solver.lookup.table_per_hs2`.

    Returns a document ``{"arrays": {name: ndarray (n_speeds, n_h, n_t)}}`` (the runner checks
    it is finite)."""
    from solver.lookup import table_per_hs2
    from worker.pipeline import run_case_arrays

    case = {key: spec[key] for key in ("hull", "mass", "environment") if key in spec}
    case["conditions"] = {"speeds": p.speeds[start:stop], "headings_deg": p.headings_deg, "omegas": p.omegas}
    from api.schemas.case import LookupTableOptions

    # the names this kind does not know pass through, as for every kind (api.schemas.case.OptionsIn)
    options = {k: v for k, v in ((spec.get("analysis") or {}).get("options") or {}).items()
               if k not in LookupTableOptions.model_fields}
    case["analysis"] = {"kind": "frequency_domain", "options": {
        **options, "added_resistance_methods": p.methods, "section_method": p.section_method}}
    doc = run_case_arrays(case, lambda f, m: progress(0.9 * f, m))
    g = float((spec.get("environment") or {}).get("g", 9.80665))
    arrays: dict[str, Any] = {}
    for method in p.methods:
        res = doc["added_resistance"]["methods"][method]
        table, defined = table_per_hs2(res["raw_per_zeta2"], res["valid"], np.asarray(p.headings_deg),
                                       np.asarray(p.omegas), np.asarray(p.tp), spectrum=p.spectrum, gamma=p.gamma,
                                       spreading=p.spreading, g=g)
        values, mask = array_names(method)
        arrays[values], arrays[mask] = table, defined
    progress(1.0, "table rows done")
    return {"arrays": arrays, "warnings": doc.get("warnings", [])}


def build_local(spec: dict[str, Any], progress: Callable[[float, str], None]) -> dict[str, Any]:
    """The ``lookup_table`` section of a table built in this process (``seakeep solve``): the
    chunks of the service, run one after the other, the arrays in the section itself. No table
    id (no service stores it); the same numbers as the workers' build."""
    p = plan(spec)
    rows: list[dict[str, Any]] = []
    n = len(p.blocks)
    for i, (a, b) in enumerate(p.blocks):
        rows.append(chunk_arrays(spec, p, a, b, lambda f, m, i=i: progress((i + f) / n, f"chunk {i + 1} of {n}: {m}")))
    doc = table_document(p, None, None, spec)
    for method in p.methods:
        values, mask = array_names(method)
        doc["r_aw_per_hs2"][method] = np.concatenate([r["arrays"][values] for r in rows])
        doc["defined"][method] = np.concatenate([r["arrays"][mask] for r in rows])
    doc["warnings"] = list(dict.fromkeys(w for r in rows for w in r["warnings"]))
    return doc


# ------------------------------------------------------------------------------ fan-out
def _sender(settings: Settings) -> Callable[[str, int], None]:
    from worker.celery_app import app_for

    app = app_for(settings)
    return lambda job_id, chunk: app.send_task(LOOKUP_CHUNK_TASK, args=[job_id, chunk], queue=settings.queue_name)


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


def start(job_id: str, attempt: int, spec: dict[str, Any], settings: Settings,
          send: Callable[[str, int], None] | None = None) -> str:
    """The parent job's run (after ``seakeep.run_job`` claimed it): chunk rows written once, the
    chunks not done sent; assembles at once when all are done already. Returns ``"running"``
    (or the final status)."""
    from worker.runner import outcome_for_exception

    try:
        p = plan(spec)
    except Exception as exc:  # noqa: BLE001 - the submission validated it; a bad stored spec fails clearly
        outcome = outcome_for_exception(exc)
        lifecycle.fail(job_id, outcome.error or {}, attempt=attempt, settings=settings)
        return "failed"
    now = utcnow()
    with session_scope(settings) as session:
        have = {c.chunk: c for c in session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id))}
        if not have:
            for i, (a, b) in enumerate(p.blocks):
                session.add(LookupChunk(job_id=job_id, chunk=i, speed_start=a, speed_stop=b, status="queued",
                                        attempts=0, enqueued_at=now))
            due = list(range(len(p.blocks)))
        else:
            stale = now - timedelta(seconds=settings.heartbeat_stale_s)
            due = [c.chunk for c in have.values() if c.status == "queued"
                   or (c.status == "running" and (c.heartbeat_at is None or c.heartbeat_at < stale))]
            if due:
                session.execute(update(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk.in_(due),
                                                          LookupChunk.status.in_(("queued", "running")))
                                .values(status="queued", enqueued_at=now))
        done = sum(1 for c in have.values() if c.status == "done")
        n = len(p.blocks)
        session.execute(update(Job).where(Job.id == job_id, Job.status == "running", Job.attempts == attempt)
                        .values(heartbeat_at=now, progress=done / n,
                                progress_message=f"{done} of {n} chunks done; {len(due)} sent"))
    try:
        unsent = send_chunks(job_id, due, settings, send)
    except Exception:  # noqa: BLE001 - no broker at all: the sweeper re-sends the queued chunks
        unsent = len(due)
    log.info("job %s: lookup table in %d chunks, %d sent (%d could not be)", job_id, n, len(due), unsent)
    if not due and assemble(job_id, settings):
        return "succeeded"
    return "running"


# ------------------------------------------------------------------------------ chunk runs
def _chunk_owned(job_id: str, chunk: int, attempt: int) -> tuple[Any, ...]:
    return (LookupChunk.job_id == job_id, LookupChunk.chunk == chunk, LookupChunk.status == "running",
            LookupChunk.attempts == attempt)


def claim_chunk(job_id: str, chunk: int, worker: str, settings: Settings) -> tuple[int, dict[str, Any], int, int] | None:
    """Take chunk ``chunk`` of job ``job_id``: (attempt, spec, speed_start, speed_stop), or None
    when there is nothing to run (done, held by a live run, its job not running). A chunk that
    has had ``max_attempts`` fails its job."""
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
            fail_chunk(session, job_id, chunk, row.attempts, lifecycle.lost_error(row.attempts) | {
                "detail": f"chunk {chunk} of the lookup table: {lifecycle.lost_error(row.attempts)['detail']}"},
                now, status=row.status)
            return None
        changed = session.execute(
            update(LookupChunk).where(LookupChunk.job_id == job_id, LookupChunk.chunk == chunk,
                                      LookupChunk.status == row.status, LookupChunk.attempts == row.attempts)
            .values(status="running", attempts=row.attempts + 1, worker=worker, started_at=now, heartbeat_at=now,
                    error=None).execution_options(synchronize_session=False)).rowcount
        if changed != 1:
            return None
        return row.attempts + 1, job.spec, row.speed_start, row.speed_stop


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
    Returns the chunk's status, or ``"skipped"``. The body of ``seakeep.run_lookup_chunk``."""
    from worker.tasks import retry_while_unavailable, worker_name

    settings = settings or get_settings()
    who = name or worker_name()
    claimed = claim_chunk(job_id, chunk, who, settings)
    if claimed is None:
        assemble(job_id, settings)  # a redelivery after the last chunk's worker died before assembling
        return "skipped"
    attempt, spec, a, b = claimed
    p = plan(spec)
    started = time.monotonic()
    with _reporter(job_id, chunk, attempt, settings) as reporter:
        outcome = run_spec(spec, reporter, time_limit_s=settings.job_time_limit_s,
                           run_case=lambda case, progress: chunk_arrays(case, p, a, b, progress))
    elapsed = time.monotonic() - started
    status = retry_while_unavailable(lambda: _record_chunk(job_id, chunk, attempt, a, len(p.blocks), outcome,
                                                           elapsed, settings),
                                     settings, f"job {job_id}: chunk {chunk}: final write")
    log.info("job %s: chunk %d (speeds %d-%d) attempt %d on %s: %s in %.2f s", job_id, chunk, a, b - 1, attempt,
             who, status, elapsed)
    if status == "done":
        assemble(job_id, settings)
    return status


def _record_chunk(job_id: str, chunk: int, attempt: int, start_row: int, n_chunks: int, outcome: Outcome,
                  elapsed: float, settings: Settings) -> str:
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
            write_arrays(session, job_id, [StoredArray(name, ("speed", "heading_deg", "tp"), np.asarray(data))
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
def hull_hash(spec: dict[str, Any]) -> str:
    """sha256 of the hull and mass of a spec: the identity tables are versioned by."""
    text = json.dumps({"hull": spec.get("hull"), "mass": spec.get("mass")}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


CONVENTIONS = {
    "heading_deg": "relative wave direction beta: from the ship's forward axis to the direction the waves travel, "
                   "counter-clockwise seen from above; 180 = head seas, 90 = waves from starboard, 0 = following "
                   "seas; 0-180 (the hull is symmetric: beta and 360 - beta give the same value)",
    "course_wave_from": "beta = course_deg - wave_from_deg - 180 (mod 360): both clockwise from North, "
                        "wave_from the direction the waves come from (Copernicus VMDR, ERA5 mwd)",
    "r_aw": "mean added resistance R_aw = Hs^2 * r_aw_per_hs2 (N), positive opposing the forward speed (linear theory)",
    "interpolation": "linear in speed and heading, PCHIP (monotone cubic) in Tp",
}
UNITS = {"speed": "m s-1", "heading_deg": "degree", "tp": "s", "r_aw_per_hs2": "N m-2"}


def table_document(p: Plan, table_id: str | None, version: int | None, spec: dict[str, Any]) -> dict[str, Any]:
    """The ``lookup_table`` section of the job's result (arrays as placeholders)."""
    doc: dict[str, Any] = {
        "id": table_id, "version": version, "method": p.methods[0], "methods": p.methods,
        "speed": p.speeds, "heading_deg": p.headings_deg, "tp": p.tp,
        "r_aw_per_hs2": {m: {PLACEHOLDER: array_names(m)[0]} for m in p.methods},
        "defined": {m: {PLACEHOLDER: array_names(m)[1]} for m in p.methods},
        "sea": {"spectrum": p.spectrum, **({"gamma": p.gamma} if p.spectrum == "jonswap" else {}),
                "spreading": p.spreading or {"kind": "long_crested"}},
        "regular_wave_omegas": p.omegas, "units": UNITS, "conventions": CONVENTIONS,
    }
    if p.calm_water is not None:
        doc["calm_water"] = p.calm_water
    return doc


def assemble(job_id: str, settings: Settings | None = None) -> bool:
    """Write the result and the table of job ``job_id`` once every chunk is done; True if this
    call did (the parent row is locked: a second caller finds it succeeded and does nothing)."""
    from solver.hull import hull_from_dict
    from solver.hydrostatics import hydrostatics
    from solver.mass import MassProperties

    settings = settings or get_settings()
    now = utcnow()
    try:
        with session_scope(settings) as session:
            job = session.execute(select(Job).where(Job.id == job_id).with_for_update()).scalar_one_or_none()
            if job is None or job.status != "running":
                return False
            chunks = session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id)).all()
            if not chunks or any(c.status != "done" for c in chunks):
                return False
            spec = job.spec
            p = plan(spec)
            env = spec.get("environment") or {}
            rho, g = float(env.get("rho", 1025.0)), float(env.get("g", 9.80665))
            hull = hull_from_dict(spec["hull"], pointer="/hull")
            mass_doc = spec.get("mass") or {}
            hydro = hydrostatics(hull, vcg=float(mass_doc.get("vcg", hull.draft)), rho=rho, g=g, lcg=mass_doc.get("lcg"))
            digest = hull_hash(spec)
            version = 1 + (session.scalar(select(func.count()).select_from(LookupTable).where(
                LookupTable.owner == job.owner, LookupTable.hull_hash == digest)) or 0)
            table_id = new_id()
            elapsed = sum(c.elapsed_s or 0.0 for c in chunks)
            skeleton = {
                "hydrostatics": hydro.to_dict(),
                "mass": MassProperties.from_dict(mass_doc, hydro).to_dict(),
                PREFIX: table_document(p, table_id, version, spec),
                "warnings": [],
                "provenance": {"solver_version": __version__, "spec_hash": job.spec_hash, "kind": "lookup_table",
                               "methods": {"added_resistance": p.methods[0],
                                           "lookup_table": "mean added resistance per Hs^2 in irregular seas "
                                           "(solver.lookup), regular-wave runs of the frequency-domain pipeline"},
                               "chunks": [{"chunk": c.chunk, "speeds": [c.speed_start, c.speed_stop],
                                           "worker": c.worker, "attempts": c.attempts, "elapsed_s": c.elapsed_s}
                                          for c in sorted(chunks, key=lambda c: c.chunk)],
                               "elapsed_s": round(elapsed, 4)},
            }
            stored = session.scalar(select(func.coalesce(func.sum(func.length(ResultArray.data)), 0))
                                    .where(ResultArray.job_id == job_id)) or 0
            text = json.dumps(skeleton, separators=(",", ":"), allow_nan=False)
            changed = session.execute(
                update(Job).where(Job.id == job_id, Job.status == "running", Job.attempts == job.attempts)
                .values(status="succeeded", finished_at=now, heartbeat_at=now, progress=1.0, progress_message="done",
                        error=None).execution_options(synchronize_session=False)).rowcount
            if changed != 1:
                session.rollback()
                return False
            session.add(Result(job_id=job_id, document=skeleton, created_at=now, storage=STORAGE_ARRAYS,
                               size_bytes=len(text.encode()) + int(stored)))
            session.add(LookupTable(id=table_id, job_id=job_id, owner=job.owner, hull_id=job.hull_id,
                                    hull_name=str(spec["hull"].get("name") or ""), hull_hash=digest,
                                    spec_hash=job.spec_hash, solver_version=__version__, version=version,
                                    method=p.methods[0], description=skeleton[PREFIX], created_at=now))
    except IntegrityError:  # SQLite: a concurrent assembler committed the result first
        return False
    log.info("job %s: lookup table %s (version %d) assembled from %d chunks", job_id, table_id, version, len(chunks))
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
            lost = lifecycle.lost_error(row.attempts)
            fail_chunk(session, job_id, chunk, row.attempts, lost | {"detail": f"chunk {chunk} of the lookup table: "
                                                                              f"{lost['detail']}"}, now)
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
    """Request class of ``seakeep.run_lookup_chunk``: a pool child that died mid-chunk (SIGKILL,
    out of memory) has its chunk queued again at once (:func:`release_lost_chunk`) before Celery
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
    """Task class of ``seakeep.run_lookup_chunk`` (see :class:`ChunkRequest`)."""

    Request = ChunkRequest


@shared_task(name=LOOKUP_CHUNK_TASK, base=ChunkTask, acks_late=True, reject_on_worker_lost=True)
def run_lookup_chunk(job_id: str, chunk: int) -> str:
    """Run chunk ``chunk`` of lookup-table job ``job_id`` (module docstring)."""
    return execute_chunk(job_id, int(chunk))
