"""A result document as a small metadata skeleton plus named binary arrays, and back.

DESIGN.md section 1: a result is a set of arrays over named dimensions plus a little metadata.
:func:`split` takes the document the worker built (numpy arrays where the data are large) and
returns the *skeleton* (the same document with each numpy array replaced by a placeholder
``{"$array": name}``) and one :class:`StoredArray` per array, named by its dotted path
(``raos.heave.amplitude``, ``added_resistance.methods.combined.valid``), with its dimension
names from :mod:`api.results.axes` (``speed``, ``heading_deg``, ``omega``, ...; ``dim_<i>`` where
none is declared). :func:`join` puts arrays (all, or the ones asked for) back in place.

Codec ``npy+zlib``: the array in NumPy's ``.npy`` format (dtype, shape and order in its header,
https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html), compressed by zlib
(RFC 1950). Doubles are stored exactly, so every view (JSON, CSV, netCDF) prints the same
numbers as the solver computed.
"""
from __future__ import annotations

import io
import json
import zlib
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from api.results.axes import walk

#: Key of a placeholder object in the skeleton: ``{"$array": "raos.heave.amplitude"}``.
PLACEHOLDER = "$array"
CODEC = "npy+zlib"
#: zlib level: 1 compresses solver doubles almost as well as 9 at several times the speed
ZLIB_LEVEL = 1


@dataclass(frozen=True)
class StoredArray:
    """One array of a result: name (dotted path), dimension names, and the data."""

    name: str
    dims: tuple[str, ...]
    data: np.ndarray

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.data.shape)

    @property
    def dtype(self) -> str:
        return self.data.dtype.str


def encode(data: np.ndarray) -> bytes:
    """``data`` as compressed ``.npy`` bytes (codec :data:`CODEC`)."""
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.ascontiguousarray(data), allow_pickle=False)
    return zlib.compress(buffer.getbuffer(), ZLIB_LEVEL)


def decode(blob: bytes, codec: str = CODEC) -> np.ndarray:
    """The array of :func:`encode` bytes."""
    if codec != CODEC:
        raise ValueError(f"unknown array codec {codec!r}")
    return np.lib.format.read_array(io.BytesIO(zlib.decompress(blob)), allow_pickle=False)


def is_placeholder(value: Any) -> bool:
    return isinstance(value, dict) and len(value) == 1 and PLACEHOLDER in value


def path_name(path: tuple[str | int, ...]) -> str:
    """The dotted name of an array at ``path`` (list items by index: ``sea_states.0.motions``)."""
    return ".".join(str(p) for p in path)


def _replace(value: Any, path: tuple[str | int, ...], names: dict[tuple[str | int, ...], str]) -> Any:
    if isinstance(value, np.ndarray):
        return {PLACEHOLDER: names[path]}
    if isinstance(value, dict):
        return {k: _replace(v, path + (k,), names) for k, v in value.items()}
    if isinstance(value, list):
        return [_replace(v, path + (i,), names) for i, v in enumerate(value)]
    return value


def _dims(leaf_axes: Any, shape: tuple[int, ...]) -> tuple[str, ...]:
    if leaf_axes is not None:
        return tuple(name for name, _ in leaf_axes)
    return tuple(f"dim_{i}" for i in range(len(shape)))


def split(document: dict[str, Any]) -> tuple[dict[str, Any], list[StoredArray]]:
    """(skeleton, arrays) of a document whose large members are numpy arrays (module doc).

    Lists stay in the skeleton as they are (a document of plain lists has no arrays), so
    :func:`join` of the result gives back exactly ``document``.
    """
    arrays: list[StoredArray] = []
    names: dict[tuple[str | int, ...], str] = {}
    axes = {leaf.path: leaf.axes for leaf in walk(document) if isinstance(leaf.value, np.ndarray)}
    for path, data in _numpy_members(document, ()):
        name = path_name(path)
        while name in {a.name for a in arrays}:  # a key with a dot in it could collide
            name += "_"
        names[path] = name
        arrays.append(StoredArray(name, _dims(axes.get(path), data.shape), data))
    return _replace(document, (), names), arrays


def _numpy_members(value: Any, path: tuple[str | int, ...]) -> Iterator[tuple[tuple[str | int, ...], np.ndarray]]:
    if isinstance(value, np.ndarray):
        yield path, value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _numpy_members(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _numpy_members(v, path + (i,))


def placeholders(skeleton: Any) -> Iterator[str]:
    """The array names a skeleton refers to, in document order."""
    if is_placeholder(skeleton):
        yield skeleton[PLACEHOLDER]
    elif isinstance(skeleton, dict):
        for v in skeleton.values():
            yield from placeholders(v)
    elif isinstance(skeleton, list):
        for v in skeleton:
            yield from placeholders(v)


def join(skeleton: Any, load: Callable[[str], np.ndarray] | Mapping[str, np.ndarray]) -> Any:
    """The document with each placeholder replaced by its array (``load(name)`` or ``load[name]``)."""
    get = load.__getitem__ if isinstance(load, Mapping) else load
    if is_placeholder(skeleton):
        return get(skeleton[PLACEHOLDER])
    if isinstance(skeleton, dict):
        return {k: join(v, get) for k, v in skeleton.items()}
    if isinstance(skeleton, list):
        return [join(v, get) for v in skeleton]
    return skeleton


def plain(document: Any) -> Any:
    """``document`` with every numpy array (and numpy scalar) as nested Python lists / numbers:
    what ``json.dumps`` of the v1 document sees."""
    if isinstance(document, np.ndarray):
        return document.tolist()
    if isinstance(document, np.generic):
        return document.item()
    if isinstance(document, dict):
        return {k: plain(v) for k, v in document.items()}
    if isinstance(document, list):
        return [plain(v) for v in document]
    return document


def nbytes(document: Any) -> int:
    """Bytes of the numpy arrays in ``document`` (uncompressed)."""
    return sum(data.nbytes for _, data in _numpy_members(document, ()))


def first_not_finite(document: Any, path: tuple[str | int, ...] = ()) -> str | None:
    """The dotted path of the first value that is not a finite number (NaN, infinity), or None:
    such a document is not strict JSON (RFC 8259 has no NaN) and cannot be served."""
    if isinstance(document, np.ndarray):
        if document.dtype.kind in "fc" and not np.isfinite(document).all():
            return path_name(path)
        return None
    if isinstance(document, float):
        return None if np.isfinite(document) else path_name(path)
    items = document.items() if isinstance(document, dict) else enumerate(document) if isinstance(document, list) else ()
    for key, value in items:
        found = first_not_finite(value, path + (key,))
        if found is not None:
            return found
    return None


def check_strict_json(document: dict[str, Any]) -> None:
    """Raise ``ValueError`` naming the first value of ``document`` that is not a finite number,
    TypeError for a member JSON cannot hold; numpy arrays are checked without being converted."""
    where = first_not_finite(document)
    if where is not None:
        raise ValueError(f"{where}: not a finite number")
    json.dumps(_without_arrays(document), allow_nan=False)


def _without_arrays(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "biuf":
            raise TypeError(f"an array of {value.dtype} cannot be stored")
        return None
    if isinstance(value, dict):
        return {k: _without_arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_without_arrays(v) for v in value]
    return value
