"""The netCDF writer (api.results.netcdf.write_netcdf, h5py in the netCDF-4 layout) against the
xarray Dataset it writes: read back by xarray's h5netcdf engine the file is identical to
``dataset(document)`` (values, dtypes, dimensions, coordinates, attributes), and it carries the
netCDF-4 dimension-scale attributes the netCDF-C library reads."""
from __future__ import annotations

import h5py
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


def test_the_netcdf4_layout_of_dimensions_and_variables(document, tmp_path):
    path = tmp_path / "r.nc"
    write_netcdf(document, str(path))
    with h5py.File(path, "r") as fh:
        dimids = {name: int(fh[name].attrs["_Netcdf4Dimid"]) for name in fh if "_Netcdf4Dimid" in fh[name].attrs}
        assert sorted(dimids.values()) == list(range(len(dimids)))  # one id per dimension, 0..n-1
        heave = fh["raos_heave_amplitude"]
        assert [dim[0].name.split("/")[-1] for dim in heave.dims] == ["speed", "heading_deg", "omega"]
        assert list(heave.attrs["_Netcdf4Coordinates"]) == [dimids["speed"], dimids["heading_deg"], dimids["omega"]]
        assert heave.compression is None and np.isnan(heave.fillvalue)  # 192 bytes: stored as they are
        assert fh["speed"].attrs["CLASS"] == b"DIMENSION_SCALE"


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
    with h5py.File(path, "r") as fh:  # 8 kB: compressed; 32 bytes: not
        assert fh["big"].compression == "gzip" and fh["r_aw"].compression is None
