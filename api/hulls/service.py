"""Hull registration and look-up; hydrostatics are computed synchronously (milliseconds)."""
from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from typing import TYPE_CHECKING, Any

import numpy as np
from sqlalchemy import select
from sqlalchemy.orm import Session

from api.auth.keys import Principal
from api.db.models import Hull
from api.jsonutil import jsonable, sha256_of
from api.pagination import page, paginate
from api.problems import Problem
from api.schemas.case import HullIn, HullRegistrationIn, check_limits
from api.settings import Settings

if TYPE_CHECKING:
    from solver.hull import Hull as SolverHull


def validate_limits(body: Any, settings: Settings) -> None:
    """Raise a 422 problem naming each field over a size limit."""
    errors = check_limits(body, settings)
    if errors:
        detail = errors[0]["detail"] if len(errors) == 1 else f"{len(errors)} size limits exceeded; see errors"
        raise Problem(422, detail, slug="limit-exceeded", title="Case too large", errors=errors)


def check_geometry(hull: HullIn, pointer: str = "/hull") -> "SolverHull":
    """The geometry semantics of a validated wire hull: ``solver.hull.build_hull`` itself (offsets
    keel -> deck, no folds, stations aft -> forward, waterline below the deck, something
    afloat; ``HullError`` with its pointer, a 422 in the API).

    The stations are built straight from the model, whose numbers the schema has already
    typed and checked finite, instead of through ``solver.hull.hull_from_dict``: its JSON walk
    re-checks each point (2.7 of 3.6 ms for the 21 x 27 offsets of the Wigley example).
    """
    from solver.hull import Station, build_hull

    stations = [Station(s.x, *points.T) for s, points in zip(hull.stations, _offsets(hull))]
    return build_hull(hull.name, hull.lpp, hull.draft, hull.trim, stations, pointer=pointer)


def _offsets(hull: HullIn) -> list[np.ndarray]:
    """Each station's offsets as an (n, 2) float array [y, z] (m)."""
    return [np.asarray(s.offsets, dtype=float).reshape(-1, 2) for s in hull.stations]


#: Geometries that passed :func:`check_geometry` lately in this process (sha256 of their numbers),
#: at most ``GEOMETRY_CACHE_SIZE``, least recently used first out.
GEOMETRY_CACHE_SIZE = 512
_checked_geometries: OrderedDict[bytes, None] = OrderedDict()
_checked_lock = threading.Lock()


def geometry_digest(hull: HullIn) -> bytes:
    """sha256 of every number :func:`check_geometry` depends on (lpp, draft, trim, each station's x
    and offsets as float64; not the name): equal digests, equal outcome of the check."""
    digest = hashlib.sha256(np.array([hull.lpp, hull.draft, hull.trim, len(hull.stations)], dtype=float).tobytes())
    for s, points in zip(hull.stations, _offsets(hull)):
        digest.update(np.array([s.x, len(points)], dtype=float).tobytes())
        digest.update(points.tobytes())
    return digest.digest()


def require_valid_geometry(hull: HullIn, pointer: str = "/hull") -> None:
    """:func:`check_geometry` for job submission, remembered: a geometry that passed lately is not
    checked again (``build_hull`` is deterministic in these numbers). A parametric study or a
    routing tool sends the same hull with other conditions over and over; its check (~2 ms for
    the 21 x 27 offsets of the Wigley example, most of a POST's CPU) then costs a hash (~0.2 ms).
    Only passes are remembered: a bad hull is checked (and refused with its pointer) each time."""
    key = geometry_digest(hull)
    with _checked_lock:
        if key in _checked_geometries:
            _checked_geometries.move_to_end(key)
            return
    check_geometry(hull, pointer)
    with _checked_lock:
        _checked_geometries[key] = None
        while len(_checked_geometries) > GEOMETRY_CACHE_SIZE:
            _checked_geometries.popitem(last=False)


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
