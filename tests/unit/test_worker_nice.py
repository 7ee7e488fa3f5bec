"""A ``seakeep worker`` process lowers its own scheduling priority (Settings.worker_nice) before
Celery starts its pool, so that solves on a host shared with the API yield the CPU to requests."""
from __future__ import annotations

import os
import subprocess
import sys

PROBE = """
import os, sys
from seakeep import cli
started = []
class App:
    def worker_main(self, argv):
        started.append(os.nice(0))
import worker.celery_app, api.db.migrate
worker.celery_app.get_celery_app = lambda: App()
base = os.nice(0)
cli.main(["worker", "--pool", "solo"])
print("nice", started[0] - base, "of", 19 - base)
"""


def _probe(env: dict[str, str]) -> str:
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=120,
                         env={**os.environ, **env})
    assert out.returncode == 0, out.stderr
    return out.stdout.strip().splitlines()[-1]


def test_a_worker_is_niced_by_default_before_its_pool_starts(tmp_path):
    _, added, _, room = _probe({"SEAKEEP_HOME": str(tmp_path)}).split()
    assert int(added) == min(10, int(room))  # nice saturates at 19


def test_worker_nice_zero_leaves_the_priority(tmp_path):
    assert _probe({"SEAKEEP_HOME": str(tmp_path), "SEAKEEP_WORKER_NICE": "0"}).split()[1] == "0"
