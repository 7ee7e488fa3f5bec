"""Composite Simpson's rule on uneven spacing, as node weights (the rule of ``scipy.integrate.simpson``).

Why our own: ``scipy.integrate`` costs 0.6-0.8 s to import (it pulls in ``scipy.optimize``,
``scipy.sparse.linalg`` and ``scipy.special``), about a third of a whole ``seakeep solve`` process,
for a rule that is ten lines. The weights below reproduce scipy's (1.11+) exactly in exact
arithmetic, so results agree to rounding (unit test: 1e-12 relative on random grids).

For each pair of intervals (x0, x1, x2) with h0 = x1 - x0, h1 = x2 - x1 (Simpson on uneven
spacing, e.g. Wikipedia "Simpson's rule", composite rule for irregularly spaced data)::

    int_{x0}^{x2} f dx ~ (h0 + h1)/6 [ (2 - h1/h0) f0 + (h0 + h1)^2/(h0 h1) f1 + (2 - h0/h1) f2 ]

With an odd number of intervals, pairs cover all but the last interval, which takes the
quadratic through the last three nodes (Cartwright 2017, eq. 8; scipy's correction)::

    int_{x_{n-2}}^{x_{n-1}} f dx ~ alpha f_{n-1} + beta f_{n-2} - eta f_{n-3},
    alpha = (2 h1^2 + 3 h0 h1) / (6 (h0 + h1)),  beta = (h1^2 + 3 h0 h1) / (6 h0),
    eta = h1^3 / (6 h0 (h0 + h1))

Two nodes: the trapezoid. The rule is exact for cubics (even interval counts) and quadratics.
"""
from __future__ import annotations

import numpy as np

__all__ = ["simpson", "simpson_weights"]


def simpson_weights(x: np.ndarray) -> np.ndarray:
    """Weights w with int f dx ~ sum_i w_i f(x_i) (module docstring).

    Parameters
    ----------
    x : (n,) strictly increasing abscissae, n >= 2 (any unit; the weights carry it).

    Returns
    -------
    (n,) float ndarray.
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    if n < 2:
        raise ValueError("Simpson's rule needs at least 2 nodes")
    h = np.diff(x)
    w = np.zeros(n)
    if n == 2:
        w[:] = 0.5 * h[0]
        return w
    m = n if n % 2 == 1 else n - 1  # nodes covered by pairs of intervals
    h0, h1 = h[0:m - 1:2], h[1:m - 1:2]
    s = h0 + h1
    w[0:m - 2:2] += s / 6.0 * (2.0 - h1 / h0)
    w[1:m - 1:2] += s / 6.0 * s * s / (h0 * h1)
    w[2:m:2] += s / 6.0 * (2.0 - h0 / h1)
    if m < n:  # odd interval count: the last interval on the quadratic of the last three nodes
        a, b = h[-2], h[-1]
        w[-1] += (2.0 * b * b + 3.0 * a * b) / (6.0 * (a + b))
        w[-2] += (b * b + 3.0 * a * b) / (6.0 * a)
        w[-3] -= b**3 / (6.0 * a * (a + b))
    return w


def simpson(y: np.ndarray, x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Integral of samples ``y`` over ``x`` along ``axis`` (``scipy.integrate.simpson(y, x=x, axis=axis)``).

    Parameters
    ----------
    y : array with ``len(x)`` samples along ``axis`` (real or complex).
    x : (n,) strictly increasing abscissae.
    axis : the axis of ``y`` that runs over ``x``.
    """
    w = simpson_weights(x)
    return np.tensordot(np.moveaxis(np.asarray(y), axis, -1), w, axes=([-1], [0]))
