"""Which added-resistance method is ``recommended``: a rule applied to measured evidence (issue 15).

Evidence: :data:`MEASURED_ERRORS`, each method's signed relative error against every measured
added resistance in shared/validation (computed and asserted by
tests/validation/test_resistance_validation_table.py, which also prints this table):

* ``wigley_I_fn030``: Wigley I, head seas, Fn 0.3, peak sigma_aw (Journee 1992, measured 27.6);
* ``kvlcc2_C1``: KVLCC2 model, head seas, Fn 0.142, lambda/L 0.917 (G2010 EFD via Ozdemir &
  Barlas 2016, measured 4.601).

The rule (:func:`choose_recommended`):

1. only methods that apply at every heading and speed are candidates
   (:data:`solver.resistance.validity.RANGES`: a routing table over all headings must not have
   holes), i.e. ``boese``, ``snnm`` and ``combined``;
2. of those, the lowest mean absolute error over the hull families (one measured case per
   family here: a slender fast hull and a full slow one, equal weight);
3. ties go to the earlier name in :data:`solver.resistance.METHODS`.

Two measured points are thin evidence, and SNNM is a regression on model tests (Liu &
Papanikolaou 2020) whose database includes Wigley hulls and full-form tankers, so its small
errors here are not independent of its fitting. The rule is kept as code so that a new measured
case added to the table (and to the test) changes the recommendation by the same rule.
"""
from __future__ import annotations

from typing import Mapping

__all__ = ["CASES", "MEASURED_ERRORS", "choose_recommended", "candidates", "markdown_table"]

#: measured cases: name -> (hull family, what is compared)
CASES: dict[str, tuple[str, str]] = {
    "wigley_I_fn030": ("slender (Wigley I)", "peak sigma_aw, head seas, Fn 0.3 (Journee 1992: 27.6)"),
    "kvlcc2_C1": ("full form (KVLCC2)", "sigma_aw at lambda/L 0.917, head seas, Fn 0.142 (G2010 EFD: 4.601)"),
}

#: signed relative error (ours / measured - 1) per method and case, as computed by
#: tests/validation/test_resistance_validation_table.py (asserted there within +-0.05)
MEASURED_ERRORS: dict[str, dict[str, float]] = {
    "gerritsma_beukelman": {"wigley_I_fn030": 0.672, "kvlcc2_C1": -0.349},
    "salvesen": {"wigley_I_fn030": 0.287, "kvlcc2_C1": -0.442},
    "boese": {"wigley_I_fn030": 1.105, "kvlcc2_C1": -0.558},
    "faltinsen_short_wave": {"wigley_I_fn030": -0.991, "kvlcc2_C1": -0.948},
    "snnm": {"wigley_I_fn030": -0.120, "kvlcc2_C1": 0.021},
    "stawave2": {"wigley_I_fn030": -0.750, "kvlcc2_C1": 0.314},
    "combined": {"wigley_I_fn030": 0.615, "kvlcc2_C1": -0.377},
}


def candidates(order: tuple[str, ...]) -> list[str]:
    """Methods of ``order`` that apply at every heading and speed (rule 1)."""
    from .validity import AFT_AT_SPEED_INVALID

    return [m for m in order if m not in AFT_AT_SPEED_INVALID and m != "stawave2"]


def _family_mean(errors: Mapping[str, float]) -> float:
    """Mean absolute error with each hull family weighted equally (rule 2)."""
    by_family: dict[str, list[float]] = {}
    for case, err in errors.items():
        by_family.setdefault(CASES[case][0] if case in CASES else case, []).append(abs(err))
    return sum(sum(v) / len(v) for v in by_family.values()) / len(by_family)


def choose_recommended(errors: Mapping[str, Mapping[str, float]], order: tuple[str, ...] | None = None) -> str:
    """The recommended method by the rule of the module docstring.

    Parameters
    ----------
    errors : method -> case -> signed relative error (-).
    order : method names in tie-break order (default :data:`solver.resistance.METHODS`).
    """
    if order is None:
        from . import METHODS as order  # noqa: N811 (the package's order)
    pool = [m for m in candidates(tuple(order)) if m in errors]
    if not pool:
        raise ValueError("no method that applies at every heading and speed has measured errors")
    return min(pool, key=lambda m: (_family_mean(errors[m]), pool.index(m)))


def markdown_table(errors: Mapping[str, Mapping[str, float]]) -> str:
    """README table: methods x measured cases, signed errors in %, the family mean and the pick."""
    cases = list(CASES)
    pick = choose_recommended(errors)
    head = "| method | " + " | ".join(f"{CASES[c][0]}: {c}" for c in cases) + " | mean abs. error | candidate |"
    rows = [head, "|" + "---|" * (len(cases) + 3)]
    pool = candidates(tuple(errors))
    for m, errs in errors.items():
        cells = " | ".join(f"{100 * errs[c]:+.0f} %" for c in cases)
        mark = "**recommended**" if m == pick else ("yes" if m in pool else "no (not every heading)")
        rows.append(f"| `{m}` | {cells} | {100 * _family_mean(errs):.0f} % | {mark} |")
    return "\n".join(rows)
