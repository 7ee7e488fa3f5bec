"""Long-wave limits of every added-resistance method (issue 15), on the container example.

Theory: in waves long against the hull the ship contours the wave (heave -> 1, pitch -> the wave
slope), so the section's velocity relative to the water is O(k^2 L) + O(k d) and a method built
on it (radiated energy, Salvesen's momentum form, Boese's waterline) falls at least like k^3,
sigma_aw ~ (L / lambda)^3 or faster (k^4 measured for G&B). The restrained hull's diffraction
alone (Salvesen's R_7) is O(k^2): a method that keeps it without the motion-wave interaction
decays only like (L / lambda)^2 (the defect: S175 0 kn sigma 0.47 at lambda/L 6, 0.19 at 10).
The empirical methods (SNNM, STAwave-2, Faltinsen's asymptote) decay exponentially there.
The same limits on the S175 offsets: tests/validation/test_s175_added_resistance.py.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from solver.hull import hull_from_dict
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.resistance import METHODS, added_resistance
from solver.strip import solve_strip

CASE = Path(__file__).resolve().parents[2] / "examples" / "container-case.json"
RHO, G = 1025.0, 9.81
RATIOS = np.array([3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0])
#: |sigma_aw| <= SIGMA_AT_3 (3 / (lambda/L))^3 for lambda/L >= 3: the k^3 bound of the docstring with the
#: largest value at lambda/L 3 measured on the container ship (0.074, G&B at 20 kn) times 2
SIGMA_AT_3 = 0.15


def _container():
    spec = json.loads(CASE.read_text())
    hull = hull_from_dict(spec["hull"])
    m = spec["mass"]
    h = hydrostatics(hull, vcg=m["vcg"], rho=RHO, g=G)
    mass = MassProperties(h.displacement, m["lcg"], m["vcg"], m["kxx"], m["kyy"], m["kzz"])
    return hull, mass


@pytest.fixture(scope="module")
def long_waves():
    hull, mass = _container()
    omegas = np.sqrt(2 * np.pi * G / (RATIOS * hull.lpp))
    st = solve_strip(hull, mass, speeds=[0.0, 10.2889], headings_deg=[180.0, 150.0], omegas=omegas, rho=RHO, g=G)
    return added_resistance(st, hull, rho=RHO, g=G)


@pytest.mark.parametrize("name", METHODS)
def test_every_method_vanishes_at_least_like_k_cubed(long_waves, name):
    sig = np.abs(np.where(long_waves.valid[name], long_waves.sigma_aw[name], 0.0))
    bound = SIGMA_AT_3 * (3.0 / RATIOS) ** 3
    assert np.all(sig <= bound[None, None, :]), (name, np.round(sig, 4))


def test_salvesen_motion_term_cancels_its_diffraction_part(long_waves):
    # R_7 (restrained hull) is O(k^2); the motion-motion and motion-wave terms cancel it as the hull
    # contours the wave: the total is below 5 % of R_7 from lambda/L 6 on (measured <= 1 %)
    total = long_waves.methods["salvesen"]
    r7 = long_waves.parts["salvesen"]["diffraction_r7"]
    far = RATIOS >= 6.0
    assert np.all(np.abs(total[..., far]) <= 0.05 * np.abs(r7[..., far]))
    # and R_7 itself is the O(k^2) term it should be: sigma(20) / sigma(10) within 20 % of 1/4
    i10, i20 = int(np.flatnonzero(RATIOS == 10.0)[0]), int(np.flatnonzero(RATIOS == 20.0)[0])
    assert r7[0, 0, i20] / r7[0, 0, i10] == pytest.approx(0.25, rel=0.2)


def test_salvesen_equals_gerritsma_beukelman_at_zero_speed_near_the_peak():
    # at U = 0 the three parts of Salvesen's form are those of the radiated-energy form (module
    # docstring of solver.resistance.salvesen); they differ only by the strip integration of the
    # exciting force against the relative-motion wave: within 6 % where sigma > 20 % of the peak
    hull, mass = _container()
    ratios = np.linspace(0.3, 2.0, 18)
    omegas = np.sqrt(2 * np.pi * G / (ratios * hull.lpp))
    st = solve_strip(hull, mass, speeds=[0.0], headings_deg=[180.0], omegas=omegas, rho=RHO, g=G)
    ar = added_resistance(st, hull, rho=RHO, g=G, methods=["gerritsma_beukelman", "salvesen"])
    gb, sal = ar.sigma_aw["gerritsma_beukelman"][0, 0], ar.sigma_aw["salvesen"][0, 0]
    core = gb > 0.2 * gb.max()
    assert sal[core] == pytest.approx(gb[core], rel=0.06)
