"""Validity of each added-resistance method by heading and speed (solver.resistance.validity, issue 15)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from solver.hull import hull_from_dict
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.resistance import METHODS, added_resistance
from solver.resistance.validity import AFT_AT_SPEED_INVALID, RANGES, heading_speed_valid
from solver.strip import solve_strip

CASE = Path(__file__).resolve().parents[2] / "examples" / "container-case.json"
RHO, G = 1025.0, 9.81
HEADINGS = np.array([180.0, 150.0, 90.0, 30.0, 0.0])


@pytest.fixture(scope="module")
def quartering():
    spec = json.loads(CASE.read_text())
    hull = hull_from_dict(spec["hull"])
    m = spec["mass"]
    h = hydrostatics(hull, vcg=m["vcg"], rho=RHO, g=G)
    mass = MassProperties(h.displacement, m["lcg"], m["vcg"], m["kxx"], m["kyy"], m["kzz"])
    ratios = np.linspace(0.4, 2.0, 17)
    st = solve_strip(hull, mass, speeds=[0.0, 7.7167], headings_deg=HEADINGS,
                     omegas=np.sqrt(2 * np.pi * G / (ratios * hull.lpp)), rho=RHO, g=G)
    return added_resistance(st, hull, rho=RHO, g=G)


def test_every_method_has_a_stated_range():
    assert set(RANGES) == set(METHODS)


def test_mask_is_false_only_for_waves_from_abaft_the_beam_at_speed():
    ok = heading_speed_valid("gerritsma_beukelman", np.array([0.0, 5.0]), HEADINGS)[..., 0]
    np.testing.assert_array_equal(ok, [[True] * 5, [True, True, True, False, False]])
    assert heading_speed_valid("snnm", np.array([5.0]), HEADINGS).all()


@pytest.mark.parametrize("name", METHODS)
def test_result_masks_and_zeroes_where_not_valid(quartering, name):
    valid, raw = quartering.valid[name], quartering.methods[name]
    aft = np.cos(np.deg2rad(HEADINGS)) > 1e-9
    if name in AFT_AT_SPEED_INVALID:
        assert not valid[1][aft].any() and np.all(raw[1][aft] == 0.0)
    if name not in ("stawave2",):
        assert valid[0].all(), name  # zero speed: every heading


def test_combined_stays_small_in_quartering_seas_and_the_mask_is_reported(quartering):
    # at 15 kn, 30 deg the masked strip formulas were a thrust as large as the head-sea peak
    # (validity module docstring); combined (SNNM motion part there) stays
    # near zero or positive and well below its head-sea peak (measured: min -0.011, max 0.17 of it)
    comb = quartering.sigma_aw["combined"][1]
    assert comb[3].min() > -0.05 and comb[3].max() < 0.4 * comb[0].max()
    assert any("not valid for waves from abaft the beam at speed" in w for w in quartering.warnings)


def test_zero_speed_following_seas_drift_force_points_along_the_waves(quartering):
    # U = 0: the mean drift force is along the wave travel; from astern (heading 0) a push forward
    gb = quartering.sigma_aw["gerritsma_beukelman"][0]
    assert gb[4].max() <= 0.0 < gb[0].max()
    assert -gb[4].min() == pytest.approx(gb[0].max(), rel=0.05)  # measured 3.343 vs 3.347 (w_e = w at U = 0)
