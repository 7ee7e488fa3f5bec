"""Strip-theory added-resistance methods on synthetic inputs with closed forms
(Gerritsma & Beukelman 1972, Salvesen 1978, Boese 1970) and on a solved Wigley hull."""
from __future__ import annotations

import numpy as np
import pytest

from solver.resistance.boese import boese
from solver.resistance.gerritsma_beukelman import gerritsma_beukelman
from solver.resistance.salvesen import salvesen

G, RHO = 9.80665, 1025.0
L = 100.0
X = np.linspace(-L / 2, L / 2, 2001)


def _arr(value, n_sec=None):
    """A (n_sec, 1, 1, 1) or (1, 1, 1) array."""
    v = np.asarray(value, dtype=complex if np.iscomplexobj(value) else float)
    return v.reshape((n_sec, 1, 1, 1) if n_sec else (1, 1, 1))


def test_gb_prism_at_rest_matches_closed_form():
    # uniform prism, constant b33, U = 0, heave eta (real), no pitch, head seas, no Smith factor:
    # R = (k w / 2) b int |eta - e^{ikx}|^2 dx = (k w b / 2) [L (1 + eta^2) - 4 eta sin(kL/2) / k]
    w, b, eta = 0.6, 2.0e4, 0.7
    k = w**2 / G
    n = X.size
    r = gerritsma_beukelman(X, _arr(np.full(n, 5e4), n), _arr(np.full(n, b), n), _arr(eta + 0j), _arr(0j),
                            [0.0], [180.0], [w], _arr(w), g=G)
    expected = k * w * b / 2 * (L * (1 + eta**2) - 4 * eta * np.sin(k * L / 2) / k)
    assert r[0, 0, 0] == pytest.approx(expected, rel=1e-6)


def test_gb_vanishes_when_the_hull_contours_long_waves():
    # heave = 1, pitch = wave slope (bow-down positive: eta5 = -ik in head seas): V_z -> O(k^2)
    w = 0.05
    k = w**2 / G
    n = X.size
    r = gerritsma_beukelman(X, _arr(np.full(n, 5e4), n), _arr(np.full(n, 2e4), n), _arr(1.0 + 0j), _arr(-1j * k),
                            [0.0], [180.0], [w], _arr(w), g=G)
    restrained = gerritsma_beukelman(X, _arr(np.full(n, 5e4), n), _arr(np.full(n, 2e4), n), _arr(0j), _arr(0j),
                                     [0.0], [180.0], [w], _arr(w), g=G)
    assert abs(r[0, 0, 0]) < 1e-3 * restrained[0, 0, 0]


def test_gb_speed_term_uses_minus_u_da33_dx():
    # a33 linear in x with slope s: b33* = b33 - U s; with V_z independent of x only b33* matters
    w, u, slope, b = 0.8, 5.0, -300.0, 2.0e4
    n = X.size
    a33 = 5e4 + slope * X
    # restrained hull in very long waves compared with the hull: V_z ~ -i w everywhere
    args = (_arr(a33, n), _arr(np.full(n, b), n), _arr(0j), _arr(0j), [u], [180.0], [w], _arr(w + w**2 / G * u))
    r = gerritsma_beukelman(X, *args, g=G)
    r0 = gerritsma_beukelman(X, *args, g=G, speed_term=False)
    assert r[0, 0, 0] / r0[0, 0, 0] == pytest.approx((b - u * slope) / b, rel=1e-9)


