"""S175: our Gerritsma-Beukelman curves against ShipX/VERES (the same method on the same hull).

Reference: shared/validation/s175/veres_added_resistance.csv (COMPUTED by VERES 4.02.3, IADDR = 1
in veres_raw/input.veres; header: heading 0 = head seas in that file, sigma_aw =
R_aw/(rho g zeta^2 B^2/L), rho 1025, g 9.81). Our heading = 180 - VERES heading.

Ours: Gerritsma & Beukelman (1972) / Loukakis & Sclavounos (1978) radiated energy, vertical
relative velocity with the Smith factor e^{-k A/B}, b33* = b33 - U da33/dx (the published form,
solver.resistance.gerritsma_beukelman). Peak sigma_aw (lambda/L of the peak), 36 VERES frequencies:

  speed  head seas 180: VERES      ours          bow seas 150: VERES  ours
  20 kn             11.26 (1.08)  12.48 (1.08)                12.05 (.98)  11.83 (.98)
  15 kn              8.28 (.98)    9.40 (.98)                  9.61 (.89)   9.32 (.89)
  10 kn              5.05 (.89)    5.91 (.89)                  6.77 (.81)   6.33 (.81)
   5 kn              2.66 (.81)    3.61 (.50)                  4.24 (.72)   3.53 (.72)
   0 kn              2.48 (.57)    4.49 (.44)                  3.15 (.64)   4.17 (.44)

(with the pitch moment of the longitudinal Froude-Krylov force in the strip solver, which makes
our long-wave pitch exactly the wave slope; VERES's is 2 % above it, see test_s175_raos.py).
Before that change, and with the option gb_relative_velocity="equivalent_wave" (measured then):

  speed  head: ours (old)  equiv. wave   bow: ours (old)  equiv. wave
  20 kn        12.97 (1.08)  11.35 (1.08)       12.29 (.98)  10.98 (.98)
  15 kn         9.81 (.98)    8.70 (.98)         9.72 (.89)   8.85 (.89)
  10 kn         6.19 (.89)    5.72 (.89)         6.63 (.81)   6.28 (.81)
   5 kn         3.61 (.50)    4.70 (.50)         3.68 (.72)   3.98 (.44)
   0 kn         4.50 (.44)    5.05 (.44)         4.18 (.44)   5.21 (.38)

"equiv. wave" is the option gb_relative_velocity="equivalent_wave": the orbital velocity of the
relative-motion concept's equivalent wave zeta* = f3 / (rho g B - w_e^2 a33 + i w_e b33) (sectional
Froude-Krylov + diffraction force f3 through the section's own coefficients; SEAWAY manual,
Journee & Adegeest 2003, for the wave loads) instead of e^{-k A/B}. It brings head seas at 15-20 kn
within 5 % of VERES but makes 0-5 kn worse (x2.0, x1.8), bow seas 7-9 % low at 10-20 kn, gives a
short-wave tail that does not decay (sigma 2.0 at lambda/L 0.04, 0 kn; VERES 0.13) and a spike where
the impedance nearly vanishes (4.1 at lambda/L 0.32, 20 kn). At U = 0 |zeta*| is within ~5 % of
e^{-k A/B}, so no equivalent-wave reading of the relative velocity can explain the 0 kn gap. Not the
default (test_equivalent_wave_closes_the_gap_only_at_high_speed).

What the VERES files show about its formulation (test_veres_own_raos_do_not_close_the_gap):
* Inputs agree: VERES's own heave/pitch RAOs (re1) in our formula change our peaks by at most
  6 % (0 kn head: 4.46 instead of 4.50 against VERES 2.48), and VERES's global A33, B33 (re7)
  agree with ours within 1-4 % up to omega = 1.1 rad/s. So the gap is in the formula, not the
  motions; at 0 kn (no speed terms) it grows from 0 % at lambda/L 1.4 to x1.5 at 0.57 and x3 at
  0.44: VERES's relative velocity decays much faster in short waves than e^{-k A/B} (with
  e^{-k T}: still x1.26 at 0.57); no published Smith depth we tried reproduces it.
* VERES's "G&B" is not the vertical-only L&S extension: it is nonzero in beam seas (sigma 0.47
  at 0 kn, 90 deg, where k cos(beta) = 0), larger at 60 deg than in head seas (5.48 vs 2.48 at
  0 kn), and it writes sway drift and yaw drift beside it; that points at L&S's full mean-force
  formulas with the lateral (sway/roll/yaw) relative velocity and a heading factor of their own.
* VERES adds a short-wave plateau (0.127 at 0 kn, 0.52 at 20 kn for lambda/L < 0.1) that the
  radiated-energy formula does not have.
The theory manual (Fathi & Hoff) was not found, so we keep the published formula and do not
tune it; the peak checks below are regression bands around these figures (the ratio ours/VERES
+-0.03, see CASES), so a regression shows up; peak positions are asserted where they agree.
"""
from __future__ import annotations

