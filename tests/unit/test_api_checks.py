"""api.jobs.checks: a case the worker would refuse is refused at submission, with the worker's pointer.

Each rule is checked against the solver itself: the same case through ``worker.runner.run_spec``
(the worker's code path) fails at the same pointer when ``inline_spec`` refuses it, and runs
when ``inline_spec`` accepts it (small linear cases of a box barge: milliseconds each).
"""
from __future__ import annotations

import copy
import math

import pytest

from api.jobs import inline  # inline_spec looks check_spec up there
from api.jobs.service import inline_spec
from api.schemas.case import MAX_OMEGA, MIN_OMEGA, CaseIn
from solver.errors import SolverError
from worker.runner import run_spec

G = 9.80665
SECTION = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]
HULL = {"name": "box", "lpp": 10.0, "draft": 1.0, "stations": [{"x": x, "offsets": SECTION} for x in (0.0, 5.0, 10.0)]}
MASS = {"lcg": 5.0, "vcg": 1.0, "kxx": 0.7, "kyy": 2.5, "kzz": 2.5}
#: a cheap time-domain run: linear, 3 strips, one ramp period
TD = {"amplitude": 0.05, "omega": 2.0, "speed": 1.0, "ramp_periods": 1.0, "nonlinear": False, "n_panels": 8,
      "table_levels": 2}


def _fd(**changes) -> dict:
    case = {"hull": copy.deepcopy(HULL), "mass": dict(MASS),
            "conditions": {"speeds": [0.0], "headings_deg": [180], "omegas": [1.0, 2.0]},
            "analysis": {"kind": "frequency_domain", "options": {}}}
    case.update(copy.deepcopy(changes))
    return case


def _td(kind: str = "time_domain", **options) -> dict:
    base = TD if kind == "time_domain" else {**{k: v for k, v in TD.items() if k != "omega"}, "amplitudes": [0.05],
                                             "omegas": [2.0], "flare_deg": [5.0]}
    return {"hull": copy.deepcopy(HULL), "mass": dict(MASS), "analysis": {"kind": kind, "options": {**base, **options}}}


def _refused(case: dict) -> SolverError | None:
    try:
        inline_spec(CaseIn.model_validate(case))
    except SolverError as exc:
        return exc
    return None


