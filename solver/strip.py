"""Salvesen-Tuck-Faltinsen (1970) strip theory: complex RAOs of the six rigid-body motions.

N. Salvesen, E.O. Tuck & O. Faltinsen, "Ship motions and sea loads", Trans. SNAME 78 (1970)
250-287; the same equations in WikiWaves "Strip Theory Of Ship Motions. Heave & Pitch" and
"Ship Roll-Sway-Yaw Motions", and in Journee & Adegeest (2003) SEAWAY theory manual ch. 6-7.

Pipeline (one hull, any number of speeds, headings and wave frequencies, all batched):

1. Hydrostatic restoring C (:mod:`solver.hydrostatics`, about G) and the rigid-body mass matrix
   M (:mod:`solver.mass`).
2. 2D sections (:mod:`solver.sections`) ONCE on a log-spaced frequency grid covering the
   encounter frequencies |w_e| of the whole case (the 2D problem depends on neither speed nor
   heading); coefficients and radiation potentials are interpolated linearly to each w_e (the
   diffraction sums, linear in the potentials, are formed at the grid frequencies by one BLAS
   product per section and interpolated after; headings with equal sin(beta) share them).
   The grid is a fixed lattice w_floor * r^n so that the same hull reuses cache entries.
3. Speed-dependent added mass and damping (:mod:`solver.strip_coefficients`, STF Table 1).
4. Froude-Krylov + diffraction exciting forces with STF's speed correction
   (:mod:`solver.exciting`, STF eq. 36-38).
5. Coupled equations solved as one stack (vertical and lateral 3x3 blocks), viscous roll damping
   linearised at the wave amplitude by a rank-one update iterated to its fixed point
   (:mod:`solver.motions`, :mod:`solver.rolldamping`).

Conventions (DESIGN.md): heading beta = 180 deg head seas, 90 deg waves travelling to port;
encounter frequency w_e = w - k U cos(beta); time factor e^{i w_e t}; motions about G
(x = LCG, y = 0, z = VCG) per unit wave amplitude (m/m, rad/m); pitch positive bow down, so the
vertical motion at x is eta3 - (x - LCG) eta5; phases relative to the incident crest at G.

Following / quartering seas: for w_e < 0 the radiation problem is the complex conjugate of the
one at |w_e| (handled inside the formulas, which take the signed w_e). Two floors keep the
results finite where linear strip theory has no meaning:

* |w_e| < w_floor = 0.1 sqrt(g/L) (the 2D heave added mass diverges): the whole case is solved
  at sign(w_e) w_floor, with a warning.
* Sway and yaw have no restoring: with a lateral force that stays finite as w_e -> 0 (short
  waves met at nearly zero encounter frequency: the ship "surfs"), the free response grows like
  F / (w_e^2 (m + A22)) without bound (S175, 20 kn, beta 40 deg: 11.6 m/m of sway in waves 39 m
  long met at w_e = -0.012 rad/s). That limit is not a steady harmonic response at all: the ship's course keeping (helm,
  autopilot) and the finite length of real wave groups act on such slow lateral drift, which
  linear theory does not model. So the sway-roll-yaw equations (mass, added mass, damping, the
  viscous roll damping) are solved at sign(w_e) max(|w_e|, min(w, w_lat)), w_lat =
  ``lateral_floor`` sqrt(g/L) (default 0.4: an encounter period of 15.7 sqrt(L/g), 66 s for a
  175 m ship), never above the wave frequency w itself (at zero speed, w_e = w, the long-wave
  limit in which the ship moves with the water particles is a true linear limit), while
  the exciting forces stay those of the true w_e (Froude-Krylov + diffraction), so the response
  to the actual wave load is kept and only the unbounded 1/w_e^2 inertia division is capped. The
  heave-pitch equations are untouched. ShipX/VERES appears to do the same: its S175 sway RAOs at
  |w_e| < 0.05 rad/s imply |F2 / x2| ~ m (0.09-0.12 rad/s)^2 whatever w_e (re1 against re8),
  i.e. a floor of 0.38-0.51 sqrt(g/L). The default 0.4 is a modelling choice read off that
  behaviour of VERES (a round value at the low end of the range), not a physical constant and
  not derived from any principle: linear theory gives no floor, and the right value depends on
  the course keeping it stands in for. (The zero-speed long-wave limit constrains nothing here:
  the floor is min(w, w_lat), so at zero speed, w_e = w, no case is ever affected whatever the
  value.) With it the S175 sway in following/quartering seas at 10-20 kn is within a mean
  0.027 m/m of VERES per curve (0.32 m/m without: tests/validation/test_s175_raos.py); since the value
  was read from the same VERES run, that comparison is a consistency check of the calibration,
  not an independent validation. The cases affected are counted in the warnings and
  ``StripResult.lateral_model`` says what was done.
* Surge has no restoring and (here) no damping, so it has the same 1/w_e^2 growth: in following
  seas the free surge reached 9-14 m/m in waves of 0.22 L (S175, 15 kn), where the water
  particles move e^{-kT} zeta_a at most. The surge equation is solved at the same floor
  frequency (force at the true w_e), counted in the warnings and described in
  ``StripResult.surge_model``; at zero speed the long-wave limit (surge = particle displacement)
  is untouched.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from .errors import SolverError
from .exciting import (
    Panels,
    assemble_exciting,
    diffraction_sectional,
    diffraction_weights,
    froude_krylov_sectional,
    incident_terms,
    potential_sums,
    surge_froude_krylov_moments,
)
from .hull import Hull
from .hydrostatics import Hydrostatics, hydrostatics, integrate_along_x
from .mass import MassProperties
from .motions import SURGE_ADDED_MASS_FRACTION, solve_with_roll_damping, system_matrix
from .rolldamping import IkedaParticulars, critical_damping, ikeda_components
from .sections import compute_sections
from .strip_coefficients import added_mass_damping, radiation_matrix, sectional_complex

__all__ = ["StripResult", "solve_strip", "require_deep_water", "rao_amplitude_phase", "DOF_NAMES"]

DOF_NAMES = ("surge", "sway", "heave", "roll", "pitch", "yaw")
SECTION_FIELDS = ("a22", "b22", "a33", "b33", "a44", "b44", "a24", "b24")
W_FLOOR_NONDIM = 0.1  # w_floor = 0.1 sqrt(g / L)
FN_STRIP_LIMIT = 0.4
ROLL_MAX_ITER = 40
LATERAL_FLOOR_NONDIM = 0.4  # sway-roll-yaw equations solved at |w_e| >= 0.4 sqrt(g / L)


@dataclass
class StripResult:
    """Strip-theory results with named axes (speed, heading, omega).

    Attributes
    ----------
    speed : (n_s,) m/s;  heading_deg : (n_h,) deg;  omega : (n_w,) rad/s (wave frequency)
    omega_e : (n_s, n_h, n_w) signed encounter frequencies (rad/s)
    k : (n_w,) wave numbers (1/m)
    motions : complex (6, n_s, n_h, n_w) surge..yaw about G per unit wave amplitude
        (m/m, rad/m), e^{i w_e t}, phase relative to the crest at G, pitch bow down.
    A, B : (6, 6, n_s, n_h, n_w) potential added mass and damping about G (SI); B excludes the
        viscous roll damping (see ``roll_damping_b44``).
    F : complex (6, n_s, n_h, n_w) exciting forces per unit wave amplitude (N/m, N m/m).
    C : (6, 6) restoring;  M : (6, 6) rigid-body mass matrix, both about G.
    sectional : dict of (n_sec, n_s, n_h, n_w) arrays ``a33_e, b33_e, a22_e, b22_e, a44_e, b44_e,
        a24_e, b24_e``: the 2D coefficients at each |w_e| (roll about the local waterline point).
    x : (n_sec,) section positions from the AP (m);  x_rel : (n_sec,) from G (m).
    lcg, vcg : m;  hydrostatics : the Hydrostatics used.
    roll_damping_method : str;  roll_damping_b44 : (n_s, n_h, n_w) linearised viscous B44
        (N m s/rad);  roll_amplitude : (n_s, n_h, n_w) roll amplitude (rad) at ``wave_amplitude``.
    wave_amplitude : m;  section_omega : the 2D frequency grid (rad/s).
    warnings : list of str.
    lateral_model : str
        How the sway-roll-yaw equations were treated at low encounter frequency (module docstring).
        A and B hold, in their lateral block, the coefficients of the equations actually solved.
    f3_e : complex (n_sec, n_s, n_h, n_w), optional
        Sectional heave exciting force per unit length and unit wave amplitude (N/m^2),
        (f3_FK + rho i w_e I_3) e^{-ikx cos b} (:mod:`solver.exciting`); its x-integral is F[2]
        without the transom end term. Used by the "equivalent wave" relative velocity of G&B.
    surge_model : str
        How the surge equation was treated at low encounter frequency (the floor of the
        sway-roll-yaw equations applies to it too: module docstring).
    """

    speed: np.ndarray
    heading_deg: np.ndarray
    omega: np.ndarray
    omega_e: np.ndarray
    k: np.ndarray
    motions: np.ndarray
    A: np.ndarray
    B: np.ndarray
    F: np.ndarray
    C: np.ndarray
    M: np.ndarray
    sectional: dict[str, np.ndarray]
    x: np.ndarray
    x_rel: np.ndarray
    lcg: float
    vcg: float
    hydrostatics: Hydrostatics
    roll_damping_method: str
    roll_damping_b44: np.ndarray
    roll_amplitude: np.ndarray
    wave_amplitude: float
    section_omega: np.ndarray
    warnings: list[str] = field(default_factory=list)
    lateral_model: str = "free sway and yaw (no low-frequency floor)"
    f3_e: np.ndarray | None = None
    surge_model: str = "free surge (no low-frequency floor)"

    def __getattr__(self, name: str) -> Any:
        # a33_e, b33_e, ... as attributes (the added-resistance methods read them directly)
        sectional = self.__dict__.get("sectional")
        if sectional is not None and name in sectional:
            return sectional[name]
        raise AttributeError(name)

    def vertical_motion(self, x: float | np.ndarray) -> np.ndarray:
        """Absolute vertical motion at ``x`` (m from the AP) on the centreline, eta3 - (x - LCG) eta5.

        Returns complex (n_s, n_h, n_w) for scalar x, (n_x, n_s, n_h, n_w) for arrays.
        """
        xr = np.asarray(x, dtype=float) - self.lcg
        xr = xr.reshape(xr.shape + (1, 1, 1))
        return self.motions[2] - xr * self.motions[4]


def rao_amplitude_phase(motions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Amplitude and phase lead (deg) of complex RAOs (e^{i w t}: phase = arg)."""
    return np.abs(motions), np.degrees(np.angle(motions))


