"""``seakeep serve``: embedded first run just works; other databases must be migrated first."""
from __future__ import annotations

import http.client
import os
import signal
import socket
import stat
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from api import server
from api.db.migrate import is_up_to_date
from api.settings import Settings

pytestmark = pytest.mark.integration
PROJECT_ROOT = Path(__file__).resolve().parents[2]


def test_embedded_first_start_migrates_and_writes_one_admin_key(tmp_path):
    settings = Settings(home=tmp_path / "home")
    assert "migrated" in server.check_migrations(settings)
    assert is_up_to_date(settings.database_url)
    key = server.ensure_admin_key(settings)
    path = settings.home / "admin.key"
    assert key.startswith("sk_") and path.read_text().strip() == key
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert server.check_migrations(settings) is None and server.ensure_admin_key(settings) is None


def test_unmigrated_postgres_is_refused_naming_the_command(empty_pg_url, capsys, monkeypatch):
    monkeypatch.setenv("SEAKEEP_DATABASE_URL", empty_pg_url)
    monkeypatch.setenv("SEAKEEP_BROKER_URL", "redis://127.0.0.1:6379/15")
    from api.settings import reset_settings

    reset_settings()
    try:
        assert server.main(["--port", "1"]) == 1
    finally:
        reset_settings()
    assert "run `seakeep migrate`" in capsys.readouterr().err
    assert not is_up_to_date(empty_pg_url)  # serve never migrates a non-embedded database


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _start_serve(tmp_path: Path, **settings: str) -> tuple[subprocess.Popen[str], str]:
    """``seakeep serve`` on the embedded default in a fresh SEAKEEP_HOME, once /readyz answers 200;
    ``settings``: more SEAKEEP_ variables (name without the prefix)."""
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
    env["SEAKEEP_HOME"] = str(tmp_path / "home")
    env.update({f"SEAKEEP_{name.upper()}": value for name, value in settings.items()})
    proc = subprocess.Popen([sys.executable, "-m", "seakeep.cli", "serve", "--port", str(port)],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 40
    while True:
        try:
            if httpx.get(f"{base}/readyz", timeout=1).status_code == 200:
                return proc, base
        except httpx.TransportError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            raise AssertionError("serve did not become ready: " + (proc.communicate()[0] or ""))
        time.sleep(0.3)


def test_serve_embedded_default_runs_a_job_end_to_end_and_stops_its_worker(tmp_path, make_case):
    proc, base = _start_serve(tmp_path)
    try:
        deadline = time.monotonic() + 40
        workers = _children(proc.pid)
        assert len(workers) == 1  # the one embedded worker
        key = (tmp_path / "home" / "admin.key").read_text().strip()
        headers = {"Authorization": f"Bearer {key}"}
        job = httpx.post(f"{base}/v1/jobs", json=make_case(), headers=headers, timeout=10).json()
        while True:
            status = httpx.get(f"{base}/v1/jobs/{job['id']}", headers=headers, timeout=5).json()["status"]
            if status in {"succeeded", "failed"}:
                break
            assert time.monotonic() < deadline + 40, f"job still {status}"
            time.sleep(0.3)
        assert status == "succeeded"
        result = httpx.get(f"{base}/v1/jobs/{job['id']}/result", headers=headers, timeout=5).json()
        assert result["hydrostatics"]["volume"] == pytest.approx(20.0, rel=1e-12)  # 10 x 2 x 1 m box
    finally:
        proc.send_signal(signal.SIGINT)
        output = proc.communicate(timeout=30)[0]
    assert proc.returncode == 0, output
    assert key in output  # the admin key was printed once at first start
    for pid in workers:  # the worker child was stopped with serve
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text()


def test_sigterm_stops_serve_and_its_embedded_worker(tmp_path):
    """A process manager stops serve with SIGTERM: the worker child must not be left behind."""
    proc, _ = _start_serve(tmp_path)
    try:
        workers = _children(proc.pid)
        assert len(workers) == 1
    finally:
        proc.send_signal(signal.SIGTERM)
        output = proc.communicate(timeout=30)[0]
    assert proc.returncode == 128 + signal.SIGTERM, output
    for pid in workers:
        assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text()


def _idle_then_request(base: str, idle_s: float) -> bool:
    """Whether a request on one keep-alive connection still gets through after ``idle_s`` of idling."""
    host, port = base.removeprefix("http://").split(":")
    conn = http.client.HTTPConnection(host, int(port), timeout=5)  # one socket, reused while open
    try:
        conn.request("GET", "/healthz")
        first = conn.getresponse()
        first.read()
        assert first.status == 200
        time.sleep(idle_s)
        try:
            conn.request("GET", "/healthz")
            return conn.getresponse().status == 200
        except (http.client.RemoteDisconnected, ConnectionError):  # closed by the server
            return False
    finally:
        conn.close()


def test_idle_connections_are_kept_for_the_keep_alive_setting(tmp_path):
    """SEAKEEP_KEEP_ALIVE_S reaches uvicorn: a connection idle for less is served, one idle for longer
    is closed by the API (with uvicorn's own 5 s default both would be served)."""
    proc, base = _start_serve(tmp_path, keep_alive_s="2", embedded_worker="false")
    try:
        assert _idle_then_request(base, 0.5)
        assert not _idle_then_request(base, 3.5)
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=30)
