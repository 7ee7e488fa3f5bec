"""Lookup-table jobs built across the workers: what the fan-out (:mod:`worker.fanout`) needs of them.

A ``lookup_table`` job (issue 11) tabulates the mean added resistance per Hs^2 over speed x
heading x Tp (:mod:`solver.lookup`). The speeds are independent (strip theory and every
added-resistance method are evaluated per speed), so the build is split into chunks of
:data:`CHUNK_SPEEDS` speeds (:attr:`Plan.blocks`); a chunk runs the pipeline's frequency-domain
path for its speeds (:func:`worker.pipeline.run_case_arrays`, the same calls as a direct run)
and :func:`solver.lookup.table_per_hs2` (:func:`chunk_arrays`). Every chunk runs all the
added-resistance methods, so that beside the table's own methods it stores the spread of the
methods per node (issue 15: ``r_aw_per_hs2_spread.{min,max}``, :func:`solver.lookup.table_spread`);
the default method is the recommended one (:data:`solver.resistance.RECOMMENDED`). The assembly (:func:`assemble_table`,
under the parent's row lock in :func:`worker.fanout.assemble`) writes the result skeleton over
the chunks' arrays and the ``lookup_tables`` row. ``seakeep solve`` runs the same chunks in one
process (:func:`build_local`).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from datetime import datetime
from typing import Any, Callable

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from api.db.models import Job, LookupChunk, LookupTable, Result, ResultArray, new_id
from api.results.arrays import PLACEHOLDER
from api.results.store import STORAGE_ARRAYS
from seakeep import __version__
from worker.fanout import FanoutKind, assemble, execute_chunk, start  # noqa: F401 - the lookup tables' entry points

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
    from solver.resistance import RECOMMENDED

    tp = list(opts.tp or DEFAULT_TP)
    method = opts.method or RECOMMENDED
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


#: Bounds of the methods' spread per node and the names of their arrays among the job's result arrays.
SPREAD_BOUNDS = ("min", "max")


def spread_name(bound: str) -> str:
    return f"{PREFIX}.r_aw_per_hs2_spread.{bound}"


# ------------------------------------------------------------------------------ numerics of a chunk
def chunk_arrays(spec: dict[str, Any], p: Plan, start: int, stop: int,
                 progress: Callable[[float, str], None]) -> dict[str, Any]:
    """The table rows of speeds ``start:stop``: the regular-wave runs of the pipeline's
    frequency-domain path with every added-resistance method, then the spectral sums of
    :func:`solver.lookup.table_per_hs2` and the methods' spread (:func:`solver.lookup.table_spread`).

    Returns a document ``{"arrays": {name: ndarray (n_speeds, n_h, n_t)}}`` with the tables and
    masks of the plan's methods and the spread's bounds (the runner checks it is finite)."""
    from solver.lookup import table_spread
    from worker.pipeline import run_case_arrays

    case = {key: spec[key] for key in ("hull", "mass", "environment") if key in spec}
    case["conditions"] = {"speeds": p.speeds[start:stop], "headings_deg": p.headings_deg, "omegas": p.omegas}
    from api.schemas.case import LookupTableOptions

    # the names this kind does not know pass through, as for every kind (api.schemas.case.OptionsIn)
    options = {k: v for k, v in ((spec.get("analysis") or {}).get("options") or {}).items()
               if k not in LookupTableOptions.model_fields}
    case["analysis"] = {"kind": "frequency_domain", "options": {
        **options, "added_resistance_methods": None, "section_method": p.section_method}}  # all: the spread
    doc = run_case_arrays(case, lambda f, m: progress(0.9 * f, m))
    g = float((spec.get("environment") or {}).get("g", 9.80665))
    methods = doc["added_resistance"]["methods"]
    tables, defined, spread = table_spread(
        {m: r["raw_per_zeta2"] for m, r in methods.items()}, {m: r["valid"] for m, r in methods.items()},
        p.methods[0], np.asarray(p.headings_deg), np.asarray(p.omegas), np.asarray(p.tp), spectrum=p.spectrum,
        gamma=p.gamma, spreading=p.spreading, g=g)
    arrays: dict[str, Any] = {}
    for method in p.methods:
        values, mask = array_names(method)
        arrays[values], arrays[mask] = tables[method], defined[method]
    for bound in SPREAD_BOUNDS:
        arrays[spread_name(bound)] = spread[bound]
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
    for bound in SPREAD_BOUNDS:
        doc["r_aw_per_hs2_spread"][bound] = np.concatenate([r["arrays"][spread_name(bound)] for r in rows])
    doc["warnings"] = list(dict.fromkeys(w for r in rows for w in r["warnings"]))
    return doc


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
UNITS = {"speed": "m s-1", "heading_deg": "degree", "tp": "s", "r_aw_per_hs2": "N m-2",
         "r_aw_per_hs2_spread": "N m-2"}
SPREAD_NOTE = ("r_aw_per_hs2_spread.min / .max: per node, the smallest and largest table value of the methods "
               "listed that are defined there (each method's own mean in the sea, as the table's); the table's "
               "method ({method}) where none is; queries answer them as r_aw_min / r_aw_max (N) beside r_aw. "
               "Where they are far apart the methods disagree: treat r_aw with that uncertainty")


def table_document(p: Plan, table_id: str | None, version: int | None, spec: dict[str, Any]) -> dict[str, Any]:
    """The ``lookup_table`` section of the job's result (arrays as placeholders)."""
    from solver.lookup import spread_methods
    from solver.resistance import METHODS, RECOMMENDED

    doc: dict[str, Any] = {
        "id": table_id, "version": version, "method": p.methods[0], "methods": p.methods,
        "recommended": RECOMMENDED,
        "speed": p.speeds, "heading_deg": p.headings_deg, "tp": p.tp,
        "r_aw_per_hs2": {m: {PLACEHOLDER: array_names(m)[0]} for m in p.methods},
        "defined": {m: {PLACEHOLDER: array_names(m)[1]} for m in p.methods},
        "r_aw_per_hs2_spread": {b: {PLACEHOLDER: spread_name(b)} for b in SPREAD_BOUNDS},
        "spread": {"methods": spread_methods(METHODS),
                   "note": SPREAD_NOTE.format(method=p.methods[0])},
        "sea": {"spectrum": p.spectrum, **({"gamma": p.gamma} if p.spectrum == "jonswap" else {}),
                "spreading": p.spreading or {"kind": "long_crested"}},
        "regular_wave_omegas": p.omegas, "units": UNITS, "conventions": CONVENTIONS,
    }
    if p.calm_water is not None:
        doc["calm_water"] = p.calm_water
    return doc


