"""Hydrostatics against the closed forms of a box barge (level and trimmed)."""
from __future__ import annotations

import numpy as np
import pytest

from solver.generators import box_barge
from solver.hydrostatics import hydrostatics

L, B, T, D, KG = 120.0, 20.0, 6.0, 12.0, 7.0
RHO, G = 1025.0, 9.80665
RG = RHO * G
# Every sectional curve of a box is a polynomial of degree <= 2 in x and Simpson's rule is
# exact for those, so only round-off separates the result from the closed form: 1e-6.
REL = 1e-6


@pytest.fixture(scope="module")
def level():
    return hydrostatics(box_barge(L, B, T, D), vcg=KG, rho=RHO, g=G)


def test_box_volume_centres_and_waterplane(level):
    assert level.volume == pytest.approx(L * B * T, rel=REL)
    assert level.displacement == pytest.approx(RHO * L * B * T, rel=REL)
    assert level.lcb == pytest.approx(L / 2, rel=REL)
    assert level.kb == pytest.approx(T / 2, rel=REL)
    assert level.awp == pytest.approx(L * B, rel=REL)
    assert level.lcf == pytest.approx(L / 2, rel=REL)
    assert level.lwl == pytest.approx(L, rel=REL) and level.bwl == pytest.approx(B, rel=REL)


def test_box_metacentric_heights(level):
    assert level.i_t == pytest.approx(L * B**3 / 12, rel=REL)
    assert level.i_l == pytest.approx(B * L**3 / 12, rel=REL)
    assert level.bm_t == pytest.approx(B**2 / (12 * T), rel=REL)
    assert level.bm_l == pytest.approx(L**2 / (12 * T), rel=REL)
    assert level.gm_t == pytest.approx(T / 2 + B**2 / (12 * T) - KG, rel=REL)
    assert level.gm_l == pytest.approx(T / 2 + L**2 / (12 * T) - KG, rel=REL)


def test_box_form_coefficients_are_one(level):
    for c in (level.cb, level.cp, level.cw, level.cm):
        assert c == pytest.approx(1.0, rel=REL)


def test_box_wetted_surface_includes_bottom_sides_and_ends(level):
    assert level.wetted_surface == pytest.approx(L * (B + 2 * T) + 2 * B * T, rel=REL)


def test_box_restoring_about_the_lcf(level):
    assert level.c33 == pytest.approx(RG * L * B, rel=REL)
    assert level.c35 == pytest.approx(0.0, abs=REL * RG * L * B * L)
    assert level.c55 == pytest.approx(RG * L * B * T * level.gm_l, rel=REL)
    assert level.c44 == pytest.approx(RG * L * B * T * (T / 2 + B**2 / (12 * T) - KG), rel=REL)


def test_restoring_about_a_given_lcg_uses_the_parallel_axis():
    lcg = 50.0
    h = hydrostatics(box_barge(L, B, T, D), vcg=KG, rho=RHO, g=G, lcg=lcg)
    arm = L / 2 - lcg  # LCF - x_ref
    assert h.x_ref == lcg
    assert h.c35 == pytest.approx(-RG * L * B * arm, rel=REL)
    expected_c55 = RG * (B * L**3 / 12 + L * B * arm**2 + L * B * T * (T / 2 - KG))
    assert h.c55 == pytest.approx(expected_c55, rel=REL)


def test_trimmed_box_moves_lcb_aft_by_the_closed_form():
    # T(x) = T + t (1/2 - x/L): V = L B T, LCB = L/2 - t L / (12 T), KB = T/2 + t^2 / (24 T);
    # the waterplane (projected) and the wetted surface do not change.
    t = 1.5
    h = hydrostatics(box_barge(L, B, T, D).with_draft(T, trim=t), vcg=KG, rho=RHO, g=G)
    assert h.trim == t
    assert h.volume == pytest.approx(L * B * T, rel=REL)
    assert h.lcb == pytest.approx(L / 2 - t * L / (12 * T), rel=REL)
    assert h.kb == pytest.approx(T / 2 + t**2 / (24 * T), rel=REL)
    assert h.awp == pytest.approx(L * B, rel=REL)
    assert h.lcf == pytest.approx(L / 2, rel=REL)
    assert h.wetted_surface == pytest.approx(L * (B + 2 * T) + 2 * B * T, rel=REL)


def test_box_barge_with_an_odd_number_of_intervals_is_still_exact():
    # scipy's Simpson on an even number of points adds a corrected last interval that is
    # exact for quadratics as well.
    h = hydrostatics(box_barge(L, B, T, D, n_stations=10).with_draft(T, trim=1.0), vcg=KG)
    assert h.lcb == pytest.approx(L / 2 - L / (12 * T), rel=REL)


def test_to_dict_carries_the_wire_names_as_floats(level):
    d = level.to_dict()
    for key in ("volume", "displacement", "lcb", "kb", "bm_t", "gm_t", "gm_l", "awp", "lcf",
                "cb", "cw", "cm", "cp", "c33", "c35", "c55", "c44", "wetted_surface"):
        assert isinstance(d[key], float)
    assert "warnings" not in d


def test_negative_gm_is_reported():
    h = hydrostatics(box_barge(L, B, T, D), vcg=20.0)
    assert h.gm_t < 0 and any("unstable in roll" in w for w in h.warnings)


def test_hydrostatics_are_vectorised_over_stations():
    # A deeper draft raises every sectional quantity consistently.
    hull = box_barge(L, B, T, D)
    areas = hull.section_area(np.full(hull.n_stations, 8.0))
    np.testing.assert_allclose(areas, B * 8.0, rtol=1e-12)


def test_no_immersed_volume_is_a_hull_error_pointing_at_the_hull(monkeypatch):
    # found by the latency work: submission no longer computes the hydrostatics, so a hull that
    # build_hull accepts but whose integrals vanish must fail in the worker as a user error at
    # /hull (a 422-style job error), not as "internal error (ValueError)"
    from solver.errors import HullError

    hull = box_barge(L, B, T, D)
    integrals = hull.section_integrals()
    monkeypatch.setattr(type(hull), "section_integrals",
                        lambda self: {k: np.zeros_like(v) for k, v in integrals.items()})
    with pytest.raises(HullError) as info:
        hydrostatics(hull, vcg=1.0)
    assert info.value.pointer == "/hull" and "no immersed volume" in str(info.value)
