"""Results and lookup tables as CF-1.8 netCDF-4 files: an xarray Dataset, CF-encoded by xarray and
written with h5py in the netCDF-4 layout (:func:`write_netcdf`).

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

``xarray.open_dataset(path)`` reads the file (with h5netcdf or netCDF4 installed), as do
``ncdump`` and the netCDF-C library (netCDF-4 is HDF5 underneath). :func:`iter_netcdf` writes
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
    return xr.Dataset(variables, coords={k: v for k, v in coords.items()}, attrs=attrs)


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
    """Write ``document`` as a netCDF-4 file at ``path``.

    The dataset is CF-encoded by xarray (``xarray.conventions.cf_encoder``: booleans as int8,
    ...) and written with h5py in the netCDF-4 layout (HDF5 dimension scales with
    ``_Netcdf4Dimid``, ``_Netcdf4Coordinates``, ``_FillValue``), the layout xarray's h5netcdf
    engine writes. h5py directly because h5netcdf costs ~6 ms of Python per variable and a
    result has hundreds (the container example: 970 variables, 12 s through ``to_netcdf`` ->
    ~1 s; benchmarks/plots.py --serve). Read back by xarray (h5netcdf or netCDF4) the file is
    ``identical`` to :func:`dataset` (tests/unit/test_netcdf_writer.py)."""
    import h5py
    import xarray as xr

    ds = dataset(document, title, strip_section)
    variables, attrs = xr.conventions.cf_encoder(dict(ds.variables), dict(ds.attrs))
    dims = list(ds.sizes)
    with h5py.File(path, "w", track_order=True) as fh:
        fh.attrs["_NCProperties"] = np.bytes_(f"version=2,h5py={h5py.__version__},"
                                              f"hdf5={h5py.version.hdf5_version}")
        for key, value in attrs.items():
            fh.attrs[key] = value
        scales = {dim: _scale(fh, dim, dimid, variables.get(dim), ds.sizes[dim]) for dimid, dim in enumerate(dims)}
        for name, var in variables.items():
            data = np.asarray(var.values)
            if name in scales:  # a coordinate variable: written as its dimension's scale
                _attributes(scales[name], var, [dims.index(name)])
                continue
            compress = ({"compression": "gzip", "compression_opts": ENCODING["complevel"], "chunks": True}
                        if data.nbytes > COMPRESS_ABOVE_BYTES else {})
            out = fh.create_dataset(name, data=data, fillvalue=_fill(data.dtype), **compress)
            for axis, dim in enumerate(var.dims):
                out.dims[axis].attach_scale(scales[dim])
            _attributes(out, var, [dims.index(d) for d in var.dims])


_NOT_A_VARIABLE = "This is a netCDF dimension but not a netCDF variable."


def _scale(fh: Any, dim: str, dimid: int, coordinate: Any, size: int) -> Any:
    """The HDF5 dimension scale of ``dim``: its coordinate variable's values, or (a dimension
    without one) ``size`` placeholders named as netCDF-C names them."""
    if coordinate is not None:
        data = np.asarray(coordinate.values)
        out = fh.create_dataset(dim, data=data, fillvalue=_fill(data.dtype))
        out.make_scale(dim)
    else:
        out = fh.create_dataset(dim, shape=(size,), dtype=">f4")
        out.make_scale(f"{_NOT_A_VARIABLE}{size:10d}")
    out.attrs["_Netcdf4Dimid"] = np.int32(dimid)
    return out


def _fill(dtype: np.dtype) -> Any:
    return np.nan if dtype.kind == "f" else None


def _attributes(out: Any, var: Any, coordinate_ids: list[int]) -> None:
    out.attrs["_Netcdf4Coordinates"] = np.array(coordinate_ids, dtype=np.int32)
    if var.dtype.kind == "f":  # as xarray writes floats: NaN is the missing value
        out.attrs["_FillValue"] = np.array([np.nan], dtype=var.dtype)
    for key, value in var.attrs.items():
        out.attrs[key] = value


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
