"""Results in the database: a small metadata document plus one row per array (``result_arrays``).

Layout (migration 0003):

- ``results``: one row per succeeded job; ``document`` holds the whole v1 document for rows
  written before 0003 (``storage = "document"``) and the *skeleton* for new ones
  (``storage = "arrays"``: the document with each large array replaced by ``{"$array": name}``,
  :mod:`api.results.arrays`); ``size_bytes`` is the stored size (skeleton JSON + array bytes).
- ``result_arrays``: one row per (job, array name, chunk): dims (names), shape, dtype, codec and
  the compressed bytes. A chunk is a block of the array's first dimension starting at ``start``
  (``chunk = 0, start = 0`` holds the whole array). Writers of fan-out work (lookup-table chunks,
  flare-study runs, grids split by speed) call :func:`write_arrays` once per chunk; a chunk run
  twice replaces its own rows, and readers concatenate the chunks in order.
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import numpy as np
from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from api.db.models import Result, ResultArray
# check_strict_json and _without_arrays live in api.results.arrays (no SQLAlchemy: seakeep solve checks
# its result without importing the database layer); imported here for the writers and api.results.netcdf
from api.results.arrays import (CODEC, StoredArray, _without_arrays, check_strict_json, decode,  # noqa: F401
                                encode, first_not_finite, join, nbytes, split)

STORAGE_DOCUMENT = "document"
STORAGE_ARRAYS = "arrays"



def stored_size(document: dict[str, Any]) -> int:
    """Bytes ``document`` takes uncompressed: its arrays plus the JSON of the rest."""
    return nbytes(document) + len(json.dumps(_without_arrays(document), separators=(",", ":")))


def write_arrays(session: Session, job_id: str, arrays: Iterable[StoredArray], *, chunk: int = 0,
                 start: int = 0) -> int:
    """Store ``arrays`` as chunk ``chunk`` (rows ``start``.. of their first dimension) of job
    ``job_id``, replacing what that chunk stored before. Returns the bytes written."""
    arrays = list(arrays)
    names = [a.name for a in arrays]
    if names:
        session.execute(delete(ResultArray).where(ResultArray.job_id == job_id, ResultArray.name.in_(names),
                                                  ResultArray.chunk == chunk))
    total = 0
    for array in arrays:
        blob = encode(array.data)
        total += len(blob)
        session.add(ResultArray(job_id=job_id, name=array.name, chunk=chunk, start=start, dims=list(array.dims),
                                shape=list(array.shape), dtype=array.dtype, codec=CODEC, data=blob))
    session.flush()
    return total


def add_result(session: Session, job_id: str, document: dict[str, Any], created_at: datetime) -> Result:
    """Add the result of job ``job_id`` (its numpy arrays as ``result_arrays`` rows, the rest as
    the skeleton) to ``session``; the caller commits it with the job's status."""
    skeleton, arrays = split(document)
    stored = write_arrays(session, job_id, arrays)
    text = json.dumps(skeleton, separators=(",", ":"), allow_nan=False)
    row = Result(job_id=job_id, document=skeleton, created_at=created_at, storage=STORAGE_ARRAYS,
                 size_bytes=len(text.encode()) + stored)
    session.add(row)
    return row


@dataclass
class StoredResult:
    """A result as read from the database: the skeleton and a loader of its arrays.

    ``skeleton`` is the whole document for rows stored before the arrays (``storage =
    "document"``), which then has no placeholders. ``load(name)`` decodes one array (chunks
    concatenated); the compressed bytes of the arrays asked for are read up front, so the
    loader needs no database session (a streamed answer runs after the request's session).
    """

    skeleton: dict[str, Any]
    blobs: dict[str, list[tuple[int, str, bytes]]]

    def load(self, name: str) -> np.ndarray:
        parts = [decode(blob, codec) for _, codec, blob in sorted(self.blobs[name], key=lambda p: p[0])]
        return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=0)

    def document(self) -> dict[str, Any]:
        """The document with numpy arrays in place (plots, netCDF)."""
        return join(self.skeleton, self.load)


def read(session: Session, row: Result, names: Callable[[dict[str, Any]], Iterable[str]] | None = None,
         skeleton: dict[str, Any] | None = None) -> StoredResult:
    """The stored result of ``row``, with the bytes of the arrays ``skeleton`` (default the row's)
    refers to, or of ``names(skeleton)``."""
    from api.results.arrays import placeholders

    skeleton = row.document if skeleton is None else skeleton
    if getattr(row, "storage", STORAGE_DOCUMENT) != STORAGE_ARRAYS:
        return StoredResult(skeleton, {})
    wanted = sorted(set(names(skeleton) if names else placeholders(skeleton)))
    blobs: dict[str, list[tuple[int, str, bytes]]] = {name: [] for name in wanted}
    if wanted:
        rows = session.execute(select(ResultArray.name, ResultArray.chunk, ResultArray.codec, ResultArray.data)
                               .where(ResultArray.job_id == row.job_id, ResultArray.name.in_(wanted)))
        for name, chunk, codec, data in rows:
            blobs[name].append((chunk, codec, bytes(data)))
    missing = [name for name, parts in blobs.items() if not parts]
    if missing:
        raise LookupError(f"result of job {row.job_id}: arrays {missing} are missing")
    return StoredResult(skeleton, blobs)
