"""Turn a case document into solver calls and the solver outputs into the v1 result document.

This is the one place where the wire (DESIGN.md section 2, "Case and result documents") meets
the numerics: the Celery task (:mod:`worker.tasks`), the embedded worker and ``seakeep solve``
all call :func:`run_case`. ``solver`` knows nothing of JSON; nothing else knows how results are
named. Stages of a ``frequency_domain`` case and their share of the progress bar:

=====================  ========  ==========================================================
stage                  progress  module
=====================  ========  ==========================================================
hull + hydrostatics    0-5 %     :mod:`solver.hull`, :mod:`solver.hydrostatics`
sections + strip       5-70 %    :mod:`solver.sections`, :mod:`solver.strip`
added resistance       70-85 %   :mod:`solver.resistance`
sea states, points     85-95 %   :mod:`solver.seastates`
=====================  ========  ==========================================================
"""
from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from api.jsonutil import spec_hash  # noqa: F401 - one canonical form for reuse and provenance
from seakeep import __version__
from solver.errors import SolverError, require_finite
from solver.hull import Hull, hull_from_dict
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.sections import SectionCache
from worker.case_blocks import solve_in_blocks

Progress = Callable[[float, str], None]

RHO_DEFAULT = 1025.0
G_DEFAULT = 9.80665
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")

#: One cache per worker process: the 2D section problem depends on the hull and the frequency
#: grid only, so repeated cases on a hull (other speeds/headings, resubmissions) reuse it.
SECTION_CACHE = SectionCache(max_entries=64)


class Cancelled(Exception):
    """Raised by a progress callback to stop a run at its next checkpoint."""


def _scaled(progress: Progress, start: float, end: float) -> Progress:
    """A progress callback mapping a stage's 0..1 onto ``start..end`` of the whole run."""
    return lambda fraction, message: progress(start + (end - start) * float(fraction), message)


def wave_frequencies(conditions: dict[str, Any], lpp: float, g: float) -> np.ndarray:
    """Wave frequencies (rad/s) from ``omegas`` or ``wavelength_ratios`` (lambda/L, deep water)."""
    if conditions.get("omegas") is not None:
        return np.asarray(conditions["omegas"], dtype=float)
    ratios = np.asarray(conditions["wavelength_ratios"], dtype=float)
    return np.sqrt(2.0 * np.pi * g / (ratios * lpp))


def _array(a: np.ndarray) -> np.ndarray:
    """An array member of the result document: float64 numpy (the store keeps it binary;
    :func:`run_case` turns the document into nested lists)."""
    return np.asarray(a, dtype=float)


def raos_document(strip: Any, lpp: float, g: float) -> dict[str, Any]:
    """``result["raos"]``: coordinates and {amplitude, phase_deg} per DOF, [speed][heading][omega]
    (numpy arrays)."""
    doc: dict[str, Any] = {
        "speed": _array(strip.speed),
        "heading_deg": _array(strip.heading_deg),
        "omega": _array(strip.omega),
        "wavelength_ratio": _array(2.0 * np.pi / (strip.k * lpp)),
        "omega_e": _array(strip.omega_e),
    }
    amplitude, phase = np.abs(strip.motions), np.degrees(np.angle(strip.motions))
    for i, name in enumerate(DOFS):
        doc[name] = {"amplitude": _array(amplitude[i]), "phase_deg": _array(phase[i])}
    # Nondimensional rotations per wave slope k*zeta_a (PNA's pitch/(k zeta_a)).
    doc["pitch_over_k_zeta"] = _array(amplitude[4] / strip.k)
    doc["roll_over_k_zeta"] = _array(amplitude[3] / strip.k)
    doc["roll_damping"] = {
        "method": strip.roll_damping_method,
        "wave_amplitude": float(strip.wave_amplitude),
        "b44_viscous": _array(strip.roll_damping_b44),
    }
    return doc