def _worker_pointer(case: dict) -> str | None:
    """The pointer the worker fails the case's stored spec at (the checks left out), None if it runs."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(inline, "check_spec", lambda spec: None)
        spec = inline_spec(CaseIn.model_validate(case))
    out = run_spec(spec)
    return (out.error or {}).get("pointer") if out.status != "succeeded" else None


def test_the_examples_and_a_plain_case_pass() -> None:
    assert _refused(_fd()) is None
    assert _refused(_td()) is None


def _encounter_period(omega: float = 2.0, speed: float = 1.0) -> float:
    return 2.0 * math.pi / (omega + omega**2 / G * speed)


@pytest.mark.parametrize("dt", [None, 0.37, 0.05, 1.0])
def test_the_run_length_rule_is_the_solvers(dt: float | None) -> None:
    # durations around ramp + one encounter period: the check and the solver agree on each
    te = _encounter_period()
    for fraction in (1.5, 1.9, 1.95, 1.966, 1.97, 1.99, 2.0, 2.01):
        case = _td(duration=fraction * te, **({"dt": dt} if dt else {}))
        refused = _refused(case)
        assert (refused.pointer if refused else None) == _worker_pointer(case), (dt, fraction)
    refused = _refused(_td(duration=1.5 * te))
    assert refused is not None and refused.pointer == "/analysis/options/duration"
    assert "no whole encounter period after the wave ramp" in refused.message and f"{2 * te:.4g} s" in refused.message


def test_time_domain_duration_of_3_s_is_refused_as_the_worker_would() -> None:
    # review finding: 202, then the job failed at the end of the simulation
    case = {**_td(), "analysis": {"kind": "time_domain", "options": {"amplitude": 0.01, "omega": 5.0, "duration": 3.0}}}
    refused = _refused(case)
    assert refused is not None and refused.pointer == "/analysis/options/duration"
    assert "encounter period is 1.257 s" in refused.message and "at least 7.54 s" in refused.message


def test_the_default_duration_is_checked_against_a_long_ramp() -> None:
    refused = _refused(_td(ramp_periods=150.0))
    assert refused is not None and refused.pointer == "/analysis/options/duration"
    assert "default duration (100 encounter periods" in refused.message


@pytest.mark.parametrize("options, pointer", [
    ({"heading_deg": 90.0}, "/analysis/options/heading_deg"),
    # following waves of 2 rad/s travel at 4.9 m/s: at 5 m/s the ship outruns them
    ({"heading_deg": 0.0, "speed": 5.0}, "/analysis/options/omega"),
])
def test_heading_and_encounter_frequency_rules_are_the_solvers(options: dict, pointer: str) -> None:
    case = _td(**options)
    refused = _refused(case)
    assert refused is not None and refused.pointer == pointer
    assert _worker_pointer(case) == pointer


def test_flare_study_runs_are_checked_per_frequency() -> None:
    # following waves at 2 m/s: 2 rad/s ones (4.9 m/s) overtake the ship, 5 rad/s ones (2 m/s) do not
    case = _td("flare_study", omegas=[2.0, 5.0], heading_deg=0.0, speed=2.0)
    refused = _refused(case)
    assert refused is not None and refused.pointer == "/analysis/options/omegas/1"
    # the solver names the same entry (it said /analysis/options/omega, which a flare study has not)
    assert _worker_pointer(case) == "/analysis/options/omegas/1"
    assert _refused(_td("flare_study", heading_deg=90.0)).pointer == "/analysis/options/heading_deg"
    assert _refused(_td("flare_study", duration=1.0)).pointer == "/analysis/options/duration"


def test_too_many_time_steps_are_refused() -> None:
    refused = _refused(_td(omega=20.0, speed=0.0, duration=36_000.0))  # 0.31 s periods, 30 steps each
    assert refused is not None and refused.pointer == "/analysis/options/duration"
    assert "at most 200000" in refused.message


def test_shallow_water_is_refused_at_the_depth_as_the_strip_solver_does() -> None:
    # omega 1 rad/s: a 61.6 m wave; the strip solver needs depth >= 30.8 m
    for depth, refused in ((30.0, True), (31.0, False)):
        case = _fd(environment={"depth": depth})
        error = _refused(case)
        assert (error is not None) is refused, depth
        assert _worker_pointer(case) == ("/environment/depth" if refused else None), depth
    assert "61.62 m" in _refused(_fd(environment={"depth": 5.0})).message


@pytest.mark.parametrize("ratio", [2.89, 0.65, 0.34, 0.89])
def test_depth_at_half_the_wave_length_is_decided_as_the_worker_does(ratio: float) -> None:
    # review finding: 2 pi g / w^2 here and 2 pi / (w^2 / g) in the solver differ in the last bit;
    # at depth = lambda / 2 (Lpp 10, lambda/L 2.89, depth 14.45) the API said 202, then the worker
    # failed (0.65: the API refused a case the worker runs). Both now call require_deep_water.
    conditions = {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [ratio]}
    case = _fd(conditions=conditions, environment={"depth": ratio * HULL["lpp"] / 2})
    refused = _refused(case)
    assert (refused.pointer if refused else None) == _worker_pointer(case), ratio


def test_shallow_water_from_wavelength_ratios_uses_the_converted_frequencies() -> None:
    # lambda/L 4 on a 10 m hull: a 40 m wave, at least 20 m of water
    conditions = {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [1.0, 4.0]}
    assert _refused(_fd(conditions=conditions, environment={"depth": 19.0})).pointer == "/environment/depth"
    assert _refused(_fd(conditions=conditions, environment={"depth": 21.0})) is None


@pytest.mark.parametrize("ratio", [1e-300, 5e-324, 1e-7])
def test_wavelength_ratios_are_held_to_the_band_of_omegas(ratio: float) -> None:
    conditions = {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [1.0, ratio]}
    refused = _refused(_fd(conditions=conditions))
    assert refused is not None and refused.pointer == "/conditions/wavelength_ratios/1"
    assert f"{MIN_OMEGA:g} .. {MAX_OMEGA:g} rad/s" in refused.message


def test_the_band_of_omegas_is_one_the_solver_runs_in() -> None:
    # the lowest frequency accepted gives finite results (1e-300 gave NaN: an internal error)
    case = _fd(conditions={"speeds": [0.0], "headings_deg": [180], "omegas": [MIN_OMEGA, 2.0]})
    assert _refused(case) is None
    assert _worker_pointer(case) is None


def test_flare_study_options_left_out_take_flare_studys_defaults(monkeypatch) -> None:
    # a flare study is run by solver.flare.flare_study (then simulate): its defaults, not simulate's
    import solver.flare
    from api.jobs.checks import check_simulation

    options = {"amplitudes": [0.05], "omegas": [2.0], "speed": 5.0}  # 5 m/s: faster than 2 rad/s waves
    check_simulation("flare_study", options, G)  # head seas by default: fine
    original = solver.flare.flare_study

    def following_by_default(hull, mass, *, heading_deg: float = 0.0, **rest):
        return original(hull, mass, heading_deg=heading_deg, **rest)

    monkeypatch.setattr(solver.flare, "flare_study", following_by_default)
    with pytest.raises(SolverError) as info:
        check_simulation("flare_study", options, G)
    assert info.value.pointer == "/analysis/options/omegas/0"


POINTS_TWICE = [{"name": "bow", "x": 9.0, "z": 2.0}, {"name": "bow", "x": 8.0, "z": 2.0}]
SEA_STATES = [{"name": "s", "hs": 1.0, "tp": 6.0}]


def test_two_points_with_one_name_are_refused_at_the_second_name() -> None:
    case = _fd(points=POINTS_TWICE, sea_states=SEA_STATES)
    refused = _refused(case)
    assert refused is not None and refused.pointer == "/points/1/name" and "used twice" in refused.message
    assert _worker_pointer(case) == "/points/1/name"


@pytest.mark.parametrize("case", [
    _fd(points=POINTS_TWICE),  # no sea states: the worker never parses the points
    _fd(points=[{"name": "bow", "x": 9.0, "z": 2.0}],
        analysis={"kind": "frequency_domain", "options": {"criteria": [{"response": "bow.slamming", "limit": 1}]}}),
    {**_td(), "points": POINTS_TWICE},  # the time domain's points are options.points
    {**_td(), "conditions": {"speeds": [0.0], "headings_deg": [180], "wavelength_ratios": [1e-7]}},
    {**_td(), "environment": {"depth": 0.5}},
], ids=["points-without-sea-states", "criteria-without-sea-states", "time-domain-points", "time-domain-conditions",
        "time-domain-depth"])
def test_what_the_worker_does_not_read_is_not_refused(case: dict) -> None:
    # review finding: these were 422s, yet the worker runs each of them
    assert _refused(case) is None
    assert _worker_pointer(case) is None


@pytest.mark.parametrize("criteria, pointer", [
    ([{"foo": "bar"}], "/analysis/options/criteria/0/response"),
    ([{"response": "roll", "limit_deg": 5}, {"response": "bow.slamming", "limit": 1}],
     "/analysis/options/criteria/1/response"),  # the point has no local_draft: no slamming
    ([{"response": "heave", "statistic": "per_hour", "limit": 1}], "/analysis/options/criteria/0/statistic"),
    ([{"response": "pitch", "limit": 1, "limit_deg": 2}], "/analysis/options/criteria/0/limit_deg"),
])
def test_criteria_are_parsed_by_the_solvers_parser_at_submission(criteria: list, pointer: str) -> None:
    case = _fd(points=[{"name": "bow", "x": 9.0, "z": 2.0, "freeboard": 1.0}],
               sea_states=SEA_STATES, analysis={"kind": "frequency_domain", "options": {"criteria": criteria}})
    refused = _refused(case)
    assert refused is not None and refused.pointer == pointer
    assert _worker_pointer(case) == pointer


def test_good_criteria_pass() -> None:
    criteria = [{"response": "roll", "limit_deg": 5}, {"response": "bow.deck_wetness", "limit": 0.05}]
    case = _fd(points=[{"name": "bow", "x": 9.0, "z": 2.0, "freeboard": 1.0}], sea_states=SEA_STATES,
               analysis={"kind": "frequency_domain", "options": {"criteria": criteria}})
    assert _refused(case) is None
