"""Regression record of the S175 nonlinear time domain before the speed work (issue 7).

The optimisation of the draft tables and the time stepping must not change the physics: this
records heave and pitch first harmonics (Ozdemir & Barlas 2016 eq. 13-14) and the quasi-mean
added resistance (Fang, Lee & Huang 2013 eq. 16) of short S175 runs, taken with the code
before that work (commit 6de449e), and asks for them within a relative 1e-6. That tolerance
is far below any modelling effect (the flare changes move F_A by ~1e-2) but above the
round-off of reordered floating-point sums over strips and levels (~1e-12 per step, grown
over 600 RK4 steps of a lightly damped oscillator).

Re-recorded once for an intended physics change: the pitch moment of the longitudinal
Froude-Krylov force (as the frequency domain's, commit 04d34b8) added to the time-domain pitch
excitation. The old record is reproduced to round-off with that term switched off; with it, per
case heave X1 -1.3..-1.7 %, pitch X1 -1.9..-2.1 %, phases within 0.3 deg, quasi-mean and max
F_A -3.4..-4.0 %.

Re-recorded a second time for an intended physics change (issue 14): a waterline above a
station's deck edge is capped there (no buoyancy or added mass above the deck; before, the
sides were continued vertically). At a = 2 m the S175's bow deck edge goes under every cycle
(by up to 3.5 m at the FP), so the capped record differs: heave X1 +0.7..+1.6 %, its phase
-2.0..-5.6 deg, pitch X1 -0.8..-1.9 %, quasi-mean and max F_A +0.5..+2.5 % (the linear case
is unchanged to round-off). With the sides continued vertically to 30 m (nothing capped) the
previous record is reproduced to 7e-16.

Case: S175 (shared/validation), sides continued to the 15.4 m deck with their top slope,
Fn 0.25, head waves, lambda/L = 1.1, a = 2 m, 20 encounter periods, default draft table.
"""
from __future__ import annotations

import math

import pytest

from seakeep.hull_files import load_reference_hull
from solver.flare import flare_variant
from solver.mass import MassProperties
from solver.sections import SectionCache
from solver.timedomain import simulate

G = 9.80665
RHO = 1025.0
REL = 1e-6

# (flare change deg, simulate options) -> heave X1 (m), eps1 (deg), pitch X1 (rad), eps1 (deg),
# quasi-mean F_A (N), max F_A (N): recorded before the optimisation, re-recorded with the
# longitudinal Froude-Krylov pitch moment and again with the deck-edge cap (module docstring)
REFERENCE = {
    "original": (0.0, {}, (2.4766273320846657, -65.84229270779822, 0.06620054484496499, -171.1686675634468,
                           1931192.3779618412, 2214611.8153527193)),
    "flare+10": (10.0, {}, (2.303220822180655, -62.987572791387926, 0.06438973218440207, -167.4597399703399,
                            1880579.9246092897, 2425555.7891721083)),
    "calm hydrodynamics": (0.0, {"hydrodynamics": "calm"},
                           (2.6261439746042314, -63.04533166366357, 0.06850895212627904, -170.86471688257842,
                            1871115.5892430106, 1958563.129485678)),
    "momentum slamming": (0.0, {"momentum_slamming": True},
                          (2.2094304360953623, -62.445095919029804, 0.05983733268749971, -169.48312963522673,
                           1541599.1278938747, 1748305.4760574822)),
    "linear": (0.0, {"nonlinear": False},
               (2.671673192796662, -65.65445200094719, 0.06759817938701086, -172.35373513840662,
                1887203.9172650184, 1887329.0026185282)),
}


@pytest.fixture(scope="module")
def s175(validation_dir):
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    return hull, mass, SectionCache(max_entries=4096)


@pytest.mark.parametrize("case", list(REFERENCE))
def test_s175_short_run_matches_the_record_before_the_optimisation(s175, case):
    hull, mass, cache = s175
    flare, options, expected = REFERENCE[case]
    h = flare_variant(hull, flare, deck_z=15.4)
    speed = 0.25 * math.sqrt(G * h.lpp)
    omega = math.sqrt(2 * math.pi * G / (1.1 * h.lpp))
    te = 2 * math.pi / (omega + omega**2 / G * speed)
    r = simulate(h, mass, amplitude=2.0, omega=omega, speed=speed, rho=RHO, g=G, duration=20 * te,
                 section_cache=cache, **options)
    got = (r.harmonics["heave"]["amplitude"][1], r.harmonics["heave"]["phase_deg"][1],
           r.harmonics["pitch"]["amplitude"][1], r.harmonics["pitch"]["phase_deg"][1],
           r.quasi_mean_added_resistance, float(r.added_resistance.max()))
    assert got == pytest.approx(expected, rel=REL)
