"""The case -> result pipeline produces the v1 result document (DESIGN.md section 2)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from solver.errors import SolverError
from solver.generators import wigley
from solver.hull import hull_to_dict
from worker.pipeline import Cancelled, run_case, spec_hash, wave_frequencies

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


@pytest.fixture(scope="module")
def case() -> dict:
    hull = wigley("journee_III", n_stations=15)
    return {
        "hull": hull_to_dict(hull),
        "mass": {"lcg": 1.5, "vcg": 0.12, "kxx": 0.12, "kyy": 0.75, "kzz": 0.75},
        "environment": {"rho": 1000.0, "g": 9.81},
        "conditions": {"speeds": [0.0, 1.08], "headings_deg": [180, 150, 90],
                       "wavelength_ratios": [0.5, 1.0, 1.5, 2.0, 3.0]},
        "analysis": {"kind": "frequency_domain", "options": {}},
        "sea_states": [{"name": "jonswap", "spectrum": "jonswap", "hs": 0.05, "tp": 1.4, "gamma": 3.3,
                        "heading_deg": 180}],
        "points": [{"name": "bow", "x": 2.9, "y": 0.0, "z": 0.25, "freeboard": 0.0625, "local_draft": 0.1875}],
    }


@pytest.fixture(scope="module")
def result(case) -> dict:
    return run_case(case)


def shape(nested) -> tuple[int, ...]:
    return np.asarray(nested).shape


def test_result_has_the_v1_sections(result):
    for name in ("hydrostatics", "raos", "added_resistance", "sea_states", "warnings", "provenance"):
        assert name in result
    for name in ("solver_version", "spec_hash", "methods", "elapsed_s"):
        assert name in result["provenance"]
    for name in ("volume", "displacement", "lcb", "kb", "bm_t", "gm_t", "gm_l", "awp", "lcf", "cb", "cw", "cm"):
        assert name in result["hydrostatics"]


def test_rao_arrays_are_indexed_speed_heading_omega(result):
    raos = result["raos"]
    n = (len(raos["speed"]), len(raos["heading_deg"]), len(raos["omega"]))
    assert n == (2, 3, 5)
    assert shape(raos["omega_e"]) == n
    for dof in DOFS:
        assert shape(raos[dof]["amplitude"]) == n
        assert shape(raos[dof]["phase_deg"]) == n
    assert shape(raos["pitch_over_k_zeta"]) == n
    # wave frequencies come back sorted ascending whatever order the ratios were given in
    assert np.all(np.diff(raos["omega"]) > 0)


def test_added_resistance_methods_side_by_side(result):
    ar = result["added_resistance"]
    assert ar["recommended"] in ar["methods"]
    for method in ar["methods"].values():
        assert shape(method["raw_per_zeta2"]) == (2, 3, 5)
        assert shape(method["sigma_aw"]) == (2, 3, 5)


def test_sea_state_statistics_per_speed(result):
    state = result["sea_states"][0]
    assert state["name"] == "jonswap"
    for dof in DOFS:
        for stat in ("m0", "m2", "significant", "tz", "mpm"):
            assert len(state["motions"][dof][stat]) == 2
    bow = state["points"]["bow"]
    assert len(bow["deck_wetness"]["per_hour"]) == 2
    assert "mean_added_resistance" in state


def test_result_is_strict_json(result):
    # allow_nan=False: NaN/Infinity are not JSON and must never reach the wire
    json.dumps(result, allow_nan=False)


def test_progress_is_monotonic_and_ends_at_one(case):
    seen: list[float] = []
    run_case(case, lambda fraction, message: seen.append(fraction))
    assert seen[0] == 0.0 and seen[-1] == 1.0
    assert all(b >= a - 1e-12 for a, b in zip(seen, seen[1:]))


def test_progress_callback_cancels_the_run(case):
    def cancel(fraction: float, message: str) -> None:
        if fraction > 0.1:
            raise Cancelled()

    with pytest.raises(Cancelled):
        run_case(case, cancel)


def test_unknown_kind_names_the_field(case):
    bad = dict(case, analysis={"kind": "no_such_kind", "options": {}})
    with pytest.raises(SolverError) as err:
        run_case(bad)
    assert err.value.pointer == "/analysis/kind"


def test_spec_hash_ignores_force_only(case):
    assert spec_hash(case) == spec_hash(dict(case, force=True))
    assert spec_hash(case) != spec_hash(dict(case, points=[]))


def test_wavelength_ratios_give_deep_water_frequencies():
    omega = wave_frequencies({"wavelength_ratios": [1.0]}, lpp=100.0, g=9.81)
    assert omega[0] == pytest.approx(np.sqrt(2 * np.pi * 9.81 / 100.0), rel=1e-12)


def test_calm_water_table_gives_speed_loss_per_sea_state(case):
    calm = {"speeds": [0.0, 0.6, 1.2], "resistance": [0.0, 2.0, 9.0], "eta_d": 0.7}
    with_calm = dict(case, analysis={"kind": "frequency_domain", "options": {"calm_water": calm}})
    state = run_case(with_calm)["sea_states"][0]
    loss = state["speed_loss"]
    assert loss["added_resistance_method"] in state["mean_added_resistance"]
    assert len(loss["attainable_speed"]) == 2
    # waves add resistance, so at constant power the ship cannot go faster than in calm water
    assert all(a <= u + 1e-9 for a, u in zip(loss["attainable_speed"], loss["speed"]))


def test_bad_calm_water_table_names_the_field(case):
    bad = dict(case, analysis={"kind": "frequency_domain", "options": {"calm_water": {"speeds": [0.0]}}})
    with pytest.raises(SolverError) as err:
        run_case(bad)
    assert err.value.pointer.startswith("/analysis/options/calm_water")


def _kind(case: dict, kind: str, options: dict) -> dict:
    return {"hull": case["hull"], "mass": case["mass"], "environment": case["environment"],
            "analysis": {"kind": kind, "options": options}}


def test_time_domain_kind_returns_the_v1_histories_and_harmonics(case):
    doc = run_case(_kind(case, "time_domain", {"amplitude": 0.005, "omega": 5.0, "speed": 1.0, "duration": 12.0}))
    td = doc["time_domain"]
    n = len(td["t"])
    assert n > 10 and len(td["heave"]) == n and len(td["pitch"]) == n and len(td["added_resistance"]) == n
    for name in ("heave", "pitch", "added_resistance"):
        assert len(td["harmonics"][name]["amplitude"]) == 4
    assert "quasi_mean_added_resistance" in td and "sigma_quasi_mean" in td
    json.dumps(doc, allow_nan=False)


def test_flare_study_kind_returns_the_table(case):
    doc = run_case(_kind(case, "flare_study", {"amplitudes": [0.005], "omegas": [5.0], "speed": 1.0,
                                               "flare_deg": [5.0, 10.0], "duration": 10.0}))
    study = doc["flare_study"]
    assert study["flare_deg"] == [5.0, 10.0]
    assert shape(study["increase_pct"]) == (2, 1, 1) and shape(study["sigma_quasi_mean"]) == (2, 1, 1)


@pytest.mark.parametrize("options, pointer", [
    ({"omega": 5.0}, "/analysis/options/amplitude"),
    ({"amplitude": 0.01, "omega": 5.0, "dt": "small"}, "/analysis/options/dt"),
    ({"amplitude": 0.01, "omega": 5.0, "nonlinear": "yes"}, "/analysis/options/nonlinear"),
    ({"amplitude": 0.01, "omega": 5.0, "motions": "frozen"}, "/analysis/options/motions"),
])
def test_bad_time_domain_options_name_the_field(case, options, pointer):
    with pytest.raises(SolverError) as err:
        run_case(_kind(case, "time_domain", options))
    assert err.value.pointer == pointer


def test_missing_mass_properties_take_documented_defaults_with_a_warning(case):
    doc = run_case(dict(case, mass={"vcg": 0.12}, sea_states=[], points=[]))
    hydro, mass = doc["hydrostatics"], doc["mass"]
    assert mass["lcg"] == pytest.approx(hydro["lcb"])
    assert mass["kyy"] == pytest.approx(0.25 * hydro["lpp"])
    assert mass["kxx"] == pytest.approx(0.35 * hydro["bwl"])
    assert any("kyy taken as 0.25 Lpp" in w for w in doc["warnings"])


def test_a_ship_out_of_equilibrium_is_flagged(case):
    heavy = dict(case["mass"], mass=1.2 * 77.92, lcg=1.3)
    doc = run_case(dict(case, mass=heavy, sea_states=[], points=[]))
    assert any("not in vertical equilibrium" in w for w in doc["warnings"])
    assert any("not in trim equilibrium" in w for w in doc["warnings"])


def test_time_domain_pressure_added_resistance_is_selectable(case):
    doc = run_case(_kind(case, "time_domain", {"amplitude": 0.005, "omega": 5.0, "speed": 1.0, "duration": 12.0,
                                               "added_resistance": "pressure"}))
    assert len(doc["time_domain"]["added_resistance"]) == len(doc["time_domain"]["t"])


def test_flare_study_with_linear_motions_is_selectable(case):
    # motions="linear" reaches the solver: the variants' heave histories are then those of
    # the calm-water equations, so the table differs from the coupled one
    opts = {"amplitudes": [0.02], "omegas": [5.0], "speed": 1.0, "flare_deg": [10.0], "duration": 10.0}
    coupled = run_case(_kind(case, "flare_study", opts))["flare_study"]
    linear = run_case(_kind(case, "flare_study", {**opts, "motions": "linear"}))["flare_study"]
    assert linear["increase_pct"] != coupled["increase_pct"]


def test_points_off_the_hull_are_flagged_and_points_above_deck_are_not(case):
    # a point 100 m ahead of a 3 m hull is almost always a coordinate mistake: warned, not refused
    from worker.pipeline import point_warnings
    from solver.hull import hull_from_dict

    hull = hull_from_dict(case["hull"], pointer="/hull")
    x_mid = 0.5 * (hull.stations[0].x + hull.stations[-1].x)
    far = point_warnings([{"name": "far", "x": 100.0, "y": 0.0, "z": 0.3}], hull)
    assert len(far) == 1 and "'far'" in far[0] and "outside the hull" in far[0]
    assert point_warnings([{"name": "mast", "x": x_mid, "z": 50.0}], hull) == []  # above deck is normal
    below = point_warnings([{"name": "deep", "x": x_mid, "y": 0.0, "z": -5.0}], hull)
    assert len(below) == 1 and "below the keel" in below[0]
    wide = point_warnings([{"name": "wide", "x": x_mid, "y": 40.0, "z": 0.1}], hull)
    assert len(wide) == 1 and "outboard" in wide[0]
