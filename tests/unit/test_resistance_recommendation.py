"""The rule that picks ``recommended`` (solver.resistance.recommendation), tested on its inputs."""
from __future__ import annotations

import pytest

from solver.resistance import METHODS, RECOMMENDED
from solver.resistance.recommendation import MEASURED_ERRORS, candidates, choose_recommended, markdown_table


def _table(**errs):
    return {m: {"wigley_I_fn030": e[0], "kvlcc2_C1": e[1]} for m, e in errs.items()}


def test_recorded_evidence_gives_snnm():
    # SNNM -12 % / +2 % (mean 7 %) against combined +62 % / -38 % (50 %), Boese +111 % / -56 % (83 %)
    assert RECOMMENDED == choose_recommended(MEASURED_ERRORS) == "snnm"


def test_only_methods_valid_at_every_heading_and_speed_are_candidates():
    assert candidates(METHODS) == ["boese", "snnm", "combined"]
    # a head-sea-only method with the smallest error is not picked
    errs = _table(stawave2=(0.0, 0.0), snnm=(0.3, 0.3), combined=(0.2, -0.5))
    assert choose_recommended(errs) == "snnm"  # 0.30 < 0.35


def test_mean_absolute_error_not_signed_and_families_weighted_equally(monkeypatch):
    # combined's errors cancel in a signed mean (+0.4, -0.4) but not in the absolute one
    assert choose_recommended(_table(combined=(0.4, -0.4), boese=(0.35, 0.35))) == "boese"
    # two cases of one family count as one family: boese's two slender cases (0, 0) and full (0.5)
    # -> 0.25; snnm (0.3, 0.3, 0.1) -> 0.2 (a plain mean over cases would give 0.167 vs 0.233)
    from solver.resistance import recommendation

    monkeypatch.setitem(recommendation.CASES, "wigley_II", ("slender (Wigley I)", "a second slender case"))
    errs = {"boese": {"wigley_I_fn030": 0.0, "wigley_II": 0.0, "kvlcc2_C1": 0.5},
            "snnm": {"wigley_I_fn030": 0.3, "wigley_II": 0.3, "kvlcc2_C1": 0.1}}
    assert choose_recommended(errs) == "snnm"


def test_ties_go_to_the_earlier_method_and_no_candidate_is_an_error():
    assert choose_recommended(_table(combined=(0.1, 0.1), boese=(0.1, -0.1))) == "boese"
    with pytest.raises(ValueError):
        choose_recommended(_table(gerritsma_beukelman=(0.0, 0.0)))


def test_markdown_table_marks_the_pick():
    text = markdown_table(MEASURED_ERRORS)
    assert "| `snnm` | -12 % | +2 % | 7 % | **recommended** |" in text
    assert text.count("\n") == len(METHODS) + 1
