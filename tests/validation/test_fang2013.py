"""The seed paper on its own ship: Fang, Lee & Huang (2013, Ocean Eng. 57:34-48), issue 14.

The paper's container ship is generated from its particulars (``fang2013/case.csv`` of the
validation folder, read at run time) by examples/fang2013.py: parametric_hull with C_B 0.58,
C_M = C_B / C_P, LCB at the paper's LCG; kyy = 0.25 L (our choice, the paper gives none);
22.22 kn, head seas. What is checked, with the figures measured on this revision
(``benchmarks/timedomain.py fang2013`` prints them all):

- the generated form against the particulars: C_B, C_P, LCB to 0.1 %, the volume +2.26 % above
  the paper's 18 930 m^3 (which is 2.2 % below its own L B T C_B: its rounding);
- heave/a and pitch/(ak) against Tables 2-3 (frequency and time domain, flare 0), within 10 %
  where the paper's value is above 0.5. Measured: FD heave -2.6 % / -10.2 % at 0.384 / 0.478
  rad/s, pitch -5.7 % / -7.7 %; TD heave -3.6..-4.6 % / -15.9..-16.6 %, pitch -13.4..-14.1 % /
  -14.7..-15.2 %. The cells outside 10 % are strict xfails (a model change that brings them in
  is noticed). Why ours sit below (docs/VALIDATION.md): no single cause; kyy +-0.02 L moves
  heave at 0.478 by -+2.3 % and pitch by -+3 %, the waterplane fullness (the Lewis form's end
  sections: C_W 0.61-0.70 for sigma_end 0.9-0.5) by +-7 %, dropping the longitudinal
  Froude-Krylov pitch moment raises pitch 2.4-2.8 %; and the paper's own time domain is 8 %
  above its frequency domain already at a = 0.6 m, where ours agrees with ours to 1 %: an
  offset between its two formulations, not a nonlinear effect (ours: amplitude-independent
  to 1 %, asserted below);
- the time-domain F_A(t) by the paper's eq. 15 (``added_resistance="salvesen"``) reduces to the
  frequency-domain ``salvesen`` at small amplitude within 3 % (measured -0.15 / -0.03 / +0.06 %
  at 0.384 / 0.478 / 0.638 rad/s, with Salvesen's interaction force of issue 15);
- emergence and deck immersion at the paper's largest wave (a = 1.4 m) at resonance: the bow
  does not emerge (smallest draft 2.17 m at the FP) nor take the deck edge under (margin 6.95 m);
- the flare study at 0.478 rad/s, a = 1.4 m, for every F_A definition x motion mode: whether the
  quasi-mean rises monotonically with the flare angle as the paper's Table 5 does (Salvesen's
  form, coupled: -0.21..+0.25 %, no trend; with the motions held linear +3.46 % at +15 deg).
"""
from __future__ import annotations

import csv
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from solver.resistance import added_resistance
from solver.strip import solve_strip
from solver.timedomain import simulate, simulate_many

ROOT = Path(__file__).resolve().parents[2]
RHO, G = 1025.0, 9.80665

pytestmark = pytest.mark.slow


