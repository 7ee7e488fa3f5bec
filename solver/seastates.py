"""Irregular-sea responses: RAOs + sea states + points -> the result's ``sea_states[]`` entries.

For each sea state (spectrum, main heading, spreading, duration) and each speed this module
integrates the response moments over wave frequency and the spread directions
(:mod:`solver.statistics`), for the six motions about the CG and for the motions,
accelerations and relative motion at the user's points (:mod:`solver.points`), and derives the
short-term statistics and event rates of PNA Vol. III section 5 (deck wetness, Ochi slamming,
propeller emergence, acceleration limits). It also evaluates the user's operability criteria
over speed x the case's headings (the sea state turned to each computed heading), and the
mean added resistance ``R = 2 sum_dir w int (R_aw/zeta_a^2) S(omega) d omega`` when the regular-
wave added resistance is given (DESIGN.md section 3).

RAOs at directions off the computed heading grid are interpolated linearly in heading on the
0-360 circle, extending a 0-180 grid by port/starboard symmetry: beta -> 360 - beta keeps
surge, heave, pitch and flips the sign of sway, roll, yaw (the mirror image of the ship in its
centre plane). A warning names every direction outside the computed range.

Integration grid: the case's wave frequencies refined ``options.frequency_refinement`` times
(default 8) with |H|^2 interpolated linearly and S(omega), omega_e evaluated exactly, so that
a narrow JONSWAP peak between two RAO frequencies is integrated correctly. Energy of the
spectrum outside the RAO frequency range is lost; a warning says how much.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .errors import SolverError, join_pointer
from .points import POINT_QUANTITIES, Point, point_responses, points_from_dicts
from .resistance.irregular import mean_added_resistance
from .resistance.spread import SPREAD_EXCLUDED
from .spectra import spectrum_from_dict
from .spreading import spreading_from_dict
from .statistics import (
    events_per_hour,
    exceedance_probability_per_cycle,
    fraction_of_time_exceeding,
    moment_kernel,
    moments_from_kernel,
    ochi_slamming_threshold_velocity,
    short_term_statistics,
    slamming_probability,
)

__all__ = ["DOFS", "MIRROR_PARITY", "criteria_from_options", "interpolate_heading", "response_names",
           "sea_state_results"]

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ANGULAR = {"roll", "pitch", "yaw"}
MIRROR_PARITY = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
"""Sign of each DOF's RAO under beta -> 360 - beta (port/starboard mirror)."""

STATISTICS = ("m0", "m1", "m2", "m4", "rms", "significant", "significant_double_amplitude", "tz", "t1", "tc",
              "bandwidth", "n_cycles", "mpm", "expected_max")
EVENTS = ("deck_wetness", "slamming", "propeller_emergence", "vertical_acceleration_exceedance",
          "lateral_acceleration_exceedance")
EVENT_STATISTICS = ("probability_per_cycle", "per_hour", "fraction_of_time")


