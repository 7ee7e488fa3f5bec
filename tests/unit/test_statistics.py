"""Short-term statistics, extreme values and event rates (solver.statistics), PNA Vol. III section 5.2-5.3."""
from __future__ import annotations

import math

import numpy as np
import pytest

from solver.spectra import TP_OVER_TZ, bretschneider
from solver.statistics import (
    encounter_density_by_binning,
    encounter_density_by_jacobian,
    events_per_hour,
    exceedance_probability_per_cycle,
    expected_maximum,
    expected_maximum_asymptotic,
    fraction_of_time_exceeding,
    most_probable_maximum,
    ochi_slamming_threshold_velocity,
    response_moments,
    short_term_statistics,
    slamming_probability,
)

G = 9.80665


# ---------------------------------------------------------------- Gaussian exceedance (PNA Table 18)
@pytest.mark.parametrize(
    "k, one_sided, two_sided",
    # standard normal tail, Abramowitz & Stegun Table 26.1 (the values of PNA Vol. III Table 18)
    [(0.5, 0.3085, 0.6171), (1.0, 0.1587, 0.3173), (1.5, 0.0668, 0.1336),
     (2.0, 0.0228, 0.0455), (2.5, 0.0062, 0.0124), (3.0, 0.00135, 0.0027)],
)
def test_fraction_of_time_above_k_sigma_is_the_gaussian_table(k, one_sided, two_sided):
    m0 = 2.25  # sigma = 1.5: the function must scale by sqrt(m0)
    level = k * 1.5
    assert fraction_of_time_exceeding(level, m0) == pytest.approx(one_sided, abs=6e-5)  # table rounding
    assert fraction_of_time_exceeding(level, m0, two_sided=True) == pytest.approx(two_sided, abs=6e-5)


# ---------------------------------------------------------------- extreme values, both definitions
def test_most_probable_maximum_in_1000_cycles_is_3_72_sqrt_m0():
    # PNA Vol. III: most probable extreme sqrt(2 ln N) sqrt(m0) = 3.72 sqrt(m0) for N = 1000
    assert most_probable_maximum(4.0, 1000.0) == pytest.approx(2.0 * 3.717, abs=2e-3)


def test_expected_maximum_in_1000_cycles_is_3_85_sqrt_m0():
    # PNA Vol. III quotes 3.85 sqrt(m0); the exact Rayleigh order statistic is 3.856. The large-N
    # asymptote 3.87 is 0.4 % higher: the tolerance separates the two definitions.
    assert expected_maximum(1000.0, m0=1.0) == pytest.approx(3.85, abs=0.007)
    assert expected_maximum_asymptotic(1000.0) == pytest.approx(3.872, abs=1e-3)
    assert expected_maximum(1000.0) < expected_maximum_asymptotic(1000.0)


def test_expected_maximum_of_one_rayleigh_amplitude_is_its_mean():
    # N = 1: E[a] of a Rayleigh amplitude = sqrt(pi/2) sqrt(m0) (closed form)
    assert expected_maximum(1.0, m0=9.0) == pytest.approx(3.0 * math.sqrt(math.pi / 2.0), rel=1e-5)


