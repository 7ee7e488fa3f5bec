"""The result as a CF netCDF file (netCDF-3 64-bit offset, ``scipy.io.netcdf_file``).

One variable per numeric array of the document, named by its dotted path with ``.`` and other
characters outside ``[A-Za-z0-9_]`` as ``_`` (``raos_heave_amplitude``; the path itself in the
attribute ``seakeep_name``), on the dimensions :mod:`api.results.axes` declares (``speed``,
``heading_deg``, ``omega``, ...) with their coordinate variables; units and long names from
:mod:`api.results.names` (CF-1.8 conventions). Booleans (``valid``) are bytes with
``flag_values``. Arrays without declared axes get their own ``<variable>_index`` dimension.
Scalars and texts (hydrostatics, warnings, provenance) are in the global attribute
``seakeep_metadata`` as JSON. No new dependency: scipy writes netCDF-3, which xarray, netCDF4
and ncdump read.

:func:`iter_netcdf` writes into a spooled temporary file (memory up to :data:`SPOOL_BYTES`,
disk beyond) and yields it in chunks.
"""
from __future__ import annotations

import io
import json
import re
import tempfile
from collections.abc import Iterator
from typing import Any

import numpy as np
from scipy.io import netcdf_file

from api.results.axes import as_array, walk
from api.results.names import COORDINATES, describe
from api.results.store import _without_arrays

SPOOL_BYTES = 16 * 1024 * 1024
CHUNK_BYTES = 1024 * 1024


def _var_name(text: str) -> str:
    name = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return name if name[:1].isalpha() else "v_" + name


def write_netcdf(document: dict[str, Any], fileobj: Any, title: str = "seakeep result") -> None:
    """Write ``document`` (nested lists or numpy arrays) as netCDF to the open binary ``fileobj``."""
    nc = netcdf_file(fileobj, "w", version=2)
    nc.Conventions = "CF-1.8"
    nc.title = title
    provenance = document.get("provenance") or {}
    nc.source = f"seakeep {provenance.get('solver_version', '')}".strip()
    nc.seakeep_metadata = json.dumps(_metadata(document), separators=(",", ":"))
    taken: set[str] = set()
    for leaf in walk(document):
        if not isinstance(leaf.value, (list, np.ndarray)):
            continue
        raw = np.asarray(leaf.value) if isinstance(leaf.value, np.ndarray) else None
        data = as_array(leaf.value)
        path = ".".join(str(p) for p in leaf.path)
        name = _var_name(".".join([leaf.section, leaf.quantity]) if leaf.quantity else leaf.section)
        while name in taken or name in nc.dimensions:
            name += "_"
        taken.add(name)
        dims = _dimensions(nc, name, leaf, data.shape, taken)
        if raw is not None and raw.dtype == bool:
            var = nc.createVariable(name, "b", dims)
            var[:] = raw.astype(np.int8)
            var.flag_values = np.array([0, 1], dtype=np.int8)
            var.flag_meanings = "false true"
        else:
            var = nc.createVariable(name, "d", dims)
            var[:] = data
        units, long_name = describe(path)
        if units:
            var.units = units
        var.long_name = long_name
        var.seakeep_name = path
    nc.flush()
    detached = io.BytesIO()
    detached.close()
    nc.fp = detached  # the caller owns fileobj: netcdf_file.close() (also at garbage collection) would close it


def _dimensions(nc: Any, name: str, leaf: Any, shape: tuple[int, ...], taken: set[str]) -> tuple[str, ...]:
    if leaf.axes is not None:
        dims = []
        for axis, values in leaf.axes:
            if axis not in nc.dimensions:
                nc.createDimension(axis, len(values))
                coord = nc.createVariable(axis, "d", (axis,))
                coord[:] = values
                units, long_name, standard = COORDINATES.get(axis, ("", axis, ""))
                coord.units, coord.long_name = units, long_name
                if standard:
                    coord.standard_name = standard
                taken.add(axis)
            elif nc.dimensions[axis] != len(values):
                break  # another array's axis of that name has another length: index this one
            dims.append(axis)
        else:
            return tuple(dims)
    dims = []
    for i, n in enumerate(shape):
        dim = f"{name}_index" if len(shape) == 1 else f"{name}_index{i}"
        nc.createDimension(dim, n)
        dims.append(dim)
    return tuple(dims)


def _metadata(document: dict[str, Any]) -> Any:
    """The document without its arrays (null in their place): scalars, texts, provenance."""
    return _without_arrays(_arrays_as_numpy(document))


def _arrays_as_numpy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _arrays_as_numpy(v) for k, v in value.items()}
    if isinstance(value, list):
        if value and all(isinstance(v, (list, int, float)) and not isinstance(v, bool) for v in value):
            arr = as_array(value)
            if arr is not None:
                return arr
        return [_arrays_as_numpy(v) for v in value]
    return value


def iter_netcdf(document: dict[str, Any], title: str = "seakeep result") -> Iterator[bytes]:
    """The netCDF bytes of ``document``, in chunks of :data:`CHUNK_BYTES`."""
    with tempfile.SpooledTemporaryFile(max_size=SPOOL_BYTES) as spool:
        write_netcdf(document, spool, title)
        spool.seek(0)
        while chunk := spool.read(CHUNK_BYTES):
            yield chunk
