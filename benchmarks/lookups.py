"""Lookup tables (issue 11): build time of the default grid with one and two workers, server-side
time of a 100 000-point query, single-point query latency from 4 clients against uvicorn.

Runs on the machine's PostgreSQL (127.0.0.1:5432, a fresh database dropped at the end) and Redis
(db 15, a queue of its own), with real ``seakeep worker`` processes (solo pool) and a real
uvicorn; every process it starts is stopped by its pid. Prints figures, asserts nothing.

    .venv/bin/python benchmarks/lookups.py [--duration 20] [--clients 4] [--skip-build]

The default grid: 0-25 kn in 1 kn (26 speeds = 26 chunks) x 0-180 deg in 15 deg x Tp 3-20 s,
on the parametric container ship of examples/ (JONSWAP gamma 3.3, long-crested, combined).
"""
from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests/integration")]

from conftest import create_database, drop_database  # noqa: E402
from worker_support import Workers, wait_until  # noqa: E402

REDIS_URL = "redis://127.0.0.1:6379/15"


def _case() -> dict:
    base = json.loads((ROOT / "examples/container-case.json").read_text())
    return {"hull": base["hull"], "mass": base["mass"], "analysis": {"kind": "lookup_table", "options": {}},
            "force": True}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def build(settings, env: dict[str, str], n_workers: int, writer: str, tmp: Path) -> tuple[float, set[str], str]:
    """Seconds from POST to succeeded with ``n_workers`` fresh workers, and the workers that took part."""
    from fastapi.testclient import TestClient
    from sqlalchemy import select

    from api.app import create_app
    from api.db.models import LookupChunk
    from api.db.session import session_scope

    pool = Workers(env, tmp / f"w{n_workers}")
    (tmp / f"w{n_workers}").mkdir()
    try:
        for _ in range(n_workers):
            pool.start(wait=False)
        for w in pool.started:
            w.wait_ready(timeout=60)
        with TestClient(create_app(settings)) as client:
            auth = {"Authorization": f"Bearer {writer}"}
            started = time.monotonic()
            job_id = client.post("/v1/jobs", json=_case(), headers=auth).json()["id"]
            job = wait_until(lambda: (j := client.get(f"/v1/jobs/{job_id}", headers=auth).json())["status"]
                             in ("succeeded", "failed") and j, 1800, "the build", interval=0.2)
            seconds = time.monotonic() - started
            assert job["status"] == "succeeded", job
            table_id = client.get(f"/v1/jobs/{job_id}/result", headers=auth).json()["lookup_table"]["id"]
        with session_scope(settings) as session:
            who = {c.worker for c in session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id))}
        return seconds, who, table_id
    finally:
        pool.close()


def big_query_server_time(settings, reader: str, table_id: str, n: int = 100_000) -> tuple[float, float]:
    """(median s, min s) of 5 runs of the route's work for an n-point body: JSON parse, numpy checks,
    table read (cached after the first) and interpolation, answer rendered; in process, no network."""
    from fastapi.testclient import TestClient

    from api.app import create_app

    rng = np.random.default_rng(1)
    body = json.dumps({"speed_kn": rng.uniform(0, 25, n).tolist(), "hs": rng.uniform(0, 8, n).tolist(),
                       "tp": rng.uniform(3, 20, n).tolist(), "course_deg": rng.uniform(0, 360, n).tolist(),
                       "wave_from_deg": rng.uniform(0, 360, n).tolist()}).encode()
    times = []
    with TestClient(create_app(settings)) as client:
        headers = {"Authorization": f"Bearer {reader}", "Content-Type": "application/json"}
        for _ in range(6):
            t0 = time.perf_counter()
            r = client.post(f"/v1/lookup-tables/{table_id}/query", content=body, headers=headers)
            times.append(time.perf_counter() - t0)
            assert r.status_code == 200 and len(r.json()["r_aw"]) == n, r.text[:300]
    return statistics.median(times[1:]), min(times[1:])


