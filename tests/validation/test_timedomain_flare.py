"""Bow-flare study on the S175 at the added-resistance peak (Fang, Lee & Huang 2013, section 4).

S175 (shared/validation offsets, continued to the 15.4 m deck with the slope of their top
segment), head waves, Fn 0.25, lambda/L = 1.1, a = 2 m; flare changes -5, 3, 5, 7, 10, 15 deg
over the forward 40 % of the hull (solver.flare.flare_variant).

What this model shows: the change of the total quasi-mean added resistance is monotonic in
the flare angle, and zero flare change is the original hull. Its sign is the opposite of the
paper's conclusion (there the resistance increases with flare): here the extra buoyancy and
damping of the flared bow on immersion reduce heave and pitch at resonance more than the wider
immersed sections add radiated energy (in shorter waves, lambda/L = 0.9, the same model does
give more resistance with more flare: benchmarks/timedomain.py prints the sweep). That
disagreement is recorded by the strict xfail below, so that a model change which reproduces the
paper's trend at this wave length is noticed. Both definitions of F_A(t) are checked: the
Gerritsma-Beukelman radiated energy (default) and the direct pressure integration
(``added_resistance="pressure"``); the latter gives the same sign (at a = 2 m, +15 deg: -4.5 %
against -3.4 %), so the disagreement is not a matter of how eq. 15 is read. (The paper's own
eq. 15, ``added_resistance="salvesen"``, and the paper's ship are in test_fang2013.py.)

The two effects of the flare, separated (``motions="linear"``: heave and pitch of the calm-water
equations, F_A(t) on the instantaneous wetted hull along that motion): with the motions held at
their linear values the flare raises the quasi-mean monotonically (measured at a = 2 m, +15 deg:
+18.5 % radiated energy, +10.5 % pressure; -5 deg: -4.4 % / -3.0 %), the trend the paper reports;
the coupled model's net decrease therefore means that the flare's effect through the motions (its
extra buoyancy and damping on immersion) outweighs its direct effect. (With the radiated-energy
F_A this mode is not an energy balance: instantaneous b33 along motions solved with calm b33; it
raises the original hull's sigma itself, 14.49 against 13.03 coupled, so the pressure F_A is the
cleaner measure of the direct effect.) The motions themselves must not
depend on the above-water form in that mode (checked to 1e-9).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from seakeep.hull_files import load_reference_hull
from solver.flare import DEFAULT_FLARE_DEG, flare_study
from solver.mass import MassProperties

G = 9.80665
RHO = 1025.0

pytestmark = pytest.mark.slow


def _s175(validation_dir):
    """S175 hull, loading, speed at Fn 0.25 and the wave frequency of lambda/L 1.1."""
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    return hull, mass, 0.25 * math.sqrt(G * hull.lpp), math.sqrt(2 * math.pi * G / (1.1 * hull.lpp))


def _run(validation_dir, **options):
    hull, mass, speed, omega = _s175(validation_dir)
    return flare_study(hull, mass, flare_deg=DEFAULT_FLARE_DEG, amplitudes=[2.0], omegas=[omega], speed=speed,
                       rho=RHO, g=G, deck_z=15.4, **options)


@pytest.fixture(scope="module", params=["radiated_energy", "pressure"])
def study(validation_dir, request):
    return _run(validation_dir, added_resistance=request.param)


#: REGRESSION BAND, NOT REFERENCE DATA: the flare's direct effect at +15 deg (motions="linear",
#: a = 2 m), % over the original hull, as this model itself computed it (benchmarks/timedomain.py
#: section 4, the README's figures). It pins the model's own output (asserted within 1.5 points),
#: so it catches a change of the model, not a disagreement with the paper or with measurements;
#: a deliberate model change that moves it re-records it, stating why. Re-recorded for the
#: deck-edge cap (issue 14: no buoyancy or added mass above the deck edge, which the bow takes
#: under every cycle at a = 2 m; before, the sides were continued vertically): the pressure F_A
#: then no longer counts the flare above the 15.4 m deck (13.15 -> 10.52); radiated 17.27 -> 18.50.
DIRECT_EFFECT_15 = {"radiated_energy": 18.50, "pressure": 10.52}


@pytest.fixture(scope="module", params=["radiated_energy", "pressure"])
def direct_effect(validation_dir, request):
    return request.param, _run(validation_dir, added_resistance=request.param, motions="linear")


def _increase(study) -> np.ndarray:
    return np.array(study["increase_pct"])[:, 0, 0]


def test_flare_effect_is_monotonic_in_the_flare_angle(study):
    flare = np.array(study["flare_deg"])
    inc = _increase(study)
    order = np.argsort(flare)
    steps = np.diff(inc[order])
    assert np.all(steps > 0) or np.all(steps < 0), inc
    # a real effect, not round-off: the 15 deg variant differs by more than 1 %
    assert abs(inc[flare == 15.0][0]) > 1.0


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="this strip model gives less added resistance with more flare (see module docstring)")
def test_added_resistance_increases_with_flare_as_fang_et_al_conclude(study):
    flare = np.array(study["flare_deg"])
    inc = _increase(study)
    assert np.all(np.diff(inc[np.argsort(flare)]) > 0)


def test_with_linear_motions_the_flare_raises_the_added_resistance_monotonically(direct_effect):
    # the flare's direct effect (module docstring): increasing with the angle, -5 deg below the
    # original; +15 deg within 1.5 points of the model's own recorded value (DIRECT_EFFECT_15: a
    # regression band, not reference data)
    f_a, study = direct_effect
    flare = np.array(study["flare_deg"])
    inc = _increase(study)
    assert np.all(np.diff(inc[np.argsort(flare)]) > 0), inc
    assert inc[flare == -5.0][0] < 0
    assert inc[flare == 15.0][0] == pytest.approx(DIRECT_EFFECT_15[f_a], abs=1.5)


def test_with_linear_motions_the_motions_do_not_see_the_flare(validation_dir):
    # the same heave and pitch for every variant: only F_A sees the above-water form
    from solver.flare import flare_variant
    from solver.timedomain import simulate

    hull, mass, speed, omega = _s175(validation_dir)
    runs = [simulate(h, mass, amplitude=2.0, omega=omega, speed=speed, rho=RHO, g=G, motions="linear",
                     duration=30 * 2 * math.pi / (omega + omega**2 * speed / G), analysis_periods=5)
            for h in (hull, flare_variant(hull, 15.0, deck_z=15.4))]
    np.testing.assert_allclose(runs[1].heave, runs[0].heave, rtol=0, atol=1e-9 * np.abs(runs[0].heave).max())
    np.testing.assert_allclose(runs[1].pitch, runs[0].pitch, rtol=0, atol=1e-9 * np.abs(runs[0].pitch).max())
    assert runs[1].quasi_mean_added_resistance > 1.05 * runs[0].quasi_mean_added_resistance