import numpy as np
import pytest

from seakeep.hull_files import load_reference_hull
from solver.mass import MassProperties
from solver.resistance import added_resistance
from solver.strip import solve_strip

RHO, G = 1025.0, 9.81


def _veres(validation_dir):
    rows = [ln for ln in (validation_dir / "s175" / "veres_added_resistance.csv").read_text().splitlines()
            if ln and not ln.startswith("#")]
    header = rows[0].split(",")
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(header)}


@pytest.fixture(scope="module")
def s175(validation_dir):
    ref = _veres(validation_dir)
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    speeds = np.unique(ref["speed_ms"])
    omegas = np.unique(ref["omega_rads"])
    st = solve_strip(hull, mass, speeds=speeds, headings_deg=[180.0, 150.0], omegas=omegas, rho=RHO, g=G)
    return ref, added_resistance(st, hull, rho=RHO, g=G), speeds, omegas


# (speed index, heading index, our heading, VERES heading, measured peak ratio ours/VERES,
# peak position asserted). The peak ratio is asserted within +-RATIO_BAND of the measured value:
# measured head 1.107 / 1.134 / 1.168 / 1.354 / 1.807, bow 0.982 / 0.969 / 0.934 / 0.831 / 1.321
# (20, 15, 10, 5, 0 kn). These are regression bands around a known code-to-code gap (module
# docstring), not agreement limits: 16-32 panels or a 2D frequency grid ratio of 1.04 move the
# ratios by <= 0.003; the change of the strip solver's pitch moment (longitudinal Froude-Krylov,
# the two tables of the module docstring) moved them by 0.037-0.058 at 10-20 kn (0.003-0.008 at
# 0-5 kn), so +-0.03 catches a change of that size where the motions matter. The former symmetric
# tolerances (rel 0.90 at 0 kn head seas: any peak from 0.25 to 4.7) could not fail.
RATIO_BAND = 0.03
CASES = [
    (4, 0, 180.0, 0.0, 1.107, True), (3, 0, 180.0, 0.0, 1.134, True), (2, 0, 180.0, 0.0, 1.168, True),
    (1, 0, 180.0, 0.0, 1.354, False), (0, 0, 180.0, 0.0, 1.807, False),
    (4, 1, 150.0, 30.0, 0.982, True), (3, 1, 150.0, 30.0, 0.969, True), (2, 1, 150.0, 30.0, 0.934, True),
    (1, 1, 150.0, 30.0, 0.831, True), (0, 1, 150.0, 30.0, 1.321, False),
]


@pytest.mark.parametrize("si,ih,ours,veres,measured_ratio,position", CASES)
def test_gb_peak_position_and_value_against_veres(s175, si, ih, ours, veres, measured_ratio, position):
    ref, ar, speeds, omegas = s175
    sel = (ref["speed_ms"] == speeds[si]) & (ref["heading_veres_deg"] == veres)
    order = np.argsort(ref["omega_rads"][sel])
    v_sig = ref["sigma_aw"][sel][order]
    our = ar.sigma_aw["gerritsma_beukelman"][si, ih]
    iv, io = int(np.argmax(v_sig)), int(np.argmax(our))
    if position:
        assert io == iv, (omegas[io], omegas[iv])
    assert our[io] / v_sig[iv] == pytest.approx(measured_ratio, abs=RATIO_BAND)


