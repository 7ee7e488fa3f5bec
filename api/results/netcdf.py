"""Results and lookup tables as CF-1.8 netCDF-4 files: an xarray Dataset written by xarray with the
netCDF4 engine (netCDF4-python, the netCDF-C library; :func:`write_netcdf`).

The one netCDF writer of the service: ``GET /v1/jobs/{id}/result.nc`` (and its alias
``?format=netcdf``) and ``GET /v1/lookup-tables/{id}/table.nc`` (issue 11) are both
:func:`iter_netcdf` of a document. The dataset (:func:`dataset`) has one variable per numeric
array of the document, named by its dotted path with ``.`` and other characters outside
``[A-Za-z0-9_]`` as ``_`` (``raos_heave_amplitude``; the path itself in the attribute
``seakeep_name``; ``strip_section`` drops the section's name for files of one section:
``r_aw_per_hs2_combined``), on the dimensions :mod:`api.results.axes` declares (``speed``,
``heading_deg``, ``omega``, ``tp``, ...) with their coordinate variables; units, long names and CF
``standard_name`` from :mod:`api.results.names`. Booleans (``valid``, ``defined``) are bytes with
``flag_values`` / ``flag_meanings``. Arrays without declared axes get their own
``<variable>_index`` dimension. Scalars and texts (hydrostatics, warnings, provenance) are in the
global attribute ``seakeep_metadata`` as JSON. Variables larger than 4 kB are zlib-compressed (level 1).

``xarray.open_dataset(path)`` reads the file (with netCDF4 or h5netcdf installed), as do
``ncdump``, ``netCDF4.Dataset`` and HDF5 readers (netCDF-4 is HDF5 underneath). :func:`iter_netcdf` writes
into a temporary file and yields it in chunks: a large result never sits in memory twice.
"""
from __future__ import annotations

import json
import os
import re
import tempfile
from collections.abc import Iterator
from typing import Any

import numpy as np

from api.results.axes import as_array, walk
from api.results.names import COORDINATES, describe
from api.results.store import _without_arrays

CHUNK_BYTES = 1024 * 1024
ENGINE = "netcdf4"
ENCODING = {"zlib": True, "complevel": 1}
#: Arrays up to this size are stored contiguous, not compressed: a zlib chunk of a few numbers
#: (the per-speed statistics) is larger than the numbers and slower to write.
COMPRESS_ABOVE_BYTES = 4096


def _var_name(text: str) -> str:
    name = re.sub(r"[^A-Za-z0-9_]", "_", text)
    return name if name[:1].isalpha() else "v_" + name


def dataset(document: dict[str, Any], title: str = "seakeep result", strip_section: bool = False) -> Any:
    """The xarray Dataset of ``document`` (nested lists or numpy arrays), module docstring."""
    import xarray as xr

    provenance = document.get("provenance") or {}
    attrs = {"Conventions": "CF-1.8", "title": title,
             "source": f"seakeep {provenance.get('solver_version', '')}".strip(),
             "references": "docs/RESULTS.md, docs/ROUTING.md",
             "seakeep_metadata": json.dumps(_metadata(document), separators=(",", ":"))}
    coords: dict[str, Any] = {}
    variables: dict[str, Any] = {}
    for leaf in walk(document):
        if not isinstance(leaf.value, (list, np.ndarray)):
            continue
        raw = np.asarray(leaf.value) if isinstance(leaf.value, np.ndarray) else None
        data = as_array(leaf.value)
        path = ".".join(str(p) for p in leaf.path)
        parts = [leaf.quantity] if strip_section and leaf.quantity else [leaf.section, leaf.quantity]
        name = _var_name(".".join(p for p in parts if p))
        while name in variables or name in coords:
            name += "_"
        dims = _dimensions(coords, name, leaf, data.shape)
        units, long_name = describe(path)
        var_attrs = {"long_name": long_name, "seakeep_name": path, **({"units": units} if units else {})}
        if raw is not None and raw.dtype == bool:
            values = raw.astype(np.int8)
            var_attrs.update(flag_values=np.array([0, 1], dtype=np.int8), flag_meanings="false true")
            var_attrs.pop("units", None)
        else:
            values = data
        variables[name] = xr.Variable(dims, values, attrs=var_attrs)
    # Coordinate variables first: netCDF-C writes a dimension scale for each dimension when its first
    # variable comes, and a coordinate variable written after the arrays on its dimension makes it
    # re-attach the scale to every one of them (the container example: 3.3 s -> 0.98 s CPU).
    return xr.Dataset({**coords, **variables}, attrs=attrs)


def _dimensions(coords: dict[str, Any], name: str, leaf: Any, shape: tuple[int, ...]) -> tuple[str, ...]:
    """The dimension names of a leaf, creating their coordinate variables on first use."""
    import xarray as xr

    if leaf.axes is not None:
        dims = []
        for axis, values in leaf.axes:
            if axis not in coords:
                units, long_name, standard = COORDINATES.get(axis, ("", axis, ""))
                attrs = {"units": units, "long_name": long_name, **({"standard_name": standard} if standard else {})}
                coords[axis] = xr.Variable((axis,), np.asarray(values, dtype=float), attrs=attrs)
            elif coords[axis].shape[0] != len(values):
                break  # another array's axis of that name has another length: index this one
            dims.append(axis)
        else:
            return tuple(dims)
    return tuple(f"{name}_index" if len(shape) == 1 else f"{name}_index{i}" for i in range(len(shape)))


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


def write_netcdf(document: dict[str, Any], path: str, title: str = "seakeep result",
                 strip_section: bool = False) -> None:
    """Write ``document`` as a netCDF-4 file at ``path``: ``xarray.Dataset.to_netcdf`` with the
    netCDF4 engine (netCDF4-python on the netCDF-C library).

    netCDF-C, not h5netcdf: the container example's result has ~980 variables, and h5netcdf
    spends ~7 ms of Python per variable on them (h5py lookups and dimension-scale attachment: 7.0 s
    CPU for the file) where netCDF-C spends ~1 ms (0.98 s; benchmarks/netcdf.py). Arrays above
    :data:`COMPRESS_ABOVE_BYTES` are zlib-compressed (:data:`ENCODING`), floats carry
    ``_FillValue = NaN`` (xarray's default). Read back by xarray (either engine) the file is
    ``identical`` to :func:`dataset` (tests/unit/test_netcdf_writer.py)."""
    ds = dataset(document, title, strip_section)
    encoding = {name: dict(ENCODING) if ds[name].nbytes > COMPRESS_ABOVE_BYTES else {} for name in ds.data_vars}
    ds.to_netcdf(path, engine=ENGINE, format="NETCDF4", encoding=encoding)


def iter_netcdf(document: dict[str, Any], title: str = "seakeep result",
                strip_section: bool = False) -> Iterator[bytes]:
    """The netCDF bytes of ``document``, in chunks of :data:`CHUNK_BYTES`."""
    fd, path = tempfile.mkstemp(suffix=".nc", prefix="seakeep-")
    os.close(fd)
    try:
        write_netcdf(document, path, title, strip_section)
        with open(path, "rb") as fh:
            while chunk := fh.read(CHUNK_BYTES):
                yield chunk
    finally:
        os.unlink(path)
