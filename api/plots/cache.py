"""Rendered plots kept per job (table ``plot_cache``): each plot is drawn once, then served.

A succeeded job's result never changes, so a plot is keyed by job id, plot name and the
running seakeep version (a release that draws differently renders again) and never
invalidated; rows go with their job (ON DELETE CASCADE). SVGs are stored zlib-compressed (a
60 kB RAO plot is ~10 kB). Concurrent requests for one plot in this process render it once
(a lock per key); two API processes may both render it, and the second insert is a no-op.

A cached plot is answered without reading the result (:func:`cached`, a primary-key look-up).
The worker draws a job's plots as soon as its result is stored (:func:`prerender`, called by
``worker.tasks`` after the successful final write, within a time budget), so the cache is warm
before anyone opens the job page. The job page still starts :func:`warm` (a background thread
rendering the job's missing plots in page order) for jobs whose plots the worker did not draw.
"""
from __future__ import annotations

import logging
import threading
import time
import zlib
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, Mapping

from sqlalchemy import select
from sqlalchemy.dialects import postgresql, sqlite
from sqlalchemy.orm import Session

from api.db.models import Job, PlotCache, Result, utcnow
from api.plots.catalog import PlotRef, catalog
from api.plots.render import render
from api.results import store as result_store

__all__ = ["svg", "cached", "warm", "prerender", "version", "PRERENDER_BUDGET_S", "PRERENDER_MAX_PLOTS"]

log = logging.getLogger(__name__)

_locks: dict[tuple[str, str], threading.Lock] = {}
_locks_guard = threading.Lock()


def version() -> str:
    """The seakeep (solver and renderer) version the cache is keyed by."""
    from seakeep import __version__

    return __version__


@contextmanager
def _rendering(job_id: str, name: str) -> Iterator[None]:
    """One render at a time per (job, plot) in this process; the lock is dropped afterwards."""
    key = (job_id, name)
    with _locks_guard:
        lock = _locks.setdefault(key, threading.Lock())
    with lock:
        yield
    with _locks_guard:
        if _locks.get(key) is lock and not lock.locked():
            del _locks[key]


def cached(session: Session, job_id: str, name: str) -> bytes | None:
    """The stored SVG of plot ``name`` of ``job_id`` for this version, else None."""
    return _cached(session, job_id, name)


def _cached(session: Session, job_id: str, name: str) -> bytes | None:
    row = session.get(PlotCache, (job_id, name, version()))
    return None if row is None else zlib.decompress(row.svg_zlib)


def _store(session: Session, job_id: str, name: str, data: bytes, seconds: float) -> None:
    values: dict[str, Any] = {"job_id": job_id, "name": name, "solver_version": version(),
                              "svg_zlib": zlib.compress(data, 6), "render_s": seconds, "created_at": utcnow()}
    dialect = session.get_bind().dialect.name
    insert = postgresql.insert if dialect == "postgresql" else sqlite.insert
    session.execute(insert(PlotCache).values(**values).on_conflict_do_nothing())
    session.commit()  # visible to the next request at once, before this one's answer is sent


def svg(session: Session, job: Job, ref: PlotRef, document: Mapping[str, Any]) -> bytes:
    """The SVG of plot ``ref`` of the succeeded ``job`` (result ``document``): from the cache,
    else rendered (:func:`api.plots.render.render`) and stored."""
    data = _cached(session, job.id, ref.name)
    if data is not None:
        return data
    with _rendering(job.id, ref.name):
        session.expire_all()  # another thread may have stored it while this one waited
        data = _cached(session, job.id, ref.name)
        if data is None:
            start = time.perf_counter()
            data = render(ref, document, job.spec)
            _store(session, job.id, ref.name, data, time.perf_counter() - start)
    return data


_warming: set[str] = set()
_warming_guard = threading.Lock()


def warm(make_session: Callable[[], Session], job: Job, refs: Sequence[PlotRef], document: Mapping[str, Any]) -> bool:
    """Render the plots ``refs`` of ``job`` that are not cached yet, in a background thread (one
    per job at a time); a request for one of them meanwhile waits for it instead of drawing it
    again. False when nothing was started (already warming)."""
    with _warming_guard:
        if job.id in _warming:
            return False
        _warming.add(job.id)

    def run() -> None:
        try:
            with make_session() as session:
                for ref in refs:
                    svg(session, job, ref, document)
        except Exception:  # noqa: BLE001 - a request renders the plot itself; the error is logged there
            log.warning("warming the plots of job %s failed", job.id, exc_info=True)
        finally:
            with _warming_guard:
                _warming.discard(job.id)

    threading.Thread(target=run, name=f"plots-{job.id[:8]}", daemon=True).start()
    return True


#: Default time the worker may spend drawing one job's plots after it succeeded, s
#: (``Settings.plot_prerender_s``; the container example's 15 plots take ~2-3 s of CPU); the
#: plots not reached are drawn on demand.
PRERENDER_BUDGET_S = 30.0
#: Most plots the worker draws for one job (a case with many headings or points lists more).
PRERENDER_MAX_PLOTS = 40


def prerender(session: Session, job_id: str, *, budget_s: float = PRERENDER_BUDGET_S,
              max_plots: int = PRERENDER_MAX_PLOTS) -> int:
    """Draw and store the plots of the succeeded job ``job_id`` that are not cached yet, in page
    order, until ``max_plots`` were looked at or ``budget_s`` (s, wall) is spent; returns how
    many were drawn. The result is read back from the store, so the plots are those the API
    would draw. A job that is not (or no longer) succeeded draws nothing."""
    start = time.monotonic()
    job = session.get(Job, job_id)
    if job is None or job.status != "succeeded":
        return 0
    row = session.scalar(select(Result).where(Result.job_id == job_id))
    if row is None:
        return 0
    document = result_store.read(session, row).document()
    drawn = 0
    for ref in catalog(document, job.spec)[:max_plots]:
        if time.monotonic() - start > budget_s:
            log.info("job %s: plot pre-render stopped after %d plots (budget %g s)", job_id, drawn, budget_s)
            break
        if _cached(session, job_id, ref.name) is None:
            svg(session, job, ref, document)
            drawn += 1
    return drawn
