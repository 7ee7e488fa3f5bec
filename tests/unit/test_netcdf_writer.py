"""The netCDF writer (api.results.netcdf.write_netcdf: xarray's netCDF4 engine, netCDF-C) against
the xarray Dataset it writes: read back by xarray with the other engine (h5netcdf, on h5py) the
file is identical to ``dataset(document)`` (values, dtypes, dimensions, coordinates, attributes),
and netCDF-C (``netCDF4.Dataset``) sees the documented dimensions, fill values and compression."""
from __future__ import annotations

import netCDF4
import numpy as np
import pytest
import xarray as xr

from api.results.netcdf import dataset, iter_netcdf, write_netcdf
from tests.unit.test_plots import wigley_case


@pytest.fixture(scope="module")
def document():
    from worker.pipeline import run_case

    return run_case(wigley_case())


def test_the_file_reads_back_identical_to_the_dataset(document, tmp_path):
    path = tmp_path / "r.nc"
    write_netcdf(document, str(path))
    expected = dataset(document)
    with xr.open_dataset(path, engine="h5netcdf") as got:
        assert got.identical(expected)
        assert set(got.coords) == {"speed", "heading_deg", "omega"}
    streamed = tmp_path / "streamed.nc"
    streamed.write_bytes(b"".join(iter_netcdf(document)))
    with xr.open_dataset(streamed, engine="h5netcdf") as got:
        assert got.identical(expected)


def test_netcdf_c_reads_the_documented_dimensions_fill_values_and_compression(document, tmp_path):
    path = tmp_path / "r.nc"
    write_netcdf(document, str(path))
    with netCDF4.Dataset(path) as nc:
        assert nc.data_model == "NETCDF4" and nc.Conventions == "CF-1.8"
        heave = nc["raos_heave_amplitude"]
        assert heave.dimensions == ("speed", "heading_deg", "omega")
        assert np.isnan(heave._FillValue) and heave.units == "m m-1"
        assert heave.size * 8 <= 4096 and not heave.filters()["zlib"]  # a few hundred bytes: stored as they are
        assert nc["speed"].dimensions == ("speed",)


def test_a_section_file_with_flags_and_an_unnamed_axis(tmp_path):
    doc = {"lookup_table": {"r_aw": [[1.0, 2.0], [3.0, np.nan]], "defined": np.array([True, False]),
                            "big": np.linspace(0.0, 1.0, 1000)}}
    path = tmp_path / "t.nc"
    write_netcdf(doc, str(path), title="t", strip_section=True)
    with xr.open_dataset(path, engine="h5netcdf") as got:
        assert got.identical(dataset(doc, "t", strip_section=True))
        assert got.attrs["title"] == "t"
        assert got["defined"].dtype == np.int8 and list(got["defined"].values) == [1, 0]  # flag bytes
        assert np.isnan(got["r_aw"].values[1, 1])
    with netCDF4.Dataset(path) as nc:  # 8 kB: compressed (zlib level 1); 32 bytes: not
        assert nc["big"].filters()["zlib"] and nc["big"].filters()["complevel"] == 1
        assert not nc["r_aw"].filters()["zlib"]
        assert nc["defined"].flag_meanings == "false true" and nc["defined"].dtype == np.int8
