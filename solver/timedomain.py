"""Nonlinear heave-pitch time domain in regular head or following waves (Fang, Lee & Huang 2013).

Coupled heave and pitch of a ship at speed U in a regular long-crested wave, integrated from
rest with the classical 4th-order Runge-Kutta scheme; the wave is switched on with a smooth
ramp r(t) = (1 - cos(pi t / T_ramp)) / 2. At every stage each strip's waterline is the calm
waterline plus its relative wave elevation (incident + diffracted + radiated, Fang et al. 2013
eq. 11-14; or incident only) and its added mass, damping, restoring and exciting forces follow
that instantaneous wetted section, including the hull above the calm waterline (the offsets
run to the deck). The strip forces are in :mod:`solver.timedomain_forces`, the coefficients
over draft in :mod:`solver.draft_tables`.

Outputs (:class:`TimeDomainResult`): histories of heave, pitch, relative wave elevation at the
strips and at asked positions, instantaneous drafts, the time-varying mean added resistance
F_A(t) (Fang et al. 2013 eq. 15) and the total quasi-mean added resistance (its average over
whole encounter periods of the steady state, eq. 16) with sigma = R / (rho g a^2 B^2 / L)
(F_A as the Gerritsma-Beukelman radiated energy by default; ``added_resistance="pressure"``:
the longitudinal pressure force on the instantaneous wetted hull, Boese 1970 in the time
domain, :meth:`solver.timedomain_forces.StripModel.pressure_resistance`;
``added_resistance="salvesen"``: the paper's eq. 15, Salvesen's 1978 near-field form on the
instantaneous sections, :meth:`solver.timedomain_forces.StripModel.salvesen_resistance`); the
0th-3rd harmonics of each history over the last whole periods (Ozdemir & Barlas 2016,
Ocean Eng. 121, eq. 13-14: X(t) = X0 + sum_n X_n cos(n omega_e t + eps_n)); the relative
elevation along the hull at the instants of maximum and minimum F_A; emergence and
deck-immersion records per strip (``immersion``: smallest instantaneous draft, largest rise of
the waterline, deck margin, share of periods emerged or with the deck edge under). A waterline
above a station's deck edge is capped there (:func:`solver.draft_tables.capped_levels`, with a
warning); a dry strip carries zero coefficients.

The step is shortened, if needed, to a whole number of steps per encounter period so that the
harmonic analysis works on exact periods.

Cost (issue 7): the draft table solves up front only the levels that the linear response
reaches and the others when a lookup first lands in them (:mod:`solver.draft_tables`); the
strip forces of tabulated runs are evaluated by :class:`solver.timedomain_forces.StripBatch`
(strip integrals folded into the table rows), and :func:`simulate_many` advances runs with the
same number of steps together as one array problem (the flare study). Same results as the
strip-by-strip :meth:`StripModel.evaluate` to round-off (tests/unit/test_timedomain*.py).
"""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from .draft_tables import DirectSections, build_draft_table, default_section_solver
from .errors import SolverError
from .hull import Hull
from .mass import MassProperties
from .timedomain_forces import StripBatch, StripModel, WaveCase, linear_relative_elevation, linear_response

__all__ = ["TimeDomainResult", "RunPlan", "simulate", "simulate_many", "harmonics", "build_model", "run_plan",
           "encounter_frequency", "ADDED_RESISTANCE"]

Progress = Callable[[float, str], None]

#: draft-table levels solved up front: the cells covering this multiple of the linear
#: relative-elevation amplitude (the S175 at a = 1-3 m, lambda/L = 1.1 reaches 0.90-1.02 of it;
#: the cell rounding adds up to a level each side); the rest on demand. 0.9 costs more (misses)
_LINEAR_REACH = 1.0
#: progress fraction reported for the draft tables of simulate_many (the rest for the stepping)
_PREPARE_SHARE = 0.3
#: most runs advanced together by simulate_many
_MAX_BATCH = 32
#: k |cos beta| times the largest strip spacing above which the strip sums of the wave forces
#: (Simpson times the local phase) start to alias; the error grows quickly beyond it
#: (solver/filon.py, tests/validation/test_s175_exciting_convergence.py)
SHORT_WAVE_KH = 1.0
#: the default step is the encounter period over STEPS_PER_PERIOD, and a period has at least
#: MIN_STEPS_PER_PERIOD steps (:func:`run_plan`)
STEPS_PER_PERIOD = 30
MIN_STEPS_PER_PERIOD = 8
#: definitions of F_A(t) (:func:`simulate`'s ``added_resistance``), the default first
ADDED_RESISTANCE = ("radiated_energy", "pressure", "salvesen")
#: the default duration, in encounter periods
DEFAULT_DURATION_PERIODS = 100
#: encounter frequencies up to this fraction of the wave frequency are refused (:func:`encounter_frequency`)
MIN_ENCOUNTER_FRACTION = 0.05


def encounter_frequency(omega: float, heading_deg: float, speed: float, g: float,
                        pointer: str = "/analysis/options/omega") -> float:
    """The encounter frequency omega_e (rad/s) of a time-domain run, after its wave checks: head
    (180) or following (0) waves only (SolverError at ``/analysis/options/heading_deg``), and
    omega_e above ``MIN_ENCOUNTER_FRACTION`` omega (SolverError at ``pointer``, the wave
    frequency's place in the case). The rules of :func:`build_model`; the API checks them at
    submission with this function (``api.jobs.checks``)."""
    if heading_deg % 180.0 != 0.0:
        raise SolverError("/analysis/options/heading_deg", "the time domain is for head (180) or following (0) waves")
    wave = WaveCase(amplitude=0.0, omega=float(omega), heading_deg=float(heading_deg), speed=float(speed), g=float(g))
    if wave.omega_e <= MIN_ENCOUNTER_FRACTION * wave.omega:
        raise SolverError(
            pointer,
            f"encounter frequency {wave.omega_e:.4g} rad/s (omega = {omega:g} rad/s at {speed:g} m/s, heading "
            f"{heading_deg:g} deg) is (near) zero or negative: the time domain needs waves that overtake or meet "
            f"the ship at a finite rate (omega_e above {MIN_ENCOUNTER_FRACTION:g} omega)",
        )
    return wave.omega_e