def test_gb_curve_shape_matches_veres_at_20_knots(s175):
    # over the whole head-sea curve at 20 kn: correlation of the shapes, not just the peak
    ref, ar, speeds, omegas = s175
    sel = (ref["speed_ms"] == speeds[4]) & (ref["heading_veres_deg"] == 0.0)
    v = ref["sigma_aw"][sel][np.argsort(ref["omega_rads"][sel])]
    ours = ar.sigma_aw["gerritsma_beukelman"][4, 0]
    core = v > 0.2 * v.max()  # the motion-dominated range (VERES adds a short-wave tail we do not)
    assert np.corrcoef(v[core], ours[core])[0, 1] > 0.98


def _veres_raos(validation_dir):
    """Heave and pitch RAOs of input_mssrepo.re1 (format: veres_raw/README.txt), ours' sign convention."""
    lines = (validation_dir / "s175" / "veres_raw" / "input_mssrepo.re1").read_text().splitlines()[6:]
    nv, nh, nf, nd = (int(v) for v in lines[3].split())
    body = iter(lines[4:])
    out = np.zeros((nv, nh, nf, nd), dtype=complex)
    for iv in range(nv):
        next(body)
        for ih in range(nh):
            next(body)
            for iw in range(nf):
                next(body)
                for d in range(nd):
                    _, re, im = next(body).split()
                    out[iv, ih, iw, d] = float(re) + 1j * float(im)
    # VERES x aft, z up: heave as ours, pitch (bow up positive) = - ours (bow down); same e^{i w t} phase
    head_bow = out[:, [0, 3]]  # VERES 0 and 30 deg = our 180 and 150
    return head_bow[..., 2], -head_bow[..., 4]


@pytest.mark.slow
def test_veres_own_raos_do_not_close_the_gap(s175, validation_dir):
    # the decisive experiment: same formula, VERES's motions -> the same peaks as with ours (the inputs
    # agree), still 1.8x VERES at 0 kn head seas (the formula differs; see the module docstring)
    from solver.resistance import _sectional_drafts
    from solver.resistance.geometry import sigma_scale
    from solver.resistance.gerritsma_beukelman import gerritsma_beukelman

    ref, ar, speeds, omegas = s175
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    st = solve_strip(hull, mass, speeds=speeds, headings_deg=[180.0, 150.0], omegas=omegas, rho=RHO, g=G)
    heave, pitch = _veres_raos(validation_dir)
    theirs = gerritsma_beukelman(st.x_rel, st.a33_e, st.b33_e, heave, pitch, st.speed, st.heading_deg, st.omega,
                                 st.omega_e, g=G, section_draft=_sectional_drafts(hull, st.x)) / sigma_scale(RHO, G, 25.4, 175.0)
    ours = ar.sigma_aw["gerritsma_beukelman"]
    np.testing.assert_allclose(theirs.max(axis=-1), ours.max(axis=-1), rtol=0.07)  # measured <= 6 %
    sel = (ref["speed_ms"] == 0.0) & (ref["heading_veres_deg"] == 0.0)
    assert theirs[0, 0].max() / ref["sigma_aw"][sel].max() == pytest.approx(1.80, abs=0.1)  # measured 1.80


