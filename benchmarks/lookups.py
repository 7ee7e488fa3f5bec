"""Lookup tables (issue 11): build time of the default grid with one and two workers, server-side
time of a 100 000-point query, single-point query latency from 4 clients against uvicorn.

Runs on the machine's PostgreSQL (127.0.0.1:5432, a fresh database dropped at the end) and Redis
(db 15, a queue of its own), with real ``seakeep worker`` processes (solo pool) and a real
uvicorn; every process it starts is stopped by its pid. Prints figures, asserts nothing.

    .venv/bin/python benchmarks/lookups.py [--duration 20] [--clients 4] [--skip-build] [--workers 1,2]

The default grid: 0-25 kn in 1 kn (26 speeds = 26 chunks) x 0-180 deg in 15 deg x Tp 3-20 s,
on the parametric container ship of examples/ (JONSWAP gamma 3.3, long-crested, combined).
``--skip-build`` builds the small table of examples/routing/lookup-case.json in this process
instead (the query figures do not depend on the table's size). The load average is printed at
the start and at each figure: the machine is shared.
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


def _load() -> str:
    return "load average %.2f %.2f %.2f" % os.getloadavg()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def build(settings, env: dict[str, str], n_workers: int, writer: str, tmp: Path) -> tuple[float, set[str], str, list]:
    """Seconds from POST to succeeded with ``n_workers`` fresh workers, the workers that took part,
    the table id and the chunks' (speed index, worker, elapsed s)."""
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
            chunks = [(c.speed_start, c.worker, c.elapsed_s)
                      for c in session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id))]
        return seconds, {w for _, w, _ in chunks}, table_id, sorted(chunks)
    finally:
        pool.close()


def inline_table(settings, writer: str) -> str:
    """Table id of examples/routing/lookup-case.json without its calm_water (as the default grid:
    no attainable-speed search), built in this process (the workers' code: the parent's fan-out,
    then each chunk run here)."""
    from fastapi.testclient import TestClient

    from api.app import create_app
    from worker import lookup_chunks
    from worker.tasks import execute_job

    case = {**json.loads((ROOT / "examples/routing/lookup-case.json").read_text()), "force": True}
    case["analysis"]["options"].pop("calm_water", None)
    with TestClient(create_app(settings)) as client:
        auth = {"Authorization": f"Bearer {writer}"}
        job_id = client.post("/v1/jobs", json=case, headers=auth).json()["id"]
        execute_job(job_id, settings)  # claims the parent, writes the chunk rows, sends them (drained below)
        for chunk in range(len(lookup_chunks.plan(case).blocks)):
            lookup_chunks.execute_chunk(job_id, chunk, settings)
        return client.get(f"/v1/jobs/{job_id}/result", headers=auth).json()["lookup_table"]["id"]


def big_body(n: int = 100_000) -> bytes:
    rng = np.random.default_rng(1)
    return json.dumps({"speed_kn": rng.uniform(0, 25, n).tolist(), "hs": rng.uniform(0, 8, n).tolist(),
                       "tp": rng.uniform(3, 20, n).tolist(), "course_deg": rng.uniform(0, 360, n).tolist(),
                       "wave_from_deg": rng.uniform(0, 360, n).tolist(), "extrapolate": "clamp"}).encode()


def route_steps(settings, table_id: str, body: bytes, runs: int = 5) -> dict[str, float]:
    """Median seconds of each step of the query route on ``body`` (decode, check, interpolate,
    encode), called directly: the route's own CPU, without transport or middleware."""
    from api.db.session import session_scope
    from api.db.models import LookupTable
    from api.lookups import query, service

    with session_scope(settings) as session:
        table = service.decoded(session, session.get(LookupTable, table_id))
    steps: dict[str, list[float]] = {"decode": [], "check": [], "interpolate": [], "encode": []}
    for _ in range(runs):
        t0 = time.perf_counter()
        doc = query.decode(body)
        t1 = time.perf_counter()
        points = query.parse(doc)
        t2 = time.perf_counter()
        out = query.answer(table_id, table, points)
        t3 = time.perf_counter()
        query.encode(out)
        t4 = time.perf_counter()
        for name, dt in zip(steps, (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            dt and steps[name].append(dt)
    return {name: statistics.median(v) for name, v in steps.items()}


def big_query_uvicorn(base: str, reader: str, table_id: str, body: bytes, runs: int = 6) -> tuple[float, float]:
    """(median s, best s) of a 100 000-point query POSTed to uvicorn on loopback (client's wall
    time: the server's whole work plus sending 4 MB and receiving 2 MB; the first run is the
    table's decode and is left out)."""
    import httpx

    times = []
    headers = {"Authorization": f"Bearer {reader}", "Content-Type": "application/json"}
    with httpx.Client(timeout=60) as http:
        for _ in range(runs):
            t0 = time.perf_counter()
            r = http.post(f"{base}/v1/lookup-tables/{table_id}/query", content=body, headers=headers)
            times.append(time.perf_counter() - t0)
            assert r.status_code == 200 and r.json()["n"] == 100_000, r.text[:300]
    return statistics.median(times[1:]), min(times[1:])


class Uvicorn:
    """One uvicorn of the app on a free port (the settings through the environment); stopped by its pid."""

    def __init__(self, env: dict[str, str], tmp: Path) -> None:
        import httpx

        port = _free_port()
        self.base = f"http://127.0.0.1:{port}"
        self._log = open(tmp / "uvicorn.log", "wb")  # noqa: SIM115 - closed in close()
        self.proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "--factory", "api.app:create_app", "--host",
                                      "127.0.0.1", "--port", str(port), "--log-level", "warning", "--no-access-log"],
                                     cwd=ROOT, env={**os.environ, **env}, stdout=self._log, stderr=subprocess.STDOUT)

        def up() -> bool:
            try:
                return httpx.get(f"{self.base}/healthz", timeout=1).status_code == 200
            except httpx.HTTPError:
                return False

        wait_until(up, 30, "uvicorn")

    def close(self) -> None:
        self.proc.terminate()
        self.proc.wait(timeout=10)
        self._log.close()


