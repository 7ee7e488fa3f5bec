"""The geometry check of a submitted hull (``solver.hull.build_hull`` on the validated wire model),
remembered per geometry. Pure (numpy + solver): ``seakeep solve`` runs it without the database
layer that :mod:`api.hulls.service` (which re-exports these names) needs."""
from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from api.schemas.case import HullIn
    from solver.hull import Hull as SolverHull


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