def require_deep_water(depth: float | None, omegas: Any, g: float) -> None:
    """The deep-water rule of :func:`solve_strip` (also checked at submission, ``api.jobs.checks``):
    ``depth`` (m; None is deep water) at least half the longest wave length 2 pi / k_min,
    k = omega^2 / g, of the wave frequencies ``omegas`` (rad/s); else SolverError at
    ``/environment/depth``."""
    if depth is None:
        return
    omegas = np.asarray(omegas, dtype=float)
    k = omegas**2 / g
    lam_max = 2.0 * np.pi / k.min()
    if not np.isfinite(depth) or depth <= 0:
        raise SolverError("/environment/depth", "environment.depth must be a positive number (m)")
    if depth < 0.5 * lam_max:
        omega = float(omegas[np.argmin(k)])
        raise SolverError(
            "/environment/depth",
            f"finite water depth is not supported by the strip-theory solver: depth {depth:g} m is less "
            f"than half the longest wave length ({lam_max:.4g} m, omega = {omega:.4g} rad/s, deep water); "
            "remove depth or use shorter waves",
        )


def _report(progress: Callable[[float, str], None] | None, fraction: float, message: str) -> None:
    if progress is not None:
        progress(fraction, message)  # may raise to cancel: let it propagate


def _as_vector(values: Any, pointer: str, what: str, *, positive: bool = False, nonneg: bool = False) -> np.ndarray:
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise SolverError(pointer, f"{what} must be a non-empty list of numbers")
    for i, v in enumerate(arr):
        if not np.isfinite(v) or (positive and v <= 0) or (nonneg and v < 0):
            need = "positive" if positive else "non-negative" if nonneg else "finite"
            raise SolverError(f"{pointer}/{i}", f"{what}[{i}] = {v!r} must be {need}")
    return arr


