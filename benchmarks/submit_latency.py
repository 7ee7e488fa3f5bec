"""API time of one ``POST /v1/jobs`` (and one ``GET /v1/jobs/{id}``), in process, one at a time:
wall time and this process's CPU time (the figure that does not grow with other load on the machine).

The app (``api.app.create_app``) runs in this process behind httpx's ASGI transport on a fresh
PostgreSQL database (``seakeep_bench_<random>``, dropped at the end) and its own Redis queue
(db 14, deleted at the end), so the figures are the API's own time: routing, validation,
authentication, the database round trips and the enqueue, without a network or a second
process. Each POST is a distinct case (the tiny Wigley case of ``benchmarks/load.py``), so none
is answered by the reuse of an identical job; the hull's numbers are the same in each (a geometry
that passed the check is remembered, ``api.hulls.service.require_valid_geometry``) unless
``--distinct-hulls`` varies the draft (every POST then runs the check). ``--keyed`` sends each POST with an
``Idempotency-Key``. ``--profile`` prints where the time goes (cProfile, cumulative, of ``--n``
POSTs): for it the sync routes and dependencies run inline in the event loop's thread instead of
anyio's thread pool, so that one profiler sees the whole request.

Per call it prints the wall time, the CPU time of the whole process (app + httpx's in-process
client), the API's own CPU time (measured around the ASGI app only: the figure of the 5 ms
target), the SQL statements sent (``before_cursor_execute``) and the pool checkouts (each one a
``pool_pre_ping`` round trip on PostgreSQL).

    .venv/bin/python benchmarks/submit_latency.py [--n 200] [--keyed] [--profile] [--case examples/wigley3-case.json]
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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]

import anyio.to_thread  # noqa: E402
import httpx  # noqa: E402
import redis as redis_lib  # noqa: E402
from sqlalchemy import event  # noqa: E402

import machine_speed  # noqa: E402
from load import admin_connection, tiny_wigley  # noqa: E402


@dataclass
class Counters:
    """What the app did during the current call: its CPU seconds, SQL statements, pool checkouts."""

    api_cpu: float = 0.0
    statements: int = 0
    checkouts: int = 0


@dataclass
class Samples:
    """Per call: wall s, process CPU s, API CPU s, statements, checkouts."""

    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    api_cpu: list[float] = field(default_factory=list)
    statements: list[int] = field(default_factory=list)
    checkouts: list[int] = field(default_factory=list)


def counting(app: Any, engine: Any, counters: Counters) -> Any:
    """``app`` wrapped so that ``counters`` gets its CPU time, and ``engine``'s statements and checkouts."""
    event.listen(engine, "before_cursor_execute", lambda *a: setattr(counters, "statements", counters.statements + 1))
    event.listen(engine.pool, "checkout", lambda *a: setattr(counters, "checkouts", counters.checkouts + 1))

    async def wrapped(scope: Any, receive: Any, send: Any) -> None:
        # one request at a time: the process's CPU during the app call is the app's (the sync
        # parts run on anyio's threads, which process_time counts too)
        cpu = time.process_time()
        try:
            await app(scope, receive, send)
        finally:
            counters.api_cpu += time.process_time() - cpu

    return wrapped


async def timed(client: httpx.AsyncClient, counters: Counters, samples: Samples, method: str, url: str,
                **kwargs: Any) -> httpx.Response:
    counters.api_cpu, counters.statements, counters.checkouts = 0.0, 0, 0
    start, cpu = time.perf_counter(), time.process_time()
    response = await client.request(method, url, **kwargs)
    samples.wall.append(time.perf_counter() - start)
    samples.cpu.append(time.process_time() - cpu)
    samples.api_cpu.append(counters.api_cpu)
    samples.statements.append(counters.statements)
    samples.checkouts.append(counters.checkouts)
    return response


