"""Mean added resistance in regular waves, several methods side by side (issue 5).

``added_resistance(strip, hull, rho=..., g=...)`` evaluates, for every speed, heading and wave
frequency of a :class:`solver.strip.StripResult`:

========================  ==========================================================  =========================
name                      method                                                      module
========================  ==========================================================  =========================
``gerritsma_beukelman``   radiated energy, Gerritsma & Beukelman (1972) with the      :mod:`.gerritsma_beukelman`
                          Loukakis & Sclavounos (1978) oblique extension
``salvesen``              Salvesen (1978), STF potentials, heave/pitch closed form    :mod:`.salvesen`
``boese``                 Boese (1970) integrated waterline pressure                  :mod:`.boese`
``faltinsen_short_wave``  Faltinsen et al. (1980) asymptote x Fujii-Takahashi alpha_d :mod:`.faltinsen`
``snnm``                  Liu & Papanikolaou (2020) semi-empirical, any heading       :mod:`.snnm`
``stawave2``              STAwave-2 (ITTC 7.5-04-01-01.1 / ISO 15016), head seas      :mod:`.stawave2`
``combined``              (1 - alpha_d) G&B + alpha_d reflection asymptote            :mod:`.combined`
========================  ==========================================================  =========================

``recommended`` is chosen by a rule on the measured evidence (:mod:`.recommendation`: the lowest
mean absolute error over the measured cases among the methods valid at every heading and speed;
``snnm`` on the Wigley I and KVLCC2 measurements we hold). Every method gives R_aw / zeta_a^2 in N/m^2 (``raw_per_zeta2``)
and sigma_aw = R_aw / (rho g zeta_a^2 B^2 / L); positive = resistance. All are quadratic in the
wave amplitude by construction (linear RAOs, second-order mean force), so R_aw = raw_per_zeta2 *
zeta_a^2. Each method has a ``valid`` mask: it is False only where a method is not defined, and
the values there are 0, never NaN: STAwave-2 outside +-45 deg of head seas; the radiated-energy
methods (``gerritsma_beukelman``, ``salvesen``) below the strip solver's encounter-frequency floor
and, in following/quartering seas at speed, where |w_e| sqrt(L/g) < 0.5
(:func:`.gerritsma_beukelman.radiated_energy_valid`: R_aw ~ 1/w_e changes sign there, a large
spurious thrust). Both are evaluated at the floored encounter frequency their RAOs were solved at.

``combined`` stays defined everywhere. For waves from abaft the beam at speed (cos b > 0, U > 0)
and wherever the radiated-energy part is not valid, its motion part is the motion part of SNNM
(Liu & Papanikolaou 2020, section 5.3: a following-sea branch fitted to measurements, small and
bounded; :mod:`.snnm`) instead of G&B. Not only the band near w_e = 0: there w_e < w, and the
radiated-energy integrand, the orbital velocity at the wave frequency w radiating through
b33(w_e) / w_e, grows relative to the head-sea case as w_e / w falls (container ship, 15 kn,
30 deg off the stern, w_e sqrt(L/g) ~ 1, still valid by the criterion above: sigma_aw = -8.9,
a thrust larger than the head-sea peak; the JONSWAP Hs 3 m Tp 8 s following-sea mean was
-120 kN against +34 kN in head seas, +10 kN with SNNM's motion part, the same to 0.1 kN on
40-120 frequencies). ``parts["combined"]["motion"]`` is the motion part used.

Irregular seas: :func:`mean_added_resistance` (module :mod:`.irregular`), called per sea state by
:func:`solver.seastates.sea_state_results` (pass it the :class:`AddedResistanceResult`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable

import numpy as np

from ..errors import SolverError
from ..hull import pchip  # scipy's PchipInterpolator slopes, no scipy.interpolate import
from ..strip import W_FLOOR_NONDIM
from .boese import boese
from .combined import blend
from .faltinsen import faltinsen_short_wave
from .geometry import ShipParticulars, particulars, sigma_scale, waterline
from .gerritsma_beukelman import (
    equivalent_wave,
    gerritsma_beukelman,
    radiated_energy_valid,
    solved_encounter_frequency,
)
from .irregular import mean_added_resistance
from .salvesen import salvesen
from .snnm import snnm
from .stawave2 import HEAD_SEA_SECTOR_DEG, stawave2
from .recommendation import MEASURED_ERRORS, choose_recommended
from .spread import SPREAD_EXCLUDED, method_spread
from .validity import heading_speed_valid

__all__ = [
    "GB_RELATIVE_VELOCITY",
    "METHODS",
    "RECOMMENDED",
    "SPREAD_EXCLUDED",
    "AddedResistanceResult",
    "added_resistance",
    "mean_added_resistance",
    "method_spread",
]

GB_RELATIVE_VELOCITY = ("smith", "equivalent_wave")
METHODS = ("gerritsma_beukelman", "salvesen", "boese", "faltinsen_short_wave", "snnm", "stawave2", "combined")
# by the rule of solver.resistance.recommendation on the measured evidence (issue 15)
RECOMMENDED = choose_recommended(MEASURED_ERRORS, METHODS)


@dataclass
class AddedResistanceResult:
    """Added resistance per method, arrays (n_s, n_h, n_w) on the strip result's axes.

    Attributes
    ----------
    speed, heading_deg, omega : the axes (m/s, deg, rad/s).
    methods : dict name -> raw_per_zeta2 (N/m^2).
    sigma_aw : dict name -> R_aw / (rho g zeta_a^2 B^2 / L) (-).
    valid : dict name -> bool mask (False where the method is not defined; value 0 there).
    parts : dict name -> dict of component arrays (N/m^2), e.g. motion / reflection parts.
    recommended : str;  beam, lpp : the B and L of the normalisation (m).
    warnings : list of str.
    spread : {"min", "max"} -> {"raw_per_zeta2", "sigma_aw"} -> array: per point, the smallest and
        largest value of the methods valid there (:func:`method_spread`).
    """

    speed: np.ndarray
    heading_deg: np.ndarray
    omega: np.ndarray
    methods: dict[str, np.ndarray]
    sigma_aw: dict[str, np.ndarray]
    valid: dict[str, np.ndarray]
    parts: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)
    recommended: str = RECOMMENDED
    beam: float = 0.0
    lpp: float = 0.0
    warnings: list[str] = field(default_factory=list)
    spread: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Wire form (DESIGN.md ``added_resistance``): nested lists [s][h][w], no NaN."""
        out = {}
        for name, raw in self.methods.items():
            out[name] = {
                "raw_per_zeta2": np.asarray(raw, dtype=float).tolist(),
                "sigma_aw": np.asarray(self.sigma_aw[name], dtype=float).tolist(),
                "valid": np.asarray(self.valid[name], dtype=bool).tolist(),
            }
        spread = {bound: {q: np.asarray(v, dtype=float).tolist() for q, v in arrays.items()}
                  for bound, arrays in self.spread.items()}
        return {"recommended": self.recommended, "methods": out, "spread": spread}


