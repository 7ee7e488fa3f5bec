"""Hull registration and look-up; hydrostatics are computed synchronously (milliseconds)."""
from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from api.auth.keys import Principal
from api.db.models import Hull
from api.hulls.geometry import (GEOMETRY_CACHE_SIZE, _checked_geometries, check_geometry,  # noqa: F401
                                geometry_digest, require_valid_geometry)
from api.jsonutil import jsonable, sha256_of
from api.pagination import page, paginate
from api.problems import Problem
from api.schemas.case import HullIn, HullRegistrationIn, check_limits
from api.settings import Settings


def validate_limits(body: Any, settings: Settings) -> None:
    """Raise a 422 problem naming each field over a size limit."""
    errors = check_limits(body, settings)
    if errors:
        detail = errors[0]["detail"] if len(errors) == 1 else f"{len(errors)} size limits exceeded; see errors"
        raise Problem(422, detail, slug="limit-exceeded", title="Case too large", errors=errors)


def compute_hydrostatics(hull: HullIn, mass: dict[str, Any], rho: float, g: float,
                         pointer: str = "/hull") -> tuple[dict[str, Any], list[str]]:
    """Hydrostatics of a wire hull after :func:`check_geometry` (``HullError`` with a pointer)."""
    from solver.hull import HullError
    from solver.hydrostatics import hydrostatics

    checked = check_geometry(hull, pointer)
    lcg = mass.get("lcg")
    try:
        result = hydrostatics(checked, vcg=float(mass["vcg"]), rho=rho, g=g, lcg=None if lcg is None else float(lcg))
    except (ValueError, ArithmeticError) as exc:  # a geometry build_hull let through: a 422, never a 500
        raise HullError(pointer, f"the hydrostatics of this hull cannot be computed: {exc}") from None
    return jsonable(result.to_dict()), list(checked.warnings)


def register(session: Session, who: Principal, body: HullRegistrationIn, settings: Settings) -> Hull:
    validate_limits(body, settings)
    spec = body.model_dump(mode="json", exclude_none=True)
    hydro, warnings = compute_hydrostatics(body.hull, spec["mass"], body.environment.rho, body.environment.g)
    row = Hull(owner=who.owner, name=body.hull.name, spec=spec,
               hydrostatics={**hydro, "warnings": warnings} if warnings else hydro,
               spec_hash=sha256_of(spec))
    session.add(row)
    session.flush()
    return row


def visible(stmt: Any, model: Any, who: Principal) -> Any:
    """Restrict ``stmt`` to the caller's rows (admin sees every owner's)."""
    return stmt if who.is_admin else stmt.where(model.owner == who.owner)


def get(session: Session, who: Principal, hull_id: str) -> Hull:
    row = session.scalar(visible(select(Hull).where(Hull.id == hull_id), Hull, who))
    if row is None:
        raise Problem(404, f"no hull {hull_id!r}", slug="not-found")
    return row


def find(session: Session, who: Principal, hull_id: str) -> Hull | None:
    return session.scalar(visible(select(Hull).where(Hull.id == hull_id), Hull, who))


def list_page(session: Session, who: Principal, cursor: str | None, limit: int) -> tuple[list[Hull], str | None]:
    stmt = paginate(visible(select(Hull), Hull, who), Hull, cursor, limit)
    return page(list(session.scalars(stmt)), limit)
