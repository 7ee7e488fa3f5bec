"""Lookup tables in the database and in this API process's cache.

Owner isolation as for jobs (:func:`api.hulls.service.visible`: admin sees every owner's). A
table's arrays are its job's ``result_arrays`` (one chunk per speed block, concatenated in order
by :func:`api.results.store.read`); decoded once per table into :class:`api.lookups.query.Decoded`
and kept in a bounded LRU (:data:`CACHE_TABLES`) with the row's id, owner and solver version. A
table row never changes once assembled (no route updates or deletes it), so the cached owner
answers the owner check exactly as the row would (:func:`cached`): a query after the first reads
nothing from the database (the API key is cached too, ``api.auth.keys``) and costs its parsing and
the interpolation only.
"""
from __future__ import annotations

import threading
from collections import OrderedDict
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from api.auth.keys import Principal
from api.db.models import LookupTable, Result
from api.hulls.service import visible
from api.lookups.query import Decoded
from api.pagination import page, paginate
from api.problems import Problem
from api.results import store

#: Decoded tables kept per API process (a 26 x 13 x 18 table of two methods is ~100 kB).
CACHE_TABLES = 64
_cache: OrderedDict[str, tuple[str, Decoded]] = OrderedDict()  # table id -> (owner, decoded)
_lock = threading.Lock()
#: Members of a table's description that are its arrays (placeholders in the row), not its description.
ARRAYS = ("r_aw_per_hs2", "defined", "r_aw_per_hs2_spread")


def get(session: Session, who: Principal, table_id: str) -> LookupTable:
    row = session.scalar(visible(select(LookupTable).where(LookupTable.id == table_id), LookupTable, who))
    if row is None:
        raise Problem(404, f"no lookup table {table_id!r}", slug="not-found")
    return row


def list_page(session: Session, who: Principal, hull_id: str | None, cursor: str | None,
              limit: int) -> tuple[list[LookupTable], str | None]:
    stmt = visible(select(LookupTable), LookupTable, who)
    if hull_id:
        stmt = stmt.where(LookupTable.hull_id == hull_id)
    return page(list(session.scalars(paginate(stmt, LookupTable, cursor, limit))), limit)


def table_out(row: LookupTable) -> dict[str, Any]:
    base = f"/v1/lookup-tables/{row.id}"
    return {"id": row.id, "job_id": row.job_id, "version": row.version, "hull_id": row.hull_id,
            "hull_name": row.hull_name, "hull_hash": row.hull_hash, "spec_hash": row.spec_hash,
            "solver_version": row.solver_version, "method": row.method, "created_at": row.created_at,
            "table": {k: v for k, v in row.description.items() if k not in ARRAYS},
            "links": {"self": base, "query": f"{base}/query", "netcdf": f"{base}/table.nc", "csv": f"{base}/table.csv",
                      "job": f"/v1/jobs/{row.job_id}"}}


def stored(session: Session, row: LookupTable) -> store.StoredResult:
    """The job result that holds the table's arrays."""
    result = session.scalar(select(Result).where(Result.job_id == row.job_id))
    if result is None:
        raise Problem(409, f"lookup table {row.id}: its job's result is missing", slug="result-missing")
    return store.read(session, result)


def cached(who: Principal, table_id: str) -> Decoded | None:
    """The decoded table from this process's cache, None when it is not there; a 404
    :class:`Problem` for a cached table of another owner (as :func:`get` would answer)."""
    with _lock:
        hit = _cache.get(table_id)
        if hit is None:
            return None
        _cache.move_to_end(table_id)
    owner, value = hit
    if not who.is_admin and owner != who.owner:
        raise Problem(404, f"no lookup table {table_id!r}", slug="not-found")
    return value


def decoded(session: Session, row: LookupTable) -> Decoded:
    """The table ready for queries, from the cache or decoded from its arrays."""
    with _lock:
        hit = _cache.get(row.id)
        if hit is not None:
            _cache.move_to_end(row.id)
            return hit[1]
    doc = stored(session, row).document()["lookup_table"]
    value = Decoded.from_document(doc, row.method)
    with _lock:
        _cache[row.id] = (row.owner, value)
        while len(_cache) > CACHE_TABLES:
            _cache.popitem(last=False)
    return value
