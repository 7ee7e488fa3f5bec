"""Results as arrays: the codec is exact, the streamed views equal the old whole-document ones."""
from __future__ import annotations

import io
import json

import numpy as np
import pytest

from api.problems import Problem
from api.results import include
from api.results.arrays import decode, encode, join, plain, split
from api.results.csv_export import to_csv
from api.results.netcdf import iter_netcdf
from api.results.stream import iter_json
from worker.pipeline import run_case_arrays
from worker.case_blocks import heading_blocks, merge_warnings


@pytest.fixture(scope="module")
def small():
    """A small frequency-domain result of the container example (2 speeds x 2 headings x 5 omegas)."""
    spec = json.load(open("examples/container-case.json"))
    spec["conditions"] = {"speeds": [0.0, 5.0], "headings_deg": [180.0, 120.0], "omegas": [0.3, 0.5, 0.7, 0.9, 1.1]}
    return run_case_arrays(spec)


@pytest.mark.parametrize("data", [np.linspace(-1e300, 1e-300, 7).reshape(7, 1), np.array([True, False]),
                                  np.arange(6, dtype=np.int64).reshape(2, 3), np.zeros((0, 4))])
def test_codec_gives_back_the_same_array_bit_for_bit(data):
    back = decode(encode(data))
    assert back.dtype == data.dtype and back.shape == data.shape and back.tobytes() == data.tobytes()


def test_streamed_json_equals_json_dumps_of_the_whole_document(small):
    skeleton, arrays = split(small)
    assert {a.name for a in arrays} >= {"raos.heave.amplitude", "added_resistance.methods.combined.valid"}
    heave = next(a for a in arrays if a.name == "raos.heave.amplitude")
    assert heave.dims == ("speed", "heading_deg", "omega") and heave.shape == (2, 2, 5)
    stored = {a.name: decode(encode(a.data)) for a in arrays}
    streamed = b"".join(iter_json(json.loads(json.dumps(skeleton)), stored.__getitem__))
    old = json.dumps(plain(small), separators=(",", ":"), ensure_ascii=False, allow_nan=False).encode()
    assert streamed == old


def test_streamed_json_in_small_slabs_is_the_same(small, monkeypatch):
    from api.results import stream

    skeleton, arrays = split(small)
    monkeypatch.setattr(stream, "SLAB", 3)  # every array written row by row
    monkeypatch.setattr(stream, "CHUNK_BYTES", 100)
    chunks = list(iter_json(skeleton, {a.name: a.data for a in arrays}.__getitem__))
    assert len(chunks) > 10
    assert b"".join(chunks) == json.dumps(plain(small), separators=(",", ":"), ensure_ascii=False).encode()


def test_csv_of_the_arrays_equals_the_csv_of_the_lists(small):
    assert to_csv(small) == to_csv(plain(small))


def test_netcdf_holds_the_arrays_on_named_dimensions_with_units(small):
    import xarray as xr

    nc = xr.open_dataset(io.BytesIO(b"".join(iter_netcdf(small))), engine="h5netcdf")
    heave = nc["raos_heave_amplitude"]
    assert heave.dims == ("speed", "heading_deg", "omega")
    assert heave.attrs["units"] == "m m-1"
    np.testing.assert_array_equal(heave.values, small["raos"]["heave"]["amplitude"])  # binary: exact
    np.testing.assert_array_equal(nc["speed"].values, [0.0, 5.0])
    assert nc.attrs["Conventions"] == "CF-1.8"
    assert nc["speed"].attrs["standard_name"] == "platform_speed_wrt_sea_water"
    valid = nc["added_resistance_methods_stawave2_valid"].values
    np.testing.assert_array_equal(valid.astype(bool), small["added_resistance"]["methods"]["stawave2"]["valid"])
    nc.close()


def test_include_keeps_the_nesting_of_the_members_asked_for_and_the_rao_axes(small):
    skeleton, _ = split(small)
    part = include.select(skeleton, ["raos.heave", "added_resistance"])
    assert list(part) == ["raos", "added_resistance"]
    assert list(part["raos"]) == ["speed", "heading_deg", "omega", "heave"]
    assert part["added_resistance"] == skeleton["added_resistance"]


def test_include_of_an_unknown_member_names_the_parameter_and_the_allowed_names(small):
    skeleton, _ = split(small)
    with pytest.raises(Problem) as err:
        include.select(skeleton, ["raos.heaving"])
    assert err.value.status == 422
    assert "raos.heave" in err.value.extra["allowed"]


def test_join_puts_every_array_back(small):
    skeleton, arrays = split(small)
    assert json.dumps(plain(join(skeleton, {a.name: a.data for a in arrays}))) == json.dumps(plain(small))


def test_blocks_of_headings_and_their_warnings_add_up():
    # 0..180 by 45: sin(beta) pairs 0/180 and 45/135 stay together, each block increasing
    blocks = heading_blocks([0, 45, 90, 135, 180], 3000, 6000)
    assert [b.tolist() for b in blocks] == [[0, 4], [1, 3], [2]]
    assert [b.tolist() for b in heading_blocks([180, 150], 10220, 40_000)] == [[0, 1]]  # small grid: one call
    merged = merge_warnings([["2 case(s) with |omega_e| < 0.0237 rad/s", "same", "no value for headings 0, 45 deg"],
                             ["3 case(s) with |omega_e| < 0.0237 rad/s", "same", "new",
                              "no value for headings 2.5 deg"]])
    assert merged == ["5 case(s) with |omega_e| < 0.0237 rad/s", "same", "no value for headings 0, 2.5, 45 deg",
                      "new"]