def sections_document(strip: Any) -> dict[str, Any]:
    """``result["sections"]`` (``options.include_sections``): sectional coefficients at the
    encounter frequencies, [section][speed][heading][omega], per unit length, SI (numpy arrays)."""
    doc: dict[str, Any] = {"x": _array(strip.x)}
    for name, values in strip.sectional.items():
        doc[name] = _array(values)
    return doc


def resistance_document(resistance: Any) -> dict[str, Any]:
    """``result["added_resistance"]`` without its normalisation: the recommended method and, per
    method, ``raw_per_zeta2`` (N/m^2), ``sigma_aw`` (-) and ``valid`` [s][h][w] as numpy arrays
    (the names and order of ``AddedResistanceResult.to_dict``, which gives nested lists), and
    ``spread.{min,max}.{raw_per_zeta2,sigma_aw}``: per point, the smallest and largest value of the
    methods valid there (solver.resistance.method_spread)."""
    return {"recommended": resistance.recommended, "methods": {
        name: {"raw_per_zeta2": np.asarray(raw, dtype=float),
               "sigma_aw": np.asarray(resistance.sigma_aw[name], dtype=float),
               "valid": np.asarray(resistance.valid[name], dtype=bool)}
        for name, raw in resistance.methods.items()},
        "spread": {bound: {q: np.asarray(v, dtype=float) for q, v in arrays.items()}
                   for bound, arrays in resistance.spread.items()}}


def _frequency_domain(spec: dict[str, Any], hull: Hull, mass: MassProperties, rho: float, g: float,
                      progress: Progress, result: dict[str, Any], methods: dict[str, str]) -> None:
    from solver.resistance import added_resistance
    from solver.strip import solve_strip

    conditions = spec["conditions"]
    options = (spec.get("analysis") or {}).get("options") or {}
    omegas = wave_frequencies(conditions, hull.lpp, g)
    order = np.argsort(omegas)
    speeds = list(conditions.get("speeds", [0.0]))
    keep_sections = bool(options.get("include_sections"))

    def solve(headings_deg: list[float], section_omega_max: float | None, block_progress: Progress) -> Any:
        return solve_strip(
            hull, mass,
            speeds=speeds,
            headings_deg=headings_deg,
            omegas=omegas[order],
            rho=rho, g=g,
            section_method=options.get("section_method", "frank"),
            roll_damping=options.get("roll_damping"),
            wave_amplitude=float(options.get("wave_amplitude") or min(1.0, hull.lpp / 100.0)),
            transom_terms=bool(options.get("transom_terms", False)),
            **({"lateral_floor": options["lateral_floor"]} if "lateral_floor" in options else {}),
            depth=(spec.get("environment") or {}).get("depth"),
            **({"section_omega_max": section_omega_max} if section_omega_max is not None else {}),
            progress=block_progress,
            section_cache=SECTION_CACHE,
        )

    # one block unless the grid is large (worker.case_blocks)
    strip, resistance = solve_in_blocks(
        solve, lambda strip: added_resistance(strip, hull, rho=rho, g=g,
                                              methods=options.get("added_resistance_methods")),
        speeds, conditions["headings_deg"], omegas[order], g, keep_sections, _scaled(progress, 0.05, 0.85))
    require_finite("strip theory (STF 1970, roll damping included)", {
        "roll damping": strip.roll_damping_b44, "motions": strip.motions})
    result["warnings"] += strip.warnings
    result["raos"] = raos_document(strip, hull.lpp, g)
    methods["sections"] = options.get("section_method", "frank")
    methods["motions"] = "Salvesen-Tuck-Faltinsen (1970) strip theory"
    methods["roll_damping"] = strip.roll_damping_method
    methods["lateral_motions"] = strip.lateral_model
    methods["surge"] = strip.surge_model
    if keep_sections:
        result["sections"] = sections_document(strip)

    result["added_resistance"] = resistance_document(resistance)
    result["added_resistance"]["normalisation"] = {"beam": float(resistance.beam), "lpp": float(resistance.lpp)}
    result["warnings"] += resistance.warnings
    methods["added_resistance"] = resistance.recommended

    if spec.get("sea_states"):
        from solver.seastates import sea_state_results  # spectra, statistics: scipy.special/integrate

        progress(0.85, "sea states")
        result["sea_states"] = sea_state_results(
            strip.speed, strip.heading_deg, strip.omega, strip.omega_e, strip.k, strip.motions,
            strip.lcg, strip.vcg, spec["sea_states"], spec.get("points") or [],
            lpp=hull.lpp, g=g, options=options,
            added_resistance=resistance, warnings=result["warnings"],
            progress=_scaled(progress, 0.85, 0.97),
        )
        methods["sea_states"] = "linear spectral analysis (PNA Vol. III sections 4-5)"
        calm = options.get("calm_water")
        if calm is not None:
            from solver.speedloss import METHOD as SPEED_LOSS_METHOD  # scipy.interpolate/optimize: only here

            _speed_loss(calm, strip.speed, result["sea_states"], resistance.recommended)
            methods["speed_loss"] = SPEED_LOSS_METHOD