@dataclass(frozen=True)
class RunPlan:
    """The time grid of one run (:func:`run_plan`)."""

    #: encounter period T_e (s)
    period: float
    #: steps per encounter period
    per_period: int
    #: the step (s): T_e / per_period
    h: float
    #: steps of the run (it ends at n_steps h)
    n_steps: int
    #: whole encounter periods between the end of the wave ramp and the end of the run
    whole_after_ramp: int


def run_plan(omega_e: float, duration: float | None, dt: float | None, ramp_periods: float) -> RunPlan:
    """The step and length of a run at encounter frequency ``omega_e``: ``dt`` (default T_e / 30)
    shortened to a whole number of steps per encounter period (at least 8), ``duration`` (default
    100 T_e) rounded up to whole steps, and the whole periods left after a ramp of
    ``ramp_periods`` T_e (:func:`simulate` needs at least one; it analyses whole periods at the
    end). SolverError at ``/analysis/options/dt`` for a step that is not positive. What
    :func:`simulate` runs, and what ``api.jobs.checks`` checks at submission."""
    te = 2.0 * math.pi / omega_e
    if dt is None:
        dt = te / STEPS_PER_PERIOD
    if dt <= 0:
        raise SolverError("/analysis/options/dt", "time step dt must be positive (s)")
    per_period = max(MIN_STEPS_PER_PERIOD, math.ceil(te / dt - 1e-9))
    h = te / per_period
    if duration is None:
        duration = DEFAULT_DURATION_PERIODS * te
    n_steps = max(1, math.ceil(duration / h - 1e-9))
    whole_after_ramp = int(math.floor((h * n_steps - ramp_periods * te) / te + 1e-9))
    return RunPlan(period=te, per_period=per_period, h=h, n_steps=n_steps, whole_after_ramp=whole_after_ramp)