# ----------------------------------------------------------------------------- heading interpolation
def interpolate_heading(
    values: np.ndarray, headings_deg: np.ndarray, targets_deg: np.ndarray, parity: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Interpolate RAOs linearly in heading on the periodic circle, with mirror symmetry.

    The computed headings and their mirror images ``360 - beta`` (sign ``parity``) make a sorted
    circle; each target takes the two headings that bracket it there, gathered straight from
    ``values`` with the sign and weight folded into one factor, so no extended copy of the RAOs
    over the mirrored headings is made (the output is the only array of the RAOs' size).

    Parameters
    ----------
    values : (n_c, n_s, n_h, n_w) array (complex or real)
        Components on the computed headings.
    headings_deg : (n_h,) array
        Computed headings (deg).
    targets_deg : (n_t,) array
        Headings wanted (deg, any real value).
    parity : (n_c,) array of +-1
        Sign of each component under beta -> 360 - beta.

    Returns
    -------
    (n_c, n_s, n_t, n_w) array, and a (n_t,) bool mask of targets outside the computed range
    (their heading folded into 0-180 lies outside the folded computed headings).
    """
    h = np.mod(np.asarray(headings_deg, dtype=float), 360.0)
    t = np.mod(np.asarray(targets_deg, dtype=float), 360.0)
    vals = np.asarray(values)
    parity = np.asarray(parity, dtype=float)
    mirror = np.mod(360.0 - h, 360.0)
    gap = np.abs(((mirror[:, None] - h[None, :]) + 180.0) % 360.0 - 180.0)
    new = ~np.any(np.isclose(gap, 0.0, atol=1e-6), axis=1)  # a mirror image that is not a computed heading
    ang = np.concatenate([h, mirror[new]])
    source = np.concatenate([np.arange(h.size), np.flatnonzero(new)])  # index into the computed headings
    mirrored = np.concatenate([np.zeros(h.size, dtype=bool), np.ones(int(new.sum()), dtype=bool)])
    order = np.argsort(ang)
    ang, source, mirrored = ang[order], source[order], mirrored[order]
    # close the circle: the first heading again at +360
    ang_c = np.append(ang, ang[0] + 360.0)
    source_c, mirrored_c = np.append(source, source[0]), np.append(mirrored, mirrored[0])
    t_shift = np.where(t < ang[0], t + 360.0, t)
    j = np.clip(np.searchsorted(ang_c, t_shift, side="right") - 1, 0, ang.size - 1)
    span = ang_c[j + 1] - ang_c[j]
    w = np.where(span > 0.0, (t_shift - ang_c[j]) / np.where(span > 0.0, span, 1.0), 0.0)
    out = np.empty(vals.shape[:2] + (t.size,) + vals.shape[3:], dtype=np.result_type(vals.dtype, float))
    for c in range(vals.shape[0]):  # a component at a time: one temporary of a component's size
        factor0 = np.where(mirrored_c[j], parity[c], 1.0) * (1.0 - w)  # sign x weight (the sign is exact)
        factor1 = np.where(mirrored_c[j + 1], parity[c], 1.0) * w
        np.multiply(vals[c][:, source_c[j]], factor0[None, :, None], out=out[c])
        out[c] += vals[c][:, source_c[j + 1]] * factor1[None, :, None]
    fold = lambda a: np.where(a > 180.0, 360.0 - a, a)  # noqa: E731
    fh, ft = fold(h), fold(t)
    outside = (ft < fh.min() - 1e-6) | (ft > fh.max() + 1e-6)
    return out, outside


# ----------------------------------------------------------------------------- helpers
def _refine(omega: np.ndarray, factor: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fine grid with ``factor`` sub-intervals per RAO interval: (omega_fine, left index, fraction)."""
    n = omega.size
    pos = np.linspace(0.0, n - 1.0, (n - 1) * factor + 1)
    i0 = np.minimum(np.floor(pos).astype(int), n - 2)
    frac = pos - i0
    return omega[i0] * (1.0 - frac) + omega[i0 + 1] * frac, i0, frac


def _to_json(a: Any) -> Any:
    """ndarray / float -> nested lists with NaN and inf as None (JSON has no NaN)."""
    arr = np.asarray(a)
    if arr.dtype == bool:
        return arr.tolist()
    arr = arr.astype(float)
    obj = np.where(np.isfinite(arr), arr, np.nan).tolist()

    def clean(x: Any) -> Any:
        if isinstance(x, list):
            return [clean(v) for v in x]
        return None if (isinstance(x, float) and math.isnan(x)) else x

    return clean(obj)


def _positive_number(doc: Mapping[str, Any], key: str, pointer: str, default: float | None) -> float:
    value = doc.get(key, default)
    if value is None:
        raise SolverError(join_pointer(pointer, key), f"sea state: '{key}' is required")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise SolverError(join_pointer(pointer, key), f"sea state: '{key}' must be a positive number, got {value!r}")
    return float(value)


def criteria_from_options(criteria: Any, responses: set[str], pointer: str) -> list[dict[str, Any]]:
    """Validate ``options.criteria``: [{"response": "roll" | "<point>.<quantity>" | "<point>.<event>",
    "statistic": "rms" | "significant" | ... | "per_hour" | "probability_per_cycle", "limit" (SI) or
    "limit_deg" (angles), "name"?}]."""
    if criteria is None:
        return []
    if not isinstance(criteria, Sequence) or isinstance(criteria, (str, bytes)):
        raise SolverError(pointer, "criteria must be a list of objects")
    out = []
    for i, c in enumerate(criteria):
        p = join_pointer(pointer, i)
        if not isinstance(c, Mapping):
            raise SolverError(p, "criterion must be an object with response, statistic and limit")
        resp = c.get("response")
        if resp not in responses:
            raise SolverError(join_pointer(p, "response"),
                              f"criterion: unknown response {resp!r}; use a DOF name or '<point>.<quantity>' "
                              f"(deck_wetness needs the point's freeboard, slamming its local_draft, "
                              f"propeller_emergence its propeller_tip_immersion)")
        is_event = resp.split(".")[-1] in EVENTS
        allowed = EVENT_STATISTICS if is_event else STATISTICS
        stat = c.get("statistic", "per_hour" if is_event else "rms")
        if stat not in allowed:
            raise SolverError(join_pointer(p, "statistic"),
                              f"criterion: statistic {stat!r} not available for {resp}; use one of {', '.join(allowed)}")
        has_deg, has_si = c.get("limit_deg") is not None, c.get("limit") is not None
        key = "limit_deg" if has_deg else "limit"
        value = c.get(key)
        if has_deg == has_si or isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0:
            raise SolverError(join_pointer(p, key), "criterion: give one non-negative 'limit' (SI) or 'limit_deg'")
        if has_deg and resp not in ANGULAR:
            raise SolverError(join_pointer(p, "limit_deg"), "criterion: 'limit_deg' only applies to roll/pitch/yaw")
        limit = math.radians(value) if has_deg else float(value)
        out.append({"name": c.get("name") or f"{resp} {stat}", "response": resp, "statistic": stat,
                    "limit": limit, **({"limit_deg": float(value)} if has_deg else {})})
    return out


def _events_of(p: Point) -> tuple[str, ...]:
    """Events a point can have: wetness needs its freeboard, slamming its local draft, ..."""
    needs = {"deck_wetness": p.freeboard, "slamming": p.local_draft, "propeller_emergence": p.propeller_tip_immersion}
    return tuple(ev for ev in EVENTS if needs.get(ev, 0.0) is not None)


def response_names(points: Sequence[Point]) -> set[str]:
    """The responses a criterion may name: the DOFs and '<point>.<quantity or event>'."""
    return set(DOFS) | {f"{p.name}.{q}" for p in points for q in POINT_QUANTITIES + _events_of(p)}


# ----------------------------------------------------------------------------- the assembly
def sea_state_results(
    speed: np.ndarray,
    heading_deg: np.ndarray,
    omega: np.ndarray,
    omega_e: np.ndarray,
    k: np.ndarray,
    motions: np.ndarray,
    lcg: float,
    vcg: float,
    sea_states: Sequence[Mapping[str, Any]],
    points: Sequence[Mapping[str, Any] | Point] | None = None,
    *,
    lpp: float,
    g: float,
    options: Mapping[str, Any] | None = None,
    added_resistance: Any = None,
    warnings: list[str] | None = None,
    sea_states_pointer: str = "/sea_states",
    points_pointer: str = "/points",
    options_pointer: str = "/analysis/options",
    progress: Callable[[float, str], None] | None = None,
) -> list[dict[str, Any]]:
    """The result document's ``sea_states[]`` entries (plain lists, JSON-ready).

    Parameters
    ----------
    speed : (n_s,) array
        Ship speeds (m/s).
    heading_deg : (n_h,) array
        Computed wave headings (deg, 180 = head seas).
    omega : (n_w,) array
        Wave frequencies (rad/s), increasing.
    omega_e : (n_s, n_h, n_w) array
        Encounter frequencies of the computed RAOs (rad/s). Encounter frequencies at interpolated
        directions are recomputed as ``omega - k U cos(beta)`` (consistent with these on the grid).
    k : (n_w,) array
        Wave numbers (rad/m) (deep or finite depth).
    motions : (6, n_s, n_h, n_w) complex array
        Surge, sway, heave (m/m), roll, pitch (bow down), yaw (rad/m) about the CG, per unit wave
        amplitude, phases relative to the crest at the CG, time factor e^{i omega_e t}.
    lcg, vcg : float
        CG from the AP and above base (m).
    sea_states : list of dict
        Wire-form sea states (DESIGN.md v1): name, spectrum + parameters, heading_deg,
        spreading, duration_s (default 3600 s) or n_cycles (extremes in N cycles).
    points : list of dict or Point
        Wire-form points (see :func:`solver.points.points_from_dicts`).
    lpp : float
        Length between perpendiculars (m), for Ochi's slamming threshold velocity.
    g : float
        Gravity (m/s^2).
    options : dict
        ``include_spectra`` (bool), ``frequency_refinement`` (int, default 8), ``criteria`` (list).
    added_resistance : solver.resistance.AddedResistanceResult or {method: (n_s, n_h, n_w) array}, optional
        Regular-wave added resistance per zeta_a^2 (N/m^2) -> ``mean_added_resistance`` (N) and
        ``mean_added_resistance_per_hs2`` (N/m^2), by :func:`solver.resistance.irregular.mean_added_resistance`.
        The result object is preferred: its ``valid`` masks make the mean ``None`` where a method is
        undefined at a direction of the sea state (a plain mapping counts every value as defined).
    warnings : list, optional
        Warnings are appended here as well as to each entry's "warnings".
    progress : callable, optional
        ``progress(i / n, "sea state <name>")`` before sea state ``i`` of ``n`` (a checkpoint: it
        may raise to stop the run, e.g. ``worker.pipeline.Cancelled``).

    Returns
    -------
    list of dict, one per sea state: {"name", "spec", "spectrum", "speed", "heading_deg",
    "motions": {dof: {stat: [s]}}, "points": {name: {quantity: {stat: [s]}, event: {...}}},
    "mean_added_resistance"?, "mean_added_resistance_per_hs2"?, "operability", "spectra"?, "warnings"}.
    """
    options = dict(options or {})
    speed = np.asarray(speed, dtype=float).reshape(-1)
    headings = np.asarray(heading_deg, dtype=float).reshape(-1)
    omega = np.asarray(omega, dtype=float).reshape(-1)
    k = np.asarray(k, dtype=float).reshape(-1)
    motions = np.asarray(motions, dtype=complex)
    if motions.shape != (6, speed.size, headings.size, omega.size):
        raise ValueError(f"motions must be (6, n_s, n_h, n_w) = (6, {speed.size}, {headings.size}, {omega.size}),"
                         f" got {motions.shape}")
    pts = [p if isinstance(p, Point) else None for p in (points or [])]
    if any(p is None for p in pts):
        pts = points_from_dicts(points, points_pointer, g)
    refinement = options.get("frequency_refinement", 8)
    if isinstance(refinement, bool) or not isinstance(refinement, int) or not 1 <= refinement <= 64:
        raise SolverError(join_pointer(options_pointer, "frequency_refinement"),
                          "frequency_refinement must be an integer from 1 to 64")
    include_spectra = bool(options.get("include_spectra", False))
    v_slam = ochi_slamming_threshold_velocity(lpp, g)

    criteria = criteria_from_options(options.get("criteria"), response_names(pts), join_pointer(options_pointer, "criteria"))

    ar_methods = getattr(added_resistance, "methods", added_resistance) or {}
    ar_valid = getattr(added_resistance, "valid", None) or {}
    w_f, i0, frac = _refine(omega, refinement)
    k_f = k[i0] * (1.0 - frac) + k[i0 + 1] * frac  # k is smooth in omega; exact on the RAO nodes
    results = []
    n_states = len(sea_states or [])
    for i, doc in enumerate(sea_states or []):  # a handful of sea states: each one fully vectorised
        if progress is not None:
            label = doc.get("name") if isinstance(doc, Mapping) and isinstance(doc.get("name"), str) else f"sea_state_{i}"
            progress(i / n_states, f"sea state {label}")
        ptr = join_pointer(sea_states_pointer, i)
        spectrum = spectrum_from_dict(doc, ptr, g)
        spreading = spreading_from_dict(doc.get("spreading"), join_pointer(ptr, "spreading"))
        beta0 = doc.get("heading_deg")
        if isinstance(beta0, bool) or not isinstance(beta0, (int, float)) or not math.isfinite(beta0):
            raise SolverError(join_pointer(ptr, "heading_deg"),
                              f"sea state: 'heading_deg' (180 = head seas) must be a number, got {beta0!r}")
        if doc.get("n_cycles") is not None:  # extremes in a number of cycles instead of a duration
            n_cycles: float | None = _positive_number(doc, "n_cycles", ptr, None)
            duration = None
        else:
            n_cycles, duration = None, _positive_number(doc, "duration_s", ptr, 3600.0)
        name = doc.get("name") if isinstance(doc.get("name"), str) else f"sea_state_{i}"
        entry_warnings: list[str] = []

        # main headings: the sea state's own, then each computed heading (operability table)
        mains = np.concatenate([[float(beta0)], headings])
        dirs = mains[:, None] + spreading.offsets_deg[None, :]  # (n_m, n_d)
        n_m, n_d = dirs.shape
        raos, outside = interpolate_heading(motions, headings, dirs.ravel(), MIRROR_PARITY)
        raos = raos.reshape(6, speed.size, n_m, n_d, omega.size)
        out_main = outside.reshape(n_m, n_d)[0]
        out_weight = float(spreading.weights[out_main].sum())
        if out_weight > 1e-3:  # directions carrying a negligible part of the spread energy are not worth a warning
            bad = sorted({float(np.mod(d, 360.0)) for d in dirs[0][out_main]})
            entry_warnings.append(
                f"sea state '{name}': directions {', '.join(f'{d:g}' for d in bad)} deg ({100 * out_weight:.1f} % of "
                f"the wave energy) lie outside the computed headings {', '.join(f'{h:g}' for h in headings)}: "
                f"RAOs there are interpolated across the gap")
        beta = np.radians(dirs)[None, :, :, None]
        we = omega[None, None, None, :] - k * speed[:, None, None, None] * np.cos(beta)  # (n_s, n_m, n_d, n_w)
        we_f = w_f[None, None, None, :] - k_f * speed[:, None, None, None] * np.cos(beta)
        s_f = spectrum.density(w_f)
        captured = float(np.trapezoid(s_f, w_f)) / (spectrum.hs**2 / 16.0)
        if captured < 0.97:
            entry_warnings.append(
                f"sea state '{name}': the RAO frequencies {omega[0]:g}-{omega[-1]:g} rad/s hold only "
                f"{100 * captured:.1f} % of the wave energy; responses are underestimated")

        kernel = moment_kernel(w_f, s_f, we_f, spreading.weights)  # (4, n_s, n_m, n_d, n_wf), shared by all
        del we_f
        heading_grid = np.degrees(beta)

        def transfer_functions() -> Any:
            """(name, complex transfer function (n_s, n_m, n_d, n_w)) of every response, a point's at a
            time: only one point's responses are alive beside the kernel."""
            yield from ((dof, raos[j]) for j, dof in enumerate(DOFS))
            for p in pts:
                for q, h in point_responses(raos, we, k, heading_grid, p, lcg=lcg, vcg=vcg, g=g).items():
                    yield f"{p.name}.{q}", h

        stats: dict[str, dict[str, np.ndarray]] = {}
        spectra_out: dict[str, Any] = {}
        for key, h in transfer_functions():  # ~6 + 12 per point responses, each vectorised over s, m, d, w
            h2 = np.abs(h) ** 2
            h2_f = h2[..., i0] * (1.0 - frac) + h2[..., i0 + 1] * frac
            m = moments_from_kernel(h2_f, kernel, directions=True)  # m0, m1, m2, m4: (4, n_s, n_m)
            stats[key] = short_term_statistics(*m, duration=duration, n_cycles=n_cycles)
            if include_spectra:
                spectra_out[key] = np.tensordot(h2[:, 0] * spectrum.density(omega), spreading.weights, axes=([1], [0]))

        events: dict[str, dict[str, np.ndarray]] = {}
        for p in pts:
            rel, relv = stats[f"{p.name}.relative_motion"], stats[f"{p.name}.relative_velocity"]

            def rayleigh_event(level: float, st: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
                prob = exceedance_probability_per_cycle(level, st["m0"])
                return {"probability_per_cycle": prob, "per_hour": events_per_hour(prob, st["tz"]),
                        "fraction_of_time": fraction_of_time_exceeding(level, st["m0"])}

            if p.freeboard is not None:
                events[f"{p.name}.deck_wetness"] = rayleigh_event(p.freeboard, rel)
            if p.local_draft is not None:
                prob = slamming_probability(p.local_draft, v_slam, rel["m0"], relv["m0"])
                events[f"{p.name}.slamming"] = {"probability_per_cycle": prob, "per_hour": events_per_hour(prob, rel["tz"]),
                                                "fraction_of_time": np.full(prob.shape, np.nan)}
            if p.propeller_tip_immersion is not None:
                events[f"{p.name}.propeller_emergence"] = rayleigh_event(p.propeller_tip_immersion, rel)
            events[f"{p.name}.vertical_acceleration_exceedance"] = rayleigh_event(
                p.vertical_acceleration_limit, stats[f"{p.name}.vertical_acceleration"])
            events[f"{p.name}.lateral_acceleration_exceedance"] = rayleigh_event(
                p.lateral_acceleration_limit, stats[f"{p.name}.lateral_acceleration_felt"])

        def stat_block(st: dict[str, np.ndarray], angular: bool) -> dict[str, Any]:
            block = {name_: _to_json(st[name_][:, 0]) for name_ in STATISTICS}
            if angular:
                for name_ in ("rms", "significant", "mpm", "expected_max"):
                    block[f"{name_}_deg"] = _to_json(np.degrees(st[name_][:, 0]))
            return block

        entry: dict[str, Any] = {
            "name": name,
            "spec": dict(doc),
            "spectrum": {"kind": spectrum.kind, "hs": spectrum.hs, "tp": spectrum.tp,
                         "parameters": dict(spectrum.params),
                         "spreading": {"kind": spreading.kind, "parameter": spreading.parameter,
                                       "directions_deg": _to_json(spreading.offsets_deg),
                                       "weights": _to_json(spreading.weights)},
                         "energy_fraction_in_rao_range": captured},
            "speed": _to_json(speed),
            "heading_deg": float(beta0),
            "duration_s": duration,
            "n_cycles": n_cycles,
            "motions": {dof: stat_block(stats[dof], dof in ANGULAR) for dof in DOFS},
            "points": {},
        }
        for p in pts:
            block: dict[str, Any] = {q: stat_block(stats[f"{p.name}.{q}"], False) for q in POINT_QUANTITIES}
            for ev in EVENTS:
                if f"{p.name}.{ev}" in events:
                    e = events[f"{p.name}.{ev}"]
                    block[ev] = {key: _to_json(e[key][:, 0]) for key in EVENT_STATISTICS}
            block["vertical_acceleration_exceedance"]["limit"] = p.vertical_acceleration_limit
            block["lateral_acceleration_exceedance"]["limit"] = p.lateral_acceleration_limit
            if "slamming" in block:
                block["slamming"]["threshold_velocity"] = v_slam
                del block["slamming"]["fraction_of_time"]
            entry["points"][p.name] = block

        if ar_methods:
            mean_raw: dict[str, Any] = {}
            per_hs2: dict[str, Any] = {}
            means: list[np.ndarray] = []  # of the methods that count in the spread, NaN where not defined
            for method, raw in ar_methods.items():
                r_i, _ = interpolate_heading(np.asarray(raw, dtype=float)[None], headings, dirs[0], np.ones(1))
                v = ar_valid.get(method)
                v_i = None if v is None else interpolate_heading(
                    np.broadcast_to(np.asarray(v, dtype=float), np.shape(raw))[None], headings, dirs[0], np.ones(1))[0][0]
                mean, defined = mean_added_resistance(r_i[0], omega, spectrum.density, weights=spreading.weights,
                                                      valid=v_i, refinement=refinement)
                mean_raw[method] = _to_json(mean)
                per_hs2[method] = _to_json(mean / spectrum.hs**2) if spectrum.hs > 0 else _to_json(mean * np.nan)
                if method not in SPREAD_EXCLUDED:
                    means.append(np.where(defined, mean, np.nan))
                if not np.all(defined):
                    entry_warnings.append(
                        f"sea state '{name}': mean added resistance by '{method}' is not defined (null) at speeds "
                        f"{', '.join(f'{u:g}' for u in speed[~defined])} m/s: the method has no value at some of the "
                        f"sea state's directions")
            entry["mean_added_resistance"] = mean_raw
            entry["mean_added_resistance_per_hs2"] = per_hs2
            if means:  # issue 15: where the methods disagree (null where none is defined)
                stack = np.stack(means)
                lo, hi = np.where(np.isnan(stack), np.inf, stack).min(axis=0), np.where(np.isnan(stack), -np.inf,
                                                                                        stack).max(axis=0)
                entry["mean_added_resistance_spread"] = {"min": _to_json(np.where(np.isfinite(lo), lo, np.nan)),
                                                         "max": _to_json(np.where(np.isfinite(hi), hi, np.nan))}

        entry["operability"] = _operability(criteria, stats, events, speed, headings)
        if include_spectra:
            entry["spectra"] = {
                "omega": _to_json(omega),
                "wave": _to_json(spectrum.density(omega)),
                "note": "response spectra over WAVE frequency (units^2 s/rad), summed over spread directions, "
                        "for the sea state's own heading, [s][w]",
                "responses": {key: _to_json(v) for key, v in spectra_out.items()},
            }
        entry["warnings"] = entry_warnings
        if warnings is not None:
            warnings.extend(entry_warnings)
        results.append(entry)
    return results


def _operability(criteria: list[dict[str, Any]], stats: dict[str, dict[str, np.ndarray]],
                 events: dict[str, dict[str, np.ndarray]], speed: np.ndarray, headings: np.ndarray) -> dict[str, Any]:
    """Criteria checked over speed x computed heading (main-heading index 1.. of the statistics)."""
    table = []
    exceeded_any = np.zeros((speed.size, headings.size), dtype=bool)
    names: list[list[list[str]]] = [[[] for _ in headings] for _ in speed]
    for c in criteria:
        source = events.get(c["response"]) if c["response"].split(".")[-1] in EVENTS else stats.get(c["response"])
        if source is None:  # an event the point cannot have (no freeboard given, ...): nothing to exceed
            value = np.full((speed.size, headings.size), np.nan)
        else:
            value = source[c["statistic"]][:, 1:]
        exceeded = np.nan_to_num(value, nan=-np.inf) > c["limit"]
        exceeded_any |= exceeded
        for s_i, h_i in zip(*np.nonzero(exceeded)):
            names[s_i][h_i].append(c["name"])
        row = {key: c[key] for key in ("name", "response", "statistic", "limit", "limit_deg") if key in c}
        row["value"] = _to_json(value)
        row["exceeded"] = _to_json(exceeded)
        table.append(row)
    return {"speed": _to_json(speed), "heading_deg": _to_json(headings), "criteria": table,
            "exceeded": names, "operable": _to_json(~exceeded_any)}
