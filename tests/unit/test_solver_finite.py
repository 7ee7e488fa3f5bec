"""Every solver stage gives finite numbers or a NonFiniteError naming the stage and station (issue 13).

A folded contour put a collocation point on another panel's node: ``0 * log(0)`` in
``green.rankine_panel`` made the 2D added mass NaN; the frequency domain stored it (an
"internal error" at storage) and the time domain cast a NaN state to a table index
(IndexError). Now: the panel integral has its finite limit, the section solver and the draft
tables check what they produce, and a NaN state reads a valid table cell so that the
integrator reports the divergence itself.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from solver.draft_tables import build_draft_table, default_section_solver
from solver.errors import NonFiniteError, SolverError, first_non_finite
from solver.generators import box_barge
from solver.green import rankine_panel
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.sections import compute_sections
from solver.timedomain import simulate

G = 9.81
RHO = 1000.0


def test_panel_integral_of_ln_r_is_finite_at_the_panel_end_points():
    # int_0^1 ln|t| dt = -1 at either end of the unit panel; ln(1/2) - 1 at its midpoint
    R, _ = rankine_panel(np.array([0j, 1 + 0j, 0.5 + 0j]), 0j, 1 + 0j)
    np.testing.assert_allclose(R, [-1.0, -1.0, math.log(0.5) - 1.0], rtol=1e-14)


def _folded_keel_contour():
    # the keel "[0.13 b, 0], [0, 0], ..." on station 5 of examples/wigley3-case.json,
    # wetted to 0.13 m (one of the drafts of the time domain's tables that gave NaN)
    y = [0.01534, 0.0, 0.0143042, 0.0276855, 0.040144, 0.0516797, 0.0622925, 0.0719824, 0.0807495,
         0.0885938, 0.0955151, 0.1015137, 0.1065894, 0.106977]
    z = [-0.13, -0.13, -0.1182812, -0.1065625, -0.0948438, -0.083125, -0.0714062, -0.0596875,
         -0.0479688, -0.03625, -0.0245312, -0.0128125, -0.0010938, 0.0]
    return np.array(y), np.array(z)


def test_section_solver_is_finite_on_a_contour_folded_onto_its_own_node():
    y, z = _folded_keel_contour()
    res = compute_sections([(y, z)], [2.0, 5.0, 8.0], rho=RHO, g=G)
    assert first_non_finite({"a33": res.a33, "b33": res.b33, "a22": res.a22, "a44": res.a44}) is None


def test_section_solver_names_the_station_of_a_non_finite_coefficient():
    good = (np.array([0.0, 0.5, 0.5]), np.array([-0.3, -0.3, 0.0]))
    bad = (np.array([0.0, 0.5, np.nan]), np.array([-0.3, -0.3, 0.0]))   # what a broken stage would pass on
    with pytest.raises(NonFiniteError) as info:
        compute_sections([good, good, bad], [1.0, 2.0], rho=RHO, g=G)
    assert info.value.pointer == "/hull/stations/2/offsets"
    assert "2D section hydrodynamics (frank): the wetted contour of station 2 has non-finite" in str(info.value)
    assert isinstance(info.value, SolverError)            # the worker maps it to an invalid-case job error


def test_section_solver_checks_its_own_output(monkeypatch):
    import solver.sections as sections

    real = sections.frank_coefficients

    def one_nan(nodes, omega, **kw):       # the solve of section 1 at the 2nd frequency breaks down
        out = real(nodes, omega, **kw)
        out["c"][1, 1, 1, 1] = np.nan
        return out

    monkeypatch.setattr(sections, "frank_coefficients", one_nan)
    box = (np.array([0.0, 0.5, 0.5]), np.array([-0.3, -0.3, 0.0]))
    with pytest.raises(NonFiniteError) as info:
        compute_sections([box, box, box], [1.0, 2.0], rho=RHO, g=G)
    assert info.value.pointer == "/hull/stations/1/offsets"
    assert "station 1 gave a non-finite a33 at omega = 2 rad/s" in str(info.value)
    unchecked = compute_sections([box, box, box], [1.0, 2.0], rho=RHO, g=G, check_finite=False)
    assert np.isnan(unchecked.a33[1, 1])          # the caller checks (the draft tables do)


def _nan_above(z_limit: float):
    """A section solver that fails (NaN) for contours wetted above ``z_limit`` m below... their waterline."""
    real = default_section_solver(rho=RHO, g=G, n_panels=12)

    def solve(contours, omega_e, k):
        out = real(contours, omega_e, k)
        deep = np.array([-z[0] > z_limit for _, z in contours])
        out["a33"] = np.where(deep, np.nan, out["a33"])
        return out
    return solve


def test_draft_table_names_the_station_and_waterline_of_a_non_finite_level():
    hull = box_barge(lpp=3.0, beam=0.5, draft=0.2, depth=0.4, n_stations=5)
    with pytest.raises(NonFiniteError) as info:
        build_draft_table(hull, omega_e=5.0, k=2.5, delta_min=-0.05, delta_max=0.05, step=0.01,
                          section_solver=_nan_above(0.22))
    assert info.value.pointer == "/hull/stations/0/offsets"
    assert "draft tables of the time domain: station 0 (x = 0 m) gave a non-finite a33" in str(info.value)
    assert "waterline at z = 0.23 m" in str(info.value)


def test_time_domain_reports_a_non_finite_table_level_it_reaches_instead_of_an_index_error():
    # NaN only at levels the large motion reaches later (solved on demand): before, the NaN
    # state was cast to a table index (IndexError, "internal error" for the client)
    hull = box_barge(lpp=3.0, beam=0.5, draft=0.2, depth=0.4, n_stations=7)
    mass = MassProperties.from_dict({"vcg": 0.2}, hydrostatics(hull, vcg=0.2, rho=RHO, g=G))
    omega = math.sqrt(2 * math.pi * G / 3.0)
    with pytest.raises(NonFiniteError) as info:
        simulate(hull, mass, amplitude=0.08, omega=omega, rho=RHO, g=G, section_solver=_nan_above(0.26),
                 duration=8.0)
    assert info.value.pointer.startswith("/hull/stations/")
    assert "draft tables of the time domain" in str(info.value)


def test_first_non_finite_finds_the_index_and_skips_non_float_arrays():
    assert first_non_finite({"ok": np.ones(3), "labels": np.array(["a"]), "none": None}) is None
    assert first_non_finite({"a": np.ones((2, 3)), "b": np.array([[1.0, 2.0], [3.0, np.inf]])}) == ("b", (1, 1))
    assert first_non_finite({"c": np.array([1 + 1j, complex(1, np.nan)])}) == ("c", (1,))


def test_a_pinched_hull_fails_as_an_invalid_case_naming_the_stage_not_as_an_internal_error():
    # found by tests/unit/test_property_contours.py: a midship station 1e-6 m wide (and a keel
    # listed outboard first) made Ikeda's roll damping overflow; the result could not be stored
    from worker.runner import run_spec

    box = [[0.0, 0.0], [0.01, 0.0], [0.01, 0.03]]
    pinched = [[0.0013, 0.0], [0.0, 0.0], [1e-6, 0.0], [1e-6, 0.03]]
    stations = [{"x": x, "offsets": pinched if x == 0.5 else box} for x in (0.0, 0.25, 0.5, 0.75, 1.0)]
    stations[-1]["offsets"] = [[0.0, 0.0], [0.01, 0.029999999999999995], [0.01, 0.03]]   # a vee stern
    spec = {"hull": {"name": "pinched", "lpp": 1.0, "draft": 0.03, "stations": stations}, "mass": {"vcg": 0.015},
            "conditions": {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [0.5, 1.0, 2.0]},
            "analysis": {"kind": "frequency_domain", "options": {}}}
    with np.errstate(all="ignore"):
        outcome = run_spec(spec)
    assert outcome.status == "failed"
    assert outcome.error["type"].endswith("invalid-case"), outcome.error
    assert outcome.error["pointer"] == "/hull"
    assert outcome.error["detail"].startswith("strip theory (STF 1970, roll damping included) gave a non-finite")
