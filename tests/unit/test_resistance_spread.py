"""The spread of the methods beside the recommended value (issue 15): min/max of the valid methods
per point, in the solver result, the wire form and the result document's named axes."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from api.results.axes import walk
from api.results.names import describe
from solver.hull import hull_from_dict
from solver.hydrostatics import hydrostatics
from solver.mass import MassProperties
from solver.resistance import SPREAD_EXCLUDED, added_resistance
from solver.strip import solve_strip

CASE = Path(__file__).resolve().parents[2] / "examples" / "container-case.json"
RHO, G = 1025.0, 9.81
HEADINGS = [180.0, 90.0, 30.0]


@pytest.fixture(scope="module")
def solved():
    spec = json.loads(CASE.read_text())
    hull = hull_from_dict(spec["hull"])
    m = spec["mass"]
    h = hydrostatics(hull, vcg=m["vcg"], rho=RHO, g=G)
    mass = MassProperties(h.displacement, m["lcg"], m["vcg"], m["kxx"], m["kyy"], m["kzz"])
    ratios = np.array([0.3, 0.6, 1.0, 1.5, 3.0])
    st = solve_strip(hull, mass, speeds=[0.0, 7.7167], headings_deg=HEADINGS,
                     omegas=np.sqrt(2 * np.pi * G / (ratios * hull.lpp)), rho=RHO, g=G)
    return st, hull


def test_spread_is_min_and_max_of_the_valid_methods(solved):
    st, hull = solved
    ar = added_resistance(st, hull, rho=RHO, g=G)
    names = [n for n in ar.methods if n not in SPREAD_EXCLUDED]
    vals = np.stack([ar.methods[n] for n in names])
    ok = np.stack([ar.valid[n] for n in names])
    np.testing.assert_array_equal(ar.spread["min"]["raw_per_zeta2"], np.where(ok, vals, np.inf).min(axis=0))
    np.testing.assert_array_equal(ar.spread["max"]["raw_per_zeta2"], np.where(ok, vals, -np.inf).max(axis=0))
    rec = ar.methods[ar.recommended]
    assert np.all(ar.spread["min"]["raw_per_zeta2"] <= rec) and np.all(rec <= ar.spread["max"]["raw_per_zeta2"])
    scale = ar.methods["snnm"][ar.sigma_aw["snnm"] != 0] / ar.sigma_aw["snnm"][ar.sigma_aw["snnm"] != 0]
    np.testing.assert_allclose(ar.spread["max"]["raw_per_zeta2"] / scale[0], ar.spread["max"]["sigma_aw"], rtol=1e-12)
    # 15 kn, 30 deg: G&B and Salvesen are masked (a thrust down to -8.8 there), so the minimum is not theirs
    g_b = ar.methods["gerritsma_beukelman"][1, 2]
    assert np.all(~ar.valid["gerritsma_beukelman"][1, 2]) and np.all(g_b == 0.0)
    # (the minimum there is Boese's, -1.32 at lambda/L 1: the methods do disagree in quartering seas)
    assert ar.spread["min"]["sigma_aw"][1, 2].min() > -2.0


def test_no_valid_method_gives_the_recommended_value(solved):
    st, hull = solved
    ar = added_resistance(st, hull, rho=RHO, g=G, methods=["stawave2"])  # head-sea sector only
    beam = ar.spread["min"]["raw_per_zeta2"][:, 1]
    np.testing.assert_array_equal(beam, ar.methods["stawave2"][:, 1])
    np.testing.assert_array_equal(ar.spread["max"]["raw_per_zeta2"], ar.spread["min"]["raw_per_zeta2"])


def test_wire_form_and_named_axes_carry_the_spread(solved):
    st, hull = solved
    ar = added_resistance(st, hull, rho=RHO, g=G)
    doc = {"raos": {"speed": st.speed.tolist(), "heading_deg": st.heading_deg.tolist(), "omega": st.omega.tolist()},
           "added_resistance": ar.to_dict()}
    assert np.array(doc["added_resistance"]["spread"]["max"]["sigma_aw"]).shape == (2, 3, 5)
    leaves = {leaf.quantity: leaf for leaf in walk(doc) if leaf.section == "added_resistance"}
    for bound in ("min", "max"):
        for q in ("raw_per_zeta2", "sigma_aw"):
            leaf = leaves[f"spread.{bound}.{q}"]
            assert [name for name, _ in leaf.axes] == ["speed", "heading_deg", "omega"]
            assert describe(f"added_resistance.spread.{bound}.{q}")[0] == ("N m-2" if q == "raw_per_zeta2" else "1")


def test_sea_state_means_carry_the_spread_of_the_defined_methods():
    from worker.pipeline import run_case

    spec = json.loads(CASE.read_text())
    spec["points"] = []
    spec["conditions"] = {"speeds": [0.0, 7.7167], "headings_deg": [0, 90, 180],
                          "omegas": np.linspace(0.2, 2.0, 30).tolist()}
    spec["sea_states"] = [{"name": n, "spectrum": "jonswap", "hs": 3.0, "tp": 8.0, "gamma": 3.3, "heading_deg": h}
                          for n, h in (("head", 180), ("following", 0))]
    spec["analysis"] = {"kind": "frequency_domain", "options": {}}
    result = run_case(spec)
    for state in result["sea_states"]:
        spread, means = state["mean_added_resistance_spread"], state["mean_added_resistance"]
        for i in range(2):
            defined = [v[i] for m, v in means.items() if m not in SPREAD_EXCLUDED and v[i] is not None]
            assert spread["min"][i] == pytest.approx(min(defined), rel=1e-12)
            assert spread["max"][i] == pytest.approx(max(defined), rel=1e-12)
            assert spread["min"][i] <= means[result["added_resistance"]["recommended"]][i] <= spread["max"][i]
    assert describe("sea_states.head.mean_added_resistance_spread.min")[0] == "N"
