"""Worker processes run one BLAS thread each (seakeep.cli.SINGLE_BLAS_THREAD): the variables are
set before numpy is first imported, and a value in the environment wins."""
from __future__ import annotations

import os
import subprocess
import sys

PROBE = """
import os, sys
from seakeep import cli
assert 'numpy' not in sys.modules, 'numpy imported before the BLAS threads are set'
try:
    cli.main(['worker', '--help'])
except SystemExit:
    pass
print('threads', os.environ.get('OPENBLAS_NUM_THREADS'), os.environ.get('OMP_NUM_THREADS'))
"""


def _probe(env: dict[str, str]) -> str:
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1]


def test_a_worker_process_runs_one_blas_thread():
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS")}
    assert _probe(env) == "threads 1 1"


def test_the_environment_overrides_the_worker_default():
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "2", "OMP_NUM_THREADS": "2"}
    assert _probe(env) == "threads 2 2"