def _speed_loss(calm: Any, speeds: np.ndarray, states: list[dict[str, Any]], method: str) -> None:
    """Add ``speed_loss`` (power increase, attainable speed) to each sea state, from the case's
    calm-water table ``options.calm_water = {"speeds": [m/s], "resistance": [N], "eta_d": -}``
    and the sea state's mean added resistance by the recommended method."""
    from solver.speedloss import speed_loss

    pointer = "/analysis/options/calm_water"
    if not isinstance(calm, dict) or not all(k in calm for k in ("speeds", "resistance", "eta_d")):
        raise SolverError(pointer, "calm_water needs speeds (m/s), resistance (N) and eta_d "
                          "(propulsive efficiency)")
    for state in states:
        r_added = (state.get("mean_added_resistance") or {}).get(method)
        if r_added is None or any(value is None for value in r_added):
            continue  # the method is not defined for this sea state at some speed (see warnings)
        loss = speed_loss(speeds, np.asarray(r_added, dtype=float), np.asarray(calm["speeds"], dtype=float),
                          np.asarray(calm["resistance"], dtype=float), float(calm["eta_d"]), pointer=pointer)
        state["speed_loss"] = loss.to_dict() | {"added_resistance_method": method}


#: Options of the time_domain and flare_study kinds passed on to solver.timedomain.simulate,
#: with the type each must have (checked here so that a bad value names its field).
SIMULATE_OPTIONS: dict[str, type] = {
    "duration": float, "dt": float, "nonlinear": bool, "coefficients": str, "relative_elevation": str,
    "hydrodynamics": str, "momentum_slamming": bool, "ramp_periods": float, "analysis_periods": int,
    "table_levels": int, "table_range": float, "n_panels": int, "added_resistance": str, "motions": str,
}
def _held_note(options: dict[str, Any]) -> str:
    """What the methods note adds for options.motions = "linear" (nothing when the run is linear anyway)."""
    if options.get("motions") == "linear" and options.get("nonlinear", True) is not False:
        return "; motions from the calm-water equations, added resistance on the instantaneous wetted hull"
    return ""


FLARE_OPTIONS: dict[str, type] = {"x_start": float, "x_full": float, "deck_z": float, "heading_deg": float}


def _typed_options(options: dict[str, Any], names: dict[str, type]) -> dict[str, Any]:
    """The options among ``names`` present in the case, converted to their type."""
    out: dict[str, Any] = {}
    for name, kind in names.items():
        if name not in options or options[name] is None:
            continue
        value = options[name]
        pointer = f"/analysis/options/{name}"
        if kind is bool:
            if not isinstance(value, bool):
                raise SolverError(pointer, f"options.{name} must be true or false")
        elif kind is str:
            if not isinstance(value, str):
                raise SolverError(pointer, f"options.{name} must be a string")
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SolverError(pointer, f"options.{name} must be a number")
        elif kind is int and int(value) != value:
            raise SolverError(pointer, f"options.{name} must be a whole number")
        out[name] = kind(value)
    return out


