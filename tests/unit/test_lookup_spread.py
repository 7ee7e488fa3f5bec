"""Lookup tables carry the spread of the added-resistance methods (issue 15) and default to the
recommended method: the table built in one process (worker.lookup_chunks.build_local, the chunks of
the service) on a small box barge, and the query's answer (api.lookups.query) at its nodes.
"""
from __future__ import annotations

import numpy as np
import pytest

from api.lookups.query import Decoded, answer, parse
from solver.lookup import table_per_hs2, table_spread
from solver.resistance import RECOMMENDED, SPREAD_EXCLUDED
from tests.unit.test_worker_solve import box_case

SPEEDS = [0.0, 1.5, 3.0]
HEADINGS = [0.0, 60.0, 120.0, 180.0]  # abaft the beam at speed G&B and Salvesen are not defined
TP = [5.0, 7.0, 9.0]


def lookup_spec(**options) -> dict:
    case = box_case()
    case.pop("conditions", None)
    case["analysis"] = {"kind": "lookup_table", "options": {
        "speeds": SPEEDS, "headings_deg": HEADINGS, "tp": TP, "omegas": [0.5, 0.7, 0.9, 1.2, 1.6, 2.2, 3.0],
        **options}}
    return case


@pytest.fixture(scope="module")
def table():
    from worker.lookup_chunks import build_local

    return build_local(lookup_spec(), lambda f, m: None)


def test_the_default_method_is_the_recommended_one(table):
    from worker.lookup_chunks import plan

    assert plan(lookup_spec()).methods == [RECOMMENDED]
    assert plan(lookup_spec(method="combined")).methods == ["combined"]  # a chosen method stays the table's
    assert table["method"] == RECOMMENDED == table["recommended"] and list(table["r_aw_per_hs2"]) == [RECOMMENDED]
    assert set(table["spread"]["methods"]).isdisjoint(SPREAD_EXCLUDED) and RECOMMENDED in table["spread"]["methods"]


def test_the_spread_holds_the_recommended_value_at_every_node_where_defined(table):
    lo, hi = (np.asarray(table["r_aw_per_hs2_spread"][b]) for b in ("min", "max"))
    value = np.asarray(table["r_aw_per_hs2"][RECOMMENDED])
    defined = np.asarray(table["defined"][RECOMMENDED])
    assert lo.shape == value.shape == (len(SPEEDS), len(HEADINGS), len(TP)) and defined.any()
    # 1e-9 N/m^2 of round-off: the bounds are the methods' own tables, the same sums
    assert (lo[defined] <= value[defined] + 1e-9).all() and (value[defined] <= hi[defined] + 1e-9).all()
    # the methods do disagree here (a spread of zero width would pass the check above trivially)
    assert (hi - lo).max() > 0.1 * np.abs(value).max()


def test_the_spread_is_the_min_and_max_of_each_methods_table_where_defined():
    rng = np.random.default_rng(3)
    headings, omega, tp = np.array([0.0, 90.0, 180.0]), np.geomspace(0.4, 2.5, 12), np.array([6.0, 9.0])
    raw = {m: rng.normal(100.0, 60.0, (2, 3, 12)) for m in ("snnm", "combined", "salvesen", "faltinsen_short_wave")}
    valid = {m: np.ones((2, 3, 12), bool) for m in raw}
    valid["salvesen"][1, 0] = False  # not defined at speed in following seas
    tables, defined, spread = table_spread(raw, valid, "snnm", headings, omega, tp)
    counted = [m for m in raw if m not in SPREAD_EXCLUDED]
    direct = {m: table_per_hs2(raw[m], valid[m], headings, omega, tp) for m in raw}
    for m in raw:  # the methods stacked along the speed axis give each method's own table
        np.testing.assert_allclose(tables[m], direct[m][0], rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(defined[m], direct[m][1])
    assert not defined["salvesen"][1, 0].any() and defined["salvesen"][0].all()
    stack = np.stack([np.where(direct[m][1], direct[m][0], np.nan) for m in counted])
    np.testing.assert_allclose(spread["min"], np.nanmin(stack, axis=0), rtol=0, atol=1e-12)
    np.testing.assert_allclose(spread["max"], np.nanmax(stack, axis=0), rtol=0, atol=1e-12)


def test_the_query_answers_the_spread_at_nodes_as_hs2_times_the_table(table):
    decoded = Decoded.from_document(table, table["method"])
    u, h, t = np.meshgrid(SPEEDS, HEADINGS, TP, indexing="ij")
    hs = np.full(u.size, 2.5)
    out = answer("t", decoded, parse({"speed": u.ravel().tolist(), "heading_deg": h.ravel().tolist(),
                                      "tp": t.ravel().tolist(), "hs": hs.tolist()}))
    defined = np.asarray(table["defined"][RECOMMENDED]).ravel()
    for bound, key in (("min", "r_aw_min"), ("max", "r_aw_max")):
        direct = 2.5 ** 2 * np.asarray(table["r_aw_per_hs2_spread"][bound]).ravel()
        np.testing.assert_allclose(out[key][defined], direct[defined], rtol=1e-9, atol=1e-9)
        assert np.isnan(out[key][~defined]).all()  # null where the table's method is not defined
    assert (out["r_aw_min"][defined] <= out["r_aw"][defined] + 1e-9).all()
    # a table built before the spread answers without it
    old = {k: v for k, v in table.items() if k != "r_aw_per_hs2_spread"}
    plain = answer("t", Decoded.from_document(old, old["method"]), parse({"speed": [1.5], "heading_deg": [180.0],
                                                                          "tp": [7.0], "hs": [1.0]}))
    assert "r_aw_min" not in plain and plain["r_aw"][0] == pytest.approx(out["r_aw"][1 * 12 + 3 * 3 + 1] / 2.5 ** 2,
                                                                    rel=1e-12)