def single_point_latency(env: dict[str, str], reader: str, table_id: str, clients: int, duration: float,
                         tmp: Path) -> tuple[int, float, float]:
    """(requests, p50 ms, p99 ms) of single-point queries from ``clients`` threads for ``duration`` s
    against a uvicorn on this machine's PostgreSQL."""
    import httpx

    port = _free_port()
    log = open(tmp / "uvicorn.log", "wb")  # noqa: SIM115
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "--factory", "api.app:create_app", "--host", "127.0.0.1",
                             "--port", str(port), "--log-level", "warning"], cwd=ROOT, env={**os.environ, **env},
                            stdout=log, stderr=subprocess.STDOUT)
    try:
        url = f"http://127.0.0.1:{port}/v1/lookup-tables/{table_id}/query"
        headers = {"Authorization": f"Bearer {reader}"}

        def up() -> bool:
            try:
                return httpx.get(f"http://127.0.0.1:{port}/healthz", timeout=1).status_code == 200
            except httpx.HTTPError:
                return False

        wait_until(up, 30, "uvicorn")
        latencies: list[float] = []
        stop = time.monotonic() + duration
        lock = threading.Lock()

        def client_loop(seed: int) -> None:
            rng = np.random.default_rng(seed)
            mine = []
            with httpx.Client(headers=headers, timeout=10) as http:
                http.post(url, json={"speed": [5.0], "hs": [2.0], "tp": [9.0], "heading_deg": [180.0]})  # warm
                while time.monotonic() < stop:
                    body = {"speed_kn": [float(rng.uniform(0, 25))], "hs": [2.0], "tp": [float(rng.uniform(3, 20))],
                            "heading_deg": [float(rng.uniform(0, 360))]}
                    t0 = time.perf_counter()
                    r = http.post(url, json=body)
                    mine.append(time.perf_counter() - t0)
                    assert r.status_code == 200, r.text
            with lock:
                latencies.extend(mine)

        threads = [threading.Thread(target=client_loop, args=(i,)) for i in range(clients)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        ms = np.asarray(latencies) * 1000.0
        return len(ms), float(np.percentile(ms, 50)), float(np.percentile(ms, 99))
    finally:
        proc.terminate()
        proc.wait(timeout=10)
        log.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--clients", type=int, default=4)
    args = parser.parse_args()

    import redis

    from api.auth.keys import create_key
    from api.db.migrate import upgrade
    from api.db.session import session_scope
    from api.settings import Settings

    url = create_database()
    queue = f"seakeep-bench-{uuid.uuid4().hex[:8]}"
    tmp = Path(tempfile.mkdtemp(prefix="seakeep-lookups-"))
    try:
        upgrade(url)
        settings = Settings(home=tmp, database_url=url, broker_url=REDIS_URL, queue_name=queue, embedded_worker=False)
        env = {"SEAKEEP_DATABASE_URL": url, "SEAKEEP_BROKER_URL": REDIS_URL, "SEAKEEP_QUEUE_NAME": queue,
               "SEAKEEP_HOME": str(tmp), "SEAKEEP_EMBEDDED_WORKER": "false"}
        with session_scope(settings) as session:
            writer = create_key(session, "bench", ["jobs:read", "jobs:write"], "writer")
            reader = create_key(session, "bench", ["lookups:read"], "reader")
        one, who1, table_id = build(settings, env, 1, writer, tmp)
        two, who2, _ = build(settings, env, 2, writer, tmp)
        print(f"default grid 26 x 13 x 18 (26 chunks): 1 worker {one:.1f} s; 2 workers {two:.1f} s "
              f"({len(who2)} took part); speed-up {one / two:.2f}x (target >= 1.6x; {os.cpu_count()} cores)")
        median, best = big_query_server_time(settings, reader, table_id)
        print(f"100 000-point query, in process (parse + check + interpolate + answer): median {median:.3f} s, "
              f"best {best:.3f} s (target < 0.3 s)")
        n, p50, p99 = single_point_latency(env, reader, table_id, args.clients, args.duration, tmp)
        print(f"single-point queries, {args.clients} clients x {args.duration:g} s against uvicorn + PostgreSQL: "
              f"{n} requests, p50 {p50:.1f} ms, p99 {p99:.1f} ms (target p99 < 20 ms)")
    finally:
        drop_database(url)
        try:
            clear_queue_client = redis.Redis.from_url(REDIS_URL)
            clear_queue_client.delete(queue, f"_kombu.binding.{queue}")
        except Exception:  # noqa: BLE001 - the queue is this run's own; leaving it is harmless
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