def _sectional_drafts(hull, x_at: np.ndarray) -> np.ndarray:
    """Mean section draft A/B (m) at ``x_at`` (m from the AP), 0 where dry.

    Capped by the local keel draft: a bulb under a fine waterline (B -> 0 at the stem) would
    otherwise give an A/B far deeper than the section reaches.
    """
    area = np.asarray(hull.section_area(), dtype=float)
    breadth = np.asarray(hull.section_breadth(), dtype=float)
    keel = np.array([s.keel_z for s in hull.stations], dtype=float)
    local = np.clip(np.asarray(hull.waterline_z(), dtype=float) - keel, 0.0, None)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(breadth > 0, area / np.where(breadth > 0, breadth, 1.0), 0.0)
    return np.interp(x_at, hull.x, np.minimum(d, local))


def _apply_heading_validity(raw: dict[str, np.ndarray], valid: dict[str, np.ndarray], speeds: np.ndarray,
                            headings: np.ndarray, warnings: list[str]) -> None:
    """Set ``valid`` False (and the value 0) where a method does not apply by heading and speed
    (:mod:`.validity`: radiated-energy methods and Faltinsen's speed term for waves from abaft
    the beam at speed), with one warning naming the methods and headings."""
    named = []
    for name in raw:
        ok = np.broadcast_to(heading_speed_valid(name, speeds, headings), raw[name].shape)
        if not ok.all():
            named.append(name)
            valid[name] = valid[name] & ok
            raw[name] = np.where(ok, raw[name], 0.0)
    if named:
        aft = headings[np.cos(np.deg2rad(headings)) > 1e-9]
        warnings.append(
            f"{', '.join(named)}: not valid for waves from abaft the beam at speed (headings "
            f"{', '.join(f'{h:g}' for h in aft)} deg at U > 0; valid = false, value 0): derived for waves from "
            f"ahead, the radiated-energy factor -k cos(beta) / omega_e makes them a thrust there while measured "
            f"added resistance is small and positive (solver.resistance.validity)")


def _kyy_over_l(strip, lpp: float) -> float:
    m = np.asarray(strip.M)
    return float(np.sqrt(m[4, 4] / m[0, 0]) / lpp)