def harmonics(t: np.ndarray, y: np.ndarray, omega_e: float, n_harmonics: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """Harmonic amplitudes and phases of a record spanning whole periods.

    X(t) = X0 + sum_n X_n cos(n omega_e t + eps_n) (Ozdemir & Barlas 2016 eq. 13-14), by
    projection on e^{-i n omega_e t} (rectangle rule on an exact number of periods, the last
    sample excluded: exact for band-limited signals).

    Parameters
    ----------
    t : ndarray (n,)
        Uniform times (s), the record covering whole periods 2 pi / omega_e (last sample = first + N T).
    y : ndarray (..., n)
    omega_e : float
        Fundamental frequency (rad/s).

    Returns
    -------
    amplitude : ndarray (..., n_harmonics + 1)
        [X0 (mean), X1, X2, X3] in the units of ``y``.
    phase_deg : ndarray (..., n_harmonics + 1)
        eps_n in degrees (phase lead on cos(n omega_e t), t = 0 at the wave crest at G); 0 for X0.
    """
    tt, yy = t[:-1], y[..., :-1]
    n = np.arange(n_harmonics + 1)
    e = np.exp(-1j * np.outer(tt, n) * omega_e)
    c = (yy @ e) / len(tt)
    amp = np.abs(c) * np.where(n == 0, 1.0, 2.0)
    amp[..., 0] = c[..., 0].real
    phase = np.degrees(np.angle(c))
    phase[..., 0] = 0.0
    return amp, phase


@dataclass
class TimeDomainResult:
    """Histories and their analysis (SI; heave at G up, pitch bow down, t = 0 wave crest at G).

    Attributes
    ----------
    t : ndarray (n_t,)
        Times (s).
    heave, pitch : ndarray (n_t,)
        m, rad.
    added_resistance : ndarray (n_t,)
        F_A(t) (N), positive opposing the forward speed.
    delta : ndarray (n_t, n_strips)
        Relative wave elevation at the strips (m): the waterline above the calm local waterline.
    drafts : ndarray (n_t, n_strips)
        Instantaneous local drafts (m) = calm local draft + delta.
    x : ndarray (n_strips,)
        Strip positions from the AP (m).
    points : dict[str, ndarray (n_t,)]
        Relative wave elevation at the asked positions.
    harmonics : dict[str, dict[str, ndarray]]
        Per history (heave, pitch, added_resistance, points...): ``amplitude`` [X0..X3], ``phase_deg``.
    quasi_mean_added_resistance : float
        Mean of F_A over the analysed whole periods (N), Fang et al. 2013 eq. 16.
    sigma_quasi_mean : float
        quasi_mean / (rho g a^2 B^2 / L).
    elevation_at_max_fa, elevation_at_min_fa : ndarray (n_strips,)
        Relative elevation along the hull at the instants of max / min F_A in the analysed window (m).
    omega_e, dt : float
        Encounter frequency (rad/s) and the step used (s).
    analysis_start : float
        Start of the analysed window (s); it ends at ``t[-1]``.
    linear : dict
        Frequency-domain solution of the linearised equations (heave, pitch per unit amplitude,
        R_aw per a^2): the small-amplitude check.
    immersion : dict
        Emergence and deck-immersion records per strip over the analysed window (lists over
        ``x``): ``min_draft``, ``max_immersion``, ``freeboard``, ``deck_margin`` (m),
        ``emerged_periods``, ``deck_immersed_periods`` (fractions of the analysed periods), see
        :func:`_immersion`.
    warnings : list of str
    """

    t: np.ndarray
    heave: np.ndarray
    pitch: np.ndarray
    added_resistance: np.ndarray
    delta: np.ndarray
    drafts: np.ndarray
    x: np.ndarray
    points: dict
    harmonics: dict
    quasi_mean_added_resistance: float
    sigma_quasi_mean: float
    elevation_at_max_fa: np.ndarray
    elevation_at_min_fa: np.ndarray
    omega_e: float
    dt: float
    analysis_start: float
    amplitude: float
    linear: dict
    immersion: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    diagnostics: dict = field(default_factory=dict)

    def to_dict(self, max_points: int = 2000, *, strips: bool = False) -> dict:
        """The wire form ``result["time_domain"]`` (DESIGN.md v1), histories decimated to at most
        ``max_points`` samples (every m-th sample, the last one kept).

        With ``strips``, also ``drafts`` and ``relative_elevation_strips`` [t][strip] (m) at ``x``."""
        n = len(self.t)
        step = max(1, math.ceil(n / max(2, int(max_points))))
        idx = np.arange(0, n, step)
        if idx[-1] != n - 1:
            idx = np.append(idx, n - 1)

        def lst(a):
            return [float(v) for v in np.asarray(a)[idx]]

        out = {
            "t": lst(self.t),
            "heave": lst(self.heave),
            "pitch": lst(self.pitch),
            "added_resistance": lst(self.added_resistance),
            "harmonics": {
                k: {"amplitude": [float(v) for v in h["amplitude"]], "phase_deg": [float(v) for v in h["phase_deg"]]}
                for k, h in self.harmonics.items()
            },
            "quasi_mean_added_resistance": float(self.quasi_mean_added_resistance),
            "sigma_quasi_mean": float(self.sigma_quasi_mean),
            "omega_e": float(self.omega_e),
            "dt": float(self.dt),
            "amplitude": float(self.amplitude),
            "analysis_start": float(self.analysis_start),
            "x": [float(v) for v in self.x],
            "relative_elevation": {k: lst(v) for k, v in self.points.items()},
            "elevation_at_max_added_resistance": [float(v) for v in self.elevation_at_max_fa],
            "elevation_at_min_added_resistance": [float(v) for v in self.elevation_at_min_fa],
            "linear": {k: float(v) for k, v in self.linear.items()},
            "immersion": {k: list(v) for k, v in self.immersion.items()},
            "warnings": list(self.warnings),
        }
        if strips:
            out["drafts"] = np.round(self.drafts[idx], 6).tolist()
            out["relative_elevation_strips"] = np.round(self.delta[idx], 6).tolist()
        return out


def build_model(
    hull: Hull,
    mass: MassProperties,
    *,
    amplitude: float,
    omega: float,
    heading_deg: float,
    speed: float,
    rho: float,
    g: float,
    coefficients: str = "table",
    relative_elevation: str = "full",
    method: str = "frank",
    n_panels: int | None = None,
    table_levels: int = 24,
    table_range: float = 6.0,
    section_solver=None,
    momentum_slamming: bool = False,
    section_cache=None,
    solve_reach: bool = True,
) -> StripModel:
    """The :class:`StripModel` of one run (section coefficients tabulated or direct).

    Parameters
    ----------
    coefficients : {"table", "direct"}
        Interpolate section coefficients on a draft grid (fast) or recompute them at every stage.
    table_levels : int
        Number of level intervals of the draft table over its range.
    table_range : float
        The table covers waterline offsets of +- ``table_range * amplitude`` (m), limited by the
        deepest keel below and the highest deck edge above the calm waterline.
    momentum_slamming : bool
        See :class:`solver.timedomain_forces.StripModel`.
    section_cache : solver.sections.SectionCache, optional
        Reuses 2D section solutions between runs (same contours, omega_e, rho, g, method).
    section_solver : callable, optional
        ``(contours, omega_e, k) -> dict``; default :mod:`solver.sections` with ``method``
        (:func:`solver.draft_tables.default_section_solver`).
    solve_reach : bool
        Solve the table levels that the linear response reaches now (True), or only the calm
        waterline (for runs that never look past it: calm or linear hydrodynamics); the other
        levels are solved when a lookup first needs them either way.
    """
    encounter_frequency(omega, heading_deg, speed, g)
    wave = WaveCase(amplitude=float(amplitude), omega=float(omega), heading_deg=float(heading_deg), speed=float(speed), g=float(g))
    solver_fn = section_solver or default_section_solver(rho=rho, g=g, method=method, n_panels=n_panels,
                                                         cache=section_cache)
    # a waterline above a station's deck edge is capped there, by the tables and by direct
    # recomputation alike (solver.draft_tables.capped_levels; _finish warns)
    if coefficients == "direct":
        sections = DirectSections(hull, wave.omega_e, wave.k, solver_fn)
    elif coefficients == "table":
        zw = np.asarray(hull.waterline_z(), dtype=float)
        keel = np.array([s.keel_z for s in hull.stations])
        below = float(np.max(zw - keel))
        lo = -min(below, table_range * amplitude)
        hi = table_range * amplitude
        step = (hi - lo) / max(2, int(table_levels))
        # only the calm level now; the levels the run reaches are solved below from the linear
        # estimate and, beyond it, on demand by the lookups (the same grid: the same values)
        zero = np.zeros(len(zw))
        sections = build_draft_table(
            hull, omega_e=wave.omega_e, k=wave.k, delta_min=lo, delta_max=hi, step=step, section_solver=solver_fn,
            solve_range=(zero, zero),
        )
    else:
        raise SolverError("/analysis/options/coefficients", "coefficients must be 'table' or 'direct'")
    if momentum_slamming and coefficients != "table":
        raise SolverError("/analysis/options/momentum_slamming", "momentum_slamming needs coefficients='table'")
    model = StripModel(hull, mass, wave, sections, rho=rho, relative_elevation=relative_elevation,
                       momentum_slamming=momentum_slamming)
    if coefficients == "table" and solve_reach:
        reach = _LINEAR_REACH * wave.amplitude * np.abs(linear_relative_elevation(model))
        sections.ensure_range(-reach, reach)
    return model


def simulate(
    hull: Hull,
    mass: MassProperties,
    *,
    amplitude: float,
    omega: float,
    heading_deg: float = 180.0,
    speed: float = 0.0,
    duration: float | None = None,
    dt: float | None = None,
    nonlinear: bool = True,
    rho: float = 1025.0,
    g: float = 9.80665,
    coefficients: str = "table",
    relative_elevation: str = "full",
    hydrodynamics: str = "instantaneous",
    momentum_slamming: bool = False,
    method: str = "frank",
    n_panels: int | None = None,
    ramp_periods: float = 5.0,
    analysis_periods: int | None = None,
    points: Sequence[float] | dict | None = None,
    table_levels: int = 24,
    table_range: float = 6.0,
    section_solver=None,
    section_cache=None,
    model: StripModel | None = None,
    added_resistance: str = "radiated_energy",
    motions: str = "coupled",
    progress: Progress | None = None,
) -> TimeDomainResult:
    """Coupled heave-pitch time-domain simulation in a regular wave.

    Parameters
    ----------
    hull : Hull
        Geometry to the deck, at its calm draft (assumed in equilibrium with ``mass``).
    mass : MassProperties
    amplitude : float
        Wave amplitude a (m).
    omega : float
        Wave frequency omega_0 (rad/s).
    heading_deg : float
        180 head waves, 0 following waves.
    speed : float
        U (m/s).
    duration : float, optional
        Simulated time (s); default 100 encounter periods.
    dt : float, optional
        Largest step (s); default T_e / 30 (amplitudes within 0.1 % of T_e / 80 on
        the S175 at resonance, a = 2 m). Shortened to a whole number of steps per period.
    nonlinear : bool
        True: instantaneous wetted sections. False: calm-water sections (the linear STF
        equations integrated in time).
    rho, g : float
        kg/m^3, m/s^2.
    coefficients : {"table", "direct"}
        Draft-table interpolation (default) or direct recomputation at every stage.
    relative_elevation : {"full", "incident"}
        Instantaneous waterline from incident + radiated + diffracted waves, or incident only.
    hydrodynamics : {"instantaneous", "calm"}
        Added mass, damping and diffraction of each strip at its instantaneous wetted section
        (Fang et al. 2013, default) or at the calm waterline (restoring and Froude-Krylov forces
        stay on the instantaneous section).
    momentum_slamming : bool
        Add the water-entry momentum force (d a33/d delta) V_rel^2 (option, off by default).
    method, n_panels
        Section method of :func:`solver.sections.compute_sections` ("frank" or "lewis").
    ramp_periods : float
        Length of the wave ramp in encounter periods.
    analysis_periods : int, optional
        Whole periods at the end analysed for harmonics and the quasi-mean; default the last
        half of the whole periods after the ramp.
    points : sequence of float or dict name -> x, optional
        Positions from the AP (m) where the relative wave elevation is recorded.
    table_levels, table_range
        Draft-table resolution, see :func:`build_model`.
    section_solver : callable, optional
        Replaces :mod:`solver.sections` (tests).
    section_cache : solver.sections.SectionCache, optional
        Reuses 2D section solutions between runs.
    model : StripModel, optional
        A prebuilt model (reuses its tables).
    added_resistance : {"radiated_energy", "pressure", "salvesen"}
        F_A(t) as the Gerritsma & Beukelman radiated energy with the instantaneous sectional
        damping and squared relative velocity (default, :meth:`StripModel.added_resistance`), or
        as the instantaneous longitudinal pressure force on the wetted hull, waterline pressure
        integrated in strip form plus the pitch-turned vertical force, minus its calm-water value
        (:meth:`StripModel.pressure_resistance`; Boese 1970 in the time domain, Faltinsen 1990
        ch. 5), or as the paper's eq. 15, Salvesen's (1978) near-field formula with the exciting
        forces, damping and drafts of the instantaneous wetted sections and the heave and pitch
        amplitudes of the encounter period centred on each instant
        (:meth:`StripModel.salvesen_resistance`). The quasi-mean is the mean of F_A over the
        analysed whole periods in every case.
    motions : {"coupled", "linear"}
        "coupled" (default): heave and pitch integrated with the instantaneous strip forces.
        "linear": heave and pitch of the calm-water (linear STF) equations, and F_A(t) evaluated
        on the instantaneous wetted hull along that motion: the above-water form then changes
        the resistance directly but not the motions, which separates the two effects of a bow
        flare (its direct one and the one through the motions; README, flare study).
    progress : callable(fraction, message), optional
        Called every 2 % of the steps; an exception it raises propagates (cancellation).

    Returns
    -------
    TimeDomainResult
    """
    options = {name: value for name, value in locals().items() if name != "progress"}
    run = _prepare(**options)
    result = _finish(run, _integrate([run], progress)[0])
    if progress is not None:
        progress(1.0, "time domain: done")
    return result


def simulate_many(cases: Sequence[dict], *, progress: Progress | None = None) -> list[TimeDomainResult]:
    """:func:`simulate` of several cases, the runs with the same number of steps advanced together.

    Each case is a dict of :func:`simulate` keyword arguments (``hull`` and ``mass`` included,
    no ``progress``). Runs on draft tables with the same number of strips and steps are
    integrated as one array problem (:class:`solver.timedomain_forces.StripBatch`): the same
    equations and results as one :func:`simulate` each (to round-off), at a fraction of the cost.

    Parameters
    ----------
    cases : sequence of dict
    progress : callable(fraction, message), optional
        Over all the cases; an exception it raises propagates (cancellation).

    Returns
    -------
    list of TimeDomainResult, in the order of ``cases``.

    Raises
    ------
    SolverError
        As :func:`simulate` (:func:`solver.flare.flare_study` checks its frequency list first,
        so that an error names the entry of options.omegas).
    """
    runs = []
    for i, case in enumerate(cases):  # the draft tables (the section solves)
        if progress is not None:
            progress(_PREPARE_SHARE * i / max(1, len(cases)), f"time domain: draft tables of run {i + 1} of {len(cases)}")
        runs.append(_prepare(**_with_defaults(case)))
    groups: dict[tuple, list[int]] = {}
    for i, run in enumerate(runs):
        key = (run.n_steps, len(run.model.x)) if StripBatch.source(run.model) is not None else ("single", i)
        members = groups.setdefault(key, [])
        if len(members) == _MAX_BATCH:  # bounds the histories held at once (~3 MB per run)
            groups[key + (i,)] = members
            members = groups[key] = []
        members.append(i)
    total = sum(run.n_steps for run in runs) or 1
    done = 0
    results: list[TimeDomainResult | None] = [None] * len(runs)
    for idx in groups.values():
        work = sum(runs[i].n_steps for i in idx)

        def sub(fraction: float, message: str, _done=done, _work=work) -> None:
            if progress is not None:
                progress(_PREPARE_SHARE + (1.0 - _PREPARE_SHARE) * (_done + fraction * _work) / total, message)

        hists = _integrate([runs[i] for i in idx], sub if progress is not None else None)
        for i, hist in zip(idx, hists):
            results[i] = _finish(runs[i], hist)
        done += work
    if progress is not None:
        progress(1.0, "time domain: done")
    return results


@dataclass
class _Run:
    """One prepared run: its model (frozen views applied), step and the options of the analysis."""

    hull: Hull
    model: StripModel
    amplitude: float
    rho: float
    g: float
    h: float
    per_period: int
    n_steps: int
    t_ramp: float
    #: whole encounter periods after the ramp (:attr:`RunPlan.whole_after_ramp`)
    whole_after_ramp: int
    nonlinear: bool
    analysis_periods: int | None
    points: dict
    added_resistance: str = "radiated_energy"
    #: with motions="linear": the instantaneous-hull model F_A(t) is evaluated on (``model`` then
    #: integrates the calm-water equations)
    resistance_model: StripModel | None = None


def _with_defaults(case: dict) -> dict:
    """A :func:`simulate_many` case with :func:`simulate`'s defaults filled in: the defaults live
    in one place, simulate's signature (unknown names raise TypeError as a call would)."""
    bound = inspect.signature(simulate).bind(**case)
    bound.apply_defaults()
    arguments = dict(bound.arguments)
    arguments.pop("progress", None)
    return arguments


def _prepare(
    hull: Hull,
    mass: MassProperties,
    *,
    amplitude: float,
    omega: float,
    heading_deg: float,
    speed: float,
    duration: float | None,
    dt: float | None,
    nonlinear: bool,
    rho: float,
    g: float,
    coefficients: str,
    relative_elevation: str,
    hydrodynamics: str,
    momentum_slamming: bool,
    method: str,
    n_panels: int | None,
    ramp_periods: float,
    analysis_periods: int | None,
    points: Sequence[float] | dict | None,
    table_levels: int,
    table_range: float,
    section_solver,
    section_cache,
    model: StripModel | None,
    added_resistance: str,
    motions: str,
) -> _Run:
    """Input checks, the model and the step of one :func:`simulate` run."""
    for key, value, ok, what in (
        ("amplitude", amplitude, amplitude > 0 if math.isfinite(amplitude) else False, "wave amplitude must be a positive number (m)"),
        ("omega", omega, omega > 0 if math.isfinite(omega) else False, "wave frequency omega must be a positive number (rad/s)"),
        ("speed", speed, speed >= 0 if math.isfinite(speed) else False, "speed must be a number >= 0 (m/s)"),
        ("duration", duration, duration is None or (math.isfinite(duration) and duration > 0), "duration must be positive (s)"),
    ):
        if not ok:
            raise SolverError(f"/analysis/options/{key}", f"{what} (got {value})")
    if added_resistance not in ADDED_RESISTANCE:
        raise SolverError("/analysis/options/added_resistance",
                          "added_resistance must be one of " + ", ".join(f"'{m}'" for m in ADDED_RESISTANCE))
    if motions not in ("coupled", "linear"):
        raise SolverError("/analysis/options/motions", "motions must be 'coupled' or 'linear'")
    if model is None:
        model = build_model(
            hull, mass, amplitude=amplitude, omega=omega, heading_deg=heading_deg, speed=speed, rho=rho, g=g,
            coefficients=coefficients if nonlinear else "table", relative_elevation=relative_elevation,
            method=method, n_panels=n_panels, table_levels=table_levels if nonlinear else 2,
            table_range=table_range, section_solver=section_solver, momentum_slamming=momentum_slamming and nonlinear,
            section_cache=section_cache, solve_reach=nonlinear and hydrodynamics == "instantaneous",
        )
    plan = run_plan(model.wave.omega_e, duration, dt, ramp_periods)
    if not nonlinear:
        model = _with_sections(model, _CalmSections(model.sections))
    elif hydrodynamics == "calm":
        model = _with_sections(model, _CalmHydrodynamics(model.sections))
    elif hydrodynamics != "instantaneous":
        raise SolverError("/analysis/options/hydrodynamics", "hydrodynamics must be 'instantaneous' or 'calm'")
    resistance_model = None
    if motions == "linear" and nonlinear:
        resistance_model, model = model, _with_sections(model, _CalmSections(model.sections))
    return _Run(hull=hull, model=model, amplitude=float(amplitude), rho=float(rho), g=float(g), h=plan.h,
                per_period=plan.per_period, n_steps=plan.n_steps, t_ramp=ramp_periods * plan.period,
                whole_after_ramp=plan.whole_after_ramp, nonlinear=bool(nonlinear),
                analysis_periods=analysis_periods, points=_points(points),
                added_resistance=added_resistance, resistance_model=resistance_model)


def _integrate(runs: Sequence[_Run], progress: Progress | None) -> list[dict]:
    """Classical RK4 on (z, theta, dz, dtheta) of runs with the same number of steps, from rest.

    One run: the state in Python floats (4 numbers; the cost is in the strip forces, vectorised
    over strips). Several: (R,) arrays, the strip forces of all runs in one
    :class:`StripBatch` evaluation. Returns per run the histories ``states`` (n_t, 4) and the
    strip diagnostics (n_t, n_strips).
    """
    n_steps = runs[0].n_steps
    single = len(runs) == 1
    batch = None
    if StripBatch.source(runs[0].model) is not None:
        batch = StripBatch([run.model for run in runs])
        evaluate, full = batch.evaluate, "raw"  # diagnostics of the whole history after the loop
    elif single:
        evaluate, full = runs[0].model.evaluate, True  # e.g. direct recomputation of the sections
    else:
        raise ValueError("runs without draft tables are integrated one at a time")
    if single:
        h, t_ramp = runs[0].h, runs[0].t_ramp
        z = th = zd = thd = 0.0

        def ramp(t: float) -> float:  # the scalar twin of _ramp (math is cheaper for one run)
            if t >= t_ramp or t_ramp <= 0:
                return 1.0
            return 0.5 * (1.0 - math.cos(math.pi * t / t_ramp))

        def finite(v) -> bool:
            return math.isfinite(v)
    else:
        h = np.array([run.h for run in runs])
        t_ramp = np.array([run.t_ramp for run in runs])
        z, th, zd, thd = (np.zeros(len(runs)) for _ in range(4))

        def ramp(t: np.ndarray) -> np.ndarray:
            return _ramp(t, t_ramp)

        def finite(v) -> bool:
            return bool(np.all(np.isfinite(v)))

    n_r, n_x = len(runs), len(runs[0].model.x)
    states = np.empty((n_steps + 1, 4, n_r))
    names = ("delta", "v_rel", "x_rel", "a33", "b33")
    stored = {"d4": (n_steps + 1, n_r, 4 * n_x), "fv": (n_steps + 1, n_r, n_x), "rv": (n_steps + 1, n_r, n_x)}
    if batch is not None:
        hist = {k: np.empty(shape, dtype=np.intp if k == "rv" else float) for k, shape in stored.items()}
    else:
        hist = {k: np.empty((n_steps + 1, n_r, n_x)) for k in names}
    # motions="linear": the instantaneous-hull models that F_A is evaluated on, at each step's state
    held_batch = None
    if batch is not None and any(run.resistance_model is not None for run in runs):
        held = [run.resistance_model or run.model for run in runs]
        if all(StripBatch.source(m) is not None for m in held):
            held_batch = StripBatch(held)
            held_hist = {k: np.empty(shape, dtype=np.intp if k == "rv" else float) for k, shape in stored.items()}
    report_every = max(1, n_steps // 50)
    h2, h6 = 0.5 * h, h / 6.0
    for i in range(n_steps + 1):
        t = h * i
        (za, ta), d = evaluate(t, (z, th, zd, thd), ramp(t), full=full)
        states[i, 0], states[i, 1], states[i, 2], states[i, 3] = z, th, zd, thd
        for k in hist:
            hist[k][i] = d[k]
        if held_batch is not None:
            d_held = held_batch.evaluate(t, (z, th, zd, thd), ramp(t), full="raw")[1]
            for k in held_hist:
                held_hist[k][i] = d_held[k]
        if not finite(z + th + zd + thd):
            t_bad = t if single else float(np.max(t))
            raise SolverError("/analysis/options/dt", f"the time integration diverged at t = {t_bad:.4g} s: reduce dt")
        if i == n_steps:
            break
        tm, r_m, r_e = t + h2, ramp(t + h2), ramp(t + h)
        zb, tb = evaluate(tm, (z + h2 * zd, th + h2 * thd, zd + h2 * za, thd + h2 * ta), r_m)
        z2, t2, zd2, td2 = zd + h2 * za, thd + h2 * ta, zd + h2 * zb, thd + h2 * tb
        zc, tc = evaluate(tm, (z + h2 * z2, th + h2 * t2, zd2, td2), r_m)
        z3, t3, zd3, td3 = zd + h2 * zb, thd + h2 * tb, zd + h * zc, thd + h * tc
        zdd, tdd = evaluate(t + h, (z + h * z3, th + h * t3, zd3, td3), r_e)
        # (k1 + 2 k2 + 2 k3 + k4) / 6 for positions (velocities of the stages) and velocities
        z = z + h6 * (zd + 2.0 * z2 + 2.0 * z3 + zd3)
        th = th + h6 * (thd + 2.0 * t2 + 2.0 * t3 + td3)
        zd = zd + h6 * (za + 2.0 * zb + 2.0 * zc + zdd)
        thd = thd + h6 * (ta + 2.0 * tb + 2.0 * tc + tdd)
        if progress is not None and i % report_every == 0:
            t_now = t if single else float(np.max(t))
            t_end = n_steps * (h if single else float(np.max(h)))
            progress(i / n_steps, f"time domain: t = {t_now:.1f} of {t_end:.1f} s")
    state_hist = tuple(states[:, k] for k in range(4))
    if batch is not None:
        hist = batch.diagnostics(state_hist, hist["d4"], hist["fv"], hist["rv"])
    if held_batch is not None:
        held_hist = held_batch.diagnostics(state_hist, held_hist["d4"], held_hist["fv"], held_hist["rv"])
    out = []
    for r, run in enumerate(runs):
        item = {k: np.ascontiguousarray(hist[k][:, r]) for k in names}
        item["states"] = np.ascontiguousarray(states[:, :, r])
        if held_batch is not None and run.resistance_model is not None:
            item["held"] = {k: np.ascontiguousarray(held_hist[k][:, r]) for k in names}
        out.append(item)
    return out


def _finish(run: _Run, hist: dict) -> TimeDomainResult:
    """Harmonics, quasi-mean, warnings and the linear check of one integrated run."""
    model, hull, n_steps, per_period, h = run.model, run.hull, run.n_steps, run.per_period, run.h
    rho, g, amplitude, t_ramp = run.rho, run.g, run.amplitude, run.t_ramp
    we = model.wave.omega_e
    warnings: list[str] = []
    kh = model.wave.k * abs(model.wave.cos_beta) * float(np.max(np.diff(model.x))) if len(model.x) > 1 else 0.0
    if kh > SHORT_WAVE_KH:
        warnings.append(
            f"the wave is short against the strip spacing (k h = {kh:.2f} > {SHORT_WAVE_KH:g}, lambda = "
            f"{2 * math.pi / model.wave.k:.3g} m): the time domain sums its strip forces with the local phase "
            "(Simpson), which aliases there; the frequency-domain solver integrates the phase exactly "
            "(solver.filon). Use more stations (hull.resampled) for this wave")
    t_hist = h * np.arange(n_steps + 1)
    ramp = _ramp(t_hist, t_ramp)
    if run.resistance_model is not None:
        # motions="linear": the strip state of the instantaneous hull along the linear motion
        model = run.resistance_model
        held = hist.get("held") or _strip_history(model, t_hist, hist["states"], ramp)
        hist = held | {"states": hist["states"]}
    states, delta = hist["states"], hist["delta"]
    if run.added_resistance == "pressure":
        fa, fa_parts = model.pressure_resistance(delta, states, t_hist, ramp, parts=True)
    elif run.added_resistance == "salvesen":
        fa, fa_parts = model.salvesen_resistance(delta, states, t_hist, per_period, parts=True)
    else:
        fa = model.added_resistance(hist["a33"], hist["b33"], hist["v_rel"], hist["x_rel"])
        fa_parts = {}
    # analysed window: whole periods at the end, after the ramp
    whole_after_ramp = run.whole_after_ramp
    if whole_after_ramp < 1:
        raise SolverError("/analysis/options/duration", "duration too short: no whole encounter period after the wave ramp")
    n_per = run.analysis_periods or max(1, whole_after_ramp // 2)
    n_per = min(n_per, whole_after_ramp)
    start = n_steps - n_per * per_period
    win = slice(start, n_steps + 1)
    tw = t_hist[win]

    pts = run.points
    zw = np.asarray(model.hull.waterline_z(), dtype=float)
    keel = np.array([s.keel_z for s in model.hull.stations])
    point_hist = {name: np.array([np.interp(xp, model.x, row) for row in delta]) for name, xp in pts.items()}
    histories = {"heave": states[:, 0], "pitch": states[:, 1], "added_resistance": fa}
    histories.update({f"relative_elevation:{k}": v for k, v in point_hist.items()})
    harm = {}
    for name, series in histories.items():
        amp, ph = harmonics(tw, series[win], we)
        harm[name] = {"amplitude": amp, "phase_deg": ph}
    qm = float(np.mean(fa[win][:-1]))
    bwl = model.hydro.bwl
    norm = rho * g * amplitude**2 * bwl**2 / model.hull.lpp
    fa_w = fa[win]
    i_max, i_min = start + int(np.argmax(fa_w)), start + int(np.argmin(fa_w))

    immersion = _immersion(model.hull, model.x, delta, start, per_period)
    deck = np.array([s.deck_z for s in model.hull.stations])
    wl_inst = zw[None, :] + delta
    over = np.any(wl_inst > deck[None, :] + model.hull.tolerance, axis=0)
    if np.any(over):
        warnings.append(f"the relative wave elevation rose above the deck edge at {int(over.sum())} strips (x = "
                        f"{model.x[over].min():.4g}-{model.x[over].max():.4g} m from the AP): their immersion was "
                        "capped at the deck edge (water on the deck adds no buoyancy or added mass here; green "
                        "water on deck is not modelled)")
    wet0 = zw > keel
    if np.any(wl_inst[:, wet0] < keel[None, wet0]):
        warnings.append("some strips emerged from the water (keel above the local waterline): their section "
                        "coefficients are zero while dry; slamming is not modelled")
    if run.nonlinear and model.sections.out_of_range(delta[start:]):
        warnings.append("the relative elevation left the draft table (coefficients held at the table ends): "
                        "increase table_range")
    lin = linear_response(model)
    linear = {
        "heave_amplitude": abs(lin.heave), "heave_phase_deg": math.degrees(np.angle(lin.heave)),
        "pitch_amplitude": abs(lin.pitch), "pitch_phase_deg": math.degrees(np.angle(lin.pitch)),
        "raw_per_zeta2": lin.added_resistance,
    }
    return TimeDomainResult(
        t=t_hist, heave=states[:, 0], pitch=states[:, 1], added_resistance=fa, delta=delta,
        drafts=(zw - keel)[None, :] + delta, x=model.x.copy(), points=point_hist, harmonics=harm,
        quasi_mean_added_resistance=qm, sigma_quasi_mean=qm / norm,
        elevation_at_max_fa=delta[i_max].copy(), elevation_at_min_fa=delta[i_min].copy(),
        omega_e=we, dt=h, analysis_start=float(t_hist[start]), amplitude=float(amplitude), linear=linear,
        immersion=immersion,
        warnings=warnings, diagnostics={"steps": n_steps, "steps_per_period": per_period, "analysed_periods": n_per,
                     # quasi-means of the parts of the pressure F_A (N): waterline, froude_krylov,
                     # rotation; of the Salvesen F_A: motion, diffraction
                     "added_resistance_parts": {k: float(np.mean(v[win][:-1])) for k, v in fa_parts.items()}},
    )


def _immersion(hull: Hull, x: np.ndarray, delta: np.ndarray, start: int, per_period: int) -> dict:
    """Emergence and deck-immersion records per strip over the analysed window (steps ``start``
    to the end, whole periods of ``per_period`` steps): ``x`` (m from the AP), ``calm_draft``
    (m), ``min_draft`` (m: the smallest instantaneous local draft, negative when the keel rose
    above the local waterline by that much), ``max_immersion`` (m: the highest rise of the
    local waterline above its calm level), ``freeboard`` (m: calm waterline to deck edge),
    ``deck_margin`` (m: freeboard - max_immersion, negative when the deck edge went under),
    ``emerged_periods`` and ``deck_immersed_periods`` (fraction of the analysed encounter periods
    in which the strip emerged, or its deck edge was immersed, at least once)."""
    zw = np.asarray(hull.waterline_z(), dtype=float)
    keel = np.array([s.keel_z for s in hull.stations])
    deck = np.array([s.deck_z for s in hull.stations])
    window = delta[start:-1] if len(delta) - 1 > start else delta[start:]
    n_per = max(1, len(window) // max(1, per_period))
    per = window[: n_per * per_period].reshape(n_per, -1, window.shape[-1]) if len(window) >= per_period else window[None]
    draft = (zw - keel)[None, None, :] + per
    wet0 = zw > keel
    emerged = (draft <= 0.0).any(axis=1) & wet0[None, :]
    immersed = (per > (deck - zw)[None, None, :] + hull.tolerance).any(axis=1)
    def lst(v: np.ndarray) -> list[float]:
        return [float(u) for u in v]
    return {
        "x": lst(x), "calm_draft": lst(zw - keel), "min_draft": lst(draft.min(axis=(0, 1))),
        "max_immersion": lst(per.max(axis=(0, 1))), "freeboard": lst(deck - zw),
        "deck_margin": lst(deck - zw - per.max(axis=(0, 1))),
        "emerged_periods": lst(emerged.mean(axis=0)), "deck_immersed_periods": lst(immersed.mean(axis=0)),
    }


def _ramp(t: np.ndarray, t_ramp) -> np.ndarray:
    """Wave ramp factor (1 - cos(pi t / T_ramp)) / 2 up to T_ramp, then 1 (arrays; T_ramp <= 0: no ramp)."""
    t_ramp = np.asarray(t_ramp, dtype=float)
    safe = np.where(t_ramp > 0, t_ramp, 1.0)
    return np.where((t >= t_ramp) | (t_ramp <= 0), 1.0, 0.5 * (1.0 - np.cos(np.pi * t / safe)))


def _strip_history(model: StripModel, t: np.ndarray, states: np.ndarray, ramp: np.ndarray) -> dict:
    """The strip diagnostics of ``model`` (delta, v_rel, x_rel, a33, b33) along given states (n_t, 4),
    one evaluation per step (models without draft tables; the tabulated ones go through
    :class:`StripBatch` during the integration)."""
    rows = [model.evaluate(float(ti), state, float(ri), full=True)[1] for ti, state, ri in zip(t, states, ramp)]
    return {k: np.array([row[k] for row in rows]) for k in ("delta", "v_rel", "x_rel", "a33", "b33")}


def _points(points) -> dict[str, float]:
    if points is None:
        return {}
    if isinstance(points, dict):
        return {str(k): float(v) for k, v in points.items()}
    return {f"x={float(p):g}": float(p) for p in points}


class _CalmHydrodynamics:
    """Radiation and diffraction coefficients frozen at the calm waterline; restoring and
    Froude-Krylov forces still on the instantaneous wetted section (``hydrodynamics="calm"``,
    the "Froude-Krylov nonlinear" strip model, e.g. Fonseca & Guedes Soares 1998, J. Ship Res. 42)."""

    kind = "calm"  # for StripBatch: radiation and diffraction of the calm waterline

    def __init__(self, sections) -> None:
        from .draft_tables import QUANTITIES

        self._sections = self.table = sections
        calm = sections.calm()
        self._vals = np.stack([calm[q] for q in QUANTITIES])

    def calm(self):
        return self._sections.calm()

    def lookup_pair(self, delta, delta_area):
        return self._sections.area_at(delta_area), self._vals

    def lookup(self, delta):
        return self._sections.area_at(delta), self._vals

    def lookup_many(self, delta):
        return self._sections.area_at(delta), np.broadcast_to(self._vals[:, None, :], (len(self._vals),) + delta.shape)

    def area_at(self, delta):
        return self._sections.area_at(delta)

    def out_of_range(self, delta):
        return self._sections.out_of_range(delta)


class _CalmSections:
    """Sections frozen at the calm waterline; restoring and FK stay linear in delta (the linear STF)."""

    kind = "linear"  # for StripBatch: calm-water coefficients and linear restoring

    def __init__(self, sections) -> None:
        self.table = sections
        self._calm = sections.calm()
        self._vals = None

    def calm(self):
        return self._calm

    def lookup(self, delta):
        if self._vals is None:
            from .draft_tables import QUANTITIES

            self._vals = np.stack([self._calm[q] for q in QUANTITIES])
        return self.area_at(delta), self._vals

    def area_at(self, delta):
        return self._calm["area"] + self._calm["breadth"] * delta

    def lookup_many(self, delta):
        vals = self.lookup(delta[0])[1]
        return self.area_at(delta), np.broadcast_to(vals[:, None, :], (len(vals),) + delta.shape)

    def lookup_pair(self, delta, delta_area):
        return self.area_at(delta_area), self.lookup(delta)[1]

    def out_of_range(self, delta):
        return False


def _with_sections(model: StripModel, sections) -> StripModel:
    """A shallow copy of ``model`` with another coefficient source."""
    out = StripModel.__new__(StripModel)
    out.__dict__.update(model.__dict__)
    out.momentum_slamming = False  # frozen coefficients: no rate of change of added mass
    out.set_sections(sections)
    return out
