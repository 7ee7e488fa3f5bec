"""The v1 case document on the wire (DESIGN.md section 2), as pydantic v2 models.

These check *shape and ranges* (types, signs, bounds, which fields exist); geometry semantics
(offsets ordered keel -> deck, stations aft -> forward, waterline below the deck) are checked by
``solver.hull.hull_from_dict``, and request-size limits by :func:`check_limits` (they depend on
the settings). Conventions: SI units everywhere (m, s, rad/s, kg), degrees only in ``*_deg``
fields, knots only in ``*_kn`` fields; ``heading_deg`` beta is the angle from the ship's forward
axis to the direction the waves travel (180 = head seas, 0 = following seas, 90 = waves
travelling to port). Unknown field names are rejected everywhere (typos would otherwise be
silently ignored), except inside ``analysis.options``: the options each analysis kind knows are
checked by its options model (:data:`OPTIONS_MODELS`), other names pass through.
"""
from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union, get_args

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from solver.errors import join_pointer

if TYPE_CHECKING:  # pydantic-settings only where limits are checked (not in seakeep solve)
    from api.settings import Settings

ANALYSIS_KINDS = ("frequency_domain", "time_domain", "flare_study", "lookup_table")
KNOT = 1852.0 / 3600.0  # m/s per knot
#: Stations may lie this far (fraction of Lpp) aft of the AP or forward of the FP (overhangs).
STATION_OVERHANG = 0.25

# Physical magnitude bounds: generous (no real ship or model comes near them) but finite, so
# that products of lengths (volumes, L^5 in added resistance) and frequencies stay far from
# float overflow and a 1e308 typo is refused at submission instead of failing inside a worker.
MAX_LENGTH_M = 1.0e4  # 10 km: any length, height, radius or position
MAX_MASS_KG = 1.0e10  # 10 Mt (the largest ships displace ~0.65 Mt)
MAX_RHO = 2000.0  # kg/m^3: denser than any brine
MAX_G = 100.0  # m/s^2
MAX_SPEED_M_S = 100.0
MAX_SPEED_KN = MAX_SPEED_M_S / KNOT
MAX_FROUDE = 10.0
MAX_OMEGA = 1000.0  # rad/s: a 1 mm wave in deep water
#: Lowest wave frequency, rad/s: 1e-3 rad/s is a period of 6283 s (1.7 h) and a deep-water wave
#: length 2 pi g / omega^2 of 62 000 km, longer than any ocean; nothing physical lies below, and
#: there the wave number omega^2 / g underflows (1e-300 rad/s gave k = 0: NaN and infinite
#: results, a job failed as an internal error). Wavelength ratios are held to the same band.
MIN_OMEGA = 1.0e-3
MAX_WAVELENGTH_RATIO = 1000.0
MAX_DEPTH_M = 1.0e5
MAX_PERIOD_S = 1000.0
MAX_WAVE_HEIGHT_M = 100.0
MAX_DURATION_S = 1.0e8  # ~3 years of exposure
#: Labels: printable text (unicode welcome), no control characters (NUL cannot be stored in
#: PostgreSQL text/JSONB; newlines and escapes corrupt CSV cells and logs).
LABEL_PATTERN = r"^[^\x00-\x1f\x7f]*$"
MAX_LABEL_LENGTH = 200

# strict: a number on the wire is a JSON number ("2.5" and true are refused, not coerced)
Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
Length = Annotated[float, Field(ge=-MAX_LENGTH_M, le=MAX_LENGTH_M, allow_inf_nan=False, strict=True)]
Heading = Annotated[float, Field(ge=0.0, le=360.0, allow_inf_nan=False, strict=True)]
Label = Annotated[str, Field(max_length=MAX_LABEL_LENGTH, pattern=LABEL_PATTERN)]
#: A wave frequency omega (absolute, not encounter), rad/s.
WaveFrequency = Annotated[float, Field(ge=MIN_OMEGA, le=MAX_OMEGA, allow_inf_nan=False, strict=True)]
WAVE_FREQUENCY_RANGE = (f"from {MIN_OMEGA:g} rad/s (a 1.7 h period, a deep-water wave of 62 000 km: nothing "
                        f"physical is slower) to {MAX_OMEGA:g} rad/s")


def _pointer_error(pointer: str, message: str) -> PydanticCustomError:
    # ``pointer`` is relative to the model raising it; api.problems appends it to the loc.
    return PydanticCustomError("case_error", message, {"pointer": pointer})