async def measure(app: Any, engine: Any, key: str, bodies: list[dict], case: Any, keyed: bool,
                  profiler: cProfile.Profile | None) -> dict[str, Samples]:
    """Wall, CPU, statements and checkouts of each POST, then of a GET of each job, one request at a time."""
    counters = Counters()
    transport = httpx.ASGITransport(app=counting(app, engine, counters))
    async with httpx.AsyncClient(transport=transport, base_url="http://bench",
                                 headers={"Authorization": f"Bearer {key}"}) as client:
        for i in range(10):  # warm-up: imports, connection pool, the broker connection
            (await client.post("/v1/jobs", json=case(-1 - i))).raise_for_status()
        posts, gets, ids = Samples(), Samples(), []
        for n, body in enumerate(bodies):
            content = json.dumps(body).encode()  # encoded outside the timing: the client's work
            headers = {"Content-Type": "application/json"}
            if keyed:
                headers["Idempotency-Key"] = f"latency-{n}"
            if profiler:
                profiler.enable()
            response = await timed(client, counters, posts, "POST", "/v1/jobs", content=content, headers=headers)
            if profiler:
                profiler.disable()
            assert response.status_code == 202, response.text
            ids.append(response.json()["id"])
        for job_id in ids:
            (await timed(client, counters, gets, "GET", f"/v1/jobs/{job_id}")).raise_for_status()
    return {"POST /v1/jobs" + (" keyed" if keyed else ""): posts, "GET /v1/jobs/{id}": gets}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--n", type=int, default=200, help="POSTs timed (default %(default)s)")
    parser.add_argument("--case", help="a case file instead of the tiny Wigley case (its hull name is varied)")
    parser.add_argument("--keyed", action="store_true", help="send each POST with an Idempotency-Key")
    parser.add_argument("--distinct-hulls", action="store_true",
                        help="vary the draft too, so that every geometry is checked (the cold path)")
    parser.add_argument("--profile", action="store_true", help="cProfile the POSTs, print the top functions")
    parser.add_argument("--sort", default="cumulative", help="profile order: cumulative or tottime")
    parser.add_argument("--dump", help="with --profile: also write the pstats file here")
    parser.add_argument("--pg", default=os.environ.get("SEAKEEP_TEST_PG_SERVER", "127.0.0.1:5432"))
    parser.add_argument("--redis", default="redis://127.0.0.1:6379/14")
    args = parser.parse_args(argv)

    from api.app import create_app
    from api.auth.keys import create_key
    from api.db.migrate import upgrade
    from api.db.session import dispose_engines, get_engine, session_scope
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
            doc = tiny_wigley(f"latency-{i}") if base_case is None else {
                **base_case, "hull": {**base_case["hull"], "name": f"latency-{i}"}}
            if args.distinct_hulls:  # another draft: a geometry the submission check has not seen
                doc["hull"]["draft"] = doc["hull"]["draft"] * (1 + 1e-6 * (i + 20))
            return doc

        bodies = [case(i) for i in range(args.n)]
        profiler = cProfile.Profile(time.process_time) if args.profile else None  # CPU time: waits for the database are not the API's cost
        if profiler:
            async def inline(func, *fargs, **_):  # type: ignore[no-untyped-def]
                return func(*fargs)

            anyio.to_thread.run_sync = inline  # starlette and fastapi look it up at each call
        app = create_app(settings)
        timings = asyncio.run(measure(app, get_engine(url), key, bodies, case, args.keyed, profiler))
        print(f"# {args.n} POSTs of {'the tiny Wigley case' if base_case is None else args.case} "
              f"({len(json.dumps(bodies[0]))} bytes), in process, PostgreSQL + Redis on loopback; "
              f"load average {os.getloadavg()[0]:.2f}")
        print(f"# {machine_speed.describe()}")
        print("# wall: the whole call (includes the database's and Redis's time, and any other load on the "
              "machine); cpu: this process's CPU time (the app and httpx's in-process client); api cpu: the "
              "app's own CPU time; sql: statements sent; checkouts: pool checkouts (each a pre-ping)")
        for label, got in timings.items():
            q = statistics.quantiles(got.wall, n=100, method="inclusive")
            print(f"{label:<20} wall median {1000 * statistics.median(got.wall):6.2f} ms  p90 {1000 * q[89]:6.2f} ms  "
                  f"p99 {1000 * q[98]:6.2f} ms   cpu median {1000 * statistics.median(got.cpu):6.2f} ms   "
                  f"api cpu median {1000 * statistics.median(got.api_cpu):6.2f} ms   "
                  f"sql {statistics.median(got.statements):g}  checkouts {statistics.median(got.checkouts):g}")
        if profiler:
            stats = pstats.Stats(profiler).strip_dirs().sort_stats(args.sort)
            stats.print_stats(45)
            if args.dump:
                stats.dump_stats(args.dump)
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
