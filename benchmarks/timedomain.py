"""Benchmark of the nonlinear heave-pitch time domain and the bow-flare study.

S175 container ship (shared/validation offsets, sides continued to the 15.4 m deck with their
top slope), head waves, Fn 0.25, lambda/L = 1.1 (the peak of the added resistance):

1. one 100-encounter-period run at a = 2 m: wall time of the draft table (2D sections on the
   waterline grid) and of the RK4 time stepping (40 steps per period), separately;
2. the flare study of Fang, Lee & Huang (2013): flare changes -5, 3, 5, 7, 10, 15 deg and the
   original hull at a = 1, 2, 3 m: total wall time and the table of the increase of the
   total quasi-mean added resistance (%);
3. the same at a = 2 m over lambda/L = 0.9, 1.1, 1.3, 1.6 (the sign of the flare effect
   depends on the wave length);
4. the flare's direct effect: the study of 2. with ``motions="linear"`` (heave and pitch of the
   calm-water equations, F_A(t) on the instantaneous wetted hull), so that the flare changes
   the resistance but not the motions.

5. (``fang2013``) the seed paper's own ship (examples/fang2013.py: generated from its
   particulars), 22.22 kn, head seas: its form against the particulars; frequency- and
   time-domain heave/a and pitch/(ak) against its Tables 2-3; the flare study at 0.478 rad/s
   (a = 0.6, 1.0, 1.4 m; flares -5 ... 15 deg) with each F_A(t) definition x each motion mode
   beside its Table 5; the paper's full grid (3 frequencies x 3 amplitudes x 7 hulls = 63 runs)
   on one core, with the wall time per run.

Run: ``OPENBLAS_NUM_THREADS=1 taskset -c 0 .venv/bin/python benchmarks/timedomain.py [pressure|salvesen|fang2013]``
(``pressure``, ``salvesen``: F_A(t) by that definition, ``added_resistance=...``; default the
radiated energy; ``fang2013``: section 5 only; ``fanout [N]``: the 63-run grid as the flare_study
job's chunks on 1 then N worker processes, without ``taskset``)
(SEAKEEP_VALIDATION_DIR if the reference data are not in ../shared/validation): the issue's
target (one run < 2 s) is for ONE core. Prints wall and CPU time per phase with the machine
load and the cores/threads the process may use (CPU time is the figure other load inflates
least); never pass/fail.
"""
from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from seakeep.hull_files import load_reference_hull
from solver.flare import DEFAULT_FLARE_DEG, flare_study, flare_variant
from solver.mass import MassProperties
from solver.timedomain import build_model, simulate

G = 9.80665
RHO = 1025.0
ROOT = Path(__file__).resolve().parents[1]


def _validation_dir() -> Path:
    env = os.environ.get("SEAKEEP_VALIDATION_DIR")
    return Path(env) if env else ROOT.parent / "shared" / "validation"


class Phase:
    """Wall and CPU time of a block (time.perf_counter, time.process_time)."""

    def __enter__(self) -> "Phase":
        self.w0, self.c0 = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc) -> None:
        self.wall, self.cpu = time.perf_counter() - self.w0, time.process_time() - self.c0

    def __str__(self) -> str:
        return f"{self.wall:.2f} s wall ({self.cpu:.2f} s CPU)"


def _print_amplitude_table(study: dict, amps: list[float]) -> None:
    """Increase (%) per flare angle and amplitude of a one-frequency flare study."""
    print("  flare (deg) | " + " | ".join(f"a = {v:g} m" for v in amps))
    orig = np.array(study["original"]["sigma_quasi_mean"])[:, 0]
    print("  original    | " + " | ".join(f"sigma {s:.3f}" for s in orig))
    for f, inc in zip(study["flare_deg"], study["increase_pct"]):
        print(f"  {f:+5.1f}       | " + " | ".join(f"{v[0]:+7.2f}" for v in inc))