def assemble_table(session: Session, job: Job, chunks: list[LookupChunk], now: datetime) -> str:
    """Add the result skeleton (over the chunks' arrays) and the ``lookup_tables`` row of
    ``job`` to ``session`` (:func:`worker.fanout.assemble` holds the parent row's lock)."""
    from solver.hull import hull_from_dict
    from solver.hydrostatics import hydrostatics
    from solver.mass import MassProperties
    from worker.fanout import chunks_provenance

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
                       "chunks": chunks_provenance(chunks, block="speeds"),
                       "elapsed_s": round(elapsed, 4)},
    }
    stored = session.scalar(select(func.coalesce(func.sum(func.length(ResultArray.data)), 0))
                            .where(ResultArray.job_id == job.id)) or 0
    text = json.dumps(skeleton, separators=(",", ":"), allow_nan=False)
    session.add(Result(job_id=job.id, document=skeleton, created_at=now, storage=STORAGE_ARRAYS,
                       size_bytes=len(text.encode()) + int(stored)))
    session.add(LookupTable(id=table_id, job_id=job.id, owner=job.owner, hull_id=job.hull_id,
                            hull_name=str(spec["hull"].get("name") or ""), hull_hash=digest,
                            spec_hash=job.spec_hash, solver_version=__version__, version=version,
                            method=p.methods[0], description=skeleton[PREFIX], created_at=now))
    return f"lookup table {table_id} (version {version})"


FANOUT = FanoutKind(
    what="the lookup table",
    blocks=lambda spec: plan(spec).blocks,
    run_chunk=lambda spec, start, stop, progress: chunk_arrays(spec, plan(spec), start, stop, progress),
    dims=lambda name: ("speed", "heading_deg", "tp"),
    assemble=assemble_table,
)