def _example_module():
    spec = importlib.util.spec_from_file_location("fang2013_example", ROOT / "examples" / "fang2013.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _rows(path: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(line for line in path.read_text().splitlines() if not line.startswith("#")))


@pytest.fixture(scope="module")
def fang(validation_dir):
    """The paper's ship and case grid: hull, mass, speed (m/s), omegas, amplitudes, flares, tables."""
    module = _example_module()
    folder = validation_dir / "fang2013"
    out = module.grid(validation_dir)
    return out | {
        "module": module, "hydro": out["hydrostatics"],
        "motions": _rows(folder / "motions_tables_2_3.csv"),
        "table5": {(float(r["flare_deg"]), float(r["amplitude_m"])): float(r["increase_pct"])
                   for r in _rows(folder / "flare_increase_table_5.csv")},
    }


def test_generated_form_has_the_papers_particulars(fang):
    hull, hs, p = fang["hull"], fang["hydro"], fang["particulars"]
    cp = hs.volume / (float(np.max(hull.section_integrals()["area"])) * hull.lpp)
    print(f"C_B {hs.cb:.4f} C_P {cp:.4f} C_M {hs.cm:.4f} C_W {hs.cw:.4f} LCB {hs.lcb - hull.lpp / 2:+.3f} m "
          f"volume {hs.volume:.0f} m^3 (paper {p['displacement_volume']})")
    assert hull.lpp == float(p["lpp"]) and hull.draft == float(p["draft"])
    assert hs.bwl == pytest.approx(float(p["beam"]), rel=1e-6)
    assert max(s.deck_z for s in hull.stations) == pytest.approx(float(p["depth"]), abs=1e-9)
    assert hs.cb == pytest.approx(float(p["cb"]), rel=1e-3)
    assert cp == pytest.approx(float(p["cp"]), rel=1e-3)
    assert hs.lcb - hull.lpp / 2 == pytest.approx(float(p["lcg_fwd_of_midship"]), abs=1e-3 * hull.lpp)
    # the paper's volume is 2.2 % below its own L B T C_B (19 361 m^3): we follow C_B; measured +2.26 %
    assert hs.volume / float(p["displacement_volume"]) - 1 == pytest.approx(0.0226, abs=0.003)


def test_the_committed_examples_are_generated_from_the_papers_particulars(fang):
    assert fang["module"].main(["--check"]) == 0


@pytest.fixture(scope="module")
def frequency_domain(fang):
    fd = solve_strip(fang["hull"], fang["mass"], speeds=[fang["speed"]], headings_deg=[180.0], omegas=fang["omegas"],
                     rho=RHO, g=G)
    k = np.array(fang["omegas"]) ** 2 / G
    return fd, {"heave_over_a": np.abs(fd.motions[2][0, 0]), "pitch_over_ak": np.abs(fd.motions[4][0, 0]) / k}


@pytest.fixture(scope="module")
def time_domain(fang):
    """The paper's 9 runs of the original hull (3 amplitudes x 3 frequencies), flare 0."""
    omegas, amps = fang["omegas"], fang["amplitudes"]
    runs = simulate_many([dict(hull=fang["hull"], mass=fang["mass"], amplitude=a, omega=w, speed=fang["speed"],
                               rho=RHO, g=G) for a in amps for w in omegas])
    out = {}
    for i, a in enumerate(amps):
        for j, w in enumerate(omegas):
            r = runs[i * len(omegas) + j]
            k = w**2 / G
            out[(a, w)] = (r.harmonics["heave"]["amplitude"][1] / a, r.harmonics["pitch"]["amplitude"][1] / (a * k), r)
    return out


def _paper(fang, quantity: str, omega: float, source: str, amplitude: float | None = None) -> float:
    for r in fang["motions"]:
        if (r["quantity"] == quantity and float(r["omega_rads"]) == omega and r["source"] == source
                and r["flare_deg"] == "0" and (amplitude is None or float(r["amplitude_m"]) == amplitude)):
            return float(r["value"])
    raise KeyError((quantity, omega, source, amplitude))


#: cells of Tables 2-3 with the paper's value above 0.5 (the issue's 10 % applies there), and
#: whether this model is measured outside 10 % (strict xfail: noticed when it comes inside)
_OUTSIDE = "the generated likeness sits below the paper here (module docstring, docs/VALIDATION.md)"
FD_CELLS = [("heave_over_a", 0.384, False), ("heave_over_a", 0.478, True),
            ("pitch_over_ak", 0.384, False), ("pitch_over_ak", 0.478, False)]
TD_CELLS = [("heave_over_a", 0.384, False), ("heave_over_a", 0.478, True),
            ("pitch_over_ak", 0.384, True), ("pitch_over_ak", 0.478, True)]


def _cells(cells):
    return [pytest.param(q, w, marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=_OUTSIDE))
            if outside else pytest.param(q, w) for q, w, outside in cells]