def test_equivalent_wave_closes_the_gap_only_at_high_speed(s175, validation_dir):
    # the relative-motion equivalent wave (module docstring): head-sea peaks at 15 and 20 kn within
    # 5 % of VERES (measured +5.1 %, +0.7 %), at 0 and 5 kn farther off than the default (measured
    # x2.04, x1.77 against x1.81, x1.36): figures stated so that a change shows up (+-0.05 / +-0.1)
    ref, ar, speeds, omegas = s175
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    st = solve_strip(hull, mass, speeds=speeds, headings_deg=[180.0], omegas=omegas, rho=RHO, g=G)
    eq = added_resistance(st, hull, rho=RHO, g=G, methods=["gerritsma_beukelman"],
                          gb_relative_velocity="equivalent_wave").sigma_aw["gerritsma_beukelman"][:, 0]
    veres_peak = np.array([ref["sigma_aw"][(ref["speed_ms"] == s) & (ref["heading_veres_deg"] == 0.0)].max()
                           for s in speeds])
    ratio = eq.max(axis=-1) / veres_peak
    default = ar.sigma_aw["gerritsma_beukelman"][:, 0].max(axis=-1) / veres_peak
    np.testing.assert_allclose(ratio[3:], 1.0, atol=0.06)
    assert ratio[0] == pytest.approx(2.04, abs=0.1) and ratio[1] == pytest.approx(1.77, abs=0.1)
    assert np.all(ratio[:2] > default[:2])


# README table, the other methods' peaks (sigma_aw), [speed 20..0 kn][head 180, bow 150]: a
# regression band of 3 % on these figures of the model (not reference data)
OTHER_PEAKS = {
    # with the interaction force of issue 15 (before: 12.74 12.70 / 10.57 10.89 / 8.39 8.93 / 6.34 6.90 / 5.31 5.49)
    "salvesen": [[10.31, 10.09], [7.52, 7.68], [4.96, 5.31], [3.78, 3.29], [4.50, 4.18]],
    "boese": [[13.72, 12.40], [11.73, 11.26], [8.42, 8.46], [4.00, 4.91], [1.22, 1.48]],
    "combined": [[12.12, 11.36], [9.00, 8.77], [5.54, 5.78], [2.87, 3.10], [2.48, 2.12]],
}


@pytest.mark.parametrize("method", sorted(OTHER_PEAKS))
def test_other_methods_peaks_are_the_readme_table(s175, method):
    _, ar, _, _ = s175
    peaks = ar.sigma_aw[method].max(axis=-1)  # (speed 0..20 kn, heading)
    np.testing.assert_allclose(peaks[::-1], OTHER_PEAKS[method], rtol=0.03)


#: head-sea peak error against VERES (computed by VERES's G&B, not measured), per method and speed
#: 0, 5, 10, 15, 20 kn, as measured (issue 15); asserted within +-0.03. Salvesen with the interaction
#: force is nearest at 10-20 kn, combined at 0-5 kn
VERES_HEAD_PEAK_ERROR = {
    "gerritsma_beukelman": (0.811, 0.357, 0.170, 0.135, 0.108),
    "salvesen": (0.814, 0.422, -0.019, -0.092, -0.084),
    "boese": (-0.508, 0.505, 0.666, 0.417, 0.219),
    "combined": (-0.001, 0.078, 0.096, 0.087, 0.076),
}


@pytest.mark.parametrize("method", sorted(VERES_HEAD_PEAK_ERROR))
def test_head_sea_peak_error_against_veres_is_the_recorded_one(s175, method):
    ref, ar, speeds, _ = s175
    for si, u in enumerate(speeds):
        sel = (ref["speed_ms"] == u) & (ref["heading_veres_deg"] == 0.0)
        err = ar.sigma_aw[method][si, 0].max() / ref["sigma_aw"][sel].max() - 1.0
        assert err == pytest.approx(VERES_HEAD_PEAK_ERROR[method][si], abs=0.03), (u, err)