def main(added_resistance: str = "radiated_energy") -> None:
    threads = {k: os.environ.get(k, "unset") for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    print(f"load average {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores; this process may use "
          f"cores {sorted(os.sched_getaffinity(0))}; {threads}")
    hull, p = load_reference_hull("s175", _validation_dir())
    mass = MassProperties(p["mass"], p["lcg"], p["vcg"], p["kxx"], p["kyy"], p["kzz"])
    hull = flare_variant(hull, 0.0, deck_z=15.4)
    speed = 0.25 * math.sqrt(G * hull.lpp)
    omega = math.sqrt(2 * math.pi * G / (1.1 * hull.lpp))
    a = 2.0

    opts = {"added_resistance": added_resistance}
    print(f"F_A(t): {added_resistance}")
    with Phase() as table:
        model = build_model(hull, mass, amplitude=a, omega=omega, heading_deg=180.0, speed=speed, rho=RHO, g=G)
    solved = model.sections.solved
    n_solved = int(np.sum(np.maximum(solved[:, 1] - solved[:, 0] + 1, 0)))
    with Phase() as stepping:
        res = simulate(hull, mass, amplitude=a, omega=omega, heading_deg=180.0, speed=speed, rho=RHO, g=G, model=model, **opts)
    solved = model.sections.solved
    n_after = int(np.sum(np.maximum(solved[:, 1] - solved[:, 0] + 1, 0)))
    print(f"S175, Fn 0.25, lambda/L 1.1, a = {a} m, {hull.n_stations} strips, "
          f"{len(model.sections.levels)} table levels ({n_solved} of {model.sections.area.size} station levels "
          f"solved up front, {n_after} after the run), {res.diagnostics['steps']} steps "
          f"({res.diagnostics['steps_per_period']} per encounter period)")
    print(f"  draft table: {table}   time stepping (100 periods): {stepping}   "
          f"total {table.wall + stepping.wall:.2f} s wall ({table.cpu + stepping.cpu:.2f} s CPU)")
    print(f"  heave/a {res.harmonics['heave']['amplitude'][1] / a:.4f}  pitch/a {res.harmonics['pitch']['amplitude'][1] / a:.5f} rad/m  "
          f"sigma_quasi_mean {res.sigma_quasi_mean:.3f}  (linear: sigma {res.linear['raw_per_zeta2'] / (RHO * G * 25.4**2 / 175.0):.3f})")

    amps = [1.0, 2.0, 3.0]
    n_runs = (len(DEFAULT_FLARE_DEG) + 1) * len(amps)
    marks = []

    def note(fraction: float, message: str) -> None:  # the draft tables come first (progress < 0.3)
        if not marks and fraction >= 0.3:
            marks.append((time.perf_counter(), time.process_time()))

    with Phase() as flare:
        study = flare_study(hull, mass, flare_deg=DEFAULT_FLARE_DEG, amplitudes=amps, omegas=[omega], speed=speed,
                            rho=RHO, g=G, progress=note, **opts)
    w_tab, c_tab = (marks[0][0] - flare.w0, marks[0][1] - flare.c0) if marks else (float("nan"),) * 2
    print(f"flare study: {n_runs} runs in {flare} ({flare.wall / n_runs:.2f} s wall per run): draft tables "
          f"{w_tab:.2f} s wall ({c_tab:.2f} s CPU), time stepping {flare.wall - w_tab:.2f} s wall "
          f"({flare.cpu - c_tab:.2f} s CPU)")
    print("  increase of total quasi-mean added resistance (%) against the original hull")
    _print_amplitude_table(study, amps)

    lams = [0.9, 1.1, 1.3, 1.6]
    omegas = [math.sqrt(2 * math.pi * G / (lam * hull.lpp)) for lam in lams]
    with Phase() as swp:
        sweep = flare_study(hull, mass, flare_deg=DEFAULT_FLARE_DEG, amplitudes=[a], omegas=omegas, speed=speed,
                            rho=RHO, g=G, **opts)
    print(f"flare study over lambda/L at a = {a:g} m ({swp}): increase (%)")
    print("  flare (deg) | " + " | ".join(f"L/L {v:g}" for v in lams))
    orig = np.array(sweep["original"]["sigma_quasi_mean"])[0]
    print("  original    | " + " | ".join(f"s {v:6.3f}" for v in orig))
    for f, inc in zip(sweep["flare_deg"], sweep["increase_pct"]):
        print(f"  {f:+5.1f}       | " + " | ".join(f"{v:+7.2f}" for v in inc[0]))

    with Phase() as direct:
        held = flare_study(hull, mass, flare_deg=DEFAULT_FLARE_DEG, amplitudes=amps, omegas=[omega], speed=speed,
                           rho=RHO, g=G, motions="linear", **opts)
    print(f"flare study with the motions held linear (motions='linear', {n_runs} runs in {direct}): increase (%)")
    _print_amplitude_table(held, amps)


def _sensitivity(fang, case: dict) -> None:
    """Why the likeness sits below the paper: heave/a and pitch/(ak) of the linear strip model at
    the paper's frequencies with one thing changed at a time (measured, not fitted)."""
    from solver.generators import parametric_hull
    from solver.hydrostatics import hydrostatics
    from solver.timedomain import build_model
    from solver.timedomain_forces import LINEAR_TERMS, linear_response

    p, base_mass = case["particulars"], case["mass"]
    lpp, beam, depth, draft = (float(p[k]) for k in ("lpp", "beam", "depth", "draft"))
    cb, cp = float(p["cb"]), float(p["cp"])
    lcb = 0.5 * lpp + float(p["lcg_fwd_of_midship"])

    def row(label: str, hull=None, kyy: float | None = None, without: tuple[str, ...] = ()) -> None:
        hull = hull or case["hull"]
        hs = hydrostatics(hull, vcg=base_mass.vcg, rho=RHO, g=G)
        k_yy = base_mass.kyy if kyy is None else kyy * lpp
        mass = MassProperties(RHO * hs.volume, hs.lcb, base_mass.vcg, base_mass.kxx, k_yy, k_yy)
        out = []
        for w in case["omegas"]:
            model = build_model(hull, mass, amplitude=0.01, omega=w, heading_deg=180.0, speed=case["speed"], rho=RHO,
                                g=G, solve_reach=False)
            lin = linear_response(model, without=without)
            out.append(f"{abs(lin.heave):.3f} / {abs(lin.pitch) / (w**2 / G):.3f}")
        print(f"  {label:50s} C_W {hs.cw:.3f} | " + " | ".join(out))

    print("sensitivity (linear strip model = our frequency domain; heave/a / pitch/(ak) at "
          + ", ".join(f"{w} rad/s" for w in case["omegas"]) + "); paper FD 0.97/1.12, 1.02/1.09, 0.19/0.26")
    row("as generated (kyy 0.25 L)")
    for kyy in (0.22, 0.24, 0.26, 0.28):
        row(f"kyy {kyy} L", kyy=kyy)
    row("C_B for the paper's volume (0.567)",
        hull=parametric_hull(lpp, beam, draft, cb=cb * float(p["displacement_volume"]) / case["hydrostatics"].volume,
                             cm=cb / cp, lcb=lcb, depth=depth))
    for se in (0.5, 0.6, 0.75, 0.9):
        row(f"end-section area coefficient {se} (0.65)",
            hull=parametric_hull(lpp, beam, draft, cb=cb, cm=cb / cp, lcb=lcb, depth=depth, sigma_end=se))
    for term in LINEAR_TERMS:
        row(f"without {term}", without=(term,))
    # a second likeness from a real container form: the S175 (ITTC; C_B 0.570, C_M 0.966 as the
    # paper's C_B / C_P) scaled affinely to the paper's L, B, T, which keeps its coefficients and
    # its LCB fraction (1.5 % L aft of midship, where the paper's LCG is 0.2 % L forward)
    from seakeep.hull_files import load_reference_hull
    from solver.hull import Station, build_hull

    s175, _ = load_reference_hull("s175", _validation_dir())
    scale = (lpp / s175.lpp, beam / hydrostatics(s175, vcg=0.0, rho=RHO, g=G).bwl, draft / s175.draft)
    scaled = build_hull("s175-scaled", lpp, draft, 0.0, [
        Station(s.x * scale[0], np.asarray(s.y) * scale[1], np.asarray(s.z) * scale[2]) for s in s175.stations])
    hs = hydrostatics(scaled, vcg=0.0, rho=RHO, g=G)
    row(f"S175 scaled to L, B, T (C_B {hs.cb:.3f}, LCB {hs.lcb - lpp / 2:+.2f} m)", hull=scaled)


def _fang2013() -> None:
    """Section 5 (module docstring): the seed paper's ship against its tables."""
    import csv
    import importlib.util

    from solver.strip import solve_strip
    from solver.timedomain import ADDED_RESISTANCE, simulate_many

    spec = importlib.util.spec_from_file_location("fang2013", ROOT / "examples" / "fang2013.py")
    fang = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fang)
    folder = _validation_dir()
    case = fang.grid(folder)
    p, hull, hs, mass = case["particulars"], case["hull"], case["hydrostatics"], case["mass"]
    sec = hull.section_integrals()
    cp = hs.volume / (float(np.max(sec["area"])) * hull.lpp)
    print(f"Fang et al. (2013) ship, generated (parametric_hull): C_B {hs.cb:.4f} (paper {p['cb']}), C_P {cp:.4f} "
          f"(paper {p['cp']}), C_M {hs.cm:.4f}, C_W {hs.cw:.4f}, LCB {hs.lcb - hull.lpp / 2:+.3f} m from midship "
          f"(paper LCG {float(p['lcg_fwd_of_midship']):+.2f}), volume {hs.volume:.0f} m^3 (paper "
          f"{float(p['displacement_volume']):.0f}: {100 * (hs.volume / float(p['displacement_volume']) - 1):+.2f} %), "
          f"kyy {mass.kyy / hull.lpp:.2f} L")
    speed, omegas, amps, flares = case["speed"], case["omegas"], case["amplitudes"], case["flares"]
    k = np.array(omegas) ** 2 / G
    rows = list(csv.DictReader(line for line in (folder / "fang2013" / "motions_tables_2_3.csv").read_text()
                               .splitlines() if not line.startswith("#")))
    with Phase() as fd_t:
        fd = solve_strip(hull, mass, speeds=[speed], headings_deg=[180.0], omegas=omegas, rho=RHO, g=G)
    fd_vals = {"heave_over_a": np.abs(fd.motions[2][0, 0]), "pitch_over_ak": np.abs(fd.motions[4][0, 0]) / k}
    cases = [dict(hull=hull, mass=mass, amplitude=a, omega=w, speed=speed, rho=RHO, g=G)
             for a in amps for w in omegas]
    with Phase() as td_t:
        td = simulate_many(cases)
    td_vals = {"heave_over_a": np.array([r.harmonics["heave"]["amplitude"][1] / r.amplitude for r in td]),
               "pitch_over_ak": np.array([r.harmonics["pitch"]["amplitude"][1] / r.amplitude for r in td])
               / np.tile(k, len(amps))}
    print(f"  frequency domain {fd_t}; time domain, 9 runs, {td_t}")
    print("  quantity      omega  | paper FD | ours FD (diff)  | a (m) | paper TD | ours TD (diff)")
    for q in ("heave_over_a", "pitch_over_ak"):
        for j, w in enumerate(omegas):
            ref_fd = next(float(r["value"]) for r in rows if r["quantity"] == q and float(r["omega_rads"]) == w
                          and r["source"] == "frequency_domain")
            for i, a in enumerate(amps):
                ref = next(float(r["value"]) for r in rows if r["quantity"] == q and float(r["omega_rads"]) == w
                           and r["source"] == "time_domain" and r["flare_deg"] == "0" and float(r["amplitude_m"]) == a)
                ours = td_vals[q][i * len(omegas) + j]
                lead = (f"  {q:13s} {w:.3f}  |   {ref_fd:.2f}   | {fd_vals[q][j]:.3f} ({100 * (fd_vals[q][j] / ref_fd - 1):+5.1f} %)"
                        if i == 0 else " " * 48)
                print(f"{lead} | {a:.1f}   |   {ref:.2f}   | {ours:.3f} ({100 * (ours / ref - 1):+5.1f} %)")
    _sensitivity(fang, case)
    table5 = {}
    for line in csv.DictReader(x for x in (folder / "fang2013" / "flare_increase_table_5.csv").read_text()
                               .splitlines() if not x.startswith("#")):
        table5[(float(line["flare_deg"]), float(line["amplitude_m"]))] = float(line["increase_pct"])
    resonance = omegas[1]
    for motions in ("coupled", "linear"):
        for f_a in ADDED_RESISTANCE:
            with Phase() as ph:
                study = flare_study(hull, mass, flare_deg=flares, amplitudes=amps, omegas=[resonance], speed=speed,
                                    rho=RHO, g=G, added_resistance=f_a, motions=motions)
            print(f"flare study at {resonance} rad/s, F_A {f_a}, motions {motions} ({len(study['increase_pct']) + 1} "
                  f"hulls x {len(amps)} amplitudes in {ph}): increase (%) [paper's Table 5]")
            print("  flare (deg) | " + " | ".join(f"a = {v:g} m" for v in amps))
            orig = np.array(study["original"]["sigma_quasi_mean"])[:, 0]
            print("  original    | " + " | ".join(f"sigma {s:6.3f}     " for s in orig))
            for f, inc in zip(study["flare_deg"], study["increase_pct"]):
                print(f"  {f:+5.1f}       | " + " | ".join(f"{v[0]:+6.2f} [{table5[(f, a)]:+6.2f}]"
                                                           for v, a in zip(inc, amps)))
    n_runs = (len(flares) + 1) * len(amps) * len(omegas)
    with Phase() as grid:
        flare_study(hull, mass, flare_deg=flares, amplitudes=amps, omegas=omegas, speed=speed, rho=RHO, g=G,
                    added_resistance="salvesen")
    print(f"the paper's full grid: {n_runs} runs (3 frequencies x 3 amplitudes x 7 hulls) in {grid} "
          f"({grid.wall / n_runs:.2f} s wall, {grid.cpu / n_runs:.2f} s CPU per run)")