def _time_domain(spec: dict[str, Any], hull: Hull, mass: MassProperties, rho: float, g: float,
                 progress: Progress, result: dict[str, Any], methods: dict[str, str]) -> None:
    from solver.timedomain import simulate

    options = dict((spec.get("analysis") or {}).get("options") or {})
    for name in ("amplitude", "omega"):
        if not isinstance(options.get(name), (int, float)) or isinstance(options.get(name), bool):
            raise SolverError(f"/analysis/options/{name}",
                              f"a time_domain analysis needs options.{name} as a number "
                              "(wave amplitude in m, wave frequency in rad/s)")
    run = simulate(
        hull, mass,
        amplitude=float(options["amplitude"]), omega=float(options["omega"]),
        heading_deg=float(options.get("heading_deg", 180.0)), speed=float(options.get("speed", 0.0)),
        rho=rho, g=g, method=options.get("section_method", "frank"), points=options.get("points"),
        section_cache=SECTION_CACHE, progress=_scaled(progress, 0.05, 0.95),
        **_typed_options(options, SIMULATE_OPTIONS),
    )
    result["time_domain"] = run.to_dict(max_points=int(options.get("max_points", 2000)),
                                        strips=bool(options.get("include_strips", False)))
    result["warnings"] += list(run.warnings)
    methods["time_domain"] = ("nonlinear strip theory on the instantaneous wetted hull (Fang, Lee & Huang 2013)"
                              + _held_note(options))


def flare_runs(spec: dict[str, Any], hull: Hull, mass: MassProperties, rho: float, g: float) -> Any:
    """The checked run list (:class:`solver.flare.StudyRuns`) of a ``flare_study`` case: what a
    one-process run runs at once and the service spreads over its workers (worker.fanout)."""
    from solver.flare import DEFAULT_FLARE_DEG, study_runs

    options = dict((spec.get("analysis") or {}).get("options") or {})
    for name in ("amplitudes", "omegas"):
        if not options.get(name) or not isinstance(options[name], list):
            raise SolverError(f"/analysis/options/{name}", f"a flare_study needs options.{name} (a non-empty list)")
    return study_runs(
        hull, mass,
        flare_deg=options.get("flare_deg", list(DEFAULT_FLARE_DEG)),
        amplitudes=options["amplitudes"], omegas=options["omegas"],
        speed=float(options.get("speed", 0.0)), rho=rho, g=g,
        method=options.get("section_method", "frank"), section_cache=SECTION_CACHE,
        **_typed_options(options, FLARE_OPTIONS), **_typed_options(options, SIMULATE_OPTIONS),
    )


def flare_section(spec: dict[str, Any], study: dict[str, Any], result: dict[str, Any], methods: dict[str, str]) -> None:
    """Put a study document (:func:`solver.flare.assemble_study`) into the result."""
    options = dict((spec.get("analysis") or {}).get("options") or {})
    result["warnings"] += list(study.pop("warnings", []))
    result["flare_study"] = study
    methods["flare_study"] = "time domain per bow-flare variant (Fang, Lee & Huang 2013)" + _held_note(options)


def _flare_study(spec: dict[str, Any], hull: Hull, mass: MassProperties, rho: float, g: float,
                 progress: Progress, result: dict[str, Any], methods: dict[str, str]) -> None:
    from solver.flare import assemble_study, run_block

    runs = flare_runs(spec, hull, mass, rho, g)
    out = run_block(runs, 0, len(runs.cases), _scaled(progress, 0.05, 0.95))
    flare_section(spec, assemble_study(runs, out["sigma_quasi_mean"], out["quasi_mean_added_resistance"],
                                       out["warnings"]), result, methods)


