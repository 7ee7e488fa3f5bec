"""Kernels blocked by a byte budget give the numbers of the unblocked computation (issue 13 item 5).

A tiny budget forces several blocks (one weight heading, or one (speed, heading) row, each);
an infinite one is the single vectorised call the kernels made before blocking.
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.blocking import blocks
from solver.exciting import potential_sums
from solver.resistance.boese import boese

RTOL = 1e-12


def close(a: np.ndarray, b: np.ndarray) -> None:
    scale = np.abs(b).max()
    assert scale > 0
    assert np.abs(a - b).max() <= RTOL * scale


def test_blocks_cover_the_axis_within_the_budget():
    assert blocks(10, 8.0, 24.0) == [slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 10)]
    assert blocks(3, 100.0, 1.0) == [slice(0, 1), slice(1, 2), slice(2, 3)]  # at least one item
    assert blocks(5, 1.0, float("inf")) == [slice(0, 5)]


def test_potential_sums_in_heading_blocks_equal_one_block():
    rng = np.random.default_rng(13)
    n_sec, n_g, n_p, n_u, n_w, n_s = 4, 9, 6, 5, 7, 3
    psi = rng.normal(size=(3, n_sec, n_g, n_p)) + 1j * rng.normal(size=(3, n_sec, n_g, n_p))
    even, odd = rng.normal(size=(2, n_sec, n_u, n_w, n_p))
    h_map = np.array([0, 4, 2, 2, 1, 3, 0, 4])  # headings sharing weights, out of order
    j = rng.integers(0, n_g - 1, size=(n_s, h_map.size, n_w))
    t = rng.uniform(size=j.shape)
    whole = potential_sums(psi, even, odd, j, t, h_map, budget=float("inf"))
    blocked = potential_sums(psi, even, odd, j, t, h_map, budget=1.0)
    assert len(blocks(n_u, n_sec * 6 * n_g * n_w * 8.0, 1.0)) == n_u
    assert blocked.shape == (3, n_sec, n_s, h_map.size, n_w)
    close(blocked, whole)


@pytest.mark.parametrize("with_roll", [True, False])
def test_boese_in_row_blocks_equals_one_block(with_roll):
    rng = np.random.default_rng(5)
    n_s, n_h, n_w, n_x = 2, 5, 6, 41
    x = np.linspace(-80.0, 85.0, n_x)
    y = 12.0 * np.sqrt(np.clip(1.0 - (x / 86.0) ** 2, 0.0, None))
    d = 8.0 * np.ones(n_x)
    motion = [rng.normal(size=(n_s, n_h, n_w)) + 1j * rng.normal(size=(n_s, n_h, n_w)) for _ in range(3)]
    roll = motion[2] if with_roll else None
    headings, omega = np.linspace(0.0, 180.0, n_h), np.linspace(0.3, 1.5, n_w)
    whole = boese(x, y, d, motion[0], motion[1], roll, headings, omega, rho=1025.0, g=9.80665, budget=float("inf"))
    blocked = boese(x, y, d, motion[0], motion[1], roll, headings, omega, rho=1025.0, g=9.80665, budget=1.0)
    for a, b in zip(blocked, whole):
        assert a.shape == (n_s, n_h, n_w)
        close(a, b)


def _wigley_case(roll_damping: dict) -> dict:
    from solver.generators import wigley
    from solver.hull import hull_to_dict

    return {
        "hull": hull_to_dict(wigley("journee_III", n_stations=11)),
        "mass": {"lcg": 1.5, "vcg": 0.12, "kxx": 0.12, "kyy": 0.75, "kzz": 0.75},
        "environment": {"rho": 1000.0, "g": 9.81},
        "conditions": {"speeds": [0.0, 0.6, 1.2], "headings_deg": [0, 30, 60, 90, 120, 150, 180],
                       "wavelength_ratios": [0.4, 0.7, 1.0, 1.4, 2.0, 3.0]},
        "analysis": {"kind": "frequency_domain", "options": {"roll_damping": roll_damping}},
        "sea_states": [{"name": "jonswap", "spectrum": "jonswap", "hs": 0.05, "tp": 1.4, "gamma": 3.3,
                        "heading_deg": 150}],
    }


def _members(document: dict, prefix: str = "") -> dict[str, np.ndarray]:
    out = {}
    for name, value in document.items():
        if isinstance(value, dict):
            out.update(_members(value, f"{prefix}{name}."))
        elif isinstance(value, np.ndarray) and value.dtype != bool:
            out[prefix + name] = value
    return out


@pytest.mark.parametrize("roll_damping, rtol", [
    ({"method": "fraction", "fraction": 0.05}, RTOL),  # roll damping independent of amplitude: the same numbers
    ({"method": "ikeda"}, 1e-5),  # the roll fixed point stops at 1e-6 over the cases of its own block
])
def test_blocks_of_headings_give_the_result_of_one_call(monkeypatch, roll_damping, rtol):
    from worker import case_blocks
    from worker.pipeline import run_case_arrays

    case = _wigley_case(roll_damping)
    one = run_case_arrays(case)
    monkeypatch.setattr(case_blocks, "BLOCK_CASES", 3 * 6 * 2)  # two headings (one sin(beta) pair) a block
    assert len(case_blocks.heading_blocks(case["conditions"]["headings_deg"], 3 * 6)) == 4
    blocked = run_case_arrays(case)
    a, b = _members(blocked), _members(one)
    assert a.keys() == b.keys() and "raos.heave.amplitude" in a and "added_resistance.methods.boese.raw_per_zeta2" in a
    for name in b:
        scale = max(np.abs(b[name]).max(), 1e-300)
        assert np.abs(a[name] - b[name]).max() <= rtol * scale + 1e-12 * (name.endswith("phase_deg")), name
    assert sorted(blocked["warnings"]) == sorted(one["warnings"])
    assert blocked["provenance"]["methods"] == one["provenance"]["methods"]
    assert blocked["sea_states"][0]["motions"]["heave"]["significant"] == pytest.approx(
        one["sea_states"][0]["motions"]["heave"]["significant"], rel=rtol)
