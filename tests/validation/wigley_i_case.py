"""The measured Wigley I case of the added-resistance validation (Journee 1992): Fn 0.3, head seas,
lambda/L 0.5-2.5, one strip-theory run shared by the tests that check methods against its measured
sigma_aw peak (tests/validation is not a package: the tests import this module by name)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from solver.generators import wigley
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.resistance import added_resistance
from solver.strip import solve_strip

RHO, G = 1000.0, 9.81
#: wavelength ratios lambda/L of the run
RATIOS = np.linspace(0.5, 2.5, 41)


def measured_peak(validation_dir: Path) -> float:
    """The measured sigma_aw peak of Wigley I at Fn 0.3 (wigley/journee1992_measured.csv)."""
    for ln in (validation_dir / "wigley" / "journee1992_measured.csv").read_text().splitlines():
        cells = ln.split(",")
        if len(cells) == 6 and cells[0] == "I" and cells[2] == "sigma_aw_peak" and cells[3] == "0.3":
            return float(cells[5])
    raise AssertionError("Wigley I sigma_aw peak not found")


def added_resistance_of_wigley_i(**options: Any):
    """``solver.resistance.added_resistance`` of the case (``options`` passed on: methods, ...)."""
    hull = wigley("journee_I")
    h = hydrostatics(hull, vcg=0.17, rho=RHO, g=G)
    mass = MassProperties(h.displacement, h.lcb, 0.17, 0.105, 0.75, 0.75)
    omegas = np.sqrt(2 * np.pi * G / (RATIOS * 3.0))
    st = solve_strip(hull, mass, speeds=[0.3 * np.sqrt(G * 3.0)], headings_deg=[180.0], omegas=omegas, rho=RHO, g=G,
                     roll_damping={"method": "fraction", "fraction": 0.05})
    return added_resistance(st, hull, rho=RHO, g=G, **options)