@pytest.mark.parametrize("epsilon", [0.0, 0.3, 0.6, 0.95])
def test_expected_maximum_in_bands_equals_the_plain_trapezoid_of_the_whole_integrand(epsilon):
    # The flat part (1.0 exactly), the transition band and the series tail, in blocks of cases sorted
    # by N, give the trapezoid of -expm1(N log F) on all 4001 points over all cases at once.
    from solver.statistics import _log_cdf_of_maxima

    rng = np.random.default_rng(3)
    n = np.concatenate([[1.0, 1.3, 2.5, 10.0, 1e7], rng.uniform(200.0, 900.0, 299), 10.0 ** rng.uniform(0, 9, 200)])
    m0 = rng.uniform(0.1, 4.0, n.size)
    n_max = n / math.sqrt(1.0 - epsilon**2)
    eta = np.linspace(0.0, max(10.0, math.sqrt(2.0 * math.log(n_max.max())) + 8.0), 4001)
    plain = np.sqrt(m0) * np.trapezoid(-np.expm1(n_max[:, None] * _log_cdf_of_maxima(eta, epsilon)), eta, axis=-1)
    np.testing.assert_allclose(expected_maximum(n, epsilon, m0), plain, rtol=1e-12)
    assert expected_maximum(n.reshape(2, -1), epsilon, m0.reshape(2, -1)).shape == (2, n.size // 2)


def test_expected_maximum_with_bandwidth_counted_in_zero_crossings_is_close_to_narrow_band():
    # Cartwright & Longuet-Higgins (1956): with N counted as zero up-crossings the bandwidth drops
    # out of the large-N expected maximum; at N = 1e4 it moves by < 1 % for eps = 0.6
    assert expected_maximum(1e4, 0.6) == pytest.approx(expected_maximum(1e4, 0.0), rel=0.01)


# ---------------------------------------------------------------- eq. 216-218 on a closed-form case
def test_deck_wetness_rates_for_the_wave_elevation_of_a_bretschneider_sea():
    # Response = the wave itself (RAO 1) at zero speed: m0 = Hs^2/16 and Tz = Tp / 1.4077 in closed
    # form. The grid reaches 25 rad/s so that the omega^-3 tail of m2 is < 0.1 % (Tz to 0.05 %).
    hs, tp, freeboard = 6.0, 11.0, 4.0
    omega = np.arange(0.01, 25.0, 0.005)
    s = bretschneider(omega, hs, tp)
    m = response_moments(omega, np.ones_like(omega), s, omega)
    stats = short_term_statistics(*m, duration=3600.0)
    m0, tz = hs**2 / 16.0, tp / TP_OVER_TZ
    assert stats["m0"] == pytest.approx(m0, rel=1e-3)
    assert stats["tz"] == pytest.approx(tz, rel=1e-3)
    p = exceedance_probability_per_cycle(freeboard, stats["m0"])
    assert p == pytest.approx(math.exp(-(freeboard**2) / (2 * m0)), rel=2e-3)  # eq. 216
    assert events_per_hour(p, stats["tz"]) == pytest.approx(3600.0 * math.exp(-(freeboard**2) / (2 * m0)) / tz,
                                                            rel=3e-3)  # eq. 218
    assert stats["n_cycles"] == pytest.approx(3600.0 / tz, rel=1e-3)


def test_statistics_of_a_zero_response_are_zero_without_periods():
    stats = short_term_statistics(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2), duration=3600.0)
    assert np.all(stats["significant"] == 0.0) and np.all(np.isnan(stats["tz"]))
    assert np.all(exceedance_probability_per_cycle(1.0, stats["m0"]) == 0.0)
    assert np.all(events_per_hour(np.ones(2), stats["tz"]) == 0.0)


def test_bandwidth_of_the_bretschneider_spectrum_is_near_one_and_of_a_narrow_spectrum_near_zero():
    omega = np.arange(0.01, 6.0, 0.001)
    narrow = np.exp(-0.5 * ((omega - 1.0) / 0.01) ** 2)
    m = response_moments(omega, np.ones_like(omega), narrow, omega)
    assert short_term_statistics(*m, n_cycles=100)["bandwidth"] < 0.03
    m = response_moments(omega, np.ones_like(omega), bretschneider(omega, 2.0, 8.0), omega)
    # m4 of omega^-5 diverges logarithmically: epsilon -> 1 with the cut-off (CLH 1956)
    assert short_term_statistics(*m, n_cycles=100)["bandwidth"] > 0.6


# ---------------------------------------------------------------- Rice / Ochi rates by simulation
def test_wetness_and_slamming_per_cycle_match_a_simulated_gaussian_record():
    # A random-phase record of a narrow-ish response (9 577 zero up-crossings): count the
    # up-crossings of level a (eq. 216) and those with velocity above v (Ochi 1964) per zero
    # up-crossing (Rice 1945). 4 690 level crossings, 3 334 slams. The seed is fixed, so the
    # record and the figures are deterministic: measured wetness +0.6 %, slamming -1.5 %, time
    # fraction +0.7 %; tolerance 2 % (the README's figure; the measured values plus a margin).
    # The one-sigma sampling error of a count this size is 1.5-1.7 %, so another seed may need
    # another look; with this one a formula error of a few per cent fails.
    # frequencies jittered inside their bins so that the record does not repeat itself
    rng = np.random.default_rng(7)
    edges = np.linspace(0.3, 1.6, 201)
    omega = edges[:-1] + rng.uniform(0.0, 1.0, 200) * np.diff(edges)
    s = bretschneider(omega, 3.0, 9.0) * np.exp(-((omega - 0.7) ** 2) / 0.08)
    amp = np.sqrt(2.0 * s * np.diff(edges))
    phase = rng.uniform(0.0, 2.0 * math.pi, omega.size)
    t = np.arange(0.0, 80000.0, 0.5)
    x = np.zeros_like(t)
    v = np.zeros_like(t)
    for a_i, w_i, p_i in zip(amp, omega, phase):  # record synthesis, test only
        x += a_i * np.cos(w_i * t + p_i)
        v -= a_i * w_i * np.sin(w_i * t + p_i)
    m0, m2 = float(np.sum(amp**2) / 2), float(np.sum((amp * omega) ** 2) / 2)
    zero_up = np.count_nonzero((x[:-1] < 0) & (x[1:] >= 0))
    level = 1.2 * math.sqrt(m0)
    up = (x[:-1] < level) & (x[1:] >= level)
    v_th = 0.8 * math.sqrt(m2)
    v_cross = 0.5 * (v[:-1] + v[1:])  # velocity at the crossing (mid-step), not at the next sample
    slams = np.count_nonzero(up & (v_cross > v_th))
    assert np.count_nonzero(up) / zero_up == pytest.approx(exceedance_probability_per_cycle(level, m0), rel=0.02)
    assert slams / zero_up == pytest.approx(slamming_probability(level, v_th, m0, m2), rel=0.02)
    assert np.mean(x > level) == pytest.approx(fraction_of_time_exceeding(level, m0), rel=0.02)


