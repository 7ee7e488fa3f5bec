"""Hull variants with a changed above-water bow flare, and the flare study of Fang et al. (2013).

Fang, Lee & Huang (2013, Ocean Eng. 57:34-48, section 4) keep the underwater hull of the S175
and change the flare of the bow above the waterline by -5, 3, 5, 7, 10 and 15 degrees, then
compare the total quasi-mean added resistance in regular head waves (their Tables 4-6, as %
increase over the original hull).

A flare change of ``d`` degrees here rotates the above-water side of each forward station about
its calm-waterline point: every point above the waterline keeps its height and its chord angle
from the vertical, ``phi = atan((y - y_wl) / (z - z_wl))``, becomes ``phi + w(x) d`` (so a
wall-sided station gets a straight flare of ``w d`` and an already flared one flares more).
``w(x)`` blends smoothly (cubic smoothstep) from 0 at ``x_start`` to 1 at ``x_full``; the part
below the calm waterline is untouched, hence the same displacement, hydrostatics at the calm
draft and linear (small-amplitude) response.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from .errors import SolverError
from .hull import Hull, Station, build_hull
from .mass import MassProperties

__all__ = ["DEFAULT_FLARE_DEG", "StudyRuns", "assemble_study", "extend_sides", "flare_study", "flare_variant",
           "run_block", "study_runs"]

#: flare changes of Fang, Lee & Huang (2013), degrees
DEFAULT_FLARE_DEG = (-5.0, 3.0, 5.0, 7.0, 10.0, 15.0)
_MAX_CHORD_DEG = 75.0  # keep rotated sides steeper than this from the vertical


def _with_point_at(y: np.ndarray, z: np.ndarray, zw: float) -> tuple[np.ndarray, np.ndarray]:
    """The contour with a vertex exactly at height ``zw`` (inserted by linear interpolation)."""
    if zw <= z[0] or zw >= z[-1] or np.any(np.isclose(z, zw, rtol=0.0, atol=1e-12)):
        return y, z
    k = int(np.searchsorted(z, zw))
    f = (zw - z[k - 1]) / (z[k] - z[k - 1])
    yc = y[k - 1] + f * (y[k] - y[k - 1])
    return np.insert(y, k, yc), np.insert(z, k, zw)


def extend_sides(hull: Hull, deck_z: float, *, dz: float | None = None, continue_slope: bool = False) -> Hull:
    """The hull with every station continued above its deck edge up to ``deck_z`` (m above base).

    Parameters
    ----------
    deck_z : float
        New deck height (m above base); stations already that high are unchanged.
    dz : float, optional
        Spacing of the added points (m); default a tenth of the draft.
    continue_slope : bool
        False: vertical sides above the old deck edge. True: continue the slope dy/dz of the top
        segment (a flared bow keeps flaring), half-breadths capped at the hull's half beam.
    """
    step = 0.1 * hull.draft if dz is None else float(dz)
    half_beam = max(float(np.max(s.y)) for s in hull.stations)
    stations = []
    for s in hull.stations:
        if s.deck_z >= deck_z - 1e-12:
            stations.append(s)
            continue
        n = max(1, math.ceil((deck_z - s.deck_z) / step))
        z_new = np.linspace(s.deck_z, deck_z, n + 1)[1:]
        slope = 0.0
        if continue_slope and len(s.z) >= 2 and s.z[-1] > s.z[-2]:
            slope = (s.y[-1] - s.y[-2]) / (s.z[-1] - s.z[-2])
        y_new = np.clip(s.y[-1] + slope * (z_new - s.deck_z), 0.0, max(half_beam, s.y[-1]))
        stations.append(Station(s.x, np.append(s.y, y_new), np.append(s.z, z_new)))
    return build_hull(hull.name, hull.lpp, hull.draft, hull.trim, stations)


def _smoothstep(x: np.ndarray, x0: float, x1: float) -> np.ndarray:
    u = np.clip((x - x0) / max(x1 - x0, 1e-12), 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def flare_variant(
    hull: Hull,
    flare_deg: float,
    *,
    x_start: float | None = None,
    x_full: float | None = None,
    deck_z: float | None = None,
) -> Hull:
    """The hull with the above-water flare of its forward part changed by ``flare_deg``.

    Parameters
    ----------
    hull : Hull
        Original hull (offsets up to the deck).
    flare_deg : float
        Change of the flare angle (deg); positive = more flare (the side leans further outboard).
    x_start : float, optional
        Aft end of the change, m from the AP; default 0.6 Lpp.
    x_full : float, optional
        Where the full change is reached, m from the AP; default 0.85 Lpp.
    deck_z : float, optional
        First extend the sides (continuing the top segment's slope) up to this height (m above
        base), for offsets that stop short of the deck.

    Returns
    -------
    Hull
        Same stations, the same contour below each calm waterline.
    """
    if not math.isfinite(flare_deg) or abs(flare_deg) >= 45.0:
        raise SolverError("/analysis/options/flare_deg", f"flare change must be within +-45 deg (got {flare_deg})")
    base = extend_sides(hull, deck_z, continue_slope=True) if deck_z is not None else hull
    x0 = 0.6 * hull.lpp if x_start is None else float(x_start)
    x1 = 0.85 * hull.lpp if x_full is None else float(x_full)
    weight = _smoothstep(base.x, x0, x1)
    zw_all = np.asarray(base.waterline_z(), dtype=float)
    limit = math.radians(_MAX_CHORD_DEG)
    stations = []
    for s, wgt, zw in zip(base.stations, weight, zw_all):
        if wgt <= 0.0 or flare_deg == 0.0 or s.deck_z <= zw:
            stations.append(s)
            continue
        y, z = _with_point_at(s.y, s.z, float(zw))
        if z[0] >= zw:  # the whole station is above water (an overhang): nothing to pivot on
            stations.append(s)
            continue
        y_wl = float(np.interp(zw, z, y))
        above = z > zw + 1e-12
        dzs = z[above] - zw
        phi = np.arctan2(y[above] - y_wl, dzs)
        phi_new = np.clip(phi + math.radians(wgt * flare_deg), -limit, limit)
        y = y.copy()
        y[above] = np.maximum(y_wl + dzs * np.tan(phi_new), 0.0)
        stations.append(Station(s.x, y, z))
    name = f"{hull.name}-flare{flare_deg:+g}"
    return build_hull(name, hull.lpp, hull.draft, hull.trim, stations)


@dataclass(frozen=True)
class StudyRuns:
    """The run list of a flare study: every hull (the original first, then each flare change) at
    every amplitude and wave frequency, flattened hull-major then amplitude then frequency (the
    order of ``[f][a][w]``), so that any block ``start:stop`` of it can run on its own."""

    flare_deg: list[float]
    amplitudes: list[float]
    omegas: list[float]
    cases: list[dict]
    labels: list[str]

    @property
    def shape(self) -> tuple[int, int, int]:
        """(hulls incl. the original, amplitudes, frequencies)."""
        return 1 + len(self.flare_deg), len(self.amplitudes), len(self.omegas)


def study_runs(
    hull: Hull,
    mass: MassProperties,
    *,
    flare_deg: Sequence[float] = DEFAULT_FLARE_DEG,
    amplitudes: Sequence[float],
    omegas: Sequence[float],
    speed: float,
    heading_deg: float = 180.0,
    rho: float = 1025.0,
    g: float = 9.80665,
    x_start: float | None = None,
    x_full: float | None = None,
    deck_z: float | None = None,
    **simulate_options,
) -> StudyRuns:
    """The checked run list of :func:`flare_study` (same parameters): one
    :func:`solver.timedomain.simulate` case per (hull, amplitude, frequency).

    Raises :class:`SolverError` naming the option entry that is out of range."""
    from .sections import SectionCache
    from .timedomain import encounter_frequency  # late: the time domain imports this module

    flares = [float(f) for f in flare_deg]
    amps = [float(a) for a in amplitudes]
    oms = [float(w) for w in omegas]
    for key, values in (("amplitudes", amps), ("omegas", oms)):
        if not values:
            raise SolverError(f"/analysis/options/{key}", f"the flare study needs at least one value in {key}")
        for j, v in enumerate(values):
            if not math.isfinite(v) or v <= 0:
                raise SolverError(f"/analysis/options/{key}/{j}", f"{key}[{j}] must be a positive number (got {v:g})")
    for j, f in enumerate(flares):
        if not math.isfinite(f) or abs(f) >= 45.0:
            raise SolverError(f"/analysis/options/flare_deg/{j}", f"flare change must be within +-45 deg (got {f:g})")
    for j, w in enumerate(oms):  # the time domain's wave rules, named at this frequency's entry
        encounter_frequency(w, heading_deg, speed, g, pointer=f"/analysis/options/omegas/{j}")
    geo = dict(x_start=x_start, x_full=x_full, deck_z=deck_z)
    hulls = [flare_variant(hull, 0.0, **geo)] + [flare_variant(hull, f, **geo) for f in flares]
    # the section solutions are kept per contour: the variants' aft body and their levels below
    # the calm waterline are solved once
    if "section_solver" not in simulate_options:
        simulate_options.setdefault("section_cache", SectionCache())
    cases, labels = [], []
    for i, h in enumerate(hulls):
        for a in amps:
            for w in oms:
                cases.append(dict(hull=h, mass=mass, amplitude=a, omega=w, heading_deg=heading_deg, speed=speed,
                                  rho=rho, g=g, **simulate_options))
                label = "original" if i == 0 else f"flare {flares[i - 1]:+g} deg"
                labels.append(f"{label}, a = {a:g} m, omega = {w:g} rad/s")
    return StudyRuns(flares, amps, oms, cases, labels)


def run_block(runs: StudyRuns, start: int, stop: int,
              progress: Callable[[float, str], None] | None = None) -> dict[str, np.ndarray]:
    """Runs ``start:stop`` of ``runs``, all through :func:`solver.timedomain.simulate_many` (runs
    of the same length advanced together as one array problem).

    Returns ``sigma_quasi_mean`` (-) and ``quasi_mean_added_resistance`` (N), one value per run,
    and ``warnings`` (str, each prefixed by its run's label)."""
    from .timedomain import simulate_many

    n = len(runs.cases)

    def sub(fraction: float, message: str) -> None:
        progress(fraction, f"flare study (runs {start + 1}-{stop} of {n}): {message}")

    results = simulate_many(runs.cases[start:stop], progress=sub if progress is not None else None)
    warnings = [f"{label}: {m}" for res, label in zip(results, runs.labels[start:stop]) for m in res.warnings]
    return {"sigma_quasi_mean": np.array([r.sigma_quasi_mean for r in results], dtype=float),
            "quasi_mean_added_resistance": np.array([r.quasi_mean_added_resistance for r in results], dtype=float),
            "warnings": np.array(warnings, dtype=str)}


def assemble_study(runs: StudyRuns, sigma: np.ndarray, force: np.ndarray, warnings: Sequence[str]) -> dict:
    """The study document of :func:`flare_study` from every run's values (flat, in run order)."""
    sigma = np.asarray(sigma, dtype=float).reshape(runs.shape)
    force = np.asarray(force, dtype=float).reshape(runs.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        increase = 100.0 * (force[1:] / force[:1] - 1.0)
    # JSON has no NaN/inf: no percentage where the original hull has no added resistance
    increase_list = np.where(np.isfinite(increase), increase, np.nan).tolist()
    increase_list = [[[None if math.isnan(v) else v for v in row] for row in plane] for plane in increase_list]
    return {
        "flare_deg": runs.flare_deg,
        "amplitudes": runs.amplitudes,
        "omegas": runs.omegas,
        "sigma_quasi_mean": sigma[1:].tolist(),
        "increase_pct": increase_list,
        "quasi_mean_added_resistance": force[1:].tolist(),
        "original": {"sigma_quasi_mean": sigma[0].tolist(), "quasi_mean_added_resistance": force[0].tolist()},
        "warnings": [str(w) for w in warnings],
    }


def flare_study(
    hull: Hull,
    mass: MassProperties,
    *,
    progress: Callable[[float, str], None] | None = None,
    **options,
) -> dict:
    """Total quasi-mean added resistance of flare variants against the original hull.

    Runs :func:`solver.timedomain.simulate` for the original hull and every
    :func:`flare_variant` at every amplitude and wave frequency (Fang, Lee & Huang 2013,
    section 4, Tables 4-6), all through :func:`solver.timedomain.simulate_many` (runs of the
    same length advanced together) with one section cache (solutions kept per contour: the
    variants' shared aft body and underwater levels are solved once). In three steps that a
    service may spread over processes: :func:`study_runs` (the run list), :func:`run_block`
    (any block of it), :func:`assemble_study`.

    Parameters
    ----------
    hull, mass
        Original hull and its loading.
    flare_deg : sequence of float
        Flare changes (deg).
    amplitudes : sequence of float
        Wave amplitudes (m).
    omegas : sequence of float
        Wave frequencies (rad/s).
    speed : float
        m/s.
    heading_deg, rho, g
        deg, kg/m^3, m/s^2.
    x_start, x_full, deck_z
        See :func:`flare_variant`; ``deck_z`` applies to the original hull as well, so the
        variants differ from it by the flare only.
    progress : callable(fraction, message), optional
        Called through the runs; an exception it raises propagates (cancellation).
    **options
        The rest is passed to :func:`solver.timedomain.simulate` (duration, dt, method, ...).

    Returns
    -------
    dict
        ``flare_deg``, ``amplitudes``, ``omegas``, ``sigma_quasi_mean`` [f][a][w],
        ``increase_pct`` [f][a][w] = 100 (R_f / R_0 - 1) (None where R_0 = 0), ``quasi_mean_added_resistance``
        [f][a][w] (N), ``original`` {``sigma_quasi_mean``, ``quasi_mean_added_resistance``} [a][w],
        ``warnings``.
    """
    runs = study_runs(hull, mass, **options)
    out = run_block(runs, 0, len(runs.cases), progress)
    return assemble_study(runs, out["sigma_quasi_mean"], out["quasi_mean_added_resistance"], out["warnings"])
