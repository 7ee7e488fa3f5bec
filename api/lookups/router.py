"""Routes of the lookup-table domain (scope ``lookups:read``; thin: services do the work)."""
from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Depends, Path, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import Response, StreamingResponse
from fastapi.security import HTTPAuthorizationCredentials

from api.auth.keys import Principal, cached_principal
from api.db.session import request_session, transaction
from api.deps import ID_PATTERN, SessionDep, current_key, require
from api.deps import _bearer as bearer  # the one HTTPBearer scheme of the OpenAPI description
from api.lookups import query, service
from api.lookups.schemas import MAX_QUERY_POINTS, LookupTableOut, LookupTablePage, QueryIn, QueryOut
from api.openapi_docs import PROBLEM_RESPONSES, problems
from api.pagination import CURSOR_MAX_LENGTH, CURSOR_PATTERN, DEFAULT_LIMIT, MAX_LIMIT
from api.problems import Problem
from api.results.netcdf import iter_netcdf

router = APIRouter(prefix="/v1/lookup-tables", tags=["lookup tables"], responses=PROBLEM_RESPONSES)
LookupKey = Annotated[Principal, Depends(require("lookups:read"))]
TableId = Annotated[str, Path(pattern=ID_PATTERN, max_length=64, description="lookup table id")]


@router.get("", response_model=LookupTablePage, summary="List lookup tables (newest first)",
            responses=problems(400, 422))
def list_tables(
    who: LookupKey, session: SessionDep,
    hull_id: Annotated[str | None, Query(pattern=ID_PATTERN, max_length=64, description="only tables of this "
                                         "registered hull")] = None,
    cursor: Annotated[str | None, Query(max_length=CURSOR_MAX_LENGTH, pattern=CURSOR_PATTERN,
                                        description="next_cursor of the previous page")] = None,
    limit: Annotated[int, Query(ge=1, le=MAX_LIMIT, description="page size")] = DEFAULT_LIMIT,
) -> dict[str, Any]:
    rows, next_cursor = service.list_page(session, who, hull_id, cursor, limit)
    return {"items": [service.table_out(r) for r in rows], "next_cursor": next_cursor}


@router.get("/{table_id}", response_model=LookupTableOut, summary="Get a lookup table's grid, units, "
            "conventions, method and provenance", responses=problems(404, 422))
def get_table(table_id: TableId, who: LookupKey, session: SessionDep) -> dict[str, Any]:
    return service.table_out(service.get(session, who, table_id))


#: Bodies up to this size are answered on the event loop (a few points: well under a millisecond
#: of work); larger ones, and any that needs the database, on the thread pool.
INLINE_BODY_BYTES = 16 * 1024
_needs_scope = require("lookups:read")


def _verified(request: Request, credentials: HTTPAuthorizationCredentials | None) -> Principal:
    """The caller verified on the database (401 unless the key is valid), as ``api.deps.current_key``."""
    with transaction(lambda: request_session(request.app.state.sessionmaker)) as session:
        return current_key(session, credentials)


def _answer(request: Request, who: Principal, table_id: str, body: bytes) -> Response:
    points = query.parse(query.decode(body))  # before the table is read: a bad query reads and changes nothing
    table = service.cached(who, table_id)  # a table queried before costs no database statement
    if table is None:
        with transaction(lambda: request_session(request.app.state.sessionmaker)) as session:
            table = service.decoded(session, service.get(session, who, table_id))
    return Response(query.encode(query.answer(table_id, table, points)), media_type="application/json")