def frequency_lattice(w_floor: float, w_max: float, ratio: float) -> np.ndarray:
    """Grid w_floor * ratio^n, n = 0..N, covering [w_floor, w_max] (rad/s), at least 4 points."""
    n = max(3, int(np.ceil(np.log(max(w_max, w_floor) / w_floor) / np.log(ratio))) + 1)
    return w_floor * ratio ** np.arange(n + 1)


def _interp_index(grid: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left grid index and linear weight of each |w| (clipped to the grid)."""
    j = np.clip(np.searchsorted(grid, w) - 1, 0, len(grid) - 2)
    t = np.clip((w - grid[j]) / (grid[j + 1] - grid[j]), 0.0, 1.0)
    return j, t


def _restoring(h: Hydrostatics) -> np.ndarray:
    c = np.zeros((6, 6))
    c[2, 2] = h.c33
    c[2, 4] = c[4, 2] = h.c35
    c[3, 3] = h.c44
    c[4, 4] = h.c55
    return c


def _roll_natural_frequency(c44: float, i44: float, a44: Callable[[float], float]) -> float:
    """Undamped roll natural frequency sqrt(C44 / (I44 + A44(w_n))) by fixed-point iteration (rad/s)."""
    if c44 <= 0:
        return 0.0
    wn = float(np.sqrt(c44 / i44))
    for _ in range(30):
        wn = float(np.sqrt(c44 / (i44 + a44(max(wn, 1e-6)))))
    return wn


def _roll_damping_model(
    spec: dict | None,
    hull: Hull,
    hydro: Hydrostatics,
    mass: MassProperties,
    w_use: np.ndarray,
    speeds: np.ndarray,
    a44_zero_speed: Callable[[float], float],
    rho: float,
    g: float,
) -> tuple[str, Callable[[np.ndarray], np.ndarray] | None, list[str]]:
    """The viscous roll damping as a function of roll amplitude, and the method's name."""
    spec = {"method": "ikeda"} if spec is None else dict(spec)
    method = str(spec.get("method", "ikeda")).lower()
    pointer = "/analysis/options/roll_damping"
    if method in ("none", "potential"):
        return "potential flow only (no viscous roll damping)", None, []
    if method in ("fraction", "critical_fraction", "fraction_of_critical"):
        frac = spec.get("fraction", spec.get("fraction_of_critical"))
        if not isinstance(frac, (int, float)) or isinstance(frac, bool) or not 0 <= frac < 1:
            raise SolverError(pointer + "/fraction", "roll_damping.fraction must be a number in [0, 1)")
        i44 = mass.mass * mass.kxx**2
        wn = _roll_natural_frequency(hydro.c44, i44, a44_zero_speed)
        b = frac * critical_damping(hydro.c44, i44 + a44_zero_speed(max(wn, 1e-6)))
        name = f"fraction of critical: {frac:g} x 2 sqrt(C44 (I44 + A44)), w_n = {wn:.4g} rad/s"
        return name, (lambda phi: np.full(phi.shape, b)), []
    if method in ("ikeda", "simplified_ikeda"):
        bk = spec.get("bilge_keels") or {}
        try:
            p = IkedaParticulars(
                lpp=hull.lpp, beam=hydro.bwl, draft=hydro.draft, cb=hydro.cb, cm=hydro.cm,
                og=hydro.draft - mass.vcg,
                bilge_keel_length=float(bk.get("length", 0.0)), bilge_keel_breadth=float(bk.get("breadth", 0.0)),
                rho=rho, g=g,
            )
        except (TypeError, ValueError):
            raise SolverError(pointer + "/bilge_keels", "bilge_keels needs numbers 'length' and 'breadth' (m)") from None
        aw = np.abs(w_use)
        u = speeds[:, None, None]
        # the viscous damping only matters near the roll resonance: check the regression's
        # frequency range there, not at every encounter frequency
        wn = _roll_natural_frequency(hydro.c44, mass.mass * mass.kxx**2, a44_zero_speed)
        warn = ikeda_components(p, np.array([max(wn, 1e-6)]), np.radians(5.0), 0.0).warnings
        name = "simplified Ikeda (Kawahara, Maekawa & Ikeda 2009): friction, eddy, lift" + (
            ", bilge keels" if p.bilge_keel_length > 0 else "") + "; wave part from strip theory"
        return name, (lambda phi: ikeda_components(p, aw, phi, u).total), warn
    raise SolverError(pointer + "/method", f"unknown roll damping method {method!r} (ikeda, fraction, none)")


def solve_strip(
    hull: Hull,
    mass: MassProperties,
    *,
    speeds,
    headings_deg,
    omegas,
    rho: float = 1025.0,
    g: float = 9.80665,
    section_method: str = "frank",
    roll_damping: dict | None = None,
    wave_amplitude: float = 1.0,
    progress: Callable[[float, str], None] | None = None,
    section_cache: Any = None,
    transom_terms: bool = False,
    depth: float | None = None,
    n_panels: int | None = None,
    grid_ratio: float = 1.08,
    lateral_floor: float | None = LATERAL_FLOOR_NONDIM,
    section_omega_max: float | None = None,
) -> StripResult:
    """Six-DOF motion RAOs by STF strip theory (module docstring).

    Parameters
    ----------
    hull : Hull
        Geometry at its draft and trim.
    mass : MassProperties
        Mass (kg), LCG (m from AP), VCG (m above base), radii of gyration (m).
    speeds : sequence of float
        Forward speeds U >= 0 (m/s).
    headings_deg : sequence of float
        Wave headings beta (deg, 180 = head seas, any value 0-360).
    omegas : sequence of float
        Wave (absolute) frequencies > 0 (rad/s), deep water.
    rho, g : float
        Water density (kg/m^3), gravity (m/s^2).
    section_method : {"frank", "lewis"}
        2D section method.
    roll_damping : dict, optional
        ``{"method": "ikeda", "bilge_keels": {"length": m, "breadth": m}}`` (default, simplified
        Ikeda), ``{"method": "fraction", "fraction": 0.05}`` (of critical) or ``{"method": "none"}``.
    wave_amplitude : float
        Wave amplitude zeta_a (m) at which the viscous roll damping is linearised.
    progress : callable(fraction, message), optional
        Called at checkpoints; may raise to cancel.
    section_cache : solver.sections.SectionCache, optional
        Reuses 2D results between calls.
    transom_terms : bool
        Include STF's transom end terms (zero for closed sterns).
    depth : float, optional
        Water depth (m). Only deep water is supported: a depth below half the longest wave
        length raises SolverError at ``/environment/depth``.
    n_panels : int, optional
        Panels per half section (default of :mod:`solver.sections`).
    grid_ratio : float
        Ratio between neighbouring frequencies of the 2D grid.
    lateral_floor : float or None
        Nondimensional floor w sqrt(L/g) of the encounter frequency at which the sway-roll-yaw
        and surge equations are solved (module docstring); None or 0 for the free linear response
        (then only the 0.1 sqrt(g/L) floor of every mode applies).
    section_omega_max : float, optional
        Highest frequency the 2D section grid must cover (rad/s); default the largest |omega_e|
        of these cases. A caller that solves a grid in blocks (of headings: worker.case_blocks)
        passes the whole grid's largest |omega_e|, so that every block interpolates one 2D solution
        (one cache entry) instead of solving the sections again on its own, shorter grid (same
        lattice points).

    Returns
    -------
    StripResult
    """
    speeds = _as_vector(speeds, "/conditions/speeds", "speeds", nonneg=True)
    headings = _as_vector(headings_deg, "/conditions/headings_deg", "headings_deg")
    omegas = _as_vector(omegas, "/conditions/omegas", "omegas", positive=True)
    if not np.isfinite(wave_amplitude) or wave_amplitude <= 0:
        raise SolverError("/analysis/options/wave_amplitude", "wave_amplitude must be a positive number (m)")
    k = omegas**2 / g
    require_deep_water(depth, omegas, g)
    warnings: list[str] = []
    _report(progress, 0.0, "hydrostatics")
    hydro = hydrostatics(hull, vcg=mass.vcg, rho=rho, g=g, lcg=mass.lcg)
    warnings += list(hydro.warnings)
    x = np.asarray(hull.x, dtype=float)
    x_rel = x - mass.lcg
    og = mass.vcg - np.asarray(hull.waterline_z(), dtype=float)  # G above each local waterline
    wx = integrate_along_x(np.eye(len(x)), x)  # quadrature weights: int f dx = wx @ f

    beta = np.radians(headings)
    omega_e = omegas[None, None, :] - k[None, None, :] * speeds[:, None, None] * np.cos(beta)[None, :, None]
    w_floor = W_FLOOR_NONDIM * np.sqrt(g / hull.lpp)
    sign = np.where(omega_e < 0, -1.0, 1.0)
    w_use = sign * np.maximum(np.abs(omega_e), w_floor)
    n_small = int(np.count_nonzero(np.abs(omega_e) < w_floor))
    if n_small:
        warnings.append(
            f"{n_small} case(s) with |omega_e| < {w_floor:.3g} rad/s (0.1 sqrt(g/L)), following/quartering "
            "seas near zero encounter frequency: linear strip theory is not valid there (no sway/yaw "
            "restoring, 2D added mass diverges); solved at |omega_e| = that floor, results indicative only"
        )
    lat_floor = 0.0 if lateral_floor is None else float(lateral_floor)
    if not np.isfinite(lat_floor) or lat_floor < 0:
        raise SolverError("/analysis/options/lateral_floor", "lateral_floor must be a non-negative number "
                          "(encounter frequency floor of sway-roll-yaw, in units of sqrt(g/L))")
    lat_floor *= np.sqrt(g / hull.lpp)
    lateral_low = (np.abs(omega_e) < 0.5 * np.sqrt(g / hull.lpp)) & (np.cos(beta)[None, :, None] > 1e-9) & (
        np.abs(np.sin(beta))[None, :, None] > 1e-9
    )
    if np.any(lateral_low):
        warnings.append(
            f"{int(np.count_nonzero(lateral_low))} following/quartering-sea case(s) with omega_e sqrt(L/g) < 0.5: "
            "sway and yaw have no restoring and their RAOs grow like 1/omega_e^2 there; linear strip theory "
            "(and the neglected autopilot/rudder) make these sway/yaw/roll values unreliable"
        )
    fn = speeds / np.sqrt(g * hull.lpp)
    if np.any(fn > FN_STRIP_LIMIT):
        warnings.append(
            f"Froude number up to {fn.max():.2f} > {FN_STRIP_LIMIT}: strip theory (STF 1970) is not reliable at "
            "high speed (steady wave system and dynamic trim are neglected)"
        )
    warnings.append(
        "surge: Froude-Krylov force on the sectional areas times 1 + A11/(rho V) (long-wave diffraction), with "
        "an added mass A11 of 5 % of the mass, no damping and no coupling with pitch (surge is not part of STF "
        "strip theory)"
    )

    _report(progress, 0.05, "2D sections")
    w_top = max(float(np.abs(w_use).max()), float(section_omega_max or 0.0))
    grid = frequency_lattice(w_floor, w_top * 1.0001, grid_ratio)
    contours = hull.wetted_contours(relative=True)
    sections = compute_sections(
        contours, grid, rho=rho, g=g, method=section_method, n_panels=n_panels, cache=section_cache
    )
    warnings += [w for w in sections.warnings if "dry or degenerate" not in w]
    n_dry = sum("dry or degenerate" in w for w in sections.warnings)
    if n_dry:
        warnings.append(f"{n_dry} dry or degenerate station(s) contribute nothing to the strip integrals")

    _report(progress, 0.6, "radiation coefficients")
    jw, tw = _interp_index(grid, np.abs(w_use))
    sec_e = {name: getattr(sections, name)[:, jw] * (1.0 - tw) + getattr(sections, name)[:, jw + 1] * tw
             for name in SECTION_FIELDS}
    c2d = sectional_complex(sec_e, w_use, og)
    t5 = radiation_matrix(c2d, x_rel, wx, w_use, speeds[:, None, None], transom_terms=transom_terms)
    a5, b5 = added_mass_damping(t5, w_use)

    _report(progress, 0.7, "exciting forces")
    half = slice(0, sections.n_panels)  # SectionSet panels: port half, then its starboard mirror
    panels = Panels(sections.ym[:, half], sections.zm[:, half], sections.ny[:, half], sections.nz[:, half],
                    sections.length[:, half])
    # the sectional terms depend on the heading only through sin(beta): beta and 180 - beta share them
    _, first, h_map = np.unique(np.round(np.sin(beta), 12), return_index=True, return_inverse=True)
    inc = incident_terms(panels, k, beta[first])
    fk = froude_krylov_sectional(panels, inc, rho, g)[:, :, h_map]
    even, odd = diffraction_weights(panels, inc)
    f1, m1 = surge_froude_krylov_moments(panels, k, inc, rho, g, og)
    f1, m1 = f1[:, h_map], m1[:, h_map]
    # diffraction surge force of a ship short against the wave: A11 times the water acceleration
    surge_factor = 1.0 + SURGE_ADDED_MASS_FRACTION * mass.mass / (rho * hydro.volume)
    sums = potential_sums(sections.phi[..., half], even, odd, jw, tw, h_map)  # (3, n_sec, n_s, n_h, n_w)
    # w_e < 0: conjugate radiation problem; the weights of psi_3 (real) and psi_2,4 (-i x real)
    # make conj(psi) contribute conj(sum) for heave and -conj(sum) for sway/roll
    parity = np.array([-1.0, 1.0, -1.0])[:, None, None, None, None]
    sums = np.where((w_use < 0)[None, None], parity * np.conj(sums), sums)
    diff = diffraction_sectional(sums, omegas)
    forces = assemble_exciting(fk, diff, f1, x_rel, k, beta, w_use, speeds, rho, og, transom_terms=transom_terms,
                               f1_moment=m1, surge_factor=surge_factor)
    phase_x = np.exp(-1j * np.outer(x_rel, np.cos(beta))[:, :, None] * k[None, None, :])[:, None]
    f3_e = (fk[1][:, None] + rho * 1j * w_use[None] * diff[1]) * phase_x  # heave: N_3 = 1, m_3 = 0

    _report(progress, 0.8, "equations of motion")
    m_mat = mass.matrix()
    c_mat = _restoring(hydro)
    kmat = system_matrix(m_mat, c_mat, t5, w_use)
    w_lat = w_use
    # never above the wave frequency itself: at zero speed (w_e = w) the long-wave limit, where the
    # ship moves with the water particles, is a true linear limit and stays untouched
    lat_floor_w = np.minimum(omegas[None, None, :], lat_floor)
    n_lat = int(np.count_nonzero(np.abs(w_use) < lat_floor_w))
    lateral_model = "free sway and yaw (no low-frequency floor)" if lat_floor == 0 else (
        f"sway-roll-yaw equations at |omega_e| >= {lat_floor:.4g} rad/s ({lat_floor / np.sqrt(g / hull.lpp):g} "
        f"sqrt(g/L)) or the wave frequency if lower, exciting forces at the true omega_e; {n_lat} case(s) affected")
    if n_lat:
        warnings.append(
            f"{n_lat} case(s) with |omega_e| < {lat_floor:.3g} rad/s: the sway-roll-yaw equations are solved at that "
            "floor frequency (forces at the true omega_e) because the free linear sway/yaw response grows without "
            "bound as omega_e -> 0; these lateral values are indicative only")
    if n_lat:
        # sway-roll-yaw equations at the lateral floor frequency (module docstring), forces at w_e;
        # only the affected cases are recomputed (a flat selection keeps the arrays small)
        low = np.abs(w_use) < lat_floor_w
        w_lat = np.where(low, sign * lat_floor_w, w_use)
        wl = w_lat[low]
        jl, tl = _interp_index(grid, np.abs(wl))
        sec_l = {name: getattr(sections, name)[:, jl] * (1.0 - tl) + getattr(sections, name)[:, jl + 1] * tl
                 for name in SECTION_FIELDS}
        u_l = np.broadcast_to(speeds[:, None, None], w_use.shape)[low]
        t5_l = radiation_matrix(sectional_complex(sec_l, wl, og), x_rel, wx, wl, u_l, transom_terms=transom_terms)
        k_l = system_matrix(m_mat, c_mat, t5_l, wl)  # (n_low, 6, 6)
        lat6 = np.ix_([1, 3, 5], [1, 3, 5])
        block = kmat[low]
        block[(slice(None),) + lat6] = k_l[(slice(None),) + lat6]
        kmat[low] = block
        a_l, b_l = added_mass_damping(t5_l, wl)
        for j in (0, 2, 4):
            for kk in (0, 2, 4):
                a5[j, kk][low] = a_l[j, kk]
                b5[j, kk][low] = b_l[j, kk]

    # surge has no restoring and no damping either: the same floor (its only frequency dependence
    # is the inertia -w_e^2 (m + A11); the force, Froude-Krylov + Taylor, does not depend on w_e)
    n_surge = int(np.count_nonzero(np.abs(w_use) < lat_floor_w))
    surge_model = "free surge (no low-frequency floor)" if lat_floor == 0 else (
        f"surge equation at |omega_e| >= {lat_floor:.4g} rad/s ({lat_floor / np.sqrt(g / hull.lpp):g} sqrt(g/L)) "
        f"or the wave frequency if lower, exciting force at the true omega_e; {n_surge} case(s) affected")
    if n_surge:
        w_surge = sign * np.maximum(np.abs(w_use), lat_floor_w)
        kmat[..., 0, 0] = -w_surge**2 * m_mat[0, 0] * (1.0 + SURGE_ADDED_MASS_FRACTION)
        warnings.append(
            f"{n_surge} case(s) with |omega_e| < {lat_floor:.3g} rad/s: the surge equation is solved at that floor "
            "frequency (force at the true omega_e) because the free surge response, with no restoring and no "
            "damping, grows without bound as omega_e -> 0; these surge values are indicative only")

    def a44_zero_speed(w: float) -> float:
        j0, t0 = _interp_index(grid, np.array([w]))
        s0 = {n: getattr(sections, n)[:, j0[0]] * (1 - t0[0]) + getattr(sections, n)[:, j0[0] + 1] * t0[0]
              for n in ("a22", "a24", "a44")}
        a44g = s0["a44"] + 2.0 * og * s0["a24"] + og**2 * s0["a22"]
        return float(wx @ a44g)

    rd_name, b44_fn, rd_warn = _roll_damping_model(
        roll_damping, hull, hydro, mass, w_lat, speeds, a44_zero_speed, rho, g
    )
    warnings += rd_warn
    eta, b44v, phi_a, n_iter = solve_with_roll_damping(kmat, forces, w_lat, b44_fn, wave_amplitude, max_iter=ROLL_MAX_ITER)
    if b44_fn is not None and n_iter >= ROLL_MAX_ITER:
        warnings.append(
            f"roll damping: the equivalent linearisation did not converge to 1e-6 in {ROLL_MAX_ITER} iterations "
            "(roll amplitudes may be off by a few per cent near resonance)"
        )

    a_full = np.zeros((6, 6) + omega_e.shape)
    b_full = np.zeros((6, 6) + omega_e.shape)
    a_full[1:, 1:] = a5
    b_full[1:, 1:] = b5
    a_full[0, 0] = SURGE_ADDED_MASS_FRACTION * mass.mass
    if not np.all(np.isfinite(eta)):
        warnings.append("non-finite motions in some cases (singular equations of motion)")
    _report(progress, 1.0, "strip theory done")
    return StripResult(
        speed=speeds, heading_deg=headings, omega=omegas, omega_e=omega_e, k=k, motions=eta,
        A=a_full, B=b_full, F=forces, C=c_mat, M=m_mat,
        sectional={f"{n}_e": v for n, v in sec_e.items()}, x=x, x_rel=x_rel,
        lcg=mass.lcg, vcg=mass.vcg, hydrostatics=hydro,
        roll_damping_method=rd_name, roll_damping_b44=b44v, roll_amplitude=phi_a,
        wave_amplitude=float(wave_amplitude), section_omega=grid, warnings=warnings, lateral_model=lateral_model,
        f3_e=f3_e, surge_model=surge_model,
    )