def _lookup_table(spec: dict[str, Any], hull: Hull, mass: MassProperties, rho: float, g: float,
                  progress: Progress, result: dict[str, Any], methods: dict[str, str]) -> None:
    """A lookup table built in this process (``seakeep solve``); the service fans it out to its
    workers instead (worker.lookup_chunks), with the same numbers."""
    from worker.lookup_chunks import build_local

    table = build_local(spec, _scaled(progress, 0.05, 0.95))
    result["warnings"] += table.pop("warnings")
    result["lookup_table"] = table
    methods["added_resistance"] = table["method"]
    methods["lookup_table"] = ("mean added resistance per Hs^2 in irregular seas (solver.lookup), regular-wave runs "
                               "of the frequency-domain pipeline, built in one process")


KINDS: dict[str, Callable[..., None]] = {
    "frequency_domain": _frequency_domain,
    "time_domain": _time_domain,
    "flare_study": _flare_study,
    "lookup_table": _lookup_table,
}


#: Tolerances of the equilibrium check: mass against displacement (fraction of the
#: displacement) and LCG against LCB (fraction of Lpp).
MASS_TOLERANCE = 0.01
LCG_TOLERANCE = 0.005


def equilibrium_warnings(mass_doc: dict[str, Any], mass: MassProperties, hydro: Any) -> list[str]:
    """Say which mass properties were defaulted and whether the ship floats in equilibrium at the
    given draft and trim (the restoring coefficients are those of that waterline, so a ship
    out of equilibrium would really sit at another one)."""
    from solver.mass import KXX_OVER_B, KYY_OVER_L, KZZ_OVER_L

    notes = {"lcg": "LCG taken at the LCB", "kxx": f"kxx taken as {KXX_OVER_B:g} B",
             "kyy": f"kyy taken as {KYY_OVER_L:g} Lpp", "kzz": f"kzz taken as {KZZ_OVER_L:g} Lpp"}
    out = [f"mass: {text} (not given)" for name, text in notes.items() if mass_doc.get(name) is None]
    displacement = float(hydro.displacement)
    if displacement > 0 and abs(mass.mass - displacement) > MASS_TOLERANCE * displacement:
        out.append(f"mass: the given mass {mass.mass:.6g} kg differs from the displacement at this draft "
                   f"({displacement:.6g} kg) by {100 * (mass.mass / displacement - 1):+.1f} %: the ship is not "
                   "in vertical equilibrium at the given draft; the restoring is that of the given waterline")
    if abs(mass.lcg - hydro.lcb) > LCG_TOLERANCE * hydro.lpp:
        out.append(f"mass: LCG {mass.lcg:.4g} m is {mass.lcg - hydro.lcb:+.3g} m from the LCB ({hydro.lcb:.4g} m): "
                   "the ship is not in trim equilibrium at the given trim")
    return out


#: how far (fraction of Lpp) a point may lie beyond the end stations before it is flagged
POINT_X_MARGIN = 0.05


def point_warnings(points: Any, hull: Hull) -> list[str]:
    """Flag points that lie off the hull (beyond the end stations by more than 5 % Lpp, outboard
    of the widest half-breadth, or below the keel): their responses are those of a point
    rigidly attached to the ship, which is rarely what a wrong coordinate meant (points above
    the deck, e.g. on a mast, are normal and not flagged)."""
    if not isinstance(points, list):
        return []
    x_lo, x_hi = float(hull.stations[0].x), float(hull.stations[-1].x)
    margin = POINT_X_MARGIN * hull.lpp
    half_beam = max(float(np.max(st.y)) for st in hull.stations)
    keel = min(st.keel_z for st in hull.stations)
    out = []
    for p in points:
        if not isinstance(p, dict) or not all(isinstance(p.get(c, 0.0), (int, float)) for c in ("x", "y", "z")):
            continue  # the solver names what is wrong with it
        p = {"y": 0.0, **p}
        where = []
        if not x_lo - margin <= p["x"] <= x_hi + margin:
            where.append(f"x = {p['x']:g} m is outside the hull ({x_lo:g} to {x_hi:g} m from the AP)")
        if abs(p["y"]) > half_beam * (1 + POINT_X_MARGIN):
            where.append(f"|y| = {abs(p['y']):g} m is outboard of the half beam {half_beam:g} m")
        if p["z"] < keel - POINT_X_MARGIN * hull.draft:
            where.append(f"z = {p['z']:g} m is below the keel ({keel:g} m above base)")
        if where:
            out.append(f"point {p.get('name')!r}: " + "; ".join(where)
                       + ": its responses are those of a point rigidly attached to the ship there")
    return out


