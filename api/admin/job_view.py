"""What the dashboard shows of one job: its case in a few lines and its result's key figures.

Pure functions of the stored spec and the v1 result document (no database, no HTML), so the
pages and their tests read the same numbers. Units as on the wire (DESIGN.md section 2), except
rotations in deg/m and headings in deg, as the plots show them.
"""
from __future__ import annotations

import math
from datetime import datetime
from typing import Any, Mapping

import numpy as np

from api.db.models import Job, utcnow
from api.jobs.views import job_out

ROTATIONS = frozenset({"roll", "pitch", "yaw"})
ERROR_SUMMARY_CHARS = 160


def _seconds(later: datetime | None, earlier: datetime | None) -> float | None:
    return None if later is None or earlier is None else (later - earlier).total_seconds()


def list_item(job: Job) -> dict[str, Any]:
    """A job as the live list shows it: the API's job answer plus owner, hull name, the wait
    and run time so far (s, also while it waits or runs) and a one-line error summary."""
    out = job_out(job)
    now = utcnow()
    error = job.error or {}
    summary = ": ".join(str(error[k]) for k in ("title", "detail") if error.get(k))
    if len(summary) > ERROR_SUMMARY_CHARS:
        summary = summary[: ERROR_SUMMARY_CHARS - 1] + "…"
    hull = (job.spec or {}).get("hull") or {}
    out.update(owner=job.owner, hull_name=str(hull.get("name", "")),
               wait_s=_seconds(job.started_at or (None if job.is_finished else now), job.created_at),
               elapsed_s=_seconds(job.finished_at or (None if job.is_finished else now), job.started_at),
               error_summary=summary)
    return out


def _values(items: Any) -> str:
    """A short text of a list of numbers: all of them when few, else first .. last (n)."""
    if not items:
        return "-"
    numbers = [f"{float(v):g}" for v in items]
    if len(numbers) <= 8:
        return ", ".join(numbers)
    return f"{numbers[0]} .. {numbers[-1]} ({len(numbers)} values)"


def case_summary(spec: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(label, text) rows: hull, speeds, headings, frequencies, sea states, points, analysis."""
    hull = spec.get("hull") or {}
    conditions = spec.get("conditions") or {}
    rows = [("hull", f"{hull.get('name', '')}: Lpp {hull.get('lpp', '-')} m, draft {hull.get('draft', '-')} m, "
                     f"{len(hull.get('stations') or [])} stations"),
            ("analysis", str((spec.get("analysis") or {}).get("kind", "")))]
    if conditions:
        rows.append(("speeds (m/s)", _values(conditions.get("speeds"))))
        rows.append(("headings (deg)", _values(conditions.get("headings_deg"))))
        if conditions.get("omegas"):
            rows.append(("wave frequencies (rad/s)", _values(conditions["omegas"])))
        if conditions.get("wavelength_ratios"):
            rows.append(("wavelength ratios λ/L", _values(conditions["wavelength_ratios"])))
    states = spec.get("sea_states") or []
    rows.append(("sea states", ", ".join(str(s.get("name", i)) for i, s in enumerate(states)) or "-"))
    points = spec.get("points") or []
    rows.append(("points", ", ".join(str(p.get("name", i)) for i, p in enumerate(points)) or "-"))
    return rows


def _floats(values: Any) -> list[float]:
    """Numbers of a document's list or numpy array (the stored results are read as arrays); None
    gives an empty list, a null item NaN."""
    if values is None:
        return []
    return [float(v) for v in np.asarray(values, dtype=float).ravel()]


def _argmax(values: np.ndarray) -> tuple[int, ...] | None:
    finite = np.where(np.isfinite(values), values, -np.inf)
    if finite.size == 0 or not np.isfinite(finite.max()):
        return None
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(finite)), finite.shape))


def peak_raos(document: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per DOF: the largest |RAO| and where (speed m/s, heading deg, omega rad/s)."""
    raos = document.get("raos") or {}
    if raos.get("omega") is None:
        return []
    speeds, headings, omegas = _floats(raos["speed"]), _floats(raos["heading_deg"]), _floats(raos["omega"])
    out = []
    for dof in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        entry = raos.get(dof)
        if not entry or entry.get("amplitude") is None:
            continue
        amplitude = np.abs(np.array(entry["amplitude"], dtype=float))
        at = _argmax(amplitude)
        if at is None:
            continue
        value = float(amplitude[at])
        value, unit = (math.degrees(value), "deg/m") if dof in ROTATIONS else (value, "m/m")
        out.append({"dof": dof, "peak": value, "unit": unit, "speed": speeds[at[0]],
                    "heading_deg": headings[at[1]], "omega": omegas[at[2]]})
    return out


def resistance_peak(document: Mapping[str, Any]) -> dict[str, Any] | None:
    """The recommended method's largest sigma_aw (and R_aw/zeta^2 in N/m^2 there) and where."""
    ar = document.get("added_resistance") or {}
    method = ar.get("recommended")
    entry = (ar.get("methods") or {}).get(method) if method else None
    raos = document.get("raos") or {}
    if not entry or entry.get("sigma_aw") is None:
        return None
    sigma = np.array(entry["sigma_aw"], dtype=float)
    at = _argmax(sigma)
    if at is None:
        return None
    raw = entry.get("raw_per_zeta2")
    return {"method": method, "sigma_aw": float(sigma[at]),
            "raw_per_zeta2": None if raw is None else float(np.array(raw, dtype=float)[at]),
            "speed": _floats(raos["speed"])[at[0]], "heading_deg": _floats(raos["heading_deg"])[at[1]],
            "omega": _floats(raos["omega"])[at[2]]}


def sea_state_rows(document: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per sea state and speed: significant heave (m), pitch and roll (deg), mean added resistance
    of the recommended method (N)."""
    recommended = (document.get("added_resistance") or {}).get("recommended")
    rows = []
    for state in document.get("sea_states") or []:
        spec = state.get("spec") or {}
        motions = state.get("motions") or {}
        mean = _floats((state.get("mean_added_resistance") or {}).get(recommended))

        def significant(dof: str, i: int) -> float | None:
            values = _floats((motions.get(dof) or {}).get("significant"))
            if i >= len(values) or not math.isfinite(values[i]):
                return None
            return math.degrees(values[i]) if dof in ROTATIONS else values[i]

        for i, u in enumerate(_floats(state.get("speed"))):
            rows.append({"name": state.get("name", ""), "hs": spec.get("hs"), "tp": spec.get("tp"),
                         "speed": u, "heave": significant("heave", i), "pitch": significant("pitch", i),
                         "roll": significant("roll", i), "mean_added_resistance": mean[i] if i < len(mean) and math.isfinite(mean[i]) else None})
    return rows
