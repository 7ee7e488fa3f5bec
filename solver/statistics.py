"""Response moments, short-term statistics and event rates of linear responses in irregular seas.

A linear response to a Gaussian sea is Gaussian with zero mean; its amplitudes are Rayleigh
distributed when the spectrum is narrow. References: PNA Vol. III (Lewis 1989), section 5.2
("statistics of responses") and 5.3 (derived responses), eqs. (200)-(218) and Table 18;
Rice (1944/45) for crossing rates; Cartwright & Longuet-Higgins (1956), Proc. R. Soc. A 237:212
(distribution of maxima, bandwidth epsilon, expected largest maximum); Ochi (1964), SNAME Trans.
72 (slamming); Ochi & Bolton (1973) for the extreme-value definitions.

Moments are integrated over the WAVE frequency ``omega`` with the encounter frequency as a
weight (PNA Vol. III section 4.3, eq. 165 ff.):

    m_n = sum_dir w_dir int |H(omega, beta)|^2 |omega_e(omega, beta)|^n S(omega) d omega

so no Jacobian ``d omega_e / d omega`` appears and the integral stays finite in following and
quartering seas, where ``omega_e`` is not monotonic in ``omega`` (the Jacobian vanishes at
``omega = g / (2 U cos beta)``). ``|omega_e|`` is used because a component of negative
encounter frequency is an oscillation at ``|omega_e|`` (with reversed phase).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from scipy.special import erfc, ndtr

__all__ = [
    "trapezoid_weights",
    "moment_kernel",
    "moments_from_kernel",
    "response_moments",
    "short_term_statistics",
    "most_probable_maximum",
    "expected_maximum",
    "expected_maximum_asymptotic",
    "exceedance_probability_per_cycle",
    "events_per_hour",
    "fraction_of_time_exceeding",
    "slamming_probability",
    "ochi_slamming_threshold_velocity",
    "encounter_density_by_jacobian",
    "encounter_density_by_binning",
]

EULER_GAMMA = 0.5772156649015329


def trapezoid_weights(omega: np.ndarray) -> np.ndarray:
    """Weights c with ``sum(c * f) == trapezoid(f, omega)`` (rad/s), (n_w,)."""
    w = np.asarray(omega, dtype=float)
    c = np.zeros_like(w)
    if w.size > 1:
        d = np.diff(w)
        c[:-1] += 0.5 * d
        c[1:] += 0.5 * d
    return c


def moment_kernel(
    omega: np.ndarray,
    wave_spectrum: np.ndarray,
    omega_e: np.ndarray,
    weights: np.ndarray | None = None,
    orders: Sequence[int] = (0, 1, 2, 4),
) -> np.ndarray:
    """The part of the moment integrals that does not depend on the response.

    ``K_n = |omega_e|^n S(omega) c(omega) w_dir`` (c: trapezoid weights), so that
    ``m_n = sum over (dir, omega) of |H|^2 K_n``: computed once per sea state and reused for every
    response. Shapes as in :func:`response_moments`; returns (len(orders), *omega_e.shape).
    """
    we = np.abs(np.asarray(omega_e, dtype=float))
    base = np.asarray(wave_spectrum, dtype=float) * trapezoid_weights(omega)
    if weights is not None:
        base = np.asarray(weights, dtype=float)[:, None] * base
    base = np.broadcast_to(base, we.shape)
    out = np.empty((len(orders), *we.shape))
    powers: dict[int, np.ndarray] = {1: we}
    for n in sorted(set(orders) - {0}):
        if n not in powers:
            powers[n] = powers[n // 2] * powers[n - n // 2]  # repeated products: far cheaper than float pow
    for i, n in enumerate(orders):  # written into the stacked kernel: no per-order temporary
        if n == 0:
            out[i] = base
        else:
            np.multiply(base, powers[n], out=out[i])
    return out


def moments_from_kernel(rao_squared: np.ndarray, kernel: np.ndarray, directions: bool) -> np.ndarray:
    """``m_n = sum |H|^2 K_n`` over frequency (and directions when ``directions``): (len(orders), ...)."""
    h2 = np.asarray(rao_squared, dtype=float)
    n_sum = 2 if directions else 1
    lead = kernel.shape[1:-n_sum]
    h2 = np.broadcast_to(h2, kernel.shape[1:]).reshape(int(np.prod(lead, dtype=int)), -1)
    k2 = kernel.reshape(kernel.shape[0], h2.shape[0], -1)
    return np.einsum("pk,npk->np", h2, k2).reshape((kernel.shape[0], *lead))  # one pass, no 4x temporary


def response_moments(
    omega: np.ndarray,
    rao_squared: np.ndarray,
    wave_spectrum: np.ndarray,
    omega_e: np.ndarray,
    weights: np.ndarray | None = None,
    orders: Sequence[int] = (0, 1, 2, 4),
) -> np.ndarray:
    """Spectral moments of a response, integrated over wave frequency (and directions).

    Parameters
    ----------
    omega : (n_w,) array
        Wave frequencies (rad/s), increasing.
    rao_squared : (..., n_dir, n_w) or (..., n_w) array
        |H|^2, squared response amplitude per unit wave amplitude (response units^2 / m^2).
    wave_spectrum : (n_w,) array
        Wave spectrum S(omega) (m^2 s/rad).
    omega_e : array broadcastable to ``rao_squared``
        Encounter frequency (rad/s) of each component.
    weights : (n_dir,) array, optional
        Spreading weights (sum 1) over the next-to-last axis; None: no direction axis.
    orders : sequence of int
        Moment orders n.

    Returns
    -------
    (len(orders), ...) array
        m_n in response units^2 (rad/s)^n (trapezoid rule in omega).
    """
    h2 = np.asarray(rao_squared, dtype=float)
    we = np.broadcast_to(np.asarray(omega_e, dtype=float), np.broadcast_shapes(h2.shape, np.shape(omega_e)))
    kernel = moment_kernel(omega, wave_spectrum, we, weights, orders)
    return moments_from_kernel(h2, kernel, weights is not None)


def _safe_div(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a / b with NaN where b == 0 (an undefined period of a response that is identically zero)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    out = np.full(a.shape, np.nan)
    np.divide(a, b, out=out, where=b > 0.0)
    return out


def most_probable_maximum(m0: np.ndarray, n_cycles: np.ndarray) -> np.ndarray:
    """Most probable largest amplitude in N cycles, ``sqrt(2 m0 ln N)`` (Rayleigh; PNA Vol. III eq. 203,
    Longuet-Higgins 1952). 3.72 sqrt(m0) for N = 1000; N < 1 gives 0."""
    n = np.maximum(np.asarray(n_cycles, dtype=float), 1.0)
    return np.sqrt(2.0 * np.asarray(m0, dtype=float) * np.log(n))


def _log_cdf_of_maxima(eta: np.ndarray, epsilon: float) -> np.ndarray:
    """log P(maximum <= eta sqrt(m0)) for the Cartwright & Longuet-Higgins (1956) distribution of maxima.

    ``F(eta) = Phi(eta/eps) - sqrt(1-eps^2) exp(-eta^2/2) Phi(eta sqrt(1-eps^2)/eps)``
    (Rayleigh ``1 - exp(-eta^2/2)`` for eps = 0, Gaussian for eps = 1).
    """
    if epsilon <= 1e-9:
        with np.errstate(divide="ignore"):  # F(0) = 0: log -> -inf, and 1 - F^N -> 1 as it should
            return np.log1p(-np.exp(-0.5 * eta**2))
    r = math.sqrt(max(1.0 - epsilon**2, 0.0))
    f = ndtr(eta / epsilon) - r * np.exp(-0.5 * eta**2) * ndtr(eta * r / epsilon)
    return np.log(np.clip(f, 1e-300, 1.0))


#: Cases per block of :func:`expected_maximum` (sorted by N, so a block's transition band is narrow;
#: 64 x 4001 doubles = 2 MB, in cache).
MAXIMA_BLOCK = 64
#: |N log F| below which 1 - F^N is summed by its series -x - x^2/2 - x^3/6 - x^4/24 (x = N log F):
#: the next term is below 1e-20 of the first.
_SERIES_BELOW = 1e-4
#: N log F below which 1 - F^N == 1.0 exactly in double precision (F^N < 4e-18 < 2^-54).
_FLAT_BELOW = -40.0


def expected_maximum(n_cycles: np.ndarray | float, epsilon: float = 0.0, m0: np.ndarray | float = 1.0) -> np.ndarray:
    """Expected value of the largest of N maxima, by the exact integral (Cartwright & Longuet-Higgins 1956).

    ``E[max] = sqrt(m0) int_0^inf (1 - F(eta)^N_max) d eta`` with F the distribution of maxima for
    bandwidth ``epsilon`` and ``N_max = N / sqrt(1 - epsilon^2)`` maxima in N zero-crossing cycles.
    For epsilon = 0 and N = 1000 this is 3.856 sqrt(m0): the "3.85" of PNA Vol. III (Table 19).

    The integral is the trapezoid rule on 4001 points of [0, sqrt(2 ln N_max) + 8]. Only each
    case's transition band is evaluated point by point: below it 1 - F^N is 1.0 to the last bit
    (a cumulative sum of the weights), above it a 4-term series in N log F whose tail sums are
    formed once per call. Cases go in blocks sorted by N, so no (cases x 4001) array is built
    (equal to the plain trapezoid to ~1e-14; ``tests/unit/test_statistics.py``).

    Parameters
    ----------
    n_cycles : array
        Number of zero up-crossing cycles N (>= 1).
    epsilon : float
        Spectral bandwidth (0 = narrow band, Rayleigh amplitudes).
    m0 : array
        Zeroth moment of the response (units^2).
    """
    n = np.maximum(np.asarray(n_cycles, dtype=float), 1.0)
    n_max = n / math.sqrt(max(1.0 - epsilon**2, 1e-12))
    top = max(10.0, float(np.sqrt(2.0 * np.log(n_max.max()))) + 8.0)
    eta = np.linspace(0.0, top, 4001)
    log_f = _log_cdf_of_maxima(eta, epsilon)  # nondecreasing (F is a distribution function)
    c = trapezoid_weights(eta)
    flat_sum = np.concatenate([[0.0], np.cumsum(c)])  # sum of c[:i]
    powers = np.cumprod(np.broadcast_to(log_f, (4, eta.size)), axis=0) * c  # c log F^k, k = 1..4
    # sum of c[i:] (log F)^k / k!, the series' coefficients of N^k (for 1 - F^N = -sum (N log F)^k / k!)
    tail_sums = np.zeros((4, eta.size + 1))
    tail_sums[:, :-1] = np.cumsum(powers[:, ::-1], axis=1)[:, ::-1] / np.array([1.0, 2.0, 6.0, 24.0])[:, None]
    flat = n_max.reshape(-1)
    order = np.argsort(flat, kind="stable")
    value = np.empty(flat.size)
    buffer = np.empty(MAXIMA_BLOCK * eta.size)
    for start in range(0, flat.size, MAXIMA_BLOCK):  # blocks of cases, not one case at a time
        idx = order[start:start + MAXIMA_BLOCK]
        nb = flat[idx]
        lo = max(int(np.searchsorted(log_f, _FLAT_BELOW / nb[0], side="right")) - 1, 0)  # the smallest N ends it
        hi = max(int(np.searchsorted(log_f, -_SERIES_BELOW / nb[-1], side="left")), lo)  # the largest N starts it
        x = buffer[: nb.size * (hi - lo)].reshape(nb.size, hi - lo)
        np.multiply(nb[:, None], log_f[lo:hi], out=x)
        np.expm1(x, out=x)  # 1 - F^N = -expm1(N log F): exact for F near 1 (the tail that sets the answer)
        series = nb * (tail_sums[0, hi] + nb * (tail_sums[1, hi] + nb * (tail_sums[2, hi] + nb * tail_sums[3, hi])))
        value[idx] = flat_sum[lo] - x @ c[lo:hi] - series
    # for epsilon > 0 the maxima can be negative: int_{-inf}^0 -F^N is left out (negligible for N >> 1)
    return np.sqrt(np.asarray(m0, dtype=float)) * value.reshape(n_max.shape)


def expected_maximum_asymptotic(n_cycles: np.ndarray | float, m0: np.ndarray | float = 1.0) -> np.ndarray:
    """Large-N expected maximum ``sqrt(m0) (sqrt(2 ln N) + gamma_E / sqrt(2 ln N))`` (Cartwright &
    Longuet-Higgins 1956, eq. 7.2 asymptote; 3.87 sqrt(m0) at N = 1000, 0.4 % above the exact 3.856)."""
    n = np.maximum(np.asarray(n_cycles, dtype=float), math.e)
    root = np.sqrt(2.0 * np.log(n))
    return np.sqrt(np.asarray(m0, dtype=float)) * (root + EULER_GAMMA / root)


def short_term_statistics(
    m0: np.ndarray,
    m1: np.ndarray,
    m2: np.ndarray,
    m4: np.ndarray,
    *,
    duration: float | None = None,
    n_cycles: float | None = None,
) -> dict[str, np.ndarray]:
    """Short-term statistics of a Gaussian response from its moments (PNA Vol. III section 5.2).

    Returns arrays (shape of m0) keyed by name:
    ``m0, m1, m2, m4``; ``rms = sqrt(m0)``; ``significant = 2 sqrt(m0)`` (significant amplitude, the
    mean of the highest third of amplitudes); ``significant_double_amplitude = 4 sqrt(m0)``;
    ``tz = 2 pi sqrt(m0/m2)`` (zero up-crossing period), ``t1 = 2 pi m0/m1`` (mean period),
    ``tc = 2 pi sqrt(m2/m4)`` (mean period between maxima);
    ``bandwidth = sqrt(1 - m2^2 / (m0 m4))`` (Cartwright & Longuet-Higgins epsilon);
    ``n_cycles`` (N = duration / tz, or the given N); ``mpm = sqrt(2 m0 ln N)`` (most probable
    maximum); ``expected_max`` (exact expected largest of N Rayleigh amplitudes, epsilon = 0).
    Periods of a response that is identically zero are NaN.
    """
    if (duration is None) == (n_cycles is None):
        raise ValueError("give exactly one of duration (s) or n_cycles")
    m0, m1, m2, m4 = (np.asarray(v, dtype=float) for v in (m0, m1, m2, m4))
    tz = 2.0 * math.pi * np.sqrt(_safe_div(m0, m2))
    n = np.full(m0.shape, float(n_cycles)) if n_cycles is not None else np.where(np.isfinite(tz), duration / tz, 1.0)
    n = np.maximum(np.nan_to_num(n, nan=1.0), 1.0)
    ratio = _safe_div(m2 * m2, m0 * m4)
    bandwidth = np.sqrt(np.clip(1.0 - ratio, 0.0, 1.0))
    return {
        "m0": m0,
        "m1": m1,
        "m2": m2,
        "m4": m4,
        "rms": np.sqrt(m0),
        "significant": 2.0 * np.sqrt(m0),
        "significant_double_amplitude": 4.0 * np.sqrt(m0),
        "tz": tz,
        "t1": 2.0 * math.pi * _safe_div(m0, m1),
        "tc": 2.0 * math.pi * np.sqrt(_safe_div(m2, m4)),
        "bandwidth": bandwidth,
        "n_cycles": n,
        "mpm": most_probable_maximum(m0, n),
        "expected_max": expected_maximum(n, 0.0, m0),
    }


def exceedance_probability_per_cycle(level: np.ndarray | float, m0: np.ndarray) -> np.ndarray:
    """Probability per cycle that the amplitude exceeds ``level``: ``exp(-a^2 / (2 m0))``.

    PNA Vol. III eq. (216) (Rayleigh amplitudes; equal to the ratio of the up-crossing rate of the
    level to the zero up-crossing rate, Rice 1945). 0 when the response is identically zero.
    """
    a = np.asarray(level, dtype=float)
    m0 = np.asarray(m0, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.exp(-(a * a) / (2.0 * m0))
    return np.where(m0 > 0.0, p, (a <= 0.0).astype(float))


def events_per_hour(probability_per_cycle: np.ndarray, tz: np.ndarray) -> np.ndarray:
    """Events per hour ``3600 p / T_z`` (PNA Vol. III eq. 218), T_z the zero-crossing period (s) of the
    response that triggers the event; 0 where T_z is undefined (no response)."""
    p = np.asarray(probability_per_cycle, dtype=float)
    tz = np.asarray(tz, dtype=float)
    ok = np.isfinite(tz) & (tz > 0.0)
    return np.where(ok, 3600.0 * p / np.where(ok, tz, 1.0), 0.0)


def fraction_of_time_exceeding(level: np.ndarray | float, m0: np.ndarray, two_sided: bool = False) -> np.ndarray:
    """Fraction of time a zero-mean Gaussian response is above ``level`` (PNA Vol. III Table 18).

    One-sided ``Q(a / sqrt(m0)) = erfc(a / sqrt(2 m0)) / 2``; ``two_sided`` gives the fraction of
    time with ``|x| > a``: ``erfc(a / sqrt(2 m0))``.
    """
    a = np.asarray(level, dtype=float)
    m0 = np.asarray(m0, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = erfc(a / np.sqrt(2.0 * m0))
    q = np.where(m0 > 0.0, q, 2.0 * (a < 0.0))
    return q if two_sided else 0.5 * q


def ochi_slamming_threshold_velocity(lpp: float, g: float) -> float:
    """Ochi's (1964) threshold relative velocity for bow slamming, ``0.093 sqrt(g L)`` (m/s)
    (12 ft/s on a 520 ft ship, Froude-scaled)."""
    return 0.093 * math.sqrt(g * lpp)


def slamming_probability(
    local_draft: np.ndarray | float, threshold_velocity: float, m0_relative: np.ndarray, m2_relative: np.ndarray
) -> np.ndarray:
    """Probability per cycle of a slam (Ochi 1964): keel emergence and relative velocity above the threshold.

    ``p = exp(-T^2 / (2 m0) - v_th^2 / (2 m2))`` with m0 the variance of the relative motion at the
    section and m2 that of the relative velocity (PNA Vol. III eq. 219).
    """
    t = np.asarray(local_draft, dtype=float)
    m0 = np.asarray(m0_relative, dtype=float)
    m2 = np.asarray(m2_relative, dtype=float)
    ok = (m0 > 0.0) & (m2 > 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.exp(-(t * t) / (2.0 * m0) - threshold_velocity**2 / (2.0 * m2))
    return np.where(ok, p, 0.0)


def encounter_density_by_jacobian(
    omega: np.ndarray, density: np.ndarray, speed: float, heading_deg: float, g: float
) -> tuple[np.ndarray, np.ndarray]:
    """Classic transform of a response spectrum to encounter frequency (PNA Vol. III eq. 166).

    ``S_e(omega_e) = S(omega) / |d omega_e / d omega|``, ``d omega_e / d omega = 1 - 2 omega U cos(beta)/g``
    (deep water). Valid only where omega_e is monotonic in omega (head and beam seas); singular at
    ``omega = g / (2 U cos beta)`` in following seas. Returns (omega_e, S_e).
    """
    c = speed * math.cos(math.radians(heading_deg)) / g
    omega_e = omega - omega**2 * c
    jac = np.abs(1.0 - 2.0 * omega * c)
    with np.errstate(divide="ignore"):
        return omega_e, density / jac


def encounter_density_by_binning(
    omega: np.ndarray, density: np.ndarray, omega_e: np.ndarray, edges: np.ndarray
) -> np.ndarray:
    """Response spectrum over |encounter frequency| by collecting energy into bins (units^2 s/rad).

    Each wave-frequency trapezoid cell's energy ``S(omega) d omega`` goes to the bin holding its
    ``|omega_e|``: energy is conserved exactly and the result stays finite in following seas, where
    the Jacobian transform is singular and several wave frequencies meet one encounter frequency.
    ``density`` and ``omega_e`` are (..., n_w); returns (..., n_bins) densities per bin width.
    """
    d = np.asarray(density, dtype=float)
    we = np.broadcast_to(np.abs(np.asarray(omega_e, dtype=float)), d.shape)
    cell = np.empty_like(omega, dtype=float)  # trapezoid weights: sum(cell * f) == trapezoid(f)
    cell[1:-1] = 0.5 * (omega[2:] - omega[:-2])
    cell[0] = 0.5 * (omega[1] - omega[0])
    cell[-1] = 0.5 * (omega[-1] - omega[-2])
    energy = (d * cell).reshape(-1, omega.size)
    idx = np.clip(np.searchsorted(edges, we.reshape(-1, omega.size), side="right") - 1, 0, edges.size - 2)
    rows = np.repeat(np.arange(energy.shape[0]), omega.size)
    out = np.zeros((energy.shape[0], edges.size - 1))
    np.add.at(out, (rows, idx.ravel()), energy.ravel())
    return (out / np.diff(edges)).reshape(d.shape[:-1] + (edges.size - 1,))
