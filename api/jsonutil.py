"""Canonical JSON, hashes and conversion of numpy values to plain JSON types."""
from __future__ import annotations

import hashlib
import json
import math
from typing import Any

import orjson


def jsonable(value: Any) -> Any:
    """``value`` with numpy scalars/arrays and tuples turned into plain JSON types.

    Non-finite floats become ``None`` (JSON has no NaN; a stored document must stay valid JSON).
    """
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "tolist"):  # numpy array or scalar
        return jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def canonical_json(value: Any) -> str:
    """Sorted keys, no whitespace, NaN refused: equal documents give equal text."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def sha256_of(value: Any) -> str:
    """sha256 hex of the canonical JSON of ``value``."""
    return hashlib.sha256(canonical_json(value).encode()).hexdigest()


def spec_json(spec: dict[str, Any]) -> str:
    """The canonical text of a stored case spec: orjson with sorted keys, no whitespace.

    ~15x faster than :func:`canonical_json` for the 13 kB Wigley spec (0.06 against 0.99 ms, a
    sixth of a submission's API time, docs/BENCHMARKS.md), and equal documents still give equal
    text. It is not the same text as :func:`canonical_json`: floats with an exponent are written
    ``1e-7`` (not ``1e-07``), non-ASCII characters as UTF-8 (not ``\\uXXXX``). So the spec hashes
    of jobs stored before migration 0007 were re-computed by it, and hashes recorded before it
    elsewhere (result provenance, lookup tables) are of the older form. The spec is validated
    first: its numbers are finite (orjson would write NaN as null) and its integers bounded.
    Idempotency request hashes keep :func:`sha256_of`: their bodies are not stored, so keys
    recorded before could not be re-hashed.
    """
    return orjson.dumps(spec, option=orjson.OPT_SORT_KEYS).decode()


def spec_hash(spec: dict[str, Any]) -> str:
    """The hash that identifies a case (``force`` excluded: it is not part of the question):
    sha256 of its :func:`spec_json`. The API's reuse check and the worker's provenance
    (``worker.pipeline``) both use this one function."""
    return hashlib.sha256(spec_json({k: v for k, v in spec.items() if k != "force"}).encode()).hexdigest()
