"""Property: any station contour ends in finite numbers or an error naming the field (issue 13).

Random hulls of 3 to 5 stations whose contours fold back (points out of order along a
horizontal run, keels listed outboard-then-inboard), repeat points, run flat or vertical,
touch the centreline, are tiny, or stop at the draft up to round-off; random frequency- and
time-domain options on small grids. Each case goes the way a submission goes: the wire
schema (``CaseIn``), the API's validation (``inline_spec``: geometry semantics and the
solver's rules at submission), then the worker's own code path (``worker.runner.run_spec``,
which maps every way a run ends to a job outcome). The claim: a refusal is a 422 whose
problem names a JSON pointer into the case, and a run ends ``succeeded`` with every number
finite or ``failed`` as ``invalid-case`` with a pointer; never an internal error, never any
other exception.

Bounded: 50 examples on 3-5 stations and 3 wave frequencies (or a 2-period linear/nonlinear
time-domain run on 8 panels) take 17 s on this machine (``--hypothesis-show-statistics`` prints
the time and the share of each ending); ``deadline=None`` because a loaded CI core would make a
per-example deadline flaky. ``derandomize`` keeps CI reproducible; a failing example is printed
in full (``note``). It found: a midship station of no area (C_M NaN, now refused at its
offsets) and a pinched midship section whose Ikeda roll damping overflowed (now an invalid-case
error naming the stage).
"""
from __future__ import annotations

import json
import math

from hypothesis import HealthCheck, event, given, note, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from api.jobs.service import inline_spec
from api.problems import Problem, from_validation_errors
from api.schemas.case import CaseIn
from solver.errors import SolverError
from worker.runner import run_spec

G = 9.80665
ULP = 2.0 ** -52

#: a few heights that matter: the keel, just below / at / just above the draft up to round-off
_ROUND_OFF = st.sampled_from([0.0, ULP, -ULP, 2 * ULP, 1e-17, -1e-17])


@st.composite
def contours(draw, draft: float, waterline: float, half_beam: float) -> list[list[float]]:
    """A station's [y, z] offsets keel -> deck: mostly plausible, often subtly broken.

    ``waterline`` is the local calm waterline (m above base, with the trim): a deck edge "at"
    it is computed the way a user might, up to round-off.
    """
    n = draw(st.integers(2, 7))
    # height steps: zero (flat runs), round-off, or real rises
    steps = draw(st.lists(st.one_of(st.just(0.0), st.just(1e-17), st.floats(0.05, 1.0)), min_size=n, max_size=n))
    total = sum(steps) or 1.0
    keel = draw(st.sampled_from([0.0, 0.0, 0.0, 0.1 * draft, 1.2 * draft]))      # raised keel, or a dry end
    top = draw(st.sampled_from(["at", "at", "above", "above", "above", "far_above", "far_above", "below"]))
    depth = {"at": waterline, "above": 1.5 * draft, "far_above": 2.5 * draft, "below": 0.99 * waterline}[top]
    depth = max(depth, keel)
    z = [keel]
    for s in steps:
        z.append(z[-1] + (depth - keel) * s / total)
    if top == "at" and depth == waterline:
        z[-1] = waterline * (1.0 + draw(_ROUND_OFF))              # the deck at the waterline, to round-off
    # half-breadths: a smooth-ish section, then mutations
    shape = draw(st.sampled_from(["box", "vee", "round", "random"]))
    ys = []
    for j in range(n + 1):
        t = j / n
        y = {"box": 1.0 if j else 0.0, "vee": t, "round": math.sin(0.5 * math.pi * t) ** 0.5,
             "random": draw(st.floats(0.0, 1.0))}[shape]
        ys.append(y * half_beam)
    pts = [[y, zz] for y, zz in zip(ys, z)]
    mutations = st.sampled_from(["fold_keel", "fold_run", "duplicate", "centreline", "vertical",
                                 "negative_round_off", "tiny"])
    for mutation in draw(st.one_of(st.just([]), st.just([]), st.lists(mutations, min_size=1, max_size=2))):
        j = draw(st.integers(0, len(pts) - 1))
        if mutation == "fold_keel":           # a deck-to-keel listing sorted by height: outboard first
            pts.insert(0, [0.13 * half_beam, pts[0][1]])
        elif mutation == "fold_run":          # an out-and-back along a horizontal run
            y0, z0 = pts[j]
            pts[j + 1:j + 1] = [[y0 + 0.2 * half_beam, z0], [max(y0 - 0.1 * half_beam, 0.0), z0]]
        elif mutation == "duplicate":
            pts.insert(j, list(pts[j]))
        elif mutation == "centreline":
            pts[j][0] = 0.0
        elif mutation == "vertical" and j + 1 < len(pts):
            pts[j + 1][0] = pts[j][0]
        elif mutation == "negative_round_off":
            pts[j][0] = -1e-17
        elif mutation == "tiny":
            pts = [[y * 1e-4, zz] for y, zz in pts]
    return pts