def test_gb_oblique_extension_scales_with_minus_cos_beta_over_omega_e_and_is_zero_in_beam_seas():
    # Loukakis & Sclavounos (1978): R = -(k cos(beta) / (2 w_e)) int b33* |V_z|^2 dx. The ratio
    # between headings is -cos(beta) w_e(180) / w_e(beta) only where int b33* |V_z|^2 dx does not
    # depend on beta. (a) Restrained hull (no motions, no Smith factor), uniform a33 and b33, at
    # speed: |V_z| = w |e^{-ikx cos b}| = w at every heading, b33* = b33, so R w_e / (-cos beta) =
    # k w^2 b L / 2 at every heading, while w_e = w - k U cos(beta) differs between them.
    w, u, b, n = 0.7, 4.0, 2.0e4, X.size
    k = w**2 / G
    betas = np.array([180.0, 150.0, 120.0, 90.0])
    cos_b = np.cos(np.radians(betas))
    we = w - k * u * cos_b
    fixed = gerritsma_beukelman(X, _arr(np.full(n, 5e4), n), _arr(np.full(n, b), n), _arr(0j), _arr(0j), [u],
                                betas, [w], we.reshape(1, -1, 1), g=G)[0, :, 0]
    assert fixed[:3] == pytest.approx(-cos_b[:3] * k * w**2 * b * L / (2 * we[:3]), rel=1e-12)
    assert fixed[1] / fixed[0] == pytest.approx(-cos_b[1] * we[0] / we[1], rel=1e-12)
    assert fixed[2] / fixed[0] == pytest.approx(-cos_b[2] * we[0] / we[2], rel=1e-12)
    assert fixed[3] == pytest.approx(0.0, abs=1e-12 * fixed[0])
    # (b) Heaving hull (eta3 = 0.3, at rest, no Smith factor): |V_z|^2 = w^2 |0.3 - e^{-ikx cos b}|^2
    # depends on beta, so the ratio is not -cos(beta); closed form of the integral instead:
    # int |0.3 - e^{-iqx}|^2 dx = 1.09 L - 0.6 * 2 sin(q L / 2) / q, q = k cos(beta) (q -> 0: 0.49 L)
    eta = 0.3
    r = gerritsma_beukelman(X, _arr(np.full(n, 5e4), n), _arr(np.full(n, b), n), _arr(eta + 0j), _arr(0j), [0.0],
                            betas, [w], np.full((1, betas.size, 1), w), g=G)[0, :, 0]
    q = k * cos_b
    integral = np.where(np.abs(q) > 1e-12, (1 + eta**2) * L - 2 * eta * 2 * np.sin(q * L / 2) / np.where(
        np.abs(q) > 1e-12, q, 1.0), (1 - eta) ** 2 * L)
    expected = -(k * cos_b) / (2 * w) * b * w**2 * integral
    assert r[:3] == pytest.approx(expected[:3], rel=1e-6)  # trapezoid on 2001 points
    assert r[3] == pytest.approx(0.0, abs=1e-9 * r[0])
    assert abs(r[1] / r[0] + cos_b[1]) > 0.05  # 0.787 against -cos(150 deg) = 0.866: not the pure cos ratio


def test_salvesen_single_dof_motion_term_is_radiated_power_over_phase_speed():
    # heave only, F3 = Z eta with Z = c - w^2 m + i w B: Im(conj(eta) F3) = w B |eta|^2, so the
    # motion term is k w B |eta|^2 / 2 >= 0 in head seas (momentum of the radiated energy)
    w, bglob, eta = 0.6, 3.0e6, 0.4 * np.exp(0.3j)
    z = 3e7 - w**2 * 4e7 + 1j * w * bglob
    f3 = z * eta
    n = X.size
    total, r7 = salvesen(_arr(eta), _arr(0j), _arr(f3), _arr(0j), X, _arr(np.zeros(n), n), [180.0], [w], _arr(w),
                         g=G, section_draft=np.full(n, 5.0))
    k = w**2 / G
    assert r7[0, 0, 0] == 0.0
    assert total[0, 0, 0] == pytest.approx(0.5 * k * w * bglob * abs(eta) ** 2, rel=1e-12)


def test_salvesen_diffraction_term_closed_form():
    # R7 = (k w^2 / (2 w_e)) int b33 e^{-2kd} dx in head seas, uniform b33 and d
    w, we, b, d = 0.9, 1.2, 1.5e4, 6.0
    n = X.size
    k = w**2 / G
    _, r7 = salvesen(_arr(0j), _arr(0j), _arr(0j), _arr(0j), X, _arr(np.full(n, b), n), [180.0], [w], _arr(we),
                     g=G, section_draft=np.full(n, d))
    assert r7[0, 0, 0] == pytest.approx(k * w**2 / (2 * we) * b * L * np.exp(-2 * k * d), rel=1e-9)


