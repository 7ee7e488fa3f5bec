"""Emergence and deck immersion in the nonlinear time domain (issue 14).

- a waterline above a station's deck edge is capped there: the draft table's area stops growing
  and every quantity keeps its deck-edge value; the run warns and records it per strip;
- a strip that emerges carries zero coefficients while dry, and the run records it;
- the running first harmonic that forms the motion amplitude of the Salvesen F_A(t) is exact
  for a steady harmonic;
- physical inputs at the API's limits (the largest wave amplitude, a low freeboard, all three F_A
  definitions) end in a result with finite numbers or an error naming a field, never an
  internal error (through the worker's code path).
"""
from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from api.schemas.case import MAX_WAVE_HEIGHT_M
from solver.draft_tables import QUANTITIES
from solver.generators import box_barge
from solver.mass import MassProperties
from solver.timedomain import ADDED_RESISTANCE, build_model, simulate
from solver.timedomain_forces import running_first_harmonic
from worker.runner import run_spec

RHO, G = 1025.0, 9.80665


def _barge(freeboard: float):
    hull = box_barge(20.0, 4.0, 1.0, 1.0 + freeboard, n_stations=7, n_points=9)
    mass = MassProperties(RHO * 20.0 * 4.0 * 1.0, 10.0, 1.0, 1.4, 5.0, 5.0)
    return hull, mass


def test_running_first_harmonic_is_exact_for_a_steady_harmonic():
    per, we = 24, 0.8
    t = np.arange(10 * per + 1) * (2 * math.pi / we / per)
    y = 0.3 + 1.7 * np.cos(we * t + 0.4) + 0.2 * np.cos(2 * we * t - 1.0)
    got = running_first_harmonic(t, y, we, per)
    np.testing.assert_allclose(got, 1.7 * np.exp(0.4j), rtol=1e-12, atol=1e-12)


def test_levels_above_the_deck_edge_are_capped_there():
    hull, mass = _barge(freeboard=0.3)
    model = build_model(hull, mass, amplitude=0.5, omega=1.6, heading_deg=180.0, speed=0.0, rho=RHO, g=G)
    table = model.sections
    n = hull.n_stations
    table.ensure(np.zeros(n, np.intp), np.full(n, len(table.levels) - 1))
    above = table.levels > 0.3 + 1e-9
    assert above.sum() >= 2
    # the immersed area stops at the deck-edge section (4 m x 1.3 m) and the coefficients stay
    np.testing.assert_allclose(table.area[3, above], 4.0 * 1.3, rtol=1e-12)
    for q in ("a33", "b33", "smith"):
        v = table.values[QUANTITIES.index(q), 3, above]
        np.testing.assert_allclose(v, v[0], rtol=1e-12)
    # between two capped levels the interpolated area is flat (zero Hermite slope), not a wiggle
    top = table.levels[above][-1]
    area, _ = table.lookup(np.full(n, top - 0.5 * table.step))
    assert area[3] == pytest.approx(4.0 * 1.3, rel=1e-12)


def test_a_run_over_the_deck_edge_warns_and_records_it():
    hull, mass = _barge(freeboard=0.2)
    r = simulate(hull, mass, amplitude=0.6, omega=1.6, rho=RHO, g=G, duration=40.0, analysis_periods=3)
    assert any("capped at the deck edge" in w for w in r.warnings), r.warnings
    im = r.immersion
    assert max(im["deck_immersed_periods"]) > 0.0
    assert min(im["deck_margin"]) < 0.0
    assert np.all(np.isfinite(r.added_resistance))


def test_an_emerging_strip_is_recorded_and_its_coefficients_are_zero_while_dry():
    hull, mass = _barge(freeboard=3.0)
    r = simulate(hull, mass, amplitude=1.5, omega=1.6, rho=RHO, g=G, duration=40.0, analysis_periods=3)
    im = r.immersion
    assert max(im["emerged_periods"]) > 0.0 and min(im["min_draft"]) < 0.0
    assert any("emerged" in w for w in r.warnings), r.warnings
    dry = r.drafts <= 0.0
    assert dry.any()
    # zero in every cell whose two levels are at or below the keel (a cell that straddles the keel
    # interpolates between the dry level and the first wet one)
    model = build_model(hull, mass, amplitude=1.5, omega=1.6, heading_deg=180.0, speed=0.0, rho=RHO, g=G)
    table = model.sections
    area, vals = table.lookup_many(r.delta)
    last_dry = table.levels[table.levels <= -1.0 + 1e-12].max()
    dry_cells = r.delta <= last_dry
    assert dry_cells.any()
    assert np.all(area[dry_cells] == 0.0)
    assert np.all(vals[:, dry_cells] == 0.0)


SECTION = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.3]]
CASE = {"hull": {"name": "box", "lpp": 10.0, "draft": 1.0,
                 "stations": [{"x": x, "offsets": SECTION} for x in (0.0, 2.5, 5.0, 7.5, 10.0)]},
        "mass": {"lcg": 5.0, "vcg": 1.0, "kxx": 0.7, "kyy": 2.5, "kzz": 2.5}}


@pytest.mark.parametrize("f_a", ADDED_RESISTANCE)
@pytest.mark.parametrize("amplitude", [0.5, MAX_WAVE_HEIGHT_M])
def test_inputs_at_the_api_limits_end_in_a_result_or_a_named_field(f_a, amplitude):
    # a 1 m draft box with 0.3 m freeboard: emerges and takes its deck under; a = 100 m is the
    # largest amplitude the API admits (a physical nonsense, but it must not be an internal error)
    case = copy.deepcopy(CASE) | {"analysis": {"kind": "time_domain", "options": {
        "amplitude": amplitude, "omega": 1.5, "speed": 1.0, "added_resistance": f_a, "duration": 30.0,
        "n_panels": 8, "table_levels": 8}}}
    out = run_spec(case)
    if out.status == "succeeded":
        td = out.document["time_domain"]
        assert all(math.isfinite(v) for v in td["added_resistance"] + td["heave"] + td["pitch"])
    else:
        assert out.error["type"] != "internal-error", out.error
        assert out.error.get("pointer", "").startswith("/"), out.error
