"""Whole-process time of ``seakeep solve`` on the full S175 grid (issue 15, "cold start").

Case: the S175 offsets of shared/validation (24 stations, at 9.5 m, loading of
``seakeep.hull_files.load_reference_hull``), 5 speeds 0-20 kn x 19 headings 0-180 deg x 36 wave
frequencies 0.2-1.6 rad/s, frequency domain: 6 DOF and every added-resistance method (the
default). Each run is a new process pinned to one core (``taskset -c 0`` when available), as a
user would start it; the figure includes interpreter start, imports, validation, the solve and
writing the result file. Prints (no pass/fail):

- median / min / max wall time of N runs;
- the import time of one run (``python -X importtime``: the sum of the top-level imports) and
  its largest top-level packages;
- one in-process breakdown: imports, case validation (the API's wire schema), the solve
  (``worker.runner.run_spec``) and writing the JSON;
- the load average before and after (the machine is shared: a busy core stretches every figure).

    .venv/bin/python benchmarks/cold_start.py [--runs N] [--validation-dir DIR] [--keep CASE.json]
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

KNOT = 1852.0 / 3600.0

#: Runs in the child for the in-process breakdown (the same steps as worker.cli.solve_main).
BREAKDOWN = r"""
import json, sys, time
t0 = time.perf_counter()
from worker.cli import load_case, _write_result
from worker.runner import run_spec
import worker.pipeline
t1 = time.perf_counter()
spec = load_case(sys.argv[1])
t2 = time.perf_counter()
outcome = run_spec(spec)
t3 = time.perf_counter()
assert outcome.status == "succeeded", outcome.error
_write_result(outcome.document, sys.argv[2])
t4 = time.perf_counter()
print(json.dumps({"imports": t1 - t0, "validation": t2 - t1, "solve": t3 - t2, "write": t4 - t3,
                  "modules": sorted(sys.modules)}))
"""


def s175_case(validation_dir: Path) -> dict:
    """The S175 case document of the module docstring."""
    import numpy as np

    from seakeep.hull_files import load_reference_hull
    from solver.hull import hull_to_dict

    hull, p = load_reference_hull("s175", validation_dir)
    return {
        "hull": hull_to_dict(hull),
        "mass": {k: p[k] for k in ("lcg", "vcg", "kxx", "kyy", "kzz")},
        "environment": {"rho": p["rho"], "g": p["g"]},
        "conditions": {"speeds": [round(v * KNOT, 6) for v in (0.0, 5.0, 10.0, 15.0, 20.0)],
                       "headings_deg": list(range(0, 181, 10)),
                       "omegas": [round(float(w), 6) for w in np.linspace(0.2, 1.6, 36)]},
        "analysis": {"kind": "frequency_domain", "options": {}},
    }


def pinned(argv: list[str]) -> list[str]:
    """``argv`` on core 0 (one core, as the issue's figure), when taskset exists."""
    return ["taskset", "-c", "0", *argv] if shutil.which("taskset") else argv


def seakeep_command() -> list[str]:
    """The installed ``seakeep`` script next to this interpreter, else ``python -m seakeep.cli``."""
    script = Path(sys.executable).with_name("seakeep")
    return [str(script)] if script.exists() else [sys.executable, "-m", "seakeep.cli"]


def wall_times(case: Path, out: Path, runs: int) -> list[float]:
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(pinned([*seakeep_command(), "solve", str(case), "-o", str(out), "-q"]),
                       check=True, cwd=ROOT)
        times.append(time.perf_counter() - t0)
    return times


def import_profile(case: Path, out: Path) -> tuple[float, list[tuple[float, str]]]:
    """Total top-level import time (s) of one solve and the top-level modules by cumulative time."""
    run = subprocess.run(pinned([sys.executable, "-X", "importtime", "-m", "seakeep.cli", "solve",
                                 str(case), "-o", str(out), "-q"]),
                         check=True, cwd=ROOT, capture_output=True, text=True)
    top = []
    for line in run.stderr.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \|( *)(\S+)", line)
        if m and len(m.group(3)) <= 1:  # depth 0: imported by the program itself
            top.append((int(m.group(2)) * 1e-6, m.group(4)))
    return sum(t for t, _ in top), sorted(top, reverse=True)


def breakdown(case: Path, out: Path) -> dict:
    run = subprocess.run(pinned([sys.executable, "-c", BREAKDOWN, str(case), str(out)]),
                         check=True, cwd=ROOT, capture_output=True, text=True)
    return json.loads(run.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--validation-dir", type=Path, default=Path(
        os.environ.get("SEAKEEP_VALIDATION_DIR", ROOT.parent / "shared" / "validation")))
    parser.add_argument("--keep", type=Path, help="also write the case document here")
    args = parser.parse_args(argv)

    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        case, out = Path(tmp) / "s175-case.json", Path(tmp) / "result.json"
        document = s175_case(args.validation_dir)
        case.write_text(json.dumps(document))
        if args.keep:
            args.keep.write_text(json.dumps(document, indent=1) + "\n")
        wall_times(case, out, 1)  # warm the page cache (.pyc files, shared libraries)
        times = wall_times(case, out, args.runs)
        imports, top = import_profile(case, out)
        parts = breakdown(case, out)
    load_after = os.getloadavg()

    c = document["conditions"]
    print(f"S175 seakeep solve, {len(document['hull']['stations'])} sections x {len(c['speeds'])} speeds x "
          f"{len(c['headings_deg'])} headings x {len(c['omegas'])} frequencies, 6 DOF + every "
          f"added-resistance method, one core ({'taskset -c 0' if shutil.which('taskset') else 'unpinned'})")
    print(f"whole process, {args.runs} runs: median {statistics.median(times):.2f} s, "
          f"min {min(times):.2f} s, max {max(times):.2f} s")
    print(f"imports (python -X importtime, top level): {imports:.2f} s; largest: "
          + ", ".join(f"{name} {t:.2f}" for t, name in top[:6]))
    print("in-process: " + ", ".join(f"{k} {parts[k]:.2f} s" for k in ("imports", "validation", "solve", "write")))
    heavy = [m for m in ("fastapi", "sqlalchemy", "celery", "matplotlib", "xarray", "pydantic_settings",
                         "scipy.integrate", "scipy.optimize", "scipy.interpolate", "scipy.special")
             if m in parts["modules"]]
    print(f"heavy modules loaded by a solve: {', '.join(heavy) or 'none'}")
    print(f"load average (1/5/15 min): before {' '.join(f'{x:.2f}' for x in load_before)}, "
          f"after {' '.join(f'{x:.2f}' for x in load_after)}")


if __name__ == "__main__":
    main()