def test_boese_waterline_part_closed_form_for_a_wedge_bow():
    # y = B/2 aft of x = 0, straight wedge to 0 at x = a; heave eta (real), head seas:
    # |s|^2 = 1 + eta^2 - 2 eta cos(kx)  ->  R_wl = rho g B/4 (1 + eta^2) - rho g eta B sin(ka) / (2 a k)
    a, bm, eta, w = 30.0, 20.0, 0.5, 0.7
    k = w**2 / G
    x = np.linspace(-L / 2, a, 40001)
    y = np.where(x < 0, bm / 2, bm / 2 * (1 - x / a))
    _, r_wl = boese(x, y, np.zeros_like(x), _arr(eta + 0j), _arr(0j), None, [180.0], [w], rho=RHO, g=G)
    expected = RHO * G * bm / 4 * (1 + eta**2) - RHO * G * eta * bm * np.sin(k * a) / (2 * a * k)
    assert r_wl[0, 0, 0] == pytest.approx(expected, rel=2e-3)  # the kink at x = 0 is one grid cell wide


def test_boese_vanishes_when_the_hull_contours_long_waves():
    # Head seas, w = 0.03 rad/s (lambda/L 685): heave 1 and pitch = wave slope (eta5 = -ik) leave a
    # relative elevation s = e^{ikx} - 1 - ikx = O((kx)^2), so R = O(k^4); a hull that only heaves
    # (eta5 = 0) leaves s = e^{ikx} - 1 = O(kx), R = O(k^2). The waterline is made fore-aft
    # asymmetric (fuller aft): on a symmetric one |s|^2, even in x, times the odd dy/dx integrates
    # to zero for any motions, and the check could not fail.
    w = 0.03
    k = w**2 / G
    y = np.where(X > 0, 10.0 * (1 - (2 * X / L) ** 2), 10.0 * (1 - (2 * X / L) ** 6))
    d = np.full_like(X, 5.0)
    total, _ = boese(X, y, d, _arr(1.0 + 0j), _arr(-1j * k), None, [180.0], [w], rho=RHO, g=G)
    heave_only, _ = boese(X, y, d, _arr(1.0 + 0j), _arr(0j), None, [180.0], [w], rho=RHO, g=G)
    # the restrained hull: |s| = 1 along the whole waterline, and int dy/dx dx = 0 on a closed
    # waterline; Boese's method has no diffracted wave, so a fixed hull has no added resistance
    restrained, _ = boese(X, y, d, _arr(0j), _arr(0j), None, [180.0], [w], rho=RHO, g=G)
    assert abs(restrained[0, 0, 0]) < 1e-12 * RHO * G * 20.0
    # ratio O((k L)^2) = O(1e-4) from the orders above, measured 6e-6; 1e-2 leaves a wide margin
    # and still fails a wrong pitch sign (eta5 = +ik: s = O(2kx), ratio measured 4.0)
    assert abs(heave_only[0, 0, 0]) > 0.0
    assert abs(total[0, 0, 0]) < 1e-2 * abs(heave_only[0, 0, 0])
    wrong, _ = boese(X, y, d, _arr(1.0 + 0j), _arr(1j * k), None, [180.0], [w], rho=RHO, g=G)
    assert abs(wrong[0, 0, 0]) > abs(heave_only[0, 0, 0])


# --------------------------------------------------------------------------- on a solved hull
@pytest.fixture(scope="module")
def wigley_strip():
    from solver.generators import wigley
    from solver.hydrostatics import hydrostatics
    from solver.mass import MassProperties
    from solver.strip import solve_strip

    hull = wigley("journee_I", n_stations=21)
    h = hydrostatics(hull, vcg=0.17, rho=1000.0, g=9.81)
    mass = MassProperties(h.displacement, h.lcb, 0.17, 0.105, 0.75, 0.75)
    lam = np.array([0.15, 0.3, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 6.0, 20.0]) * 3.0
    omegas = np.sqrt(2 * np.pi * 9.81 / lam)[::-1]
    u = 0.3 * np.sqrt(9.81 * 3.0)
    st = solve_strip(hull, mass, speeds=[0.0, u], headings_deg=[180.0, 150.0, 90.0], omegas=omegas, rho=1000.0,
                     g=9.81, roll_damping={"method": "fraction", "fraction": 0.05})
    return st, hull, 2 * np.pi * 9.81 / omegas**2 / 3.0


