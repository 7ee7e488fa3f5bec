"""A ``seakeep solve`` process imports neither the web stack, the database layer, Celery nor plotting.

Issue 15 (cold start): a whole ``seakeep solve`` of the S175 grid was 2.7-3.0 s, a third of it
imports (FastAPI, SQLAlchemy, pydantic-settings, scipy.integrate for Simpson's rule, ...).
These tests run the solve's own code path in a fresh interpreter (the ``seakeep`` entry point
through ``seakeep.cli.main``) on a small box barge and fail when a module that a solve does not
need is imported again. The figure itself is printed by benchmarks/cold_start.py.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from tests.unit.test_worker_solve import box_case

ROOT = Path(__file__).resolve().parents[2]

#: Packages a frequency-domain solve must not import (top-level names and scipy submodules
#: whose import alone costs 0.2-0.8 s).
FORBIDDEN = ("fastapi", "starlette", "sqlalchemy", "celery", "kombu", "billiard", "matplotlib", "xarray",
             "pydantic_settings", "h5py", "scipy.integrate", "scipy.interpolate", "scipy.optimize")

PROBE = r"""
import json, sys
from seakeep.cli import main
code = main(["solve", sys.argv[1], "-o", sys.argv[2], "-q"])
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""


def _solve_modules(tmp_path: Path, case: dict) -> set[str]:
    path, out = tmp_path / "case.json", tmp_path / "result.json"
    path.write_text(json.dumps(case))
    run = subprocess.run([sys.executable, "-c", PROBE, str(path), str(out)], cwd=ROOT,
                         capture_output=True, text=True, timeout=120, check=True)
    answer = json.loads(run.stdout.strip().splitlines()[-1])
    assert answer["code"] == 0, run.stderr
    assert json.loads(out.read_text())["raos"]  # the solve did run
    return set(answer["modules"])


def _loaded(modules: set[str], name: str) -> bool:
    return name in modules or any(m.startswith(name + ".") for m in modules)


def test_a_frequency_domain_solve_imports_no_web_database_celery_or_plotting(tmp_path):
    case = box_case()
    case["conditions"] = {"speeds": [0.0, 1.0], "headings_deg": [180, 90], "omegas": [0.8, 1.2, 1.6]}
    modules = _solve_modules(tmp_path, case)
    assert [name for name in FORBIDDEN if _loaded(modules, name)] == []


def test_the_import_check_can_fail(tmp_path):
    # the same probe sees a heavy module when the run needs it: --plots draws with matplotlib
    case = box_case()
    path, out = tmp_path / "case.json", tmp_path / "result.json"
    path.write_text(json.dumps(case))
    probe = PROBE.replace('"-q"]', '"-q", "--plots", sys.argv[3]]')
    run = subprocess.run([sys.executable, "-c", probe, str(path), str(out), str(tmp_path / "plots")],
                         cwd=ROOT, capture_output=True, text=True, timeout=180, check=True)
    modules = set(json.loads(run.stdout.strip().splitlines()[-1])["modules"])
    assert _loaded(modules, "matplotlib")