def run_case(spec: dict[str, Any], progress: Progress | None = None) -> dict[str, Any]:
    """Run one case document and return the v1 result document (nested lists: plain JSON data).

    :func:`run_case_arrays` with its numpy arrays turned into lists; the worker stores the
    arrays themselves (:mod:`api.results.store`).
    """
    from api.results.arrays import plain

    return plain(run_case_arrays(spec, progress))


def run_case_arrays(spec: dict[str, Any], progress: Progress | None = None) -> dict[str, Any]:
    """Run one case document and return the v1 result document, its large members (RAOs,
    added resistance, sectional coefficients) as numpy arrays [s][h][w].

    Parameters
    ----------
    spec : the case document (DESIGN.md), validated for shape by the wire schema
        (``api.schemas.case.CaseIn``), with speeds in m/s and any hull_id resolved.
    progress : called as ``progress(fraction, message)`` at checkpoints; it may raise
        :class:`Cancelled` to stop the run.

    Raises
    ------
    solver.errors.SolverError : bad input only the solver can see (carries a JSON pointer).
    Cancelled : when the progress callback asks to stop.
    """
    report = progress or (lambda fraction, message: None)
    started = time.perf_counter()
    env = spec.get("environment") or {}
    rho, g = float(env.get("rho", RHO_DEFAULT)), float(env.get("g", G_DEFAULT))
    kind = (spec.get("analysis") or {}).get("kind", "frequency_domain")
    if kind not in KINDS:
        raise SolverError("/analysis/kind", f"analysis kind {kind!r} is not available in this version "
                          f"(available: {', '.join(KINDS)})")
    report(0.0, "reading the hull")
    hull, mass, result, methods = case_head(spec, rho, g)
    report(0.05, "hydrostatics done")
    KINDS[kind](spec, hull, mass, rho, g, report, result, methods)
    report(1.0, "done")
    return case_tail(spec, kind, result, methods, time.perf_counter() - started)


def case_head(spec: dict[str, Any], rho: float, g: float) -> tuple[Hull, MassProperties, dict[str, Any], dict[str, str]]:
    """Hull, mass, and the start of the result (hydrostatics, mass, the case's warnings) and of
    its methods note: what every kind's result begins with."""
    hull = hull_from_dict(spec["hull"], pointer="/hull")
    mass_doc = spec.get("mass") or {}
    hydro = hydrostatics(hull, vcg=float(mass_doc.get("vcg", hull.draft)), rho=rho, g=g,
                         lcg=mass_doc.get("lcg"))
    mass = MassProperties.from_dict(mass_doc, hydro)
    result: dict[str, Any] = {
        "hydrostatics": hydro.to_dict(),
        "mass": mass.to_dict(),
        "warnings": list(hull.warnings) + list(hydro.warnings) + equilibrium_warnings(mass_doc, mass, hydro)
        + point_warnings(spec.get("points"), hull),
    }
    return hull, mass, result, {"hydrostatics": "Simpson integration of the station offsets"}


def case_tail(spec: dict[str, Any], kind: str, result: dict[str, Any], methods: dict[str, str],
              elapsed_s: float) -> dict[str, Any]:
    """The end of every result: warnings said once, the provenance."""
    # The same remark from several stages is said once.
    result["warnings"] = list(dict.fromkeys(result["warnings"]))
    result["provenance"] = {
        "solver_version": __version__,
        "spec_hash": spec_hash(spec),
        "kind": kind,
        "methods": methods,
        "elapsed_s": round(elapsed_s, 4),
    }
    return result