@router.post(
    "/{table_id}/query", response_model=QueryOut, summary="Added resistance at many points (vectorised)",
    description="Equal-length arrays, one item per point: `speed` (m/s) or `speed_kn`, `hs` (m; alias VHM0, "
    "swh), `tp` (s; alias VTPK, pp1d), and `heading_deg` (beta: 180 = head seas) or `course_deg` + "
    "`wave_from_deg` (both clockwise from North, waves coming from; alias VMDR, mwd). Answers `r_aw` (N) per "
    "point with the spread of the methods defined there, `r_aw_min` / `r_aw_max` (N), and `delta_power` (W) and "
    "`attainable_speed` (m/s) when the table has calm-water data. Linear in "
    "speed and heading, PCHIP in Tp. A point outside the grid is a 422 naming the first one unless "
    f"`\"extrapolate\": \"clamp\"`. At most {MAX_QUERY_POINTS} points. See docs/ROUTING.md.",
    openapi_extra={"requestBody": {"required": True, "content": {
        "application/json": {"schema": QueryIn.model_json_schema()}}}},
    responses=problems(404, 413, 415, 422),
)
async def query_table(table_id: TableId, request: Request,
                      credentials: Annotated[HTTPAuthorizationCredentials | None, Depends(bearer)]) -> Response:
    # Async, with no sync dependency: a cached key and table are answered on the event loop with
    # no thread hand-off (each costs up to a GIL switch interval under load); the body is decoded
    # by orjson and checked by numpy (api.lookups.query), not by pydantic.
    cached = credentials is not None and cached_principal(request.app.state.sessionmaker.kw["bind"].url,
                                                          credentials.credentials)
    who = await _needs_scope(cached or await run_in_threadpool(_verified, request, credentials))
    if "json" not in request.headers.get("content-type", "").split(";")[0]:
        raise Problem(415, f"POST {request.url.path} takes a JSON body: send Content-Type: application/json",
                      slug="unsupported-media-type")
    body = await request.body()
    if len(body) <= INLINE_BODY_BYTES and service.cached(who, table_id) is not None:
        return _answer(request, who, table_id, body)
    return await run_in_threadpool(_answer, request, who, table_id, body)


@router.get("/{table_id}/table.nc", summary="The table as CF-1.8 netCDF-4 (xarray.open_dataset reads it)",
            responses={**problems(404, 422), 200: {"content": {"application/x-netcdf": {}}}})
def table_netcdf(table_id: TableId, who: LookupKey, session: SessionDep) -> StreamingResponse:
    row = service.get(session, who, table_id)
    document = service.stored(session, row).document()
    body = iter_netcdf({"lookup_table": document["lookup_table"], "provenance": document.get("provenance", {})},
                       title=f"seakeep added-resistance lookup table {row.id} ({row.hull_name}, version {row.version})",
                       strip_section=True)
    return StreamingResponse(body, media_type="application/x-netcdf",
                             headers={"Content-Disposition": f'attachment; filename="{row.id}.nc"'})


#: ``r_aw_per_hs2_min`` / ``_max``: the node's spread of the methods (the same on every method's row;
#: empty for a table built before issue 15).
CSV_COLUMNS = ("method", "speed", "speed_kn", "heading_deg", "tp", "r_aw_per_hs2", "defined", "r_aw_per_hs2_min",
               "r_aw_per_hs2_max")


@router.get("/{table_id}/table.csv", summary="The table as long-form CSV (one row per method and node)",
            responses={**problems(404, 422), 200: {"content": {"text/csv": {}}}})
def table_csv(table_id: TableId, who: LookupKey, session: SessionDep) -> StreamingResponse:
    row = service.get(session, who, table_id)
    doc = service.stored(session, row).document()["lookup_table"]
    return StreamingResponse(_csv_rows(doc), media_type="text/csv; charset=utf-8",
                             headers={"Content-Disposition": f'attachment; filename="{row.id}.csv"'})


def _csv_rows(doc: dict[str, Any]) -> Iterator[bytes]:
    from solver.lookup import KNOT

    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    speeds, headings, tps = (np.asarray(doc[k], dtype=float) for k in ("speed", "heading_deg", "tp"))
    spread = doc.get("r_aw_per_hs2_spread")
    lo, hi = (None, None) if spread is None else (np.asarray(spread["min"], float), np.asarray(spread["max"], float))
    for method, values in doc["r_aw_per_hs2"].items():
        defined = np.asarray(doc["defined"][method], dtype=bool)
        for i, u in enumerate(speeds):  # one speed's rows per chunk of the stream
            for j, h in enumerate(headings):
                for k, t in enumerate(tps):
                    bounds = ("", "") if lo is None else (repr(float(lo[i, j, k])), repr(float(hi[i, j, k])))
                    writer.writerow((method, repr(float(u)), repr(float(u / KNOT)), repr(float(h)), repr(float(t)),
                                     repr(float(values[i, j, k])), int(defined[i, j, k]), *bounds))
            yield out.getvalue().encode()
            out.seek(0)
            out.truncate()