@pytest.fixture(scope="module")
def wigley_result(wigley_strip):
    from solver.resistance import added_resistance

    st, hull, lam = wigley_strip
    return added_resistance(st, hull, rho=1000.0, g=9.81), lam


MOTION_METHODS = ("gerritsma_beukelman", "salvesen", "combined")


@pytest.mark.parametrize("name", MOTION_METHODS)
def test_motion_methods_are_non_negative_in_head_seas(wigley_result, name):
    ar, _ = wigley_result
    sig = ar.sigma_aw[name][:, 0]
    assert np.all(sig >= -1e-6 * np.abs(sig).max()), sig


@pytest.mark.parametrize("name", ("gerritsma_beukelman", "salvesen", "boese", "snnm", "stawave2", "combined"))
def test_added_resistance_vanishes_in_very_long_waves(wigley_result, name):
    ar, lam_l = wigley_result
    sig = ar.sigma_aw[name][1, 0]  # Fn 0.3, head seas
    assert lam_l[0] == pytest.approx(20.0)
    assert abs(sig[0]) < 0.01 * np.abs(sig).max()


def test_combined_reaches_the_short_wave_asymptote(wigley_result):
    # lambda/L = 0.15 (< 0.3): combined = the Faltinsen asymptote within 10 %
    from solver.generators import wigley
    from solver.resistance.faltinsen import faltinsen_short_wave
    from solver.resistance.geometry import waterline

    ar, lam_l = wigley_result
    hull = wigley("journee_I", n_stations=21)
    w = ar.omega[-1:]
    bare = faltinsen_short_wave(waterline(hull), ar.speed, [180.0], w, rho=1000.0, g=9.81, draft_factor=False,
                                speed_term="liu2020")
    assert lam_l[-1] == pytest.approx(0.15)
    np.testing.assert_allclose(ar.methods["combined"][:, 0, -1], bare[:, 0, 0], rtol=0.10)


def test_wire_form_is_nested_lists_without_nan(wigley_result):
    ar, _ = wigley_result
    doc = ar.to_dict()
    assert doc["recommended"] == "snnm"  # the rule of solver.resistance.recommendation (issue 15)
    for name, m in doc["methods"].items():
        arr = np.array(m["sigma_aw"])
        assert arr.shape == (2, 3, 11) and np.all(np.isfinite(arr)), name
        assert np.array(m["valid"]).shape == (2, 3, 11)
    assert np.array(doc["methods"]["stawave2"]["valid"])[0, :, 0].tolist() == [True, True, False]


def test_raw_per_zeta2_does_not_depend_on_the_wave_amplitude_in_head_seas():
    # R_aw = raw_per_zeta2 * zeta_a^2: with linear RAOs (head seas: no amplitude-dependent roll
    # damping involved) the transfer function is the same at any wave amplitude
    from solver.generators import wigley
    from solver.hydrostatics import hydrostatics
    from solver.mass import MassProperties
    from solver.resistance import added_resistance
    from solver.strip import solve_strip

    hull = wigley("journee_III", n_stations=15)
    h = hydrostatics(hull, vcg=0.17, rho=1000.0, g=9.81)
    mass = MassProperties(h.displacement, h.lcb, 0.17, 0.105, 0.75, 0.75)
    res = []
    for amp in (0.01, 0.08):
        st = solve_strip(hull, mass, speeds=[1.0], headings_deg=[180.0], omegas=[3.0, 4.5, 6.0], rho=1000.0, g=9.81,
                         wave_amplitude=amp)
        res.append(added_resistance(st, hull, rho=1000.0, g=9.81))
    for name in res[0].methods:
        np.testing.assert_allclose(res[0].methods[name], res[1].methods[name], rtol=1e-9, err_msg=name)


def test_unknown_method_names_point_at_the_case_option(wigley_result):
    from solver.errors import SolverError
    from solver.generators import wigley
    from solver.resistance import added_resistance

    class _Strip:  # never reached: the names are checked first
        pass

    with pytest.raises(SolverError) as e:
        added_resistance(_Strip(), wigley("journee_I"), rho=1000.0, g=9.81, methods=["maruo"])
    assert e.value.pointer == "/analysis/options/added_resistance_methods"