def test_ochi_threshold_is_12_ft_per_s_on_a_520_ft_ship():
    assert ochi_slamming_threshold_velocity(520 * 0.3048, G) == pytest.approx(12 * 0.3048, rel=0.01)


# ---------------------------------------------------------------- wave vs encounter frequency
def _heave_like_rao_squared(omega_e: np.ndarray) -> np.ndarray:
    r = np.abs(omega_e) / 0.8
    return 1.0 / ((1.0 - r**2) ** 2 + (2 * 0.15 * r) ** 2)


def test_m0_is_the_same_in_wave_and_encounter_frequency_in_head_seas():
    # Head seas: omega_e(omega) is monotonic, so the Jacobian transform (PNA eq. 166) is valid; both
    # trapezoid integrals resolve the response peak (0.002 rad/s grid): agreement to 0.2 %.
    omega = np.arange(0.05, 3.0, 0.002)
    speed, beta = 8.0, 180.0
    we = omega - omega**2 / G * speed * math.cos(math.radians(beta))
    s_resp = _heave_like_rao_squared(we) * bretschneider(omega, 4.0, 10.0)
    m0_wave = response_moments(omega, _heave_like_rao_squared(we), bretschneider(omega, 4.0, 10.0), we)[0]
    we_j, s_e = encounter_density_by_jacobian(omega, s_resp, speed, beta, G)
    np.testing.assert_allclose(we_j, we)
    assert np.trapezoid(s_e, we_j) == pytest.approx(m0_wave, rel=2e-3)
    edges = np.linspace(0.0, we.max() + 0.01, 400)
    binned = encounter_density_by_binning(omega, s_resp, we, edges)
    assert np.sum(binned * np.diff(edges)) == pytest.approx(m0_wave, rel=1e-12)  # energy conserved


def test_following_sea_moments_stay_finite_where_the_jacobian_is_singular():
    # Following seas: d omega_e / d omega = 0 at omega = g/(2U) (on the grid here), where the
    # Jacobian density is infinite; the wave-frequency moments and the binned encounter spectrum
    # stay finite and agree. With RAO = 1, m0 is the wave m0 whatever the speed.
    speed = 8.0
    omega = np.arange(0.05, 3.0, 0.001)
    omega = np.sort(np.append(omega, G / (2 * speed)))
    we = omega - omega**2 / G * speed
    s = bretschneider(omega, 4.0, 10.0)
    _, s_e = encounter_density_by_jacobian(omega, s, speed, 0.0, G)
    assert not np.all(np.isfinite(s_e))
    m = response_moments(omega, np.ones_like(omega), s, we)
    assert np.all(np.isfinite(m))
    assert m[0] == pytest.approx(np.trapezoid(s, omega), rel=1e-12)
    edges = np.linspace(0.0, np.abs(we).max() + 0.01, 300)
    binned = encounter_density_by_binning(omega, s, we, edges)
    assert np.all(np.isfinite(binned))
    centres = 0.5 * (edges[1:] + edges[:-1])
    assert np.sum(binned * centres**2 * np.diff(edges)) == pytest.approx(m[2], rel=0.01)  # bin width error


def test_moments_average_over_spread_directions_with_their_weights():
    omega = np.linspace(0.2, 2.0, 200)
    s = bretschneider(omega, 2.0, 8.0)
    h2 = np.stack([np.full_like(omega, 1.0), np.full_like(omega, 3.0)])  # two directions
    m = response_moments(omega, h2, s, omega, weights=np.array([0.25, 0.75]))
    assert m[0] == pytest.approx(2.5 * np.trapezoid(s, omega))
