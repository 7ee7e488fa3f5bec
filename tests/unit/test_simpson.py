"""solver.simpson: our composite Simpson's rule gives scipy.integrate.simpson's answer.

scipy is the reference (its 1.11+ rule, Cartwright's correction for an odd interval count);
1e-12 of the integral's scale (sum |w_i f_i|): the weights are the same in exact arithmetic,
only the order of the floating-point sums differs.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import simpson as scipy_simpson

from solver.simpson import simpson, simpson_weights


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6, 7, 24, 25, 40])
def test_equals_scipy_on_random_uneven_grids(n):
    rng = np.random.default_rng(n)
    for _ in range(25):
        x = np.cumsum(rng.uniform(0.05, 3.0, n)) - 7.0
        y = rng.normal(size=(4, 3, n)) + 1j * rng.normal(size=(4, 3, n))
        expected = scipy_simpson(y, x=x, axis=-1)
        scale = np.abs(y) @ np.abs(simpson_weights(x))
        assert np.all(np.abs(simpson(y, x) - expected) <= 1e-12 * scale)


def test_any_axis_equals_scipy():
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.uniform(0.1, 2.0, 10))  # 9 intervals: the odd-count correction
    y = rng.normal(size=(5, 10, 2))
    np.testing.assert_allclose(simpson(y, x, axis=1), scipy_simpson(y, x=x, axis=1), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("n", [3, 4, 9, 10])
def test_exact_for_quadratics_on_uneven_spacing(n):
    # both the pairs and the last-interval correction interpolate quadratics exactly
    x = np.sort(np.random.default_rng(n).uniform(0.0, 4.0, n))
    f = 3.0 * x**2 - 2.0 * x + 0.5
    exact = (x[-1] ** 3 - x[0] ** 3) - (x[-1] ** 2 - x[0] ** 2) + 0.5 * (x[-1] - x[0])
    assert simpson(f, x) == pytest.approx(exact, rel=1e-12)


def test_two_nodes_is_the_trapezoid_and_one_node_is_refused():
    assert simpson(np.array([1.0, 3.0]), np.array([0.0, 2.0])) == pytest.approx(4.0, rel=1e-15)
    with pytest.raises(ValueError):
        simpson_weights(np.array([1.0]))