def _client(url: str, reader: str, seed: int, duration: float, start_at: float) -> list[float]:
    """One client process: single-point queries on one keep-alive connection for ``duration`` s."""
    import httpx

    rng = np.random.default_rng(seed)
    mine = []
    with httpx.Client(headers={"Authorization": f"Bearer {reader}"}, timeout=10) as http:
        http.post(url, json={"speed": [5.0], "hs": [2.0], "tp": [9.0], "heading_deg": [180.0]})  # warm
        time.sleep(max(0.0, start_at - time.time()))
        stop = time.monotonic() + duration
        while time.monotonic() < stop:
            body = {"speed_kn": [float(rng.uniform(0, 25))], "hs": [2.0], "tp": [float(rng.uniform(3, 20))],
                    "heading_deg": [float(rng.uniform(0, 360))], "extrapolate": "clamp"}
            t0 = time.perf_counter()
            r = http.post(url, json=body)
            mine.append(time.perf_counter() - t0)
            assert r.status_code == 200, r.text
    return mine


def single_point_latency(base: str, reader: str, table_id: str, clients: int, duration: float) -> tuple[int, float, float]:
    """(requests, p50 ms, p99 ms) of single-point queries from ``clients`` client processes for
    ``duration`` s against the uvicorn at ``base``. Processes, not threads: 4 httpx threads in one
    interpreter measured their own GIL (p50 ~90 ms against ~7 ms from 4 processes, same server)."""
    import multiprocessing

    url = f"{base}/v1/lookup-tables/{table_id}/query"
    start_at = time.time() + 5.0  # every client warmed up and connected first
    with multiprocessing.get_context("spawn").Pool(clients) as pool:
        runs = pool.starmap(_client, [(url, reader, i, duration, start_at) for i in range(clients)])
    ms = np.concatenate([np.asarray(r) for r in runs]) * 1000.0
    return len(ms), float(np.percentile(ms, 50)), float(np.percentile(ms, 99))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--clients", type=int, default=4)
    parser.add_argument("--skip-build", action="store_true", help="no worker builds: a small table built in process")
    parser.add_argument("--workers", default="1,2", help="worker counts of the default-grid builds (comma list)")
    args = parser.parse_args()

    import redis

    from api.auth.keys import create_key
    from api.db.migrate import upgrade
    from api.db.session import session_scope
    from api.settings import Settings

    url = create_database()
    queue = f"seakeep-bench-{uuid.uuid4().hex[:8]}"
    tmp = Path(tempfile.mkdtemp(prefix="seakeep-lookups-"))
    print(f"start: {_load()}, {os.cpu_count()} cores", flush=True)
    try:
        upgrade(url)
        settings = Settings(home=tmp, database_url=url, broker_url=REDIS_URL, queue_name=queue, embedded_worker=False)
        env = {"SEAKEEP_DATABASE_URL": url, "SEAKEEP_BROKER_URL": REDIS_URL, "SEAKEEP_QUEUE_NAME": queue,
               "SEAKEEP_HOME": str(tmp), "SEAKEEP_EMBEDDED_WORKER": "false"}
        with session_scope(settings) as session:
            writer = create_key(session, "bench", ["jobs:read", "jobs:write"], "writer")
            reader = create_key(session, "bench", ["lookups:read"], "reader")
        if args.skip_build:
            table_id = inline_table(settings, writer)
        else:
            times = {}
            for n in (int(v) for v in args.workers.split(",")):
                seconds, who, table_id, chunks = build(settings, env, n, writer, tmp)
                times[n] = seconds
                cost = [e for _, _, e in chunks]
                print(f"default grid 26 x 13 x 18 (26 chunks), {n} worker(s): {seconds:.1f} s, {len(who)} took part; "
                      f"chunk time {min(cost):.2f}-{max(cost):.2f} s, sum {sum(cost):.1f} s ({_load()})", flush=True)
            if 1 in times and 2 in times:
                print(f"speed-up 2 vs 1 workers: {times[1] / times[2]:.2f}x (target >= 1.6x; {os.cpu_count()} cores)")
        body = big_body()
        steps = route_steps(settings, table_id, body)
        print("100 000-point query, the route's own steps (median of 5): " + ", ".join(
            f"{k} {v * 1000:.0f} ms" for k, v in steps.items()) + f", total {sum(steps.values()) * 1000:.0f} ms "
            f"({len(body) / 1e6:.1f} MB body; {_load()})", flush=True)
        server = Uvicorn(env, tmp)
        try:
            median, best = big_query_uvicorn(server.base, reader, table_id, body)
            print(f"100 000-point query POSTed to uvicorn (client wall time incl. transport): median {median:.3f} s, "
                  f"best {best:.3f} s (target < 0.3 s server-side; {_load()})", flush=True)
            n, p50, p99 = single_point_latency(server.base, reader, table_id, args.clients, args.duration)
            print(f"single-point queries, {args.clients} clients x {args.duration:g} s against uvicorn + PostgreSQL: "
                  f"{n} requests, p50 {p50:.1f} ms, p99 {p99:.1f} ms (target p99 < 20 ms; {_load()})")
        finally:
            server.close()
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