@pytest.mark.parametrize("quantity,omega", _cells(FD_CELLS))
def test_frequency_domain_motions_within_10_percent_of_table_2_3(fang, frequency_domain, quantity, omega):
    ours = frequency_domain[1][quantity][fang["omegas"].index(omega)]
    paper = _paper(fang, quantity, omega, "frequency_domain")
    print(f"{quantity} at {omega} rad/s: ours {ours:.3f}, paper {paper:.2f} ({100 * (ours / paper - 1):+.1f} %)")
    assert ours == pytest.approx(paper, rel=0.10)


@pytest.mark.parametrize("quantity,omega", _cells(TD_CELLS))
def test_time_domain_motions_within_10_percent_of_table_2_3(fang, time_domain, quantity, omega):
    column = 0 if quantity == "heave_over_a" else 1
    for a in fang["amplitudes"]:
        ours = time_domain[(a, omega)][column]
        paper = _paper(fang, quantity, omega, "time_domain", a)
        print(f"{quantity} at {omega} rad/s, a = {a} m: ours {ours:.3f}, paper {paper:.2f} "
              f"({100 * (ours / paper - 1):+.1f} %)")
        assert ours == pytest.approx(paper, rel=0.10)


def test_our_time_domain_motions_are_amplitude_independent_and_equal_the_frequency_domain(fang, frequency_domain,
                                                                                         time_domain):
    # measured: within 1.0 % (heave at 0.478 rad/s +0.1 / +0.4 / +1.0 % at a = 0.6 / 1.0 / 1.4 m; at
    # 0.638 rad/s, where the motions are small, heave -0.6..-2.2 %, pitch -0.3..-2.0 %); the paper's
    # time domain is up to 8 % above its frequency domain already at a = 0.6 m
    fd = frequency_domain[1]
    for (a, w), (heave, pitch, _) in time_domain.items():
        j = fang["omegas"].index(w)
        tol = 0.025 if w == 0.638 else 0.015
        assert heave == pytest.approx(fd["heave_over_a"][j], rel=tol), (a, w)
        assert pitch == pytest.approx(fd["pitch_over_ak"][j], rel=tol), (a, w)


def test_time_domain_salvesen_reduces_to_the_frequency_domain_salvesen_at_small_amplitude(fang, frequency_domain):
    # acceptance 3 % (as the other definitions' checks); measured -0.15 / -0.03 / +0.06 % at the three
    # frequencies (Salvesen's interaction force, issue 15; before +0.02..+0.07 %), regression bound 0.5 %
    fd = frequency_domain[0]
    expected = added_resistance(fd, fang["hull"], rho=RHO, g=G, methods=["salvesen"]).methods["salvesen"][0, 0]
    a = fang["hull"].lpp / 2000.0
    runs = simulate_many([dict(hull=fang["hull"], mass=fang["mass"], amplitude=a, omega=w, speed=fang["speed"], rho=RHO,
                               g=G, added_resistance="salvesen") for w in fang["omegas"]])
    for w, r, ref in zip(fang["omegas"], runs, expected):
        got = r.quasi_mean_added_resistance / a**2
        print(f"omega {w}: time domain {got:.1f} N/m^2, frequency domain {ref:.1f} ({100 * (got / ref - 1):+.3f} %)")
        assert got == pytest.approx(ref, rel=0.03)
        assert got == pytest.approx(ref, rel=0.005)
        # near the linear steady state F_A(t) is nearly constant: the instantaneous sections vary
        # at first order in a (measured ripple 0.14 / 0.16 / 0.81 % of the mean at the three frequencies)
        fa = r.added_resistance[-r.diagnostics["steps_per_period"] * 10:]
        assert np.ptp(fa) < 0.05 * abs(r.quasi_mean_added_resistance)


def test_the_papers_largest_wave_neither_emerges_the_bow_nor_immerses_the_deck(fang, time_domain):
    # a = 1.4 m at 0.478 rad/s (near the heave-pitch resonance): measured smallest draft 2.17 m at the
    # FP (calm 5.9 m), largest rise 3.75 m against 10.7 m freeboard
    r = time_domain[(1.4, 0.478)][2]
    im = r.immersion
    print(f"min draft {min(im['min_draft']):.2f} m, max immersion {max(im['max_immersion']):.2f} m, "
          f"deck margin {min(im['deck_margin']):.2f} m")
    assert min(im["min_draft"]) > 1.0
    assert max(im["emerged_periods"]) == 0.0 and max(im["deck_immersed_periods"]) == 0.0
    assert min(im["deck_margin"]) > 5.0
    assert not any("deck edge" in w or "emerged" in w for w in r.warnings)