def added_resistance(
    strip,
    hull,
    *,
    rho: float,
    g: float,
    methods: Iterable[str] | None = None,
    smith: bool = True,
    stawave2_version: str = "2017",
    gb_relative_velocity: str = "smith",
) -> AddedResistanceResult:
    """All (or the chosen) added-resistance methods on one strip-theory result.

    Parameters
    ----------
    strip : solver.strip.StripResult
        Motions, exciting forces and sectional coefficients at the encounter frequencies.
    hull : solver.hull.Hull
        The hull the strip result was computed for (waterline and particulars).
    rho, g : float
        kg/m^3, m/s^2 (the case's environment).
    methods : iterable of str, optional
        Subset of :data:`METHODS` (default all). ``combined`` needs G&B (computed if absent).
        ``recommended`` is ``combined`` when it is computed, else the first method asked for.

    Raises
    ------
    SolverError
        Unknown method names (pointer ``/analysis/options/added_resistance_methods``).
    smith : bool
        Smith-effect factor e^{-k d} on the orbital velocity in G&B (default True).
    stawave2_version : {"2017", "2021"}
    gb_relative_velocity : {"smith", "equivalent_wave"}
        Wave elevation in the G&B relative velocity (and hence ``combined``): the incident wave with
        the Smith factor e^{-k A/B} (default), or the equivalent wave of the relative-motion concept,
        :func:`.gerritsma_beukelman.equivalent_wave`, from the strip result's sectional exciting forces
        ``f3_e`` (``smith`` is then ignored). Measured on S175 against VERES in
        tests/validation/test_s175_added_resistance.py: better at 15-20 kn head seas, worse at 0-5 kn
        and in bow seas, so not the default.

    Returns
    -------
    AddedResistanceResult
    """
    wanted = list(METHODS) if methods is None else list(dict.fromkeys(methods))
    unknown = sorted(set(wanted) - set(METHODS))
    if unknown or not wanted:
        raise SolverError("/analysis/options/added_resistance_methods",
                          f"unknown added-resistance method(s) {unknown}; choose from {list(METHODS)}"
                          if unknown else "added_resistance_methods must name at least one method")
    speeds = np.asarray(strip.speed, dtype=float)
    headings = np.asarray(strip.heading_deg, dtype=float)
    omega = np.asarray(strip.omega, dtype=float)
    # the heave-pitch RAOs, a33_e and b33_e belong to the floored encounter frequency (solver.strip)
    w_floor = W_FLOOR_NONDIM * np.sqrt(g / hull.lpp)
    omega_e = solved_encounter_frequency(strip.omega_e, w_floor)
    shape = (speeds.size, headings.size, omega.size)
    p: ShipParticulars = particulars(hull)
    scale = sigma_scale(rho, g, p.beam, p.lpp)
    kyy = _kyy_over_l(strip, p.lpp)
    heave, pitch, roll = strip.motions[2], strip.motions[4], strip.motions[3]
    x_rel = np.asarray(strip.x_rel, dtype=float)
    d_sec = _sectional_drafts(hull, np.asarray(strip.x, dtype=float))
    warnings: list[str] = []
    raw: dict[str, np.ndarray] = {}
    parts: dict[str, dict[str, np.ndarray]] = {}
    valid: dict[str, np.ndarray] = {}
    all_valid = np.ones(shape, dtype=bool)

    re_ok = np.broadcast_to(radiated_energy_valid(strip.omega_e, speeds, headings, lpp=hull.lpp, g=g, w_floor=w_floor),
                            shape)
    need_gb = "gerritsma_beukelman" in wanted or "combined" in wanted
    if gb_relative_velocity not in GB_RELATIVE_VELOCITY:
        raise SolverError("/analysis/options/gb_relative_velocity",
                          f"gb_relative_velocity must be one of {list(GB_RELATIVE_VELOCITY)}")
    if need_gb:
        wave = None
        if gb_relative_velocity == "equivalent_wave":
            if getattr(strip, "f3_e", None) is None:
                raise SolverError("/analysis/options/gb_relative_velocity",
                                  "the equivalent wave needs the sectional exciting forces (StripResult.f3_e)")
            wave = equivalent_wave(strip.f3_e, strip.a33_e, strip.b33_e, np.asarray(hull.section_breadth()),
                                   omega_e, rho=rho, g=g)
        gb = gerritsma_beukelman(x_rel, strip.a33_e, strip.b33_e, heave, pitch, speeds, headings, omega, omega_e,
                                 g=g, section_draft=d_sec if smith else None, wave=wave)
    if "gerritsma_beukelman" in wanted:
        raw["gerritsma_beukelman"], valid["gerritsma_beukelman"] = np.where(re_ok, gb, 0.0), re_ok
    if "salvesen" in wanted:
        total, r7 = salvesen(heave, pitch, strip.F[2], strip.F[4], x_rel, strip.b33_e, headings, omega, omega_e,
                             g=g, section_draft=d_sec, speeds=speeds)
        raw["salvesen"], parts["salvesen"] = np.where(re_ok, total, 0.0), {"diffraction_r7": np.where(re_ok, r7, 0.0)}
        valid["salvesen"] = re_ok
    n_bad = int(np.count_nonzero(~re_ok))
    if n_bad:
        named = [m for m in ("gerritsma_beukelman", "salvesen") if m in wanted]
        fallback = " ('combined' uses the SNNM motion part there)" if "combined" in wanted else ""
        warnings.append(
            f"{' and '.join(named) or 'the radiated-energy part of combined'}: not valid in {n_bad} case(s) of "
            f"following/quartering seas at speed with |omega_e| sqrt(L/g) < 0.5 or below the strip solver's floor "
            f"(the radiated-energy argument gives R ~ 1/omega_e, which changes sign there; valid = false, "
            f"value 0){fallback}")
    if "boese" in wanted:
        xf = np.linspace(hull.x[0], hull.x[-1], 241)
        yf = np.clip(pchip(hull.x, 0.5 * np.asarray(hull.section_breadth()), xf), 0.0, None)
        total, r_wl = boese(xf - strip.lcg, yf, _sectional_drafts(hull, xf), heave, pitch, roll, headings, omega,
                            rho=rho, g=g)
        raw["boese"], parts["boese"] = total, {"waterline": r_wl}
    wl = waterline(hull) if ("faltinsen_short_wave" in wanted or "combined" in wanted) else None
    if "faltinsen_short_wave" in wanted:
        raw["faltinsen_short_wave"] = faltinsen_short_wave(wl, speeds, headings, omega, rho=rho, g=g, draft=p.draft)
    if "snnm" in wanted or "combined" in wanted:
        snnm_m, snnm_r = snnm(p, kyy, speeds, headings, omega, rho=rho, g=g)
    if "snnm" in wanted:
        raw["snnm"], parts["snnm"] = snnm_m + snnm_r, {"motion": snnm_m, "reflection": snnm_r}
    if "stawave2" in wanted:
        m, r, ok = stawave2(p, kyy, speeds, headings, omega, rho=rho, g=g, version=stawave2_version)
        raw["stawave2"], parts["stawave2"], valid["stawave2"] = m + r, {"motion": m, "reflection": r}, ok
        outside = headings[~ok[0, :, 0]]
        if outside.size:
            warnings.append(
                f"stawave2 is a head-sea method (+-{HEAD_SEA_SECTOR_DEG:g} deg off the bow): no value for headings "
                f"{', '.join(f'{h:g}' for h in outside)} deg (valid = false, value 0)"
            )
        fr = speeds / np.sqrt(g * p.lpp)
        if np.any(fr < 0.1):
            warnings.append("stawave2: its motion part is fitted for Fn >= 0.1 and vanishes at zero speed")
    if "combined" in wanted:
        bare = faltinsen_short_wave(wl, speeds, headings, omega, rho=rho, g=g, draft_factor=False, speed_term="liu2020")
        # waves from abaft the beam at speed: SNNM's motion part (module docstring)
        aft = (np.cos(np.deg2rad(headings))[None, :, None] > 1e-9) & (speeds[:, None, None] > 0.0)
        motion = np.where(aft | ~re_ok, snnm_m, gb)
        raw["combined"] = blend(motion, bare, omega, p.draft, g)
        parts["combined"] = {"motion_gerritsma_beukelman": np.where(re_ok, gb, 0.0), "motion": motion,
                             "reflection_bare": bare}
    raw = {name: np.broadcast_to(raw[name], shape).astype(float) for name in wanted}
    valid = {name: valid.get(name, all_valid) for name in wanted}
    _apply_heading_validity(raw, valid, speeds, headings, warnings)
    sigma = {name: raw[name] / scale for name in wanted}
    recommended = RECOMMENDED if RECOMMENDED in wanted else wanted[0]
    return AddedResistanceResult(
        speed=speeds, heading_deg=headings, omega=omega, methods=raw, sigma_aw=sigma, valid=valid, parts=parts,
        recommended=recommended, beam=p.beam, lpp=p.lpp, warnings=warnings,
        spread=method_spread(raw, valid, recommended, scale),
    )