@st.composite
def cases(draw) -> dict:
    lpp = draw(st.sampled_from([1.0, 3.0, 50.0, 175.0]))
    draft = lpp * draw(st.sampled_from([0.03, 0.06]))
    half_beam = lpp * draw(st.sampled_from([0.01, 0.06, 0.1]))
    n = draw(st.integers(3, 5))
    trim = draw(st.sampled_from([0.0, 0.0, 0.02 * draft, -0.05 * draft]))
    t_aft, t_fore = draft + trim / 2, draft - trim / 2
    stations = []
    for i in range(n):
        x = lpp * i / (n - 1)
        waterline = t_aft + (t_fore - t_aft) * x / lpp          # not the solver's formula: round-off differs
        stations.append({"x": x, "offsets": draw(contours(draft, waterline, half_beam))})
    case = {"hull": {"name": "random", "lpp": lpp, "draft": draft, "trim": trim, "stations": stations},
            "mass": {"vcg": draw(st.sampled_from([0.5, 1.0])) * draft}}
    omega_l = math.sqrt(2 * math.pi * G / lpp)        # lambda = Lpp
    if draw(st.booleans()):
        case["conditions"] = {"speeds": [0.0, 0.1 * math.sqrt(G * lpp)][: draw(st.integers(1, 2))],
                              "headings_deg": draw(st.sampled_from([[180], [180, 90], [150, 30]])),
                              "wavelength_ratios": [0.5, 1.0, 2.0]}
        case["analysis"] = {"kind": "frequency_domain",
                            "options": {"section_method": draw(st.sampled_from(["frank", "lewis"]))}}
    else:
        case["analysis"] = {"kind": "time_domain", "options": {
            "amplitude": draft * draw(st.sampled_from([0.05, 0.5, 1.5])), "omega": omega_l,
            "speed": draw(st.sampled_from([0.0, 0.2 * math.sqrt(G * lpp)])), "ramp_periods": 1.0,
            "analysis_periods": 2, "n_panels": 8, "table_levels": 4,
            "nonlinear": draw(st.booleans())}}
    return case


def _pointer_of_refusal(case: dict) -> str | None:
    """The pointer of the 422 the API answers for ``case``, None if it accepts it (spec in case)."""
    try:
        model = CaseIn.model_validate(case)
    except ValidationError as exc:
        problem = from_validation_errors(exc.errors(), CaseIn)
        assert problem.status == 422, problem.detail
        return problem.errors[0]["pointer"]
    try:
        case["_spec"] = inline_spec(model)
    except SolverError as exc:
        return exc.pointer
    except Problem as exc:
        assert exc.status == 422, exc.detail
        return (exc.errors or [{}])[0].get("pointer", "")
    return None


def _non_finite(doc, path: str = ""):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _non_finite(v, f"{path}/{k}")
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _non_finite(v, f"{path}/{i}")
    elif isinstance(doc, float) and not math.isfinite(doc):
        yield path


@settings(max_examples=50, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(cases())
def test_every_contour_ends_in_finite_numbers_or_an_error_naming_the_field(case):
    note(json.dumps(case))            # printed in full with a failing example
    pointer = _pointer_of_refusal(case)
    kind = case["analysis"]["kind"]
    if pointer is not None:
        event(f"{kind}: refused at submission")
        assert pointer.startswith("/"), f"a 422 that names no field: {pointer!r}"
        return
    outcome = run_spec(case.pop("_spec"), time_limit_s=60.0)
    event(f"{kind}: {outcome.status}")
    if outcome.status == "succeeded":
        assert list(_non_finite(outcome.document)) == []
        return
    assert outcome.status == "failed"
    assert outcome.error["type"].endswith("invalid-case"), outcome.error
    assert outcome.error["pointer"].startswith("/"), outcome.error
