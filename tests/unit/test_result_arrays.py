"""Results as arrays: the codec is exact, the streamed views equal the old whole-document ones."""
from __future__ import annotations

import io
import json

import numpy as np
import pytest
from scipy.io import netcdf_file

from api.problems import Problem
from api.results import include
from api.results.arrays import decode, encode, join, plain, split
from api.results.csv_export import to_csv
from api.results.netcdf import iter_netcdf
from api.results.stream import iter_json
from worker.pipeline import run_case_arrays
from worker.speed_blocks import merge_warnings, speed_blocks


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
    nc = netcdf_file(io.BytesIO(b"".join(iter_netcdf(small))), "r", mmap=False)
    heave = nc.variables["raos_heave_amplitude"]
    assert heave.dimensions == (b"speed", b"heading_deg", b"omega") or heave.dimensions == ("speed", "heading_deg", "omega")
    assert heave.units == b"m m-1"
    np.testing.assert_array_equal(heave.data, small["raos"]["heave"]["amplitude"])
    np.testing.assert_array_equal(nc.variables["speed"].data, [0.0, 5.0])
    assert nc.Conventions == b"CF-1.8"
    valid = nc.variables["added_resistance_methods_stawave2_valid"].data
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


def test_blocks_of_speeds_and_their_warnings_add_up():
    assert speed_blocks(12, 10220, 40_000) == [slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)]
    assert speed_blocks(3, 100_000, 40_000) == [slice(0, 1), slice(1, 2), slice(2, 3)]
    merged = merge_warnings([["2 case(s) with |omega_e| < 0.0237 rad/s", "same"],
                             ["3 case(s) with |omega_e| < 0.0237 rad/s", "same", "new"]])
    assert merged == ["5 case(s) with |omega_e| < 0.0237 rad/s", "same", "new"]
