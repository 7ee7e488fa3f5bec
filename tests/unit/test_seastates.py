"""Assembly of the result's sea_states[] entries (solver.seastates) on synthetic RAOs with known answers."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from solver.errors import SolverError
from solver.seastates import MIRROR_PARITY, interpolate_heading, sea_state_results
from solver.spectra import TP_OVER_TZ

G = 9.80665
LPP, LCG, VCG = 175.0, 85.0, 9.5
OMEGA = np.linspace(0.1, 4.0, 80)
K = OMEGA**2 / G
SPEED = np.array([0.0, 6.0])
HEADINGS = np.arange(0.0, 181.0, 15.0)


def encounter(speed=SPEED, headings=HEADINGS):
    return OMEGA - K * speed[:, None, None] * np.cos(np.radians(headings))[None, :, None]


def run(motions, sea_states, points=None, options=None, **kw):
    return sea_state_results(SPEED, HEADINGS, OMEGA, encounter(), K, motions, LCG, VCG, sea_states, points,
                             lpp=LPP, g=G, options=options, **kw)


def unit_heave():
    m = np.zeros((6, SPEED.size, HEADINGS.size, OMEGA.size), dtype=complex)
    m[2] = 1.0
    return m


BRET = {"name": "b", "spectrum": "ittc", "hs": 4.0, "tp": 10.0, "heading_deg": 180.0}


# ----------------------------------------------------------------------------- heading interpolation
def test_interpolation_returns_the_computed_raos_on_the_grid():
    rng = np.random.default_rng(0)
    vals = rng.normal(size=(6, 2, HEADINGS.size, 5)) + 1j * rng.normal(size=(6, 2, HEADINGS.size, 5))
    out, outside = interpolate_heading(vals, HEADINGS, HEADINGS, MIRROR_PARITY)
    np.testing.assert_allclose(out, vals, rtol=0, atol=1e-14)
    assert not outside.any()


def test_mirror_heading_keeps_heave_and_flips_sway_roll_yaw():
    rng = np.random.default_rng(1)
    vals = rng.normal(size=(6, 1, HEADINGS.size, 3)) + 0j
    out, outside = interpolate_heading(vals, HEADINGS, np.array([360.0 - 150.0, -30.0]), MIRROR_PARITY)
    i150, i30 = list(HEADINGS).index(150.0), list(HEADINGS).index(30.0)
    np.testing.assert_allclose(out[:, :, 0], MIRROR_PARITY[:, None, None] * vals[:, :, i150])
    np.testing.assert_allclose(out[:, :, 1], MIRROR_PARITY[:, None, None] * vals[:, :, i30])
    assert not outside.any()


def test_interpolation_is_linear_between_headings_and_flags_the_uncomputed_range():
    h = np.array([90.0, 120.0, 150.0, 180.0])
    vals = np.broadcast_to(h[None, None, :, None], (6, 1, 4, 1)).astype(float)
    out, outside = interpolate_heading(vals, h, np.array([135.0, 30.0, 190.0]), np.ones(6))
    assert out[2, 0, 0, 0] == pytest.approx(135.0)
    assert out[2, 0, 2, 0] == pytest.approx(170.0)  # a third of the way from 180 to 210 (mirror of 150)
    assert outside.tolist() == [False, True, False]


def _interpolate_heading_by_extended_copy(values, headings_deg, targets_deg, parity):
    """The former interpolate_heading (before 2026-12): RAOs copied over the mirrored headings and the
    closed circle, then interpolated. The reference the gather of two bracketing headings must equal."""
    h = np.mod(np.asarray(headings_deg, dtype=float), 360.0)
    t = np.mod(np.asarray(targets_deg, dtype=float), 360.0)
    mirror = np.mod(360.0 - h, 360.0)
    new = np.array([not np.any(np.isclose(np.abs(((m - h) + 180.0) % 360.0 - 180.0), 0.0, atol=1e-6))
                    for m in mirror])
    ang = np.concatenate([h, mirror[new]])
    ext = np.concatenate([values, parity[:, None, None, None] * values[:, :, new]], axis=2)
    order = np.argsort(ang)
    ang, ext = ang[order], ext[:, :, order]
    ang_c = np.append(ang, ang[0] + 360.0)
    ext_c = np.concatenate([ext, ext[:, :, :1]], axis=2)
    t_shift = np.where(t < ang[0], t + 360.0, t)
    j = np.clip(np.searchsorted(ang_c, t_shift, side="right") - 1, 0, ang.size - 1)
    span = ang_c[j + 1] - ang_c[j]
    w = np.where(span > 0.0, (t_shift - ang_c[j]) / np.where(span > 0.0, span, 1.0), 0.0)
    return ext_c[:, :, j] * (1.0 - w)[None, None, :, None] + ext_c[:, :, j + 1] * w[None, None, :, None]


@pytest.mark.parametrize("headings", [
    HEADINGS,                                     # 0-180: every target beyond 180 takes mirrored headings
    np.array([0.0, 40.0, 90.0, 135.0, 180.0, 200.0, 270.0, 330.0]),  # some mirrors computed, some not
    np.array([100.0, 130.0, 170.0]),              # a partial range: gaps across 0 and 180
    np.array([-30.0, 45.0, 380.0, 180.0]),        # headings off 0-360 and unsorted
])
def test_gathered_interpolation_equals_the_extended_copy_on_random_data(headings):
    rng = np.random.default_rng(7)
    vals = rng.normal(size=(6, 3, headings.size, 4)) + 1j * rng.normal(size=(6, 3, headings.size, 4))
    targets = np.concatenate([rng.uniform(-400.0, 760.0, 300), headings, 360.0 - headings, [0.0, 180.0, 360.0]])
    out, _ = interpolate_heading(vals, headings, targets, MIRROR_PARITY)
    ref = _interpolate_heading_by_extended_copy(vals, headings, targets, MIRROR_PARITY)
    assert out.shape == ref.shape == (6, 3, targets.size, 4)
    np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12)
    real, _ = interpolate_heading(vals.real[:1], headings, targets, np.ones(1))  # a real array (added resistance)
    ref_real = _interpolate_heading_by_extended_copy(vals.real[:1], headings, targets, np.ones(1))
    np.testing.assert_allclose(real, ref_real, rtol=1e-12, atol=1e-12)


# ----------------------------------------------------------------------------- moments and statistics
def test_unit_heave_in_long_crested_head_seas_has_the_wave_moments():
    # Heave RAO 1 at zero speed: the response is the wave. m0 = Hs^2/16 (the RAO range holds 99.7 %
    # of this spectrum's energy) and m2 is the closed form (Tz = Tp / 1.4077) less the omega^-3 tail
    # A / (2 W^2) above the last RAO frequency W (3 % of m2 here): both to 0.4 %.
    (res,) = run(unit_heave(), [BRET])
    heave = res["motions"]["heave"]
    assert heave["m0"][0] == pytest.approx(16.0 / 16.0, rel=4e-3)
    assert heave["significant"][0] == pytest.approx(2.0, rel=2e-3)  # 2 sqrt(m0) = Hs/2
    wp = 2 * math.pi / 10.0
    m2_full = 1.0 * (2 * math.pi / (10.0 / TP_OVER_TZ)) ** 2  # m0 (2 pi / Tz)^2
    m2 = m2_full - 5.0 / 16.0 * 16.0 * wp**4 / (2 * OMEGA[-1] ** 2)
    assert heave["m2"][0] == pytest.approx(m2, rel=4e-3)
    assert heave["tz"][0] == pytest.approx(2 * math.pi * math.sqrt(1.0 / m2), rel=4e-3)
    assert res["motions"]["sway"]["m0"] == [0.0, 0.0] and res["motions"]["sway"]["tz"] == [None, None]
    json.dumps(res, allow_nan=False)  # plain lists, no NaN: ready for JSON


def test_short_crested_heave_averages_the_rao_over_the_cos2_spreading():
    # |H(beta)| = |cos beta| on a 5 deg grid; cos^2 spreading (2/pi) cos^2 about head seas:
    # m0 / m0_wave = int (2/pi) cos^4 = 3/4 (closed form). Linear interpolation of H between grid
    # headings lowers |H|^2 by < (5 deg)^2/8 ~ 0.1 %; 5 deg discrete directions: 0.5 % tolerance.
    headings = np.arange(0.0, 181.0, 5.0)
    m = np.zeros((6, SPEED.size, headings.size, OMEGA.size), dtype=complex)
    m[2] = np.cos(np.radians(headings))[None, :, None]
    sea = dict(BRET, spreading={"kind": "cosn", "n": 2, "step_deg": 5})
    (long,) = run(unit_heave(), [BRET])
    (short,) = sea_state_results(SPEED, headings, OMEGA, encounter(headings=headings), K, m, LCG, VCG, [sea],
                                 lpp=LPP, g=G)
    assert short["motions"]["heave"]["m0"][0] / long["motions"]["heave"]["m0"][0] == pytest.approx(0.75, rel=5e-3)


def test_spreading_keeps_the_energy_of_a_heading_independent_response():
    sea = dict(BRET, spreading={"kind": "cos2s", "s": 4})
    (long,), (short,) = run(unit_heave(), [BRET]), run(unit_heave(), [sea])
    assert short["motions"]["heave"]["m0"][0] == pytest.approx(long["motions"]["heave"]["m0"][0], rel=1e-12)


def test_following_seas_statistics_are_finite_and_energy_is_independent_of_speed():
    # Unit heave at 6 m/s in following seas: the encounter frequency passes through zero and
    # turns back (omega = g/2U = 0.82 rad/s) inside the RAO range; m0 stays the wave m0.
    (res,) = run(unit_heave(), [dict(BRET, heading_deg=0.0)])
    heave = res["motions"]["heave"]
    assert heave["m0"][1] == pytest.approx(heave["m0"][0], rel=1e-12)
    assert all(math.isfinite(v) for v in heave["m2"] + heave["m4"] + heave["tz"])
    assert heave["tz"][1] > heave["tz"][0]  # encounter periods lengthen in following seas


# ----------------------------------------------------------------------------- points and events
def test_deck_wetness_of_a_motionless_ship_follows_pna_eq_216_and_218():
    # RAOs 0: the relative motion at the bow is the wave itself, m0 = Hs^2/16, Tz = Tp/1.4077 at zero
    # speed, so p = exp(-F^2/(2 m0)) and N/h = 3600 p / Tz in closed form (1 % from the m2 tail).
    zero = np.zeros((6, SPEED.size, HEADINGS.size, OMEGA.size), dtype=complex)
    bow = {"name": "bow", "x": 170.0, "y": 0.0, "z": 15.4, "freeboard": 2.5, "local_draft": 1.0}
    (res,) = run(zero, [BRET], [bow])
    m0, tz = 1.0, 10.0 / TP_OVER_TZ
    p = math.exp(-2.5**2 / (2 * m0))
    wet = res["points"]["bow"]["deck_wetness"]
    assert wet["probability_per_cycle"][0] == pytest.approx(p, rel=0.01)
    assert wet["per_hour"][0] == pytest.approx(3600 * p / tz, rel=0.02)
    slam = res["points"]["bow"]["slamming"]
    # Ochi: relative velocity variance = m2 of the wave; threshold 0.093 sqrt(g L)
    m2 = res["points"]["bow"]["relative_motion"]["m2"][0]
    v_th = 0.093 * math.sqrt(G * LPP)
    assert slam["threshold_velocity"] == pytest.approx(v_th)
    assert slam["probability_per_cycle"][0] == pytest.approx(math.exp(-1 / (2 * m0) - v_th**2 / (2 * m2)), rel=0.01)
    # same quantity, |i w_e r|^2 vs |r|^2 w_e^2 interpolated between RAO frequencies: 0.1 %
    assert res["points"]["bow"]["relative_velocity"]["m0"][0] == pytest.approx(m2, rel=1e-3)


def test_point_at_the_cg_reproduces_the_heave_statistics():
    rng = np.random.default_rng(5)
    m = rng.normal(size=(6, SPEED.size, HEADINGS.size, OMEGA.size)) * (1 + 0.5j)
    (res,) = run(m, [dict(BRET, heading_deg=150.0)], [{"name": "cg", "x": LCG, "y": 0.0, "z": VCG}])
    assert res["points"]["cg"]["vertical_motion"]["m0"] == pytest.approx(res["motions"]["heave"]["m0"], rel=1e-12)


def test_mean_added_resistance_of_a_constant_raw_is_twice_raw_times_m0():
    raw = np.full((SPEED.size, HEADINGS.size, OMEGA.size), 2.0e4)  # N/m^2
    (res,) = run(unit_heave(), [dict(BRET, spreading={"kind": "cos2s", "s": 10})], added_resistance={"gb": raw})
    m0 = res["motions"]["heave"]["m0"][0]  # the wave m0 integrated on the same grid
    assert res["mean_added_resistance"]["gb"] == pytest.approx([2 * 2.0e4 * m0] * 2, rel=1e-9)


def test_response_spectra_integrate_to_m0():
    (res,) = run(unit_heave(), [BRET], options={"include_spectra": True})
    spec = res["spectra"]["responses"]["heave"]
    # native RAO grid (0.05 rad/s) vs the refined integration grid: trapezoid error < 1 %
    assert np.trapezoid(spec[0], OMEGA) == pytest.approx(res["motions"]["heave"]["m0"][0], rel=0.01)


# ----------------------------------------------------------------------------- warnings, operability, errors
def test_warns_when_the_rao_range_misses_wave_energy_or_directions():
    narrow = np.linspace(0.5, 1.0, 11)
    m = np.ones((6, 1, 2, 11), dtype=complex)
    warnings: list[str] = []
    (res,) = sea_state_results(np.zeros(1), np.array([150.0, 180.0]), narrow, np.tile(narrow, (1, 2, 1)),
                               narrow**2 / G, m, LCG, VCG, [dict(BRET, heading_deg=90.0)], lpp=LPP, g=G,
                               warnings=warnings)
    assert any("of the wave energy" in w for w in res["warnings"])
    assert any("outside the computed headings" in w for w in res["warnings"])
    assert warnings == res["warnings"]


def test_operability_table_marks_exceeded_criteria_over_speed_and_heading():
    m = np.zeros((6, SPEED.size, HEADINGS.size, OMEGA.size), dtype=complex)
    m[3] = np.sin(np.radians(HEADINGS))[None, :, None] * 0.15  # roll only in oblique seas (rad/m)
    criteria = [{"name": "roll 6 deg rms", "response": "roll", "statistic": "rms", "limit_deg": 6.0}]
    (res,) = run(m, [BRET], options={"criteria": criteria})
    op = res["operability"]
    roll_rms = np.degrees(0.15 * np.abs(np.sin(np.radians(HEADINGS))) * 1.0)  # sqrt(m0) = 1 m per unit RAO
    expected = roll_rms * 0.997 > 6.0  # 99.7 % of the energy is in the RAO range
    assert op["criteria"][0]["exceeded"][0] == expected.tolist()
    assert op["operable"][0] == (~expected).tolist()
    assert op["exceeded"][0][list(HEADINGS).index(90.0)] == ["roll 6 deg rms"]
    assert op["exceeded"][0][list(HEADINGS).index(180.0)] == []


@pytest.mark.parametrize(
    "sea, options, pointer",
    [
        (dict(BRET, heading_deg=None), None, "/sea_states/0/heading_deg"),
        (dict(BRET, hs=-1.0), None, "/sea_states/0/hs"),
        (dict(BRET, duration_s=0), None, "/sea_states/0/duration_s"),
        (dict(BRET, spreading={"kind": "cos2s"}), None, "/sea_states/0/spreading/s"),
        (BRET, {"criteria": [{"response": "nose.slamming", "limit": 1}]}, "/analysis/options/criteria/0/response"),
        (BRET, {"criteria": [{"response": "heave", "limit_deg": 1}]}, "/analysis/options/criteria/0/limit_deg"),
        (BRET, {"criteria": [{"response": "aft.deck_wetness", "limit": 1}]}, "/analysis/options/criteria/0/response"),
        (BRET, {"criteria": [{"response": "heave", "statistic": "per_hour", "limit": 1}]},
         "/analysis/options/criteria/0/statistic"),
    ],
)
def test_bad_input_names_the_field(sea, options, pointer):
    with pytest.raises(SolverError) as info:
        run(unit_heave(), [sea], [{"name": "aft", "x": 5.0, "y": 0.0, "z": 12.0}], options=options)
    assert info.value.pointer == pointer


def test_extremes_in_a_number_of_cycles_instead_of_a_duration():
    # unit heave: m0 = wave m0; MPM in 1000 cycles = 3.72 sqrt(m0), expected maximum 3.86 sqrt(m0)
    (res,) = run(unit_heave(), [dict(BRET, n_cycles=1000)])
    heave = res["motions"]["heave"]
    root = math.sqrt(heave["m0"][0])
    assert heave["n_cycles"][0] == 1000.0
    assert heave["mpm"][0] == pytest.approx(3.717 * root, rel=1e-3)
    assert heave["expected_max"][0] == pytest.approx(3.856 * root, rel=1e-3)


def test_event_criteria_use_the_event_rates_of_the_point():
    # motionless ship: relative motion = the wave at every heading and speed, p = exp(-F^2 / (2 m0))
    # = 0.044 for F = 2.5 m, m0 = 1 m^2; a limit of 0.03 per cycle is exceeded everywhere, 0.06 nowhere
    zero = np.zeros((6, SPEED.size, HEADINGS.size, OMEGA.size), dtype=complex)
    bow = {"name": "bow", "x": 170.0, "y": 0.0, "z": 15.4, "freeboard": 2.5}
    criteria = [{"name": "wet3", "response": "bow.deck_wetness", "statistic": "probability_per_cycle", "limit": 0.03},
                {"name": "wet6", "response": "bow.deck_wetness", "statistic": "probability_per_cycle", "limit": 0.06}]
    (res,) = run(zero, [BRET], [bow], options={"criteria": criteria})
    wet3, wet6 = res["operability"]["criteria"]
    assert np.all(wet3["exceeded"]) and not np.any(wet6["exceeded"])
    np.testing.assert_allclose(wet3["value"], math.exp(-2.5**2 / 2), rtol=0.01)
    assert res["operability"]["operable"] == [[False] * HEADINGS.size] * SPEED.size
    # no motions: no acceleration, so the default 0.2 g / 0.1 g limits are never exceeded
    assert res["points"]["bow"]["vertical_acceleration_exceedance"]["per_hour"] == [0.0, 0.0]
    assert res["points"]["bow"]["vertical_acceleration_exceedance"]["limit"] == pytest.approx(0.2 * G)


# ----------------------------------------------------------------------------- mean added resistance (issue 5)
def _ar_curve(w):
    return 1e5 * np.exp(-(((w - 0.7) / 0.15) ** 2)) + 2e3  # N/m^2, a regular-wave R_aw / zeta^2


def test_narrow_spectrum_mean_added_resistance_is_the_regular_wave_value_on_the_pipeline_path():
    # a tabulated spectrum concentrated at w0 with m0 = a^2/2 is a regular wave of amplitude a:
    # the sea-state mean -> raw(w0) a^2; checked through sea_state_results (what the pipeline calls)
    w0, a, width = OMEGA[16], 1.5, 0.002  # centred on an RAO frequency (0.89 rad/s)
    w_tab = np.linspace(w0 - 0.1, w0 + 0.1, 2001)
    s_tab = (a**2 / 2) * np.exp(-0.5 * ((w_tab - w0) / width) ** 2) / (width * np.sqrt(2 * np.pi))
    sea = {"name": "narrow", "spectrum": "tabulated", "omega": w_tab.tolist(), "s": s_tab.tolist(), "heading_deg": 180.0}
    raw = np.broadcast_to(_ar_curve(OMEGA), (SPEED.size, HEADINGS.size, OMEGA.size))
    (res,) = run(unit_heave(), [sea], added_resistance={"gb": raw}, options={"frequency_refinement": 64})
    # tolerance: raw is interpolated linearly between RAO frequencies 0.05 rad/s apart; the chords on
    # either side of w0 lie 0.7 % above this curve over the spectrum's width (3 % for a 0.01 rad/s width)
    np.testing.assert_allclose(res["mean_added_resistance"]["gb"], _ar_curve(w0) * a**2, rtol=1e-2)


def test_mean_added_resistance_equals_the_integral_of_the_curve_times_the_spectrum():
    from solver.spectra import spectrum_from_dict

    sea = dict(BRET, spectrum="jonswap", gamma=3.3)
    raw = np.broadcast_to(_ar_curve(OMEGA), (SPEED.size, HEADINGS.size, OMEGA.size))
    (res,) = run(unit_heave(), [sea], added_resistance={"gb": raw})
    fine = np.linspace(OMEGA[0], OMEGA[-1], 40001)  # independent quadrature, 500x the RAO grid
    spec = spectrum_from_dict(sea, "/sea_states/0", G)
    expected = 2 * np.trapezoid(np.interp(fine, OMEGA, _ar_curve(OMEGA)) * spec.density(fine), fine)
    np.testing.assert_allclose(res["mean_added_resistance"]["gb"], expected, rtol=2e-3)  # 8x refinement
    np.testing.assert_allclose(res["mean_added_resistance_per_hs2"]["gb"], expected / 4.0**2, rtol=2e-3)


def test_a_method_undefined_at_the_sea_states_directions_gives_null_and_a_warning():
    from solver.resistance import AddedResistanceResult

    shape = (SPEED.size, HEADINGS.size, OMEGA.size)
    raw = np.broadcast_to(_ar_curve(OMEGA), shape).copy()
    head_only = np.broadcast_to((np.abs(HEADINGS - 180.0) <= 45.0)[None, :, None], shape)
    ar = AddedResistanceResult(
        speed=SPEED, heading_deg=HEADINGS, omega=OMEGA,
        methods={"gb": raw, "stawave2": np.where(head_only, raw, 0.0)},
        sigma_aw={"gb": raw, "stawave2": raw}, valid={"gb": np.ones(shape, bool), "stawave2": head_only})
    head, beam = run(unit_heave(), [BRET, dict(BRET, name="beam", heading_deg=90.0)], added_resistance=ar)
    assert head["mean_added_resistance"]["stawave2"] == pytest.approx(head["mean_added_resistance"]["gb"])
    assert beam["mean_added_resistance"]["stawave2"] == [None, None]
    assert beam["mean_added_resistance"]["gb"][0] > 0
    assert any("'stawave2' is not defined" in w for w in beam["warnings"])
    json.dumps(beam)  # strict JSON (no NaN)