def test_every_method_vanishes_in_long_waves_on_the_s175(validation_dir):
    # issue 15: the S175 at 0 and 20 kn, head and bow seas, lambda/L 3-20 (solver.resistance.salvesen
    # before the interaction force: 1.49 at 3, 0.19 at 10). Bound |sigma| <= 0.2 (3 / (lambda/L))^3,
    # the k^3 rate of tests/unit/test_resistance_long_waves.py (measured largest: Boese 0.168 at
    # lambda/L 3, 0.166 at 0 kn bow seas: the roll resonance, T_roll 16.7 s ~ lambda/L 2.5 with GM 1 m,
    # moves its waterline; 0.006 at lambda/L 4); Salvesen's total below 5 % of its O(k^2) diffraction
    # part R_7 from lambda/L 6 on
    from solver.resistance import METHODS

    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    ratios = np.array([3.0, 4.0, 6.0, 10.0, 20.0])
    st = solve_strip(hull, mass, speeds=[0.0, 10.289], headings_deg=[180.0, 150.0],
                     omegas=np.sqrt(2 * np.pi * G / (ratios * hull.lpp)), rho=RHO, g=G)
    ar = added_resistance(st, hull, rho=RHO, g=G)
    bound = 0.2 * (3.0 / ratios) ** 3
    for name in METHODS:
        sig = np.abs(np.where(ar.valid[name], ar.sigma_aw[name], 0.0))
        assert np.all(sig <= bound), (name, np.round(sig, 4))
    far = ratios >= 6.0
    r7 = ar.parts["salvesen"]["diffraction_r7"][..., far]
    assert np.all(np.abs(ar.methods["salvesen"][..., far]) <= 0.05 * np.abs(r7))


#: lambda/L of the peak, S175 at Fn 0.15 / 0.25, head 180 / bow 150 / quartering 30 deg, per valid method as
#: measured (issue 15; lambda/L step 0.05), beside the seed study (AQWA against Fujii's tank tests, quoted in
#: issue 15): 1.0 / 1.1, 0.9 / 1.0, 0.7 / 0.7 (quartering much smaller than head seas). G&B and Salvesen are
#: not valid at 30 deg with speed (solver.resistance.validity). Asserted within +-0.05 (one grid step).
SEED_PEAKS = {180.0: (1.0, 1.1), 150.0: (0.9, 1.0), 30.0: (0.7, 0.7)}
PEAK_POSITIONS = {
    "gerritsma_beukelman": {180.0: (0.90, 1.10), 150.0: (0.85, 1.00)},
    "salvesen": {180.0: (0.90, 1.10), 150.0: (0.85, 1.00)},
    "boese": {180.0: (0.95, 1.15), 150.0: (0.90, 1.10), 30.0: (0.75, 0.80)},
    "snnm": {180.0: (1.00, 1.15), 150.0: (0.90, 1.00), 30.0: (0.85, 1.00)},
    "combined": {180.0: (0.95, 1.10), 150.0: (0.85, 1.00), 30.0: (0.90, 1.00)},
}


@pytest.fixture(scope="module")
def s175_headings(validation_dir):
    hull, p = load_reference_hull("s175", validation_dir)
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    ratios = np.round(np.arange(0.3, 2.01, 0.05), 3)
    speeds = np.array([0.15, 0.25]) * np.sqrt(G * hull.lpp)
    st = solve_strip(hull, mass, speeds=speeds, headings_deg=list(SEED_PEAKS),
                     omegas=np.sqrt(2 * np.pi * G / (ratios * hull.lpp)), rho=RHO, g=G)
    return ratios, added_resistance(st, hull, rho=RHO, g=G)


@pytest.mark.parametrize("method", sorted(PEAK_POSITIONS))
def test_peak_positions_by_heading_beside_the_seed_study(s175_headings, method):
    ratios, ar = s175_headings
    for ih, heading in enumerate(SEED_PEAKS):
        valid = ar.valid[method][:, ih]
        if heading not in PEAK_POSITIONS[method]:
            assert not valid.any()
            continue
        for si in range(2):
            peak = ratios[np.argmax(ar.sigma_aw[method][si, ih])]
            assert peak == pytest.approx(PEAK_POSITIONS[method][heading][si], abs=0.051), (heading, si)


def test_quartering_peaks_are_much_smaller_than_head_seas(s175_headings):
    # the seed study's finding; measured combined 30/180 deg peak ratio 0.24 (Fn 0.15), 0.26 (0.25)
    _, ar = s175_headings
    for name in ("combined", "snnm", "boese"):
        head, quartering = ar.sigma_aw[name][:, 0].max(axis=-1), ar.sigma_aw[name][:, 2].max(axis=-1)
        assert np.all(quartering < 0.4 * head), (name, quartering / head)
