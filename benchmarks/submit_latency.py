"""API time of one ``POST /v1/jobs`` (and one ``GET /v1/jobs/{id}``), in process, one at a time:
wall time and this process's CPU time (the figure that does not grow with other load on the machine).

The app (``api.app.create_app``) runs in this process behind httpx's ASGI transport on a fresh
PostgreSQL database (``seakeep_bench_<random>``, dropped at the end) and its own Redis queue
(db 14, deleted at the end), so the figures are the API's own time: routing, validation,
authentication, the database round trips and the enqueue, without a network or a second
process. Each POST is a distinct case (the tiny Wigley case of ``benchmarks/load.py``), so none
is answered by the reuse of an identical job. ``--profile`` prints where the time goes (cProfile,
cumulative, of ``--n`` POSTs): for it the sync routes and dependencies run inline in the event
loop's thread instead of anyio's thread pool, so that one profiler sees the whole request.

    .venv/bin/python benchmarks/submit_latency.py [--n 200] [--profile] [--case examples/wigley3-case.json]
"""
from __future__ import annotations

import argparse
import asyncio
import cProfile
import json
import os
import pstats
import statistics
import sys
import tempfile
import time
import uuid
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]

import anyio.to_thread  # noqa: E402
import httpx  # noqa: E402
import redis as redis_lib  # noqa: E402

from load import admin_connection, tiny_wigley  # noqa: E402


async def measure(app: object, key: str, bodies: list[dict], case: object,
                  profiler: cProfile.Profile | None) -> dict[str, tuple[list[float], list[float]]]:
    """Wall and CPU seconds (this process: the app and the in-process client) of each POST,
    then of a GET of each job, one request at a time."""
    transport = httpx.ASGITransport(app=app)  # type: ignore[arg-type]
    async with httpx.AsyncClient(transport=transport, base_url="http://bench",
                                 headers={"Authorization": f"Bearer {key}"}) as client:
        for i in range(10):  # warm-up: imports, connection pool, the broker connection
            (await client.post("/v1/jobs", json=case(-1 - i))).raise_for_status()  # type: ignore[operator]
        post_s, get_s, ids, post_cpu, get_cpu = [], [], [], [], []
        for body in bodies:
            content = json.dumps(body).encode()  # encoded outside the timing: the client's work
            headers = {"Content-Type": "application/json"}
            if profiler:
                profiler.enable()
            start, cpu = time.perf_counter(), time.process_time()
            response = await client.post("/v1/jobs", content=content, headers=headers)
            post_s.append(time.perf_counter() - start)
            post_cpu.append(time.process_time() - cpu)
            if profiler:
                profiler.disable()
            assert response.status_code == 202, response.text
            ids.append(response.json()["id"])
        for job_id in ids:
            start, cpu = time.perf_counter(), time.process_time()
            (await client.get(f"/v1/jobs/{job_id}")).raise_for_status()
            get_s.append(time.perf_counter() - start)
            get_cpu.append(time.process_time() - cpu)
    return {"POST /v1/jobs": (post_s, post_cpu), "GET /v1/jobs/{id}": (get_s, get_cpu)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=200, help="POSTs timed (default %(default)s)")
    parser.add_argument("--case", help="a case file instead of the tiny Wigley case (its hull name is varied)")
    parser.add_argument("--profile", action="store_true", help="cProfile the POSTs, print the top functions")
    parser.add_argument("--pg", default=os.environ.get("SEAKEEP_TEST_PG_SERVER", "127.0.0.1:5432"))
    parser.add_argument("--redis", default="redis://127.0.0.1:6379/14")
    args = parser.parse_args(argv)

    from api.app import create_app
    from api.auth.keys import create_key
    from api.db.migrate import upgrade
    from api.db.session import dispose_engines, session_scope
    from api.settings import Settings

    name = f"seakeep_bench_{uuid.uuid4().hex[:10]}"
    conn, user = admin_connection(args.pg)
    with conn:
        conn.execute(f'CREATE DATABASE "{name}"')
    queue = f"seakeep-bench-{name}"
    try:
        url = f"postgresql+psycopg://{user}@{args.pg}/{name}"
        upgrade(url)
        settings = Settings(home=Path(tempfile.mkdtemp(prefix="seakeep-latency-")), database_url=url,
                            broker_url=args.redis, queue_name=queue, embedded_worker=False)
        with session_scope(settings) as session:
            key = create_key(session, "bench", ["jobs:read", "jobs:write"], "latency benchmark")
        base_case = json.loads(Path(args.case).read_text()) if args.case else None

        def case(i: int) -> dict:
            if base_case is None:
                return tiny_wigley(f"latency-{i}")
            return {**base_case, "hull": {**base_case["hull"], "name": f"latency-{i}"}}

        bodies = [case(i) for i in range(args.n)]
        profiler = cProfile.Profile() if args.profile else None
        if profiler:
            async def inline(func, *fargs, **_):  # type: ignore[no-untyped-def]
                return func(*fargs)

            anyio.to_thread.run_sync = inline  # starlette and fastapi look it up at each call
        timings = asyncio.run(measure(create_app(settings), key, bodies, case, profiler))
        print(f"# {args.n} POSTs of {'the tiny Wigley case' if base_case is None else args.case} "
              f"({len(json.dumps(bodies[0]))} bytes), in process, PostgreSQL + Redis on loopback")
        print("# wall: the whole call (includes the database's and Redis's time, and any other load on the "
              "machine); cpu: this process's CPU time (the app and httpx's in-process client)")
        for label, (wall, cpu) in timings.items():
            q = statistics.quantiles(wall, n=100, method="inclusive")
            print(f"{label:<18} wall median {1000 * statistics.median(wall):6.2f} ms  p90 {1000 * q[89]:6.2f} ms  "
                  f"p99 {1000 * q[98]:6.2f} ms   cpu median {1000 * statistics.median(cpu):6.2f} ms")
        if profiler:
            stats = pstats.Stats(profiler).strip_dirs().sort_stats("cumulative")
            stats.print_stats(45)
    finally:
        dispose_engines()
        conn, _ = admin_connection(args.pg)
        with conn:
            conn.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')
        client_redis = redis_lib.Redis.from_url(args.redis)
        client_redis.delete(queue, f"_kombu.binding.{queue}")
        client_redis.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
