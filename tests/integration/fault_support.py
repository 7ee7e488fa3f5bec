"""Services of the fault tests (tests/integration/test_faults.py), each a process the test starts
on a free loopback port and kills by its own pid: a Redis server, a PostgreSQL cluster under a
temp folder (``initdb`` / ``pg_ctl``, run as the ``postgres`` user when the tests run as root),
the API (a uvicorn subprocess) and the workers (``worker_support.Workers`` with
:class:`FaultWorker`).

Run as a script (``python fault_support.py worker ARGS``) this module is a worker: the seams of
``worker_support`` plus one more, test-only and outside the production code: a case with
``analysis.options.test_kill_worker: true`` SIGKILLs the process that runs it at its first
progress checkpoint (a "poison" job, as a case that crashes the solver in native code would).
"""
from __future__ import annotations

import glob
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from worker_support import PROJECT_ROOT, WorkerProcess, slowed, wait_until


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def port_open(port: int) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=0.2):
            return True
    except OSError:
        return False


class RedisServer:
    """A ``redis-server`` of the test's own on a free port, with or without AOF."""

    def __init__(self, folder: Path, aof: bool) -> None:
        self.folder = folder
        self.aof = aof
        self.port = free_port()
        self.proc: subprocess.Popen[bytes] | None = None
        folder.mkdir(parents=True, exist_ok=True)

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> "RedisServer":
        self.proc = subprocess.Popen(
            ["redis-server", "--port", str(self.port), "--bind", "127.0.0.1", "--save", "",
             "--appendonly", "yes" if self.aof else "no", "--appendfsync", "everysec",
             "--dir", str(self.folder), "--logfile", str(self.folder / "redis.log")],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        wait_until(lambda: port_open(self.port), 10, "redis-server to listen")
        return self

    def kill(self) -> None:
        """SIGKILL (a crash: no final save, the AOF as far as it was fsynced)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(timeout=10)


class PostgresCluster:
    """A PostgreSQL cluster of the test's own: ``initdb`` in a temp folder, then ``pg_ctl``.

    The folder is a fresh ``/tmp/seakeep-faults-pg-*`` (pytest's own temp folders are private
    to root, which the ``postgres`` user cannot enter); :meth:`remove` deletes it.
    """

    def __init__(self) -> None:
        bins = sorted(glob.glob("/usr/lib/postgresql/*/bin/pg_ctl"))
        if not bins:
            raise RuntimeError("no PostgreSQL binaries under /usr/lib/postgresql/*/bin")
        self.bin = Path(bins[-1]).parent
        self.folder = Path(tempfile.mkdtemp(prefix="seakeep-faults-pg-"))
        self.data = self.folder / "data"
        self.port = free_port()
        if os.geteuid() == 0:  # PostgreSQL refuses to run as root
            shutil.chown(self.folder, "postgres", "postgres")
        self._run(self.bin / "initdb", "-D", str(self.data), "-U", "postgres", "--auth=trust",
                  "--no-sync", "-E", "UTF8")

    def _run(self, *argv: Any) -> None:
        prefix = ["runuser", "-u", "postgres", "--"] if os.geteuid() == 0 else []
        subprocess.run([*prefix, *map(str, argv)], check=True, capture_output=True, timeout=60)

    def url(self, database: str = "postgres") -> str:
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/{database}"

    def start(self) -> "PostgresCluster":
        options = (f"-p {self.port} -k {self.folder} -c listen_addresses=127.0.0.1 -c fsync=off "
                   "-c synchronous_commit=off -c full_page_writes=off")
        self._run(self.bin / "pg_ctl", "-D", self.data, "-o", options, "-l", self.folder / "pg.log",
                  "-w", "-t", "30", "start")
        return self

    def stop(self, mode: str = "fast") -> None:
        """``pg_ctl stop -m fast``: every connection is dropped, as in a server restart."""
        self._run(self.bin / "pg_ctl", "-D", self.data, "-m", mode, "-w", "-t", "30", "stop")

    def remove(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)

    def create_database(self, name: str) -> str:
        import psycopg

        with psycopg.connect(f"postgresql://postgres@127.0.0.1:{self.port}/postgres",
                             autocommit=True) as conn:
            conn.execute(f'CREATE DATABASE "{name}"')
        return self.url(name)


class ApiServer:
    """``uvicorn api.app:create_app`` in a subprocess (its own process group) on a free port."""

    def __init__(self, env: dict[str, str], log_path: Path) -> None:
        self.env = env
        self.log_path = log_path
        self.port = free_port()
        self.proc: subprocess.Popen[bytes] | None = None

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self) -> "ApiServer":
        inherited = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
        with open(self.log_path, "ab") as log:
            self.proc = subprocess.Popen(
                [sys.executable, "-m", "uvicorn", "api.app:create_app", "--factory", "--host", "127.0.0.1",
                 "--port", str(self.port), "--log-level", "warning"],
                cwd=PROJECT_ROOT, env={**inherited, **self.env, "PYTHONUNBUFFERED": "1"},
                stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)
        wait_until(lambda: self.proc.poll() is None and port_open(self.port) or self._died(), 30,
                   "the API to listen")
        return self

    def _died(self) -> bool:
        if self.proc is not None and self.proc.poll() is not None:
            raise AssertionError(f"the API exited:\n{self.log()[-3000:]}")
        return False

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=10)

    def log(self) -> str:
        return self.log_path.read_text(errors="replace") if self.log_path.exists() else ""


class FaultWorker(WorkerProcess):
    """A ``seakeep worker`` with this module's seams (see the module docstring)."""

    script = Path(__file__).resolve()


def poisoned(run_case: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
    """The pipeline, killing its own process at the first checkpoint of a ``test_kill_worker`` case."""
    def run(spec: dict[str, Any], progress: Callable[[float, str], None]) -> dict[str, Any]:
        if ((spec.get("analysis") or {}).get("options") or {}).get("test_kill_worker"):
            def die(fraction: float, message: str) -> None:
                os.kill(os.getpid(), signal.SIGKILL)
                time.sleep(10)  # not reached

            return run_case(spec, die)
        return run_case(spec, progress)

    return run


def main(argv: list[str]) -> int:
    if not argv or argv[0] != "worker":
        print("usage: fault_support.py worker [seakeep worker options]", file=sys.stderr)
        return 2
    from worker import pipeline
    from worker.cli import worker_main

    # both entry points: the task runs run_case_arrays, seakeep solve and older paths run_case
    pipeline.run_case = poisoned(slowed(pipeline.run_case))
    pipeline.run_case_arrays = poisoned(slowed(pipeline.run_case_arrays))
    return worker_main(argv[1:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
