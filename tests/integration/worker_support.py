"""Helpers for the worker integration tests: real ``seakeep worker`` processes, bounded waits.

A worker is started as its own process group (``start_new_session``), so a test can kill the
whole group with SIGKILL, as a lost machine would, and every group a test started is killed
when the test ends (:class:`Workers`, used through the ``workers`` fixture of the tests).

Run as a script (``python worker_support.py worker ARGS``) this module is the worker itself:
``worker.cli.worker_main`` with one test seam, which slows the *real* pipeline down at its
first ``SLOW_CHECKPOINTS`` progress checkpoints by ``analysis.options.test_checkpoint_delay_s``
seconds each (0 by default), so that a test can kill, cancel or time out a job while it is
running, for a time that does not grow with the number of checkpoints the pipeline has. The task, the claim,
the heartbeats, the runner and the database writes are the production code.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

PROJECT_ROOT = Path(__file__).resolve().parents[2]
#: Checkpoints slowed by ``test_checkpoint_delay_s`` (the pipeline has at least this many).
SLOW_CHECKPOINTS = 3


def box_case(delay_s: float = 0.0) -> dict[str, Any]:
    """A 10 m x 2 m x 1 m box barge case (volume 20 m^3); ``delay_s`` per checkpoint."""
    section = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]
    case: dict[str, Any] = {
        "hull": {"name": "box", "lpp": 10.0, "draft": 1.0,
                 "stations": [{"x": x, "offsets": section} for x in (0.0, 5.0, 10.0)]},
        "mass": {"lcg": 5.0, "vcg": 1.0, "kxx": 0.7, "kyy": 2.5, "kzz": 2.5},
        "conditions": {"speeds": [0.0], "headings_deg": [180], "omegas": [0.5, 1.0]},
        "analysis": {"kind": "frequency_domain", "options": {}},
    }
    if delay_s:
        case["analysis"]["options"]["test_checkpoint_delay_s"] = delay_s
    return case


def wait_until(predicate: Callable[[], Any], timeout: float, what: str,
               interval: float = 0.1) -> Any:
    """Poll ``predicate`` until it returns something truthy; fail after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


from seakeep.cli import BLAS_THREAD_VARIABLES  # noqa: E402


class WorkerProcess:
    """One ``seakeep worker`` subprocess (its own process group), logging to a file."""

    #: the script run as the worker (a subclass may bring its own seams: tests/integration/fault_support.py)
    script = Path(__file__).resolve()

    def __init__(self, env: dict[str, str], log_path: Path, pool: str = "solo",
                 concurrency: int = 1) -> None:
        self.log_path = log_path
        self._log = open(log_path, "ab")  # noqa: SIM115 - closed in stop()/kill()
        # only the settings the test gives: none of this process's SEAKEEP_* leak in
        inherited = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
        # no plot pre-rendering after each success unless a test asks (1-2 s of matplotlib per job;
        # the pre-render has unit tests, the browser tests run it through seakeep serve)
        # one BLAS thread per worker process, as `seakeep worker` sets (seakeep.cli.SINGLE_BLAS_THREAD):
        # this script calls worker_main directly
        blas = {name: inherited.get(name, "1") for name in BLAS_THREAD_VARIABLES}
        full_env = {**inherited, **blas, "SEAKEEP_PLOT_PRERENDER_S": "0", **env, "PYTHONUNBUFFERED": "1"}
        self.proc = subprocess.Popen(
            [sys.executable, str(self.script), "worker", "--pool", pool,
             "--concurrency", str(concurrency), "--loglevel", "info"],
            cwd=PROJECT_ROOT, env=full_env, stdout=self._log, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, start_new_session=True,
        )

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    def log(self) -> str:
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def wait_ready(self, timeout: float = 20.0) -> "WorkerProcess":
        """Wait until Celery says the worker is consuming (``ready.`` in its log)."""
        def ready() -> bool:
            if not self.alive:
                raise AssertionError(f"worker exited early:\n{self.log()[-3000:]}")
            return " ready." in self.log()

        wait_until(ready, timeout, "the worker to be ready")
        return self

    def kill(self) -> None:
        """SIGKILL the whole process group (a worker machine lost mid-job)."""
        if self.alive:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.proc.wait(timeout=10)
        self._log.close()

    def stop(self, timeout: float = 10.0) -> None:
        """Warm shutdown (SIGTERM to the group), SIGKILL if it does not exit in time."""
        if self.alive:
            try:
                os.killpg(self.proc.pid, signal.SIGTERM)
                self.proc.wait(timeout=timeout)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass
        self.kill()


def service_env(settings: Any, home: Path, **extra: str) -> dict[str, str]:
    """The ``SEAKEEP_*`` settings of a worker of ``settings``' database, broker and queue, with its
    own ``home`` (the base environment of :class:`Workers` in the integration tests)."""
    return {"SEAKEEP_DATABASE_URL": settings.database_url, "SEAKEEP_BROKER_URL": settings.broker_url,
            "SEAKEEP_QUEUE_NAME": settings.queue_name, "SEAKEEP_HOME": str(home), **extra}


class Workers:
    """Starts workers for one test and makes sure each one is gone when the test ends."""

    def __init__(self, base_env: dict[str, str], log_dir: Path,
                 process_class: type[WorkerProcess] = WorkerProcess) -> None:
        self.base_env = base_env
        self.log_dir = log_dir
        self.process_class = process_class
        self.started: list[WorkerProcess] = []

    def start(self, wait: bool = True, pool: str = "solo", **env: str) -> WorkerProcess:
        """Start a worker with the base settings plus ``env`` (``SEAKEEP_*`` overrides)."""
        n = len(self.started) + 1
        worker = self.process_class({**self.base_env, **env}, self.log_dir / f"worker-{n}.log",
                                    pool=pool)
        self.started.append(worker)
        return worker.wait_ready() if wait else worker

    def logs(self) -> str:
        return "\n".join(f"--- {w.log_path.name}\n{w.log()[-4000:]}" for w in self.started)

    def close(self) -> None:
        for worker in self.started:
            worker.stop(timeout=5.0)


def slowed(run_case: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
    """The real pipeline, sleeping ``test_checkpoint_delay_s`` before its first checkpoints."""
    def run(spec: dict[str, Any], progress: Callable[[float, str], None]) -> dict[str, Any]:
        delay = float(((spec.get("analysis") or {}).get("options") or {})
                      .get("test_checkpoint_delay_s", 0.0))
        calls = [0]

        def slow_progress(fraction: float, message: str) -> None:
            calls[0] += 1
            if calls[0] <= SLOW_CHECKPOINTS:
                time.sleep(delay)
            progress(fraction, message)

        return run_case(spec, slow_progress if delay else progress)

    return run


def main(argv: list[str]) -> int:
    if not argv or argv[0] != "worker":
        print("usage: worker_support.py worker [seakeep worker options]", file=sys.stderr)
        return 2
    from worker import pipeline
    from worker.cli import worker_main

    # both entry points: the task runs run_case_arrays, seakeep solve and older paths run_case
    pipeline.run_case = slowed(pipeline.run_case)
    pipeline.run_case_arrays = slowed(pipeline.run_case_arrays)
    return worker_main(argv[1:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