# --------------------------------------------------------------------------- equivalent wave option
def test_gb_explicit_wave_reproduces_the_smith_wave():
    # passing the incident wave with the Smith factor as ``wave`` is the default path exactly
    w, d = 0.9, 3.0
    k = w**2 / G
    n = X.size
    args = (X, _arr(np.full(n, 5e4), n), _arr(np.full(n, 2e4), n), _arr(0.3 + 0.1j), _arr(0.002j), [2.0], [150.0],
            [w], _arr(w - k * 2.0 * np.cos(np.radians(150.0))))
    wave = _arr(np.exp(-1j * k * X * np.cos(np.radians(150.0)) - k * d), n)
    r_smith = gerritsma_beukelman(*args, g=G, section_draft=np.full(n, d))
    r_wave = gerritsma_beukelman(*args, g=G, wave=wave)
    assert r_wave[0, 0, 0] == pytest.approx(r_smith[0, 0, 0], rel=1e-12)


def test_equivalent_wave_is_the_incident_wave_in_long_waves_at_rest(wigley_strip):
    # lambda = 60 L at U = 0: the section follows the wave, FK + diffraction = the hydromechanical
    # force of the relative motion, zeta* -> e^{-ikx cos b}; measured 0.018, the O(kT) = 0.02 Smith
    # decay of the Froude-Krylov force, hence 0.03
    from solver.resistance.gerritsma_beukelman import equivalent_wave

    st, hull, lam = wigley_strip
    zs = equivalent_wave(st.f3_e, st.a33_e, st.b33_e, hull.section_breadth(), st.omega_e, rho=1000.0, g=9.81)
    wet = hull.section_breadth() > 0
    iw = int(np.argmax(lam))
    incident = np.exp(-1j * st.k[iw] * st.x_rel * np.cos(np.radians(180.0)))
    np.testing.assert_allclose(zs[wet, 0, 0, iw], incident[wet], atol=0.03)


def test_equivalent_wave_is_close_to_the_smith_factor_at_rest(wigley_strip):
    # U = 0, head seas, lambda/L >= 0.5: |zeta*| and e^{-k A/B} differ by a few per cent
    # (both are the Froude-Krylov decay over the section; zeta* adds diffraction); measured <= 4.6 %
    from solver.resistance import _sectional_drafts
    from solver.resistance.gerritsma_beukelman import equivalent_wave

    st, hull, lam = wigley_strip
    zs = equivalent_wave(st.f3_e, st.a33_e, st.b33_e, hull.section_breadth(), st.omega_e, rho=1000.0, g=9.81)
    wet = hull.section_breadth() > 0
    smith = np.exp(-st.k[None, :] * _sectional_drafts(hull, st.x)[:, None])
    sel = lam >= 0.5
    np.testing.assert_allclose(np.abs(zs[wet, 0, 0][:, sel]), smith[wet][:, sel], rtol=0.08)


def test_gb_options_agree_in_long_waves_and_the_option_is_checked(wigley_strip):
    from solver.errors import SolverError
    from solver.resistance import added_resistance

    st, hull, lam = wigley_strip
    smith = added_resistance(st, hull, rho=1000.0, g=9.81, methods=["gerritsma_beukelman"])
    eqw = added_resistance(st, hull, rho=1000.0, g=9.81, methods=["gerritsma_beukelman"],
                           gb_relative_velocity="equivalent_wave")
    a, b = smith.sigma_aw["gerritsma_beukelman"], eqw.sigma_aw["gerritsma_beukelman"]
    assert np.all(np.isfinite(b))
    # head seas at U = 0, lambda/L 1-2 (where zeta* ~ e^{-kd}): measured < 1 % apart
    near_peak = (lam >= 1.0) & (lam <= 2.0)
    np.testing.assert_allclose(b[0, 0, near_peak], a[0, 0, near_peak], rtol=0.03)
    with pytest.raises(SolverError) as e:
        added_resistance(st, hull, rho=1000.0, g=9.81, gb_relative_velocity="froude_krylov")
    assert e.value.pointer == "/analysis/options/gb_relative_velocity"
