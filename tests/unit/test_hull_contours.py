"""Station contours that fold back on themselves, and heights equal up to round-off (issue 13).

A contour with z non-decreasing can only lie over itself along a horizontal run of points:
such a run must go one way (solver.hull._check_folds). The run at the keel height starts at
the centreline, so the only contour its points describe is the one ordered outboard: a keel
listed outboard-then-inboard (what a deck-to-keel CSV sorted by height gives) is put in
order, with a warning. Heights are compared with ``1e-9 * max(Lpp, depth)``
(solver.hull.length_tolerance).
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.errors import HullError
from solver.hull import Station, build_hull, hull_from_dict, length_tolerance
from solver.hydrostatics import hydrostatics


def _box_doc(bottom: list, side_top: float = 2.0, draft: float = 1.0, trim: float = 0.0) -> dict:
    """A 10 m barge with three identical stations: ``bottom`` points, then the side to ``side_top``."""
    offsets = bottom + [[1.0, 0.5], [1.0, side_top]]
    return {"lpp": 10.0, "draft": draft, "trim": trim,
            "stations": [{"x": x, "offsets": offsets} for x in (0.0, 5.0, 10.0)]}


def test_keel_listed_outboard_then_inboard_is_put_in_order_with_a_warning():
    folded = hull_from_dict(_box_doc([[0.6, 0.0], [0.3, 0.0], [0.0, 0.0]]))
    ordered = hull_from_dict(_box_doc([[0.0, 0.0], [0.3, 0.0], [0.6, 0.0]]))
    assert [list(s.y) for s in folded.stations] == [list(s.y) for s in ordered.stations]
    assert len(folded.warnings) == 3 and all("outboard-then-inboard" in w for w in folded.warnings)
    assert "station 1 (x = 5 m)" in folded.warnings[1]
    assert ordered.warnings == ()
    # the repaired hull is the ordered one: same displacement to round-off
    assert hydrostatics(folded, vcg=0.5).volume == pytest.approx(hydrostatics(ordered, vcg=0.5).volume, rel=1e-12)


def test_keel_of_the_issue_csv_sorted_by_height_is_repaired():
    # issue 13: "[0.13, 0], [0, 0], ..." as a deck-to-keel CSV sorted by z gives
    doc = _box_doc([[0.13, 0.0], [0.0, 0.0]])
    hull = hull_from_dict(doc)
    assert hull.stations[0].y[:2].tolist() == [0.0, 0.13]
    assert "folded back along the bottom" in hull.warnings[0]


def test_contour_folding_back_along_a_horizontal_run_is_refused_at_the_point():
    doc = _box_doc([[0.0, 0.0], [1.0, 0.0]])
    doc["stations"][1]["offsets"] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.5], [1.2, 1.5], [0.8, 1.5], [1.0, 2.0]]
    with pytest.raises(HullError) as info:
        hull_from_dict(doc)
    assert info.value.pointer == "/hull/stations/1/offsets/4"
    assert "folds back on itself at z = 1.5 m" in str(info.value)
    assert "station 1 (x = 5 m)" in str(info.value)


def test_fold_on_the_deck_is_refused_and_a_deck_run_going_inboard_is_not():
    doc = _box_doc([[0.0, 0.0], [1.0, 0.0]])
    doc["stations"][2]["offsets"] = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0]]
    assert hull_from_dict(doc).warnings == ()          # side, then the deck to the centreline
    doc["stations"][2]["offsets"] = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0], [0.0, 2.0], [0.5, 2.0]]
    with pytest.raises(HullError) as info:
        hull_from_dict(doc)
    assert info.value.pointer == "/hull/stations/2/offsets/4"


def test_repeated_points_are_not_a_fold():
    doc = _box_doc([[0.0, 0.0], [0.5, 0.0], [0.5, 0.0], [1.0, 0.0]])
    doc["stations"][0]["offsets"].insert(4, [1.0, 0.5])   # the side point twice
    assert hull_from_dict(doc).warnings == ()


def test_deck_edge_at_the_draft_up_to_round_off_is_at_the_draft():
    # issue 13: z = 0.9999999999999999 with draft 1 was "waterline z = 1 m, deck edge z = 1 m"
    hull = hull_from_dict(_box_doc([[0.0, 0.0], [1.0, 0.0]], side_top=0.9999999999999999))
    y, z = hull.wetted_contours()[1]
    assert z[-1] == 0.0 and y[-1] == 1.0                 # the contour ends on the waterline
    assert hull.section_breadth()[1] == pytest.approx(2.0, rel=1e-15)
    with pytest.raises(HullError, match="waterline z = 1 m, deck edge z = 0.999999 m"):
        hull_from_dict(_box_doc([[0.0, 0.0], [1.0, 0.0]], side_top=1.0 - 1e-6))


def test_trimmed_waterline_at_the_deck_passes_however_it_was_computed():
    # stations whose deck edge is the user's waterline T_aft + (T_fore - T_aft) x / L, which
    # differs from the solver's draft + trim (1/2 - x/L) by one unit in the last place
    lpp, draft, trim = 3.0, 1.0, 0.3
    t_aft, t_fore = draft + trim / 2, draft - trim / 2
    xs = lpp * np.array([0, 2, 4, 9, 12, 14, 16, 21, 22, 27, 29]) / 29
    stations = [Station(x, [0.0, 0.5, 0.5], [0.0, 0.1, t_aft + (t_fore - t_aft) * x / lpp]) for x in xs]
    solver_zw = draft + trim * (0.5 - xs / lpp)
    assert np.any(np.array([s.deck_z for s in stations]) < solver_zw)   # the round-off is there
    hull = build_hull("trimmed", lpp, draft, trim, stations)
    assert all(z[-1] == 0.0 for _, z in hull.wetted_contours())
    assert np.allclose(hull.section_breadth(), 1.0, rtol=1e-15)


def test_negative_round_off_in_half_breadth_and_height_is_zero():
    doc = _box_doc([[-1e-17, 0.0], [1.0, 0.0]])
    doc["stations"][1]["offsets"] = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.5], [1.0, 0.5 - 1e-17], [1.0, 2.0]]
    hull = hull_from_dict(doc)
    assert hull.stations[0].y[0] == 0.0
    assert np.all(np.diff(hull.stations[1].z) >= 0.0)
    with pytest.raises(HullError) as info:                  # a real negative half-breadth still fails
        hull_from_dict(_box_doc([[-1e-3, 0.0], [1.0, 0.0]]))
    assert info.value.pointer == "/hull/stations/0/offsets/0"


def test_tolerance_scales_with_the_hull():
    big = [Station(0.0, [0, 1], [0.0, 30.0])]
    assert length_tolerance(300.0, big) == pytest.approx(3e-7)
    assert length_tolerance(1.0, big) == pytest.approx(3e-8)      # depth larger than Lpp
    assert length_tolerance(float("nan"), [Station(0.0, [0, 1], [0.0, float("nan")])]) == 0.0


def test_station_without_immersed_area_between_floating_stations_is_refused():
    # found by tests/unit/test_property_contours.py: C_M and C_P were NaN
    doc = _box_doc([[0.0, 0.0], [1.0, 0.0]])
    doc["stations"][1]["offsets"] = [[0.0, 0.0], [0.0, 0.0], [0.0, 2.0]]
    with pytest.raises(HullError) as info:
        hull_from_dict(doc)
    assert info.value.pointer == "/hull/stations/1/offsets"
    assert "no immersed area at the draft" in str(info.value)
    doc["stations"][0]["offsets"] = [[0.0, 0.0], [0.0, 2.0], [0.0, 3.0]]     # a stem at an end is fine
    doc["stations"][1]["offsets"] = doc["stations"][2]["offsets"]
    assert hull_from_dict(doc).warnings == ()


def test_a_hull_wetted_at_one_station_only_is_refused_at_the_draft():
    # found by tests/unit/test_property_contours.py: the time domain's result was NaN
    doc = _box_doc([[0.0, 0.0], [1.0, 0.0]])
    for st in doc["stations"][:2]:
        st["offsets"] = [[0.0, 1.2], [1.0, 1.2], [1.0, 2.0]]      # keels above the waterline
    with pytest.raises(HullError) as info:
        hull_from_dict(doc)
    assert info.value.pointer == "/hull/draft"
    assert "at least 2 wetted stations" in str(info.value)
