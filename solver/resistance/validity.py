"""Where each added-resistance method applies, by heading and speed (issue 15).

One table, :data:`RANGES`, read by :func:`solver.resistance.added_resistance` to set each
method's ``valid`` mask (False: value 0 there, a warning names the cases); the frequency band of
the radiated-energy methods in following seas (|w_e| sqrt(L/g) < 0.5) is a separate rule,
:func:`solver.resistance.gerritsma_beukelman.radiated_energy_valid`, and STAwave-2's +-45 deg
sector is :data:`solver.resistance.stawave2.HEAD_SEA_SECTOR_DEG`.

Waves from abaft the beam at speed (cos b > 0 with b = 180 deg head seas, U > 0):

* ``gerritsma_beukelman`` and ``salvesen``: derived for head seas (Gerritsma & Beukelman 1972;
  Salvesen 1978), extended to oblique waves through the factor -k cos b / w_e of the incident
  wave gradient (Loukakis & Sclavounos 1978, J. Ship Res. 22(1)). With the waves overtaking the
  ship that factor turns the radiated energy into a thrust: S175, b = 30 deg, Fn 0.15, both
  negative over the whole curve (G&B down to -8.8, Salvesen -9.9, against +7.3 / +6.0 at the
  head-sea peak), while model tests in quartering seas show a small positive added resistance
  (the S175 seed study, AQWA against Fujii's tank tests: peak at lambda/L 0.7, much smaller than
  in head seas; Liu & Papanikolaou 2020, Ocean Eng. 206, section 5.3, fit their following-sea
  branch to such measurements). Not valid there.
* ``faltinsen_short_wave``: the forward-speed factor 1 + 2 w U / g of Faltinsen et al. (1980)
  is derived for waves from ahead; from abaft it makes the stern thrust grow with speed. Not
  valid there (``combined`` uses the Liu & Papanikolaou 2020 form of the speed term instead).
* ``boese`` (a pressure integration along the relative waterline, no cos b factor), ``snnm``
  (any heading by construction), ``combined`` (SNNM's motion part there): valid.

At zero speed every method is valid at every heading: the mean drift force then points along
the wave direction, so a negative R_aw in following seas (a push from astern) is physical.
"""
from __future__ import annotations

import numpy as np

__all__ = ["AFT_AT_SPEED_INVALID", "RANGES", "heading_speed_valid"]

#: method -> where it applies (text for docs and warnings, with the reference)
RANGES: dict[str, str] = {
    "gerritsma_beukelman": "head to beam seas at any speed, any heading at zero speed "
                           "(Gerritsma & Beukelman 1972; Loukakis & Sclavounos 1978)",
    "salvesen": "head to beam seas at any speed, any heading at zero speed (Salvesen 1978)",
    "boese": "any heading and speed (Boese 1970; waterline pressure)",
    "faltinsen_short_wave": "head to beam seas at any speed, any heading at zero speed (Faltinsen et al. 1980)",
    "snnm": "any heading and speed (Liu & Papanikolaou 2020)",
    "stawave2": "within 45 deg of head seas (ITTC 7.5-04-01-01.1 / ISO 15016)",
    "combined": "any heading and speed",
}
#: methods not valid for waves from abaft the beam at speed (module docstring)
AFT_AT_SPEED_INVALID = frozenset({"gerritsma_beukelman", "salvesen", "faltinsen_short_wave"})


def heading_speed_valid(method: str, speeds: np.ndarray, headings_deg: np.ndarray) -> np.ndarray:
    """bool (n_s, n_h, 1): True where ``method`` applies by heading and speed (module docstring).

    Parameters
    ----------
    method : a name of :data:`solver.resistance.METHODS`;  speeds : (n_s,) m/s;
    headings_deg : (n_h,) deg, 180 = head seas.
    """
    u = np.asarray(speeds, dtype=float)[:, None, None]
    cb = np.cos(np.deg2rad(np.asarray(headings_deg, dtype=float)))[None, :, None]
    if method in AFT_AT_SPEED_INVALID:
        return ~((cb > 1e-9) & (u > 0.0))
    return np.ones((u.shape[0], cb.shape[1], 1), dtype=bool)
