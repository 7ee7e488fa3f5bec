"""Flare-study jobs built across the workers: what the fan-out (:mod:`worker.fanout`) needs of them.

A ``flare_study`` job (Fang, Lee & Huang 2013, section 4; :mod:`solver.flare`) is a list of
independent time-domain runs: every hull (the original and each flare change) at every
amplitude and wave frequency (63 for the paper's full grid). The run list
(:func:`worker.pipeline.flare_runs`) is cut into chunks of :data:`RUNS_PER_CHUNK` consecutive
runs; a chunk runs its block (:func:`solver.flare.run_block`) and stores one value per run
(``flare_study.runs.*``, dimension ``run``) plus its runs' warnings; the assembly puts every
run's values through :func:`solver.flare.assemble_study` and the pipeline's own head and tail
(:func:`worker.pipeline.case_head`, :func:`worker.pipeline.flare_section`,
:func:`worker.pipeline.case_tail`), so the result document is the one a one-process run gives
(``seakeep solve``, the time-domain numbers equal to 1e-12), with ``provenance.chunks`` added;
the per-run arrays are then dropped (the result is plain JSON). The store keeps numeric arrays
only, so a chunk's warnings are stored as the UTF-8 bytes of a JSON list (``uint8``).
"""
from __future__ import annotations

import json
from datetime import datetime
from typing import Any, Callable

import numpy as np
from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from api.db.models import Job, LookupChunk, ResultArray
from api.results.arrays import decode
from api.results.store import add_result
from worker.fanout import FanoutKind

#: Runs per chunk: nine (one hull of the paper's grid): a chunk advances its runs together
#: (simulate_many) and reuses its hull's sections; 3-run chunks cost twice the CPU (63-run grid:
#: 34 s against 18 s in chunks of 9; benchmarks/timedomain.py fanout).
RUNS_PER_CHUNK = 9
PREFIX = "flare_study.runs"
SIGMA, FORCE, WARNINGS = (f"{PREFIX}.{n}" for n in ("sigma_quasi_mean", "quasi_mean_added_resistance", "warnings"))


def _head(spec: dict[str, Any]) -> tuple[Any, dict[str, Any], dict[str, str]]:
    """The run list of the case, with the start of its result and methods note."""
    from worker.pipeline import G_DEFAULT, RHO_DEFAULT, case_head, flare_runs

    env = spec.get("environment") or {}
    rho, g = float(env.get("rho", RHO_DEFAULT)), float(env.get("g", G_DEFAULT))
    hull, mass, result, methods = case_head(spec, rho, g)
    return flare_runs(spec, hull, mass, rho, g), result, methods


def blocks(spec: dict[str, Any]) -> list[tuple[int, int]]:
    """(start, stop) of each chunk in the flat run list (hull-major, then amplitude, then omega)."""
    n = len(_head(spec)[0].cases)
    return [(i, min(i + RUNS_PER_CHUNK, n)) for i in range(0, n, RUNS_PER_CHUNK)]


def chunk_arrays(spec: dict[str, Any], start: int, stop: int, progress: Callable[[float, str], None]) -> dict[str, Any]:
    """Runs ``start:stop`` of the study: ``{"arrays": {name: ndarray (runs,) or (warnings,)}}``."""
    from solver.flare import run_block

    progress(0.0, "flare runs")
    out = run_block(_head(spec)[0], start, stop, progress)
    progress(1.0, "flare runs done")
    # the store keeps numeric arrays only: the warnings travel as the UTF-8 bytes of a JSON list
    text = json.dumps([str(w) for w in out["warnings"]]).encode()
    return {"arrays": {SIGMA: out["sigma_quasi_mean"], FORCE: out["quasi_mean_added_resistance"],
                       WARNINGS: np.frombuffer(text, dtype=np.uint8)}}


def _per_chunk(session: Session, job_id: str, name: str) -> list[np.ndarray]:
    rows = session.execute(select(ResultArray.data, ResultArray.codec).where(
        ResultArray.job_id == job_id, ResultArray.name == name).order_by(ResultArray.chunk)).all()
    return [decode(data, codec) for data, codec in rows]


def _joined(session: Session, job_id: str, name: str) -> np.ndarray:
    parts = _per_chunk(session, job_id, name)
    return np.concatenate(parts) if parts else np.empty(0)


def assemble_flare(session: Session, job: Job, chunks: list[LookupChunk], now: datetime) -> str:
    """Add the result of ``job`` from its chunks' runs to ``session`` (:func:`worker.fanout.assemble`
    holds the parent row's lock); the per-run arrays are deleted in the same transaction."""
    from solver.flare import assemble_study
    from worker.fanout import chunks_provenance
    from worker.pipeline import case_tail, flare_section

    runs, result, methods = _head(job.spec)
    sigma, force = _joined(session, job.id, SIGMA), _joined(session, job.id, FORCE)
    if sigma.shape != (len(runs.cases),) or force.shape != sigma.shape:
        raise RuntimeError(f"flare study: {sigma.size} run values stored for {len(runs.cases)} runs")
    warnings = [w for part in _per_chunk(session, job.id, WARNINGS) for w in json.loads(part.tobytes().decode())]
    study = assemble_study(runs, sigma, force, warnings)
    flare_section(job.spec, study, result, methods)
    document = case_tail(job.spec, "flare_study", result, methods, sum(c.elapsed_s or 0.0 for c in chunks))
    document["provenance"]["chunks"] = chunks_provenance(chunks, block="runs")
    session.execute(delete(ResultArray).where(ResultArray.job_id == job.id, ResultArray.name.like(f"{PREFIX}.%")))
    add_result(session, job.id, document, now)
    return f"flare study of {len(runs.cases)} runs"


FANOUT = FanoutKind(
    what="the flare study",
    blocks=blocks,
    run_chunk=chunk_arrays,
    dims=lambda name: ("warning",) if name == WARNINGS else ("run",),
    assemble=assemble_flare,
)
