"""The stored spec of a case with an inline hull: the pure part of job submission.

Pure (pydantic model in, dict out; no session, no web stack): ``seakeep solve`` validates a case
file with it, so the local path and ``POST /v1/jobs`` (:mod:`api.jobs.service`, which re-exports
these names) store the same spec without the solve importing SQLAlchemy or FastAPI.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from api.hulls.geometry import require_valid_geometry
from api.jobs.checks import check_spec
from api.problems import invalid

if TYPE_CHECKING:
    from api.schemas.case import CaseIn


def inline_spec(case: CaseIn) -> dict[str, Any]:
    """The stored spec of a case with an inline hull (pure: no session, no key).

    Checks the geometry semantics (``api.hulls.geometry.check_geometry``: ``HullError`` with its
    pointer, a 422 in the API; a geometry that passed lately is not checked again,
    ``require_valid_geometry``), converts ``speeds_kn`` / ``froude_numbers`` to m/s and checks the
    rules the solver would otherwise apply only in the worker (``api.jobs.checks.check_spec``:
    ``SolverError``, a 422). ``seakeep solve`` uses it, so the local path and ``POST /v1/jobs``
    store the same spec.
    """
    if case.hull_id is not None or case.hull is None:
        raise invalid("/hull_id", "a registered hull needs the service; give 'hull' and 'mass' inline")
    spec = case.model_dump(mode="json", exclude_none=True)
    spec.pop("force", None)
    # the geometry checks (build_hull, ~2 ms for the Wigley example) stay at submission: a bad
    # contour or a hull that floats nothing is a 422 naming the field, not a failed job
    require_valid_geometry(case.hull)
    return _checked(spec, case)


def _checked(spec: dict[str, Any], case: CaseIn) -> dict[str, Any]:
    """``spec`` (hull inline) with its speeds in m/s, after the solver's rules (check_spec)."""
    if case.conditions is not None:
        spec["conditions"]["speeds"] = case.conditions.speeds_m_s(spec["hull"]["lpp"], case.environment.g)
    check_spec(spec)
    return spec