def _grid_chunk(block: tuple[int, int]) -> float:
    """One chunk of the paper's grid in a worker process (the run list rebuilt there, as a
    Celery worker does from the job's spec): its CPU time, s."""
    from solver.flare import run_block
    from worker.flare_chunks import _head

    started = time.process_time()
    run_block(_head(_GRID_SPEC)[0], *block)
    return time.process_time() - started


_GRID_SPEC: dict = {}


def _fang2013_fanout(workers: int) -> None:
    """The paper's full grid (63 runs) as the flare_study job's chunks (worker.flare_chunks:
    RUNS_PER_CHUNK = 9 runs each) on one process, then spread over ``workers`` processes (the chunk
    numerics of the Celery workers; broker and database round trips excluded, ~0.1 s per chunk)."""
    import json
    import multiprocessing

    from worker.flare_chunks import blocks

    spec = json.loads((ROOT / "examples" / "fang2013-flare-study-case.json").read_text())
    spec["analysis"]["options"]["omegas"] = [0.384, 0.478, 0.638]
    _GRID_SPEC.update(spec)
    chunks = blocks(spec)
    ctx = multiprocessing.get_context("fork")
    for n in (1, workers):
        with Phase() as ph, ctx.Pool(n) as pool:
            cpu = sum(pool.map(_grid_chunk, chunks, chunksize=1))
        print(f"the paper's full grid: 63 runs in {len(chunks)} chunks on {n} worker process(es): {ph.wall:.1f} s wall, "
              f"{cpu:.1f} s CPU in the workers; load average {os.getloadavg()[0]:.2f} (1 min)")


if __name__ == "__main__":
    if sys.argv[1:2] == ["fanout"]:
        print(f"load average {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores")
        _fang2013_fanout(int(sys.argv[2]) if len(sys.argv) > 2 else 2)
    elif sys.argv[1:2] == ["fang2013"]:
        print(f"load average {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores")
        _fang2013()
    else:
        main(*sys.argv[1:2])