class Wire(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class StationIn(Wire):
    """One transverse station: the port half contour from keel to deck edge."""

    x: Length = Field(description="longitudinal position from the aft perpendicular, forward positive (m)")
    offsets: list[tuple[Length, Length]] = Field(
        min_length=3, description="[y, z] points from the keel/centreline to the deck edge: y = half-breadth >= 0 (m), "
        "z = height above the baseline (m), z non-decreasing; include the part above the waterline",
    )


class HullIn(Wire):
    """Hull geometry by station offsets, body axes with origin at the AP on the baseline."""

    name: Label = Field("hull", description="label of the hull")
    lpp: Finite = Field(gt=0, le=MAX_LENGTH_M, description="length between perpendiculars Lpp (m)")
    draft: Finite = Field(gt=0, le=MAX_LENGTH_M, description="mean draft at Lpp/2 (m)")
    trim: Length = Field(0.0, description="trim = draft aft - draft fore (m), positive by the stern")
    stations: list[StationIn] = Field(
        min_length=3, description="stations from aft to forward (strictly increasing x)"
    )

    @model_validator(mode="after")
    def _stations_within_the_hull(self) -> "HullIn":
        lo, hi = -STATION_OVERHANG * self.lpp, (1 + STATION_OVERHANG) * self.lpp
        for i, s in enumerate(self.stations):
            if not lo <= s.x <= hi:
                raise _pointer_error(
                    f"/stations/{i}/x",
                    f"station {i} at x = {s.x:g} m lies outside the hull: stations must be within "
                    f"{lo:g} m .. {hi:g} m (Lpp = {self.lpp:g} m from the AP, overhangs up to "
                    f"{STATION_OVERHANG:.0%} of Lpp)",
                )
        return self


class MassIn(Wire):
    """Mass properties; motions are reported about the centre of gravity."""

    lcg: Length | None = Field(None, description="longitudinal centre of gravity from the AP (m); default LCB")
    vcg: Finite = Field(ge=0, le=MAX_LENGTH_M, description="vertical centre of gravity above the baseline (m)")
    kxx: Finite | None = Field(None, gt=0, le=MAX_LENGTH_M, description="roll radius of gyration (m); default 0.35 B")
    kyy: Finite | None = Field(None, gt=0, le=MAX_LENGTH_M, description="pitch radius of gyration (m); default 0.25 Lpp")
    kzz: Finite | None = Field(None, gt=0, le=MAX_LENGTH_M, description="yaw radius of gyration (m); default 0.25 Lpp")
    mass: Finite | None = Field(None, gt=0, le=MAX_MASS_KG, description="mass (kg); default rho * displaced volume")


class EnvironmentIn(Wire):
    """Water properties."""

    rho: Finite = Field(1025.0, gt=0, le=MAX_RHO, description="water density (kg/m^3)")
    g: Finite = Field(9.80665, gt=0, le=MAX_G, description="gravitational acceleration (m/s^2)")
    depth: Finite | None = Field(None, gt=0, le=MAX_DEPTH_M, description="water depth (m); omitted = deep water")


class ConditionsIn(Wire):
    """Speeds, headings and wave frequencies of a frequency-domain case.

    Speeds: exactly one of ``speeds`` (m/s), ``speeds_kn`` (knots) or ``froude_numbers``
    (Fn = U / sqrt(g Lpp)); stored converted to ``speeds`` in m/s. Waves: exactly one of
    ``omegas`` (rad/s) or ``wavelength_ratios`` (lambda / Lpp).
    """

    speeds: list[Annotated[float, Field(ge=0, le=MAX_SPEED_M_S, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, description="forward speeds U (m/s)")
    speeds_kn: list[Annotated[float, Field(ge=0, le=MAX_SPEED_KN, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, description="forward speeds (knots), converted to m/s")
    froude_numbers: list[Annotated[float, Field(ge=0, le=MAX_FROUDE, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, description="Froude numbers U/sqrt(g Lpp), converted to m/s")
    headings_deg: list[Heading] = Field(
        default_factory=lambda: [180.0], min_length=1,
        description="wave headings beta (deg, 0..360): angle from the ship's forward axis to the "
        "direction the waves travel; 180 = head seas, 0 = following seas, 90 = waves towards port")
    omegas: list[WaveFrequency] | None = Field(
        None, min_length=1, description="wave frequencies omega (rad/s), absolute (not encounter), each once, "
        + WAVE_FREQUENCY_RANGE)
    wavelength_ratios: list[Annotated[float, Field(gt=0, le=MAX_WAVELENGTH_RATIO, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, description="wavelength ratios lambda/Lpp (deep water), each once; the wave frequencies "
        "they give on the hull, omega = sqrt(2 pi g / (ratio Lpp)), must lie in the band of omegas")

    @model_validator(mode="after")
    def _one_way_each(self) -> "ConditionsIn":
        given = [n for n in ("speeds", "speeds_kn", "froude_numbers") if getattr(self, n) is not None]
        if len(given) > 1:
            raise _pointer_error(f"/{given[1]}", f"give the speeds one way only: {' and '.join(given)} were both given")
        if self.omegas is not None and self.wavelength_ratios is not None:
            raise _pointer_error(
                "/wavelength_ratios",
                "give either omegas (rad/s) or wavelength_ratios (lambda/L), not both")
        if self.omegas is None and self.wavelength_ratios is None:
            raise _pointer_error("/omegas", "wave frequencies are required: give omegas (rad/s) or wavelength_ratios (lambda/L)")
        return self

    @model_validator(mode="after")
    def _each_value_once(self) -> "ConditionsIn":
        # the result arrays are indexed by speed, heading and frequency: a repeated value is a
        # repeated row that plots, CSV consumers and interpolation cannot tell apart
        from api.problems import FIELD_WORDS

        for name in ("speeds", "speeds_kn", "froude_numbers", "headings_deg", "omegas", "wavelength_ratios"):
            first_index: dict[float, int] = {}
            for j, value in enumerate(getattr(self, name) or []):
                i = first_index.setdefault(value, j)
                if i != j:
                    words, unit = FIELD_WORDS[name]
                    raise _pointer_error(f"/{name}/{j}", f"{words} item {j} ({f'{value:g} {unit}'.strip()}) repeats "
                                         f"item {i}: give each value once")
        return self

    def speeds_m_s(self, lpp: float, g: float) -> list[float]:
        """The speeds in m/s, whichever way they were given (default: [0.0])."""
        if self.speeds is not None:
            return list(self.speeds)
        if self.speeds_kn is not None:
            return [v * KNOT for v in self.speeds_kn]
        if self.froude_numbers is not None:
            return [fn * math.sqrt(g * lpp) for fn in self.froude_numbers]
        return [0.0]

    @property
    def n_waves(self) -> int:
        return len(self.omegas if self.omegas is not None else self.wavelength_ratios or [])


# ------------------------------------------------------------------ analysis options per kind
#: Kinds that run in this version.
AVAILABLE_KINDS = ("frequency_domain", "time_domain", "flare_study", "lookup_table")
#: Added-resistance method names (``solver.resistance.METHODS``, repeated so the schema module
#: does not import the solver at import time; a unit test keeps the two equal).
ADDED_RESISTANCE_METHODS = ("gerritsma_beukelman", "salvesen", "boese", "faltinsen_short_wave", "snnm",
                            "stawave2", "combined")
#: Bounds of a time-domain run: steps of duration / dt and the simulated time (10 h), so a
#: typo cannot book a worker for days.
MAX_TIME_STEPS = 200_000
MAX_SIMULATED_S = 36_000.0
MIN_DT_S = 1.0e-4
#: Most (flare, amplitude, omega) runs of a flare study (each is a time-domain run) and the
#: longest of its lists.
MAX_FLARE_RUNS = 200
MAX_FLARE_LIST = 50
#: Most points of a time-domain run where the relative wave elevation is recorded (each adds a
#: history interpolated at every step).
MAX_TIME_DOMAIN_POINTS = 100

Strict = Annotated[bool, Field(strict=True)]
PositiveF = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]
SectionMethod = Literal["frank", "lewis"]


class OptionsIn(BaseModel):
    """Known options are checked; unknown extra names pass through (each kind reads its own)."""

    model_config = ConfigDict(extra="allow", allow_inf_nan=False)


class BilgeKeelsIn(Wire):
    length: Finite = Field(gt=0, le=MAX_LENGTH_M, description="total bilge keel length, both sides (m)")
    breadth: Finite = Field(gt=0, le=MAX_LENGTH_M, description="bilge keel breadth (m)")


class RollDampingIn(Wire):
    method: Literal["ikeda", "simplified_ikeda", "fraction", "critical_fraction", "fraction_of_critical",
                    "none", "potential"] = Field("ikeda", description="viscous roll damping model")
    fraction: Finite | None = Field(None, ge=0, lt=1, description="fraction of critical roll damping (-)")
    fraction_of_critical: Finite | None = Field(None, ge=0, lt=1, description="alias of fraction")
    bilge_keels: BilgeKeelsIn | None = Field(None, description="bilge keels for the Ikeda model")

    @model_validator(mode="after")
    def _fraction_given(self) -> "RollDampingIn":
        if "fraction" in self.method and self.fraction is None and self.fraction_of_critical is None:
            raise _pointer_error("/fraction", "roll_damping: the fraction method needs 'fraction' in [0, 1)")
        return self


class CalmWaterIn(Wire):
    speeds: list[Annotated[float, Field(ge=0, le=MAX_SPEED_M_S, allow_inf_nan=False, strict=True)]] = Field(
        min_length=1, max_length=500, description="speeds of the calm-water table, increasing (m/s)")
    resistance: list[Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]] = Field(
        min_length=1, max_length=500, description="calm-water resistance at each speed (N)")
    eta_d: Finite = Field(gt=0, le=1, description="propulsive efficiency eta_D (-)")

    @model_validator(mode="after")
    def _table(self) -> "CalmWaterIn":
        if any(b <= a for a, b in zip(self.speeds, self.speeds[1:])):
            raise _pointer_error("/speeds", "calm_water.speeds must be strictly increasing")
        if len(self.resistance) != len(self.speeds):
            raise _pointer_error("/resistance", f"calm_water.resistance needs one value per speed "
                                 f"({len(self.speeds)}), {len(self.resistance)} given")
        return self


class FrequencyDomainOptions(OptionsIn):
    """``analysis.options`` of ``kind = "frequency_domain"`` (worker.pipeline._frequency_domain):
    the known names are checked, other names pass through."""

    section_method: SectionMethod = Field("frank", description="sectional hydrodynamics: frank or lewis")
    roll_damping: RollDampingIn | None = Field(None, description="viscous roll damping; default simplified Ikeda")
    wave_amplitude: Finite | None = Field(None, gt=0, le=MAX_WAVE_HEIGHT_M,
                                          description="wave amplitude for the roll damping linearisation (m)")
    lateral_floor: Finite | None = Field(None, ge=0, le=10.0, description="floor of the lateral and surge encounter frequency, as a multiple of sqrt(g/Lpp) (-); null: free response")
    added_resistance_methods: list[Literal[ADDED_RESISTANCE_METHODS]] | None = Field(  # type: ignore[valid-type]
        None, min_length=1, description="added-resistance methods; default all")
    calm_water: CalmWaterIn | None = Field(None, description="calm-water resistance table for speed loss")
    include_sections: Strict = Field(False, description="report sectional coefficients")
    include_spectra: Strict = Field(False, description="report response spectra of the sea states")
    transom_terms: Strict = Field(False, description="Salvesen-Tuck-Faltinsen transom end terms")
    frequency_refinement: int | None = Field(None, ge=1, le=64, strict=True,
                                             description="frequency refinement of the sea-state integrals (-); default 8")
    criteria: list[dict[str, Any]] | None = Field(None, max_length=200, description="operability criteria")


class _SimulateOptions(OptionsIn):
    section_method: SectionMethod = Field("frank", description="sectional hydrodynamics: frank or lewis")
    speed: Finite = Field(0.0, ge=0, le=MAX_SPEED_M_S, description="forward speed (m/s)")
    heading_deg: Heading = Field(180.0, description="wave heading beta (deg), 180 = head seas")
    duration: Finite | None = Field(None, gt=0, le=MAX_SIMULATED_S, description="simulated time (s)")
    dt: Finite | None = Field(None, ge=MIN_DT_S, le=MAX_PERIOD_S, description="time step (s)")
    nonlinear: Strict = Field(True, description="nonlinear (instantaneous wetted hull) or linear")
    momentum_slamming: Strict = Field(False, description="momentum slamming force")
    ramp_periods: Finite | None = Field(None, ge=0, le=1000, description="ramp-up length in encounter periods; default 5")
    analysis_periods: int | None = Field(None, ge=1, le=10_000, strict=True, description="periods analysed")
    table_levels: int | None = Field(None, ge=2, le=1000, strict=True, description="levels of the section tables; default 24")
    n_panels: int | None = Field(None, ge=4, le=1000, strict=True, description="panels per section")
    # the options below are passed on to solver.timedomain.simulate (worker.pipeline.SIMULATE_OPTIONS);
    # null means the default, as there
    coefficients: Literal["table", "direct"] | None = Field(
        "table", description="section coefficients: interpolated in a table over draft ('table') or "
        "recomputed at every stage ('direct')")
    relative_elevation: Literal["full", "incident"] | None = Field(
        "full", description="instantaneous waterline from the incident + radiated + diffracted waves "
        "('full') or from the incident wave only ('incident')")
    hydrodynamics: Literal["instantaneous", "calm"] | None = Field(
        "instantaneous", description="added mass, damping and diffraction of each strip at its instantaneous "
        "wetted section ('instantaneous', Fang et al. 2013) or at the calm waterline ('calm'); restoring and "
        "Froude-Krylov forces stay on the instantaneous section")
    table_range: Finite | None = Field(
        6.0, gt=0, le=1000, description="the draft table covers waterline offsets of +- table_range x the "
        "wave amplitude (-), limited by the keel below")
    added_resistance: Literal["radiated_energy", "pressure", "salvesen"] | None = Field(
        "radiated_energy", description="F_A(t): Gerritsma-Beukelman radiated energy with the instantaneous "
        "sectional damping ('radiated_energy'), the longitudinal pressure force on the instantaneous wetted "
        "hull ('pressure', Boese 1970 / Faltinsen 1990 ch. 5), or Salvesen's (1978) near-field formula with the "
        "exciting forces, damping and drafts of the instantaneous wetted sections and the heave and pitch "
        "amplitudes of the encounter period centred on each instant ('salvesen', Fang et al. 2013 eq. 15)")
    motions: Literal["coupled", "linear"] | None = Field(
        "coupled", description="heave and pitch from the instantaneous strip forces ('coupled') or from the "
        "calm-water equations with F_A(t) on the instantaneous wetted hull along them ('linear')")

    @model_validator(mode="after")
    def _steps(self) -> "_SimulateOptions":
        if self.duration is not None and self.dt is not None and self.duration / self.dt > MAX_TIME_STEPS:
            raise _pointer_error("/dt", f"duration / dt = {self.duration / self.dt:.0f} time steps; "
                                 f"at most {MAX_TIME_STEPS} (make dt longer or the duration shorter)")
        return self


#: ``options.points`` of the time domain on the wire: positions x from the AP (m), by name or not.
TimeDomainPoints = Union[Annotated[list[Length], Field(max_length=MAX_TIME_DOMAIN_POINTS)],
                         Annotated[dict[Label, Length], Field(max_length=MAX_TIME_DOMAIN_POINTS)]]


def _points_by_name(points: Any) -> Any:
    """``options.points`` as one dict (a list as {"0": x0, "1": x1, ...}, so that an error points
    at the list index), checked for its kind and count."""
    if points is None:
        return None
    if isinstance(points, list):
        points = {str(i): x for i, x in enumerate(points)}
    if not isinstance(points, dict):
        raise _pointer_error("", "options.points must be a list of positions x from the AP (m) or {name: x}")
    if len(points) > MAX_TIME_DOMAIN_POINTS:
        raise _pointer_error("", f"options.points: {len(points)} points given, at most {MAX_TIME_DOMAIN_POINTS}")
    for name in points:
        if not isinstance(name, str) or len(name) > MAX_LABEL_LENGTH or not re.fullmatch(LABEL_PATTERN, name):
            raise _pointer_error("", f"options.points: the name {name!r} is not a label (printable text, "
                                 f"at most {MAX_LABEL_LENGTH} characters)")
    return points


class TimeDomainOptions(_SimulateOptions):
    """``analysis.options`` of ``kind = "time_domain"`` (worker.pipeline._time_domain): the known
    names are checked, other names pass through."""

    amplitude: Finite = Field(gt=0, le=MAX_WAVE_HEIGHT_M, description="regular wave amplitude (m)")
    omega: Finite = Field(ge=MIN_OMEGA, le=MAX_OMEGA, description="wave frequency (rad/s), " + WAVE_FREQUENCY_RANGE)
    max_points: int = Field(2000, ge=2, le=200_000, strict=True, description="most samples per reported history")
    include_strips: Strict = Field(False, description="report the strip diagnostics")
    points: Annotated[dict[str, Length] | None,
                      BeforeValidator(_points_by_name, json_schema_input_type=TimeDomainPoints | None)] = Field(
        None, description="where the relative wave elevation is recorded: positions x from the AP (m), "
        "as a list [x, ...] or as {name: x}")


class FlareStudyOptions(_SimulateOptions):
    """``analysis.options`` of ``kind = "flare_study"`` (worker.pipeline._flare_study): the known
    names are checked, other names pass through."""

    amplitudes: list[Annotated[float, Field(gt=0, le=MAX_WAVE_HEIGHT_M, allow_inf_nan=False, strict=True)]] = Field(
        min_length=1, max_length=MAX_FLARE_LIST, description="wave amplitudes (m)")
    omegas: list[WaveFrequency] = Field(
        min_length=1, max_length=MAX_FLARE_LIST, description="wave frequencies (rad/s), " + WAVE_FREQUENCY_RANGE)
    flare_deg: list[Annotated[float, Field(gt=-45, lt=45, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, max_length=MAX_FLARE_LIST, description="bow flare angle variants (deg)")
    x_start: Length | None = Field(None, description="where the flare modification starts, from the AP (m)")
    x_full: Length | None = Field(None, description="where it reaches full flare, from the AP (m)")
    deck_z: Length | None = Field(None, description="deck height of the modified bow (m)")

    @model_validator(mode="after")
    def _runs(self) -> "FlareStudyOptions":
        n_flare = 1 + (len(self.flare_deg) if self.flare_deg is not None else len(_default_flare_deg()))  # + the original hull
        runs = n_flare * len(self.amplitudes) * len(self.omegas)
        if runs > MAX_FLARE_RUNS:
            raise _pointer_error("/flare_deg" if self.flare_deg is not None else "/amplitudes",
                                 f"(original + flare_deg) x amplitudes x omegas = {runs} time-domain runs; "
                                 f"at most {MAX_FLARE_RUNS}")
        return self


def _default_flare_deg() -> tuple[float, ...]:
    from solver.flare import DEFAULT_FLARE_DEG

    return tuple(DEFAULT_FLARE_DEG)


#: Largest lookup-table grid: speeds, headings, peak periods, regular-wave frequencies.
MAX_LOOKUP_SPEEDS, MAX_LOOKUP_HEADINGS, MAX_LOOKUP_TP, MAX_LOOKUP_OMEGAS = 100, 73, 60, 200
LookupSpeed = Annotated[float, Field(ge=0, le=MAX_SPEED_M_S, allow_inf_nan=False, strict=True)]
LookupSpeedKn = Annotated[float, Field(ge=0, le=MAX_SPEED_KN, allow_inf_nan=False, strict=True)]
LookupHeading = Annotated[float, Field(ge=0.0, le=180.0, allow_inf_nan=False, strict=True)]
AddedResistanceMethod = Literal[ADDED_RESISTANCE_METHODS]  # type: ignore[valid-type]


class LookupTableOptions(OptionsIn):
    """``analysis.options`` of ``kind = "lookup_table"`` (worker.lookup_chunks, solver.lookup): the
    grid of the table of mean added resistance per Hs^2 and the sea it is for. Every grid is
    strictly increasing; defaults 0-25 kn in 1 kn, 0-180 deg in 15 deg, Tp 3-20 s in 1 s."""

    speeds: list[LookupSpeed] | None = Field(None, min_length=1, max_length=MAX_LOOKUP_SPEEDS,
                                             description="ship speeds of the table (m/s)")
    speeds_kn: list[LookupSpeedKn] | None = Field(None, min_length=1, max_length=MAX_LOOKUP_SPEEDS,
                                                  description="ship speeds of the table (knots), instead of speeds")
    headings_deg: list[LookupHeading] | None = Field(
        None, min_length=1, max_length=MAX_LOOKUP_HEADINGS, description="relative wave headings beta (deg, 0-180: "
        "the hull is symmetric), 180 = head seas, 0 = following seas")
    tp: list[Annotated[float, Field(ge=1.0, le=40.0, allow_inf_nan=False, strict=True)]] | None = Field(
        None, min_length=1, max_length=MAX_LOOKUP_TP, description="peak periods Tp (s)")
    spectrum: Literal["jonswap", "ittc", "bretschneider"] = Field("jonswap", description="wave spectrum")
    gamma: Finite = Field(3.3, ge=1, le=20, description="JONSWAP peak enhancement factor (-)")
    spreading: SpreadingIn | None = Field(None, description="short-crested spreading (cos2s); omitted = long-crested")
    method: AddedResistanceMethod | list[AddedResistanceMethod] | None = Field(
        None, description="added-resistance method(s) tabulated, the first one answers queries; default the "
        "recommended method (solver.resistance.RECOMMENDED, now snnm)")
    calm_water: CalmWaterIn | None = Field(None, description="calm-water resistance table: the table then also "
                                           "answers added power and attainable speed")
    omegas: list[WaveFrequency] | None = Field(
        None, min_length=4, max_length=MAX_LOOKUP_OMEGAS, description="wave frequencies of the regular-wave runs "
        "(rad/s, increasing); default 40 from 0.6 omega_p of the longest Tp to 3 omega_p of the shortest")
    section_method: SectionMethod = Field("frank", description="sectional hydrodynamics: frank or lewis")

    @model_validator(mode="after")
    def _grid(self) -> "LookupTableOptions":
        if self.speeds is not None and self.speeds_kn is not None:
            raise _pointer_error("/speeds_kn", "give the speeds one way only: speeds and speeds_kn were both given")
        for name in ("speeds", "speeds_kn", "headings_deg", "tp", "omegas"):
            values = getattr(self, name) or []
            for j in range(1, len(values)):
                if values[j] <= values[j - 1]:
                    raise _pointer_error(f"/{name}/{j}", f"{name} must increase strictly: item {j} ({values[j]:g}) "
                                         f"is not above item {j - 1} ({values[j - 1]:g})")
        if self.calm_water is not None:
            speeds = self.speeds_m_s()
            lo, hi = self.calm_water.speeds[0], self.calm_water.speeds[-1]
            if min(speeds) < lo - 1e-9 or max(speeds) > hi + 1e-9:
                raise _pointer_error("/calm_water/speeds", f"the calm-water table ({lo:g}-{hi:g} m/s) must cover "
                                     f"the table's speeds ({min(speeds):g}-{max(speeds):g} m/s)")
        return self

    def speeds_m_s(self) -> list[float]:
        """The table's speeds in m/s (default 0-25 kn in 1 kn)."""
        from solver.lookup import DEFAULT_SPEEDS_KN

        if self.speeds is not None:
            return list(self.speeds)
        return [v * KNOT for v in (self.speeds_kn if self.speeds_kn is not None else DEFAULT_SPEEDS_KN)]


OPTIONS_MODELS: dict[str, type[OptionsIn]] = {
    "frequency_domain": FrequencyDomainOptions, "time_domain": TimeDomainOptions, "flare_study": FlareStudyOptions,
    "lookup_table": LookupTableOptions,
}


def _options_error(kind: str, options: dict[str, Any]) -> PydanticCustomError | None:
    """The first error of ``options`` against the model of ``kind`` (pointer below ``/options``)."""
    from pydantic import ValidationError

    model = OPTIONS_MODELS.get(kind)
    if model is None:
        return None
    from api.problems import validation_message  # the API's words for every pydantic error

    try:
        model.model_validate(options)
    except ValidationError as exc:
        err = exc.errors()[0]
        pointer = join_pointer("/options", *err["loc"]) + (err.get("ctx") or {}).get("pointer", "")
        whole = not err["loc"] and err["type"] != "case_error"  # the words of an empty loc are the body's
        return _pointer_error(pointer, f"options: {err['msg']}" if whole else validation_message(err, model))
    return None


#: ``analysis.options``: validated as an object here and against the model of the case's kind by
#: :func:`_options_error`; documented (JSON schema) as one of the models of :data:`OPTIONS_MODELS`.
OptionsObject = Annotated[
    dict[str, Any], BeforeValidator(lambda value: value, json_schema_input_type=Union[tuple(OPTIONS_MODELS.values())]),
]


class AnalysisIn(Wire):
    """What to compute; ``options`` depend on the kind and may carry any extra fields."""

    kind: Literal["frequency_domain", "time_domain", "flare_study", "lookup_table"] = Field(
        "frequency_domain", description="analysis kind: " + ", ".join(AVAILABLE_KINDS))
    options: OptionsObject = Field(
        default_factory=dict, description="kind-specific options (SI units): the known names are checked "
        "against the model of the kind (" + ", ".join(f"{kind}: {model.__name__}" for kind, model in OPTIONS_MODELS.items())
        + "); other names pass through")

    @field_validator("options")
    @classmethod
    def _storable_options(cls, value: dict[str, Any]) -> dict[str, Any]:
        bad = _first_bad_option(value, "", 0)
        if bad is not None:
            raise _pointer_error(*bad)
        return value

    @model_validator(mode="after")
    def _kind_available_and_options_valid(self) -> "AnalysisIn":
        if self.kind not in AVAILABLE_KINDS:
            raise _pointer_error("/kind", f"analysis kind {self.kind!r} is not available in this version; "
                                 f"use one of {', '.join(AVAILABLE_KINDS)}")
        error = _options_error(self.kind, self.options)
        if error is not None:
            raise error
        return self


#: Deepest nesting accepted in ``analysis.options`` (the real options nest 3 levels).
MAX_OPTIONS_DEPTH = 16


def _unstorable_text(text: str) -> str | None:
    """Why ``text`` cannot be stored (None when it can): PostgreSQL text/JSONB refuses the NUL
    character, and UTF-8 cannot encode a lone surrogate (``"\\ud800"`` in the JSON)."""
    if "\x00" in text:
        return "the NUL character"
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return "a lone surrogate escape (\\ud800-\\udfff without its pair): it is not unicode text and cannot be stored"
    return None


def _first_bad_option(value: Any, pointer: str, depth: int) -> tuple[str, str] | None:
    """(pointer, message) of the first value in ``options`` that cannot be stored: NaN or
    Infinity, text with a NUL character or a lone surrogate (:func:`_unstorable_text`), or too
    deep nesting. A bad name points at the object holding it (the pointer must not repeat it)."""
    if isinstance(value, float) and not math.isfinite(value):
        return pointer, "options must not contain NaN or Infinity"
    if isinstance(value, str):
        reason = _unstorable_text(value)
        return None if reason is None else (pointer, f"options must not contain {reason}")
    if isinstance(value, dict):
        items: Any = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return None
    if depth >= MAX_OPTIONS_DEPTH:
        return pointer, f"options nest too deeply: at most {MAX_OPTIONS_DEPTH} levels"
    for key, item in items:
        reason = _unstorable_text(key) if isinstance(key, str) else None
        if reason is not None:
            return pointer, f"option names must not contain {reason}"
        found = _first_bad_option(item, join_pointer(pointer, key), depth + 1)
        if found is not None:
            return found
    return None


class SpreadingIn(Wire):
    kind: Literal["cos2s", "cosn", "long_crested", "none"] = Field(
        "cos2s", description="directional spreading function: cos^2s, cos^n, or none (long-crested)")
    s: Finite | None = Field(None, gt=0, description="spreading exponent s of cos^2s (default 10)")
    n: Finite | None = Field(None, gt=0, description="spreading exponent n of cos^n")
    step_deg: Finite = Field(10.0, ge=0.5, le=45.0, description="direction step of the discretisation (deg)")

    @model_validator(mode="after")
    def _exponent(self) -> "SpreadingIn":
        if self.kind == "cos2s" and self.s is None:
            self.s = 10.0
        if self.kind == "cosn" and self.n is None:
            raise _pointer_error("/n", "spreading: a cosn spreading needs the exponent n")
        return self


Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
WaveHeight = Annotated[float, Field(gt=0, le=MAX_WAVE_HEIGHT_M, allow_inf_nan=False, strict=True)]
#: Shortest wave period accepted, s: 0.01 s is a 0.16 mm deep-water wave, below any basin's;
#: 5e-324 s made solver.spectra divide by an underflowed g Tp^2 / (2 pi) (a 500).
MIN_PERIOD_S = 0.01
Period = Annotated[float, Field(ge=MIN_PERIOD_S, le=MAX_PERIOD_S, allow_inf_nan=False, strict=True)]


class SeaStateIn(Wire):
    """An irregular sea state (spectrum + heading) for short-term statistics.

    Parameters by spectrum: ``jonswap`` hs, tp, gamma (3.3), sigma_a (0.07), sigma_b (0.09);
    ``ittc``/``bretschneider`` hs and one of tp, tz, t1; ``pierson_moskowitz`` hs or wind_speed;
    ``ochi_hubble`` hs1, tp1, lambda1, hs2, tp2, lambda2; ``tabulated`` omega (rad/s) and
    s (m^2 s/rad). Checked in full by ``solver.spectra.spectrum_from_dict``.
    """

    name: Label = Field(description="label used in the result")
    spectrum: Literal["jonswap", "pierson_moskowitz", "bretschneider", "ittc", "ochi_hubble", "tabulated"] = Field(
        "jonswap", description="wave spectrum")
    hs: WaveHeight | None = Field(None, description="significant wave height Hs (m)")
    tp: Period | None = Field(None, description="peak period Tp (s)")
    tz: Period | None = Field(None, description="zero-crossing period Tz (s), ITTC/Bretschneider")
    t1: Period | None = Field(None, description="mean period T1 (s), ITTC/Bretschneider")
    gamma: Finite | None = Field(None, ge=1, le=100, description="JONSWAP peak enhancement factor gamma (-)")
    sigma_a: Positive | None = Field(None, description="JONSWAP width below the peak (-), default 0.07")
    sigma_b: Positive | None = Field(None, description="JONSWAP width above the peak (-), default 0.09")
    normalisation: Literal["exact", "dnv"] | None = Field(
        None, description="JONSWAP scaling: 'exact' (m0 = Hs^2/16 numerically) or 'dnv' (DNV-RP-C205 factor)")
    wind_speed: Finite | None = Field(None, gt=0, le=MAX_SPEED_M_S, description="Pierson-Moskowitz wind speed at 19.5 m (m/s)")
    hs1: WaveHeight | None = Field(None, description="Ochi-Hubble swell Hs (m)")
    tp1: Period | None = Field(None, description="Ochi-Hubble swell Tp (s)")
    lambda1: Positive | None = Field(None, description="Ochi-Hubble swell shape (-)")
    hs2: WaveHeight | None = Field(None, description="Ochi-Hubble wind-sea Hs (m)")
    tp2: Period | None = Field(None, description="Ochi-Hubble wind-sea Tp (s)")
    lambda2: Positive | None = Field(None, description="Ochi-Hubble wind-sea shape (-)")
    omega: list[Finite] | None = Field(None, max_length=2000, description="tabulated spectrum: frequencies (rad/s)")
    s: list[Finite] | None = Field(None, max_length=2000, description="tabulated spectrum: S(omega) (m^2 s/rad)")
    heading_deg: Heading = Field(180.0, description="mean wave heading beta (deg), 180 = head seas")
    spreading: SpreadingIn | None = Field(None, description="short-crested spreading; omitted = long-crested")
    duration_s: Finite = Field(3600.0, gt=0, le=MAX_DURATION_S, description="exposure duration for extremes (s)")

    @model_validator(mode="after")
    def _spectrum_parameters(self) -> "SeaStateIn":
        from solver.errors import SolverError
        from solver.spectra import spectrum_from_dict

        try:
            spectrum_from_dict(self.model_dump(exclude_none=True), pointer="")
        except SolverError as exc:
            raise _pointer_error(exc.pointer, str(exc)) from None
        except ArithmeticError:  # extreme but in-range parameters: a 422, never a 500
            raise _pointer_error("", "the spectrum parameters of this sea state are out of the range "
                                 "the spectrum can be evaluated in (check hs and the periods)") from None
        return self


class PointIn(Wire):
    """A point on the ship for motions, relative motion, deck wetness and slamming."""

    name: Label = Field(description="label used in the result")
    x: Length = Field(description="from the AP, forward positive (m)")
    y: Length = Field(0.0, description="to port (m)")
    z: Length = Field(description="above the baseline (m)")
    freeboard: Finite | None = Field(None, ge=0, le=MAX_LENGTH_M, description="freeboard at the point for deck wetness (m)")
    local_draft: Finite | None = Field(None, ge=0, le=MAX_LENGTH_M, description="local draft for slamming (m)")
    propeller_tip_immersion: Finite | None = Field(
        None, ge=0, le=MAX_LENGTH_M, description="immersion of the propeller tip below the calm waterline, for emergence (m)")
    swell_up: Positive | None = Field(None, description="dynamic swell-up factor on the relative motion (-)")
    vertical_acceleration_limit: Positive | None = Field(
        None, description="vertical acceleration limit for exceedance rates (m/s^2), default 0.2 g")
    lateral_acceleration_limit: Positive | None = Field(
        None, description="lateral acceleration limit for exceedance rates (m/s^2), default 0.1 g")


class CaseIn(Wire):
    """A case: the body of ``POST /v1/jobs``, the file of ``seakeep solve``, the stored spec.

    Give the hull either inline (``hull`` + ``mass``) or by ``hull_id`` of a registered hull.
    """

    hull_id: str | None = Field(None, min_length=1, max_length=64, pattern=r"^[A-Za-z0-9_-]+$", description="id of a hull registered with POST /v1/hulls")
    hull: HullIn | None = Field(None, description="inline hull (instead of hull_id)")
    mass: MassIn | None = Field(None, description="mass properties (with an inline hull)")
    environment: EnvironmentIn = Field(default_factory=EnvironmentIn, description="water properties")
    conditions: ConditionsIn | None = Field(None, description="speeds, headings, wave frequencies")
    analysis: AnalysisIn = Field(default_factory=AnalysisIn, description="analysis kind and options")
    sea_states: list[SeaStateIn] = Field(default_factory=list, description="irregular sea states")
    points: list[PointIn] = Field(default_factory=list, description="points for derived responses")
    force: Strict = Field(False, description="run again even if an identical case exists (true or false)")

    @model_validator(mode="after")
    def _hull_one_way(self) -> "CaseIn":
        if self.hull_id is not None and (self.hull is not None or self.mass is not None):
            raise _pointer_error("/hull_id", "give either hull_id or an inline hull + mass, not both")
        if self.hull_id is None:
            if self.hull is None:
                raise _pointer_error("/hull", "a hull is required: give an inline hull (with mass) or hull_id")
            if self.mass is None:
                raise _pointer_error("/mass", "mass properties are required with an inline hull (at least vcg)")
        if self.analysis.kind == "frequency_domain" and self.conditions is None:
            raise _pointer_error("/conditions", "a frequency_domain analysis needs conditions "
                                 "(speeds, headings_deg, omegas or wavelength_ratios)")
        return self


class HullRegistrationIn(Wire):
    """The body of ``POST /v1/hulls``."""

    hull: HullIn = Field(description="hull geometry")
    mass: MassIn = Field(description="mass properties")
    environment: EnvironmentIn = Field(default_factory=EnvironmentIn, description="water for the hydrostatics")


# ------------------------------------------------------------------ limits and names
def check_limits(case: CaseIn | HullRegistrationIn, settings: Settings) -> list[dict[str, str]]:
    """Size limits of the settings that ``case`` exceeds, as problem ``errors`` items."""
    errors: list[dict[str, str]] = []

    def over(pointer: str, what: str, n: int, limit: int) -> None:
        if n > limit:
            errors.append({"pointer": pointer, "detail": f"too many {what}: {n} given, the limit is {limit}"})

    hull = case.hull
    if hull is not None:
        over("/hull/stations", "stations", len(hull.stations), settings.max_stations)
        for i, s in enumerate(hull.stations):
            over(f"/hull/stations/{i}/offsets", f"offset points at station {i}", len(s.offsets),
                 settings.max_points_per_station)
    cond = getattr(case, "conditions", None)
    if cond is not None:
        name = "omegas" if cond.omegas is not None else "wavelength_ratios"
        over(f"/conditions/{name}", "wave frequencies", cond.n_waves, settings.max_omegas)
        speed_name = next((n for n in ("speeds", "speeds_kn", "froude_numbers") if getattr(cond, n) is not None), None)
        n_speeds = len(getattr(cond, speed_name)) if speed_name else 1
        if speed_name:
            over(f"/conditions/{speed_name}", "speeds", n_speeds, settings.max_speeds)
        over("/conditions/headings_deg", "headings", len(cond.headings_deg), settings.max_headings)
        if not errors:
            over("/conditions", "cases (speeds x headings x frequencies)",
                 n_speeds * len(cond.headings_deg) * cond.n_waves, settings.max_cases_per_job)
        analysis = getattr(case, "analysis", None)
        if not errors and analysis is not None and analysis.kind == "frequency_domain":
            from api.results.limits import result_size_errors  # the stored result's size, estimated

            errors += result_size_errors(n_speeds, len(cond.headings_deg), cond.n_waves, analysis.options,
                                         len(hull.stations) if hull is not None else 0, settings)
    sea_states, points = getattr(case, "sea_states", None) or [], getattr(case, "points", None) or []
    n_errors = len(errors)
    over("/sea_states", "sea states", len(sea_states), settings.max_sea_states)
    over("/points", "points", len(points), settings.max_points)
    if len(errors) == n_errors:  # each point is evaluated in each sea state
        over("/points", "sea states x points", len(sea_states) * len(points), settings.max_sea_state_points)
    return errors


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The wire model an annotation holds (``X``, ``X | None``, ``list[X]``, ``Annotated[X, ...]``)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        model = _model_in(arg)
        if model is not None:
            return model
    return None


def allowed_fields(loc: tuple[Any, ...] | list[Any], root: type[BaseModel] | None = None) -> list[str]:
    """Field names allowed in the object at ``loc`` of a body of model ``root`` (default
    :class:`CaseIn`), for 'unknown field' messages: [] where ``loc`` leaves the models (free-form
    objects such as ``analysis.options``, whose models are applied per kind)."""
    model: type[BaseModel] | None = root or CaseIn
    for part in loc:
        if isinstance(part, int):  # an item of a list
            continue
        field = model.model_fields.get(part) if model is not None else None
        if field is None:
            return []
        model = _model_in(field.annotation)
    return list(model.model_fields) if model is not None else []
