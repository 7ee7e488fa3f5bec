"""``GET /v1/jobs/{id}/result`` answers: JSON, CSV or netCDF of a stored result, streamed.

Each format is a view of the stored arrays (DESIGN.md section 1): the route reads the skeleton
and the compressed bytes of the arrays the answer needs (all, or those under ``?include=``)
while its session is open, then a generator decodes one array at a time as it writes.
"""
from __future__ import annotations

from typing import Literal

from fastapi.responses import StreamingResponse
from sqlalchemy.orm import Session

from api.db.models import Result
from api.results import include as including
from api.results import store
from api.results.csv_export import iter_csv
from api.results.netcdf import iter_netcdf
from api.results.stream import iter_json

MEDIA_TYPES = {"json": "application/json", "csv": "text/csv; charset=utf-8", "netcdf": "application/x-netcdf"}
SUFFIXES = {"csv": "csv", "netcdf": "nc"}


def answer(session: Session, row: Result, job_id: str, format: Literal["json", "csv", "netcdf"],
           include: str | None) -> StreamingResponse:
    """The streamed answer of the result ``row`` in ``format``, limited to ``include``."""
    skeleton = row.document
    paths = including.parse(include)
    if paths is not None:
        skeleton = including.select(skeleton, paths)
    stored = store.read(session, row, skeleton=skeleton)
    headers = {}
    if format in SUFFIXES:
        headers["Content-Disposition"] = f'attachment; filename="{job_id}.{SUFFIXES[format]}"'
    if format == "json":
        body = iter_json(stored.skeleton, stored.load)
    elif format == "csv":
        body = (text.encode() for text in iter_csv(stored.document()))
    else:
        body = iter_netcdf(stored.document(), title=f"seakeep result of job {job_id}")
    return StreamingResponse(body, media_type=MEDIA_TYPES[format], headers=headers)
