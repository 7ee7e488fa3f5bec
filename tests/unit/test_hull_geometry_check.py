"""``api.hulls.service.check_geometry`` (the submission check, from the validated wire model)
refuses and accepts exactly what ``solver.hull.hull_from_dict`` (the worker's parse) does, with
the same pointer and words."""
from __future__ import annotations

import copy

import pytest

from api.hulls.service import check_geometry
from api.schemas.case import HullIn
from solver.hull import HullError, hull_from_dict

SECTION = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]
BOX = {"name": "box", "lpp": 10.0, "draft": 1.0,
       "stations": [{"x": x, "offsets": copy.deepcopy(SECTION)} for x in (0.0, 5.0, 10.0)]}


def _variant(path: tuple, value: object) -> dict:
    doc = copy.deepcopy(BOX)
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return doc


CASES = [
    _variant(("stations", 1, "offsets"), [[0.0, 0.0], [1.0, 0.5], [1.0, 0.2], [1.0, 2.0]]),  # z decreasing
    _variant(("stations", 2, "x"), 5.0),  # not forward of station 1
    _variant(("draft",), 3.0),  # waterline above the deck
    _variant(("stations", 1, "offsets"), [[0.0, 0.0], [0.5, 0.0], [0.5, 1.0], [1.0, 1.0], [0.2, 1.0], [0.2, 2.0]]),  # fold
    _variant(("stations", 0, "offsets"), [[0.5, 0.0], [0.0, 0.0], [1.0, 1.0], [1.0, 2.0]]),  # keel listed outboard first
    BOX,
]


@pytest.mark.parametrize("doc", CASES)
def test_submission_check_agrees_with_the_workers_parse(doc: dict) -> None:
    def outcome(check):  # type: ignore[no-untyped-def]
        try:
            hull = check()
        except HullError as exc:
            return ("refused", exc.pointer, exc.message)
        return ("accepted", hull.warnings, [s.y.tolist() for s in hull.stations])

    expected = outcome(lambda: hull_from_dict(doc))
    assert outcome(lambda: check_geometry(HullIn.model_validate(doc))) == expected
    if doc is not BOX:
        assert expected[0] == "refused" or expected[1], expected  # each bad variant is refused or warned
