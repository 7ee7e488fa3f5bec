"""Fixtures of the browser tests: a real ``seakeep serve`` and Debian's headless Chromium.

- ``server`` (module): ``seakeep serve`` on the embedded default (SQLite + its one embedded
  worker process running the real pipeline) in a fresh ``SEAKEEP_HOME``, on a free port, stopped
  with SIGINT at the end (serve stops its worker);
- ``browser`` (module): Chromium at ``/usr/bin/chromium`` driven by Playwright through
  ``executable_path`` (Playwright's own browser download is never used), with the flags that keep
  it off the network (the machine's network is closed: without them it waits on refused
  connections) and a fresh user-data folder per context;
- ``shot(page, name)``: a full-page screenshot to ``tests/artifacts/<name>.png`` (git-ignored).

Without ``/usr/bin/chromium`` the tests skip, except under ``CI=true`` (``.ci/run`` installs it).
"""
from __future__ import annotations

import os
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest

PROJECT_ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = PROJECT_ROOT / "tests" / "artifacts"
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]


@dataclass
class Server:
    """A running ``seakeep serve``: its base URL, the first admin key and its SQLite database."""

    base: str
    admin_key: str
    database: Path
    log: Path

    def sql(self, statement: str, *params: Any) -> list[tuple[Any, ...]]:
        """Run one statement on the server's database (test set-up only; committed at once)."""
        with sqlite3.connect(self.database, timeout=10) as conn:
            return conn.execute(statement, params).fetchall()

    def api(self, method: str, path: str, key: str | None = None, **kwargs: Any) -> httpx.Response:
        headers = {"Authorization": f"Bearer {key or self.admin_key}"}
        return httpx.request(method, self.base + path, headers=headers, timeout=30, **kwargs)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    folder = tmp_path_factory.mktemp("serve")
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
    env.update(SEAKEEP_HOME=str(folder / "home"), PYTHONUNBUFFERED="1")
    log = folder / "serve.log"
    with open(log, "wb") as out:
        proc = subprocess.Popen([sys.executable, "-m", "seakeep.cli", "serve", "--port", str(port)],
                                cwd=PROJECT_ROOT, env=env, stdout=out, stderr=subprocess.STDOUT)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                if httpx.get(f"{base}/readyz", timeout=1).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if proc.poll() is not None or time.monotonic() > deadline:
                raise AssertionError("serve did not become ready:\n" + log.read_text(errors="replace"))
            time.sleep(0.3)
        key = (folder / "home" / "admin.key").read_text().strip()
        yield Server(base, key, folder / "home" / "seakeep.db", log)
    finally:
        proc.send_signal(signal.SIGINT)  # serve stops its embedded worker, then exits
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.fixture(scope="module")
def browser() -> Iterator[Callable[[], Any]]:
    """``browser()`` -> a new browser context (its own cookies and user-data folder)."""
    if not CHROMIUM.exists():
        message = f"{CHROMIUM} is missing (apt-get install -y chromium; .ci/run does it)"
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail(message)
        pytest.skip(message)
    from playwright.sync_api import sync_playwright

    contexts = []
    with sync_playwright() as playwright:
        def new_context() -> Any:
            context = playwright.chromium.launch_persistent_context(
                tempfile.mkdtemp(prefix="seakeep-chromium-"), executable_path=str(CHROMIUM), headless=True,
                args=CHROMIUM_ARGS, viewport={"width": 1400, "height": 900})
            context.set_default_timeout(30_000)
            contexts.append(context)
            return context

        try:
            yield new_context
        finally:
            for context in contexts:
                context.close()


@pytest.fixture(scope="session")
def shot() -> Callable[[Any, str], Path]:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)

    def take(page: Any, name: str) -> Path:
        path = ARTIFACTS / f"{name}.png"
        page.screenshot(path=str(path), full_page=True)
        return path

    return take
