"""Units and long names of result quantities: one table for the netCDF variables (and docs).

Patterns match the dotted path of an array (``raos.heave.amplitude``); the first match wins.
Units follow UDUNITS spelling as CF asks (``m s-1``, ``rad s-1``); RAO amplitudes are per unit
wave amplitude (DESIGN.md section 2).
"""
from __future__ import annotations

from fnmatch import fnmatchcase

#: (pattern, units, long_name)
QUANTITIES: tuple[tuple[str, str, str], ...] = (
    ("raos.omega_e", "rad s-1", "encounter frequency"),
    ("raos.wavelength_ratio", "1", "wave length over Lpp"),
    ("raos.surge.amplitude", "m m-1", "surge amplitude per unit wave amplitude"),
    ("raos.sway.amplitude", "m m-1", "sway amplitude per unit wave amplitude"),
    ("raos.heave.amplitude", "m m-1", "heave amplitude per unit wave amplitude"),
    ("raos.roll.amplitude", "rad m-1", "roll amplitude per unit wave amplitude"),
    ("raos.pitch.amplitude", "rad m-1", "pitch amplitude per unit wave amplitude (bow down positive)"),
    ("raos.yaw.amplitude", "rad m-1", "yaw amplitude per unit wave amplitude"),
    ("raos.*.phase_deg", "degree", "phase lead relative to the incident wave crest at the CG"),
    ("raos.*_over_k_zeta", "1", "rotation amplitude per wave slope k zeta_a"),
    ("raos.roll_damping.b44_viscous", "N m s rad-1", "linearised viscous roll damping"),
    ("added_resistance.methods.*.raw_per_zeta2", "N m-2", "mean added resistance per wave amplitude squared"),
    ("added_resistance.methods.*.sigma_aw", "1", "added resistance coefficient R_aw / (rho g zeta_a^2 B^2 / L)"),
    ("added_resistance.methods.*.valid", "1", "1 where the method is defined, 0 where not (value 0 there)"),
    ("added_resistance.spread.min.raw_per_zeta2", "N m-2", "smallest mean added resistance per wave amplitude "
     "squared of the methods valid at this point"),
    ("added_resistance.spread.max.raw_per_zeta2", "N m-2", "largest mean added resistance per wave amplitude "
     "squared of the methods valid at this point"),
    ("added_resistance.spread.min.sigma_aw", "1", "smallest added resistance coefficient of the methods valid "
     "at this point"),
    ("added_resistance.spread.max.sigma_aw", "1", "largest added resistance coefficient of the methods valid "
     "at this point"),
    ("sea_states.*.mean_added_resistance_spread.min", "N", "smallest mean added resistance in the sea state of "
     "the methods defined there"),
    ("sea_states.*.mean_added_resistance_spread.max", "N", "largest mean added resistance in the sea state of "
     "the methods defined there"),
    ("sections.a*", "kg m-1", "sectional added mass per unit length"),
    ("sections.b*", "kg s-1 m-1", "sectional damping per unit length"),
    ("lookup_table.r_aw_per_hs2.*", "N m-2", "mean added resistance in irregular seas per significant wave "
     "height squared: R_aw = Hs^2 * value"),
    ("lookup_table.defined.*", "1", "1 where the method is defined at this node, 0 where not (value 0 there)"),
    ("lookup_table.r_aw_per_hs2_spread.min", "N m-2", "smallest mean added resistance per Hs^2 at this node of "
     "the methods defined there (the spread of the methods)"),
    ("lookup_table.r_aw_per_hs2_spread.max", "N m-2", "largest mean added resistance per Hs^2 at this node of "
     "the methods defined there (the spread of the methods)"),
)
#: Coordinates: name -> (units, long_name, CF standard_name or "")
COORDINATES: dict[str, tuple[str, str, str]] = {
    "speed": ("m s-1", "forward speed", "platform_speed_wrt_sea_water"),
    "heading_deg": ("degree", "wave heading beta: from the ship's forward axis to the wave travel "
                    "direction; 180 = head seas, 0 = following seas", ""),
    "omega": ("rad s-1", "wave angular frequency", ""),
    "omegas": ("rad s-1", "wave angular frequency", ""),
    "flare_deg": ("degree", "bow flare change", ""),
    "amplitudes": ("m", "wave amplitude", ""),
    "t": ("s", "time", "time"),
    "tp": ("s", "peak period of the wave spectrum", "sea_surface_wave_period_at_variance_spectral_density_maximum"),
    "x": ("m", "x from the aft perpendicular, forward positive", ""),
}


def describe(name: str) -> tuple[str, str]:
    """(units, long_name) of the array called ``name`` (``("", name)`` when not in the table)."""
    for pattern, units, long_name in QUANTITIES:
        if fnmatchcase(name, pattern):
            return units, long_name
    return "", name