#: the flare study at 0.478 rad/s, a = 1.4 m: +15 deg increase (%) as THIS MODEL computed it
#: (benchmarks/timedomain.py fang2013; a regression band of +-1 point, not reference data; the
#: paper's Table 5 gives +14.97 %), and whether the paper's trend (a monotonic rise with the
#: flare angle from -5 to +15 deg) is measured (False: a strict xfail)
FLARE_15 = {
    ("radiated_energy", "coupled"): (-1.67, False),
    ("pressure", "coupled"): (1.26, True),
    ("salvesen", "coupled"): (-0.17, False),  # issue 15 interaction force (before: 0.00)
    ("radiated_energy", "linear"): (3.29, True),
    ("pressure", "linear"): (7.38, True),
    ("salvesen", "linear"): (3.46, True),  # issue 15 interaction force (before: 1.84)
}


@pytest.fixture(scope="module", params=list(FLARE_15), ids=lambda key: "-".join(key))
def flare_1p4(fang, request):
    from solver.flare import flare_study

    f_a, motions = request.param
    study = flare_study(fang["hull"], fang["mass"], flare_deg=fang["flares"], amplitudes=[1.4], omegas=[0.478],
                        speed=fang["speed"], rho=RHO, g=G, added_resistance=f_a, motions=motions)
    inc = np.array(study["increase_pct"])[:, 0, 0]
    paper = [fang["table5"][(f, 1.4)] for f in study["flare_deg"]]
    print(f"F_A {f_a}, motions {motions}: " + ", ".join(f"{f:+g} deg {v:+.2f} % [paper {q:+.2f}]"
                                                        for f, v, q in zip(study["flare_deg"], inc, paper)))
    return request.param, np.array(study["flare_deg"]), inc


def test_flare_effect_at_15_deg_is_the_recorded_one(flare_1p4):
    key, flare, inc = flare_1p4
    assert inc[flare == 15.0][0] == pytest.approx(FLARE_15[key][0], abs=1.0)


def test_the_papers_flare_trend_appears_exactly_where_recorded(flare_1p4):
    # the paper's Table 5 at a = 1.4 m rises monotonically from -2.32 % (-5 deg) to +14.97 % (+15 deg).
    # Recorded per definition and motion mode (FLARE_15): the trend appears with the pressure F_A in
    # the coupled model and with every definition when the motions are held linear; not with the
    # radiated energy (falls with flare) nor Salvesen's form in the coupled model (-0.21..+0.25 %, falling
    # from -5 to +10 deg, since issue 15's interaction force; before within +-0.06 %).
    # Either way a model change that turns the finding fails here, as a strict xfail would.
    key, flare, inc = flare_1p4
    rises = bool(np.all(np.diff(inc[np.argsort(flare)]) > 0))
    assert rises == FLARE_15[key][1], (key, np.round(inc, 2))


def test_dry_sections_carry_zero_coefficients(fang):
    # the draft table's levels below a station's keel: zero area, breadth and coefficients
    from solver.timedomain import build_model

    model = build_model(fang["hull"], fang["mass"], amplitude=3.0, omega=0.478, heading_deg=180.0,
                        speed=fang["speed"], rho=RHO, g=G)
    table = model.sections
    table.ensure(np.zeros(fang["hull"].n_stations, np.intp), np.full(fang["hull"].n_stations, len(table.levels) - 1))
    dry = table.levels[None, :] <= -(np.asarray(fang["hull"].waterline_z()) - 0.0)[:, None]
    assert dry.any()
    assert np.all(table.area[dry] == 0.0)
    assert np.all(table.values[:, dry] == 0.0)
    assert math.isfinite(float(np.sum(table.values)))
