"""The v1 JSON result document written piecewise from a skeleton and its stored arrays.

:func:`iter_json` yields exactly the bytes of ``json.dumps(document, separators=(",", ":"),
ensure_ascii=False, allow_nan=False)`` (what FastAPI's ``JSONResponse`` sends) for the document
that :func:`api.results.arrays.join` would build, without building it: the skeleton's small
members are dumped as they are, and each array is dumped one slab (a few thousand numbers) at a
time as it is decoded, so the peak memory is one array, not the document's nested lists.
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from api.results.arrays import PLACEHOLDER, is_placeholder

#: Most numbers dumped in one ``json.dumps`` call (a sub-array of at most this size is one call).
SLAB = 20_000
#: Bytes gathered before a chunk is yielded to the server.
CHUNK_BYTES = 256 * 1024


def _dumps(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), ensure_ascii=False, allow_nan=False)


def _array_pieces(data: np.ndarray) -> Iterator[str]:
    if data.ndim == 0 or data.size <= SLAB:
        yield _dumps(data.tolist())
        return
    yield "["
    for i in range(data.shape[0]):
        if i:
            yield ","
        yield from _array_pieces(data[i])
    yield "]"


def _pieces(value: Any, load: Callable[[str], np.ndarray]) -> Iterator[str]:
    if is_placeholder(value):
        yield from _array_pieces(load(value[PLACEHOLDER]))
    elif isinstance(value, np.ndarray):
        yield from _array_pieces(value)
    elif isinstance(value, dict):
        yield "{"
        for i, (key, item) in enumerate(value.items()):
            yield ("," if i else "") + _dumps(str(key)) + ":"
            yield from _pieces(item, load)
        yield "}"
    elif isinstance(value, list) and any(isinstance(v, (dict, list, np.ndarray)) for v in value):
        yield "["
        for i, item in enumerate(value):
            if i:
                yield ","
            yield from _pieces(item, load)
        yield "]"
    else:
        yield _dumps(value.item() if isinstance(value, np.generic) else value)


def iter_json(skeleton: Any, load: Callable[[str], np.ndarray]) -> Iterator[bytes]:
    """The compact JSON of the document (skeleton + arrays by ``load(name)``), in chunks of
    about :data:`CHUNK_BYTES` bytes (UTF-8)."""
    buffer: list[str] = []
    size = 0
    for piece in _pieces(skeleton, load):
        buffer.append(piece)
        size += len(piece)
        if size >= CHUNK_BYTES:
            yield "".join(buffer).encode()
            buffer, size = [], 0
    if buffer:
        yield "".join(buffer).encode()
