"""Load benchmark of the production shape: submit and status calls from concurrent clients.

Starts its own stack on this machine and tears it down at the end (bounded in time):

- a fresh PostgreSQL database ``seakeep_bench_<random>`` on ``--pg`` (trust auth, user postgres,
  else root), migrated to the head revision, dropped at the end;
- its own broker queue (``SEAKEEP_QUEUE_NAME=seakeep-bench-<random>``) on ``--redis`` (db 14 by
  default), its keys deleted at the end;
- ``seakeep serve --no-worker`` (uvicorn) on a free loopback port and ``--workers`` Celery
  workers (``seakeep worker --pool solo``), each a process this script started and stops by pid.

Then, for each mode (without and with ``Idempotency-Key``; with a key every POST is sent a
second time, a client retry that must replay the same job), ``--clients`` asyncio clients
(httpx.AsyncClient) submit ``--jobs`` distinct tiny Wigley cases in one of two client models:

- ``--model poll`` (default; the model of issue 13's latency targets): each client submits a
  case, polls its status (``GET /v1/jobs/{id}``) at the ``Retry-After`` the API sends with a job
  that is not final (1 s; ``--poll-interval`` to set another) until it is final, then submits its
  next case. The request rate is then what 20 such users offer, well below what the API can serve.
  The clients start one after another over ``--ramp`` s (default 1 s; 0: all in the same
  millisecond, a thundering herd whose first round queues 20 POSTs deep).
- ``--model saturate``: each POST followed at once by one GET, back to back, no think time; the
  jobs are polled until final afterwards. A saturated closed loop: by Little's law every call's
  latency is then clients / throughput, whatever the code does, so its latencies say how fast the
  API drains a burst (its throughput), not what a user waits under normal load.

Printed: per call the count, rate, p50/p99/max latency and status codes, the offered request rate,
and the check that no job was lost or doubled (one ``jobs`` row per case body and per key, every
job succeeded with one result). Measures; never passes or fails.

    .venv/bin/python benchmarks/load.py [--clients 20] [--jobs 200] [--workers 2] [--model poll|saturate] [--ramp 1]
"""
from __future__ import annotations

import argparse
import asyncio
import copy
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import uuid
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import httpx  # noqa: E402
import machine_speed  # noqa: E402
import psycopg  # noqa: E402
import redis as redis_lib  # noqa: E402

FINAL = {"succeeded", "failed", "cancelled"}


def tiny_wigley(tag: str) -> dict[str, Any]:
    """The Wigley III example case cut to one speed and four frequencies; ``tag`` names the hull,
    so that each submission is a distinct case (no reuse of an identical earlier job)."""
    case = json.loads((ROOT / "examples" / "wigley3-case.json").read_text())
    case["hull"]["name"] = f"wigley-bench-{tag}"
    case["conditions"] = {"speeds": [1.085], "headings_deg": [180], "omegas": [3.0, 5.0, 7.0, 9.0]}
    return case


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# --- the stack --------------------------------------------------------------------------------

def admin_connection(server: str) -> tuple[psycopg.Connection, str]:
    errors = []
    for user in ("postgres", "root"):
        try:
            return psycopg.connect(f"postgresql://{user}@{server}/postgres", autocommit=True, connect_timeout=5), user
        except psycopg.OperationalError as exc:
            errors.append(f"{user}: {exc}")
    raise SystemExit(f"PostgreSQL at {server} is not reachable: {'; '.join(errors)}")


@dataclass
class Stack:
    """The database, queue, API and workers of one run (each torn down by :meth:`close`)."""

    pg_server: str
    redis_url: str
    n_workers: int
    api_workers: int = 1
    idle_workers: bool = False
    name: str = field(default_factory=lambda: uuid.uuid4().hex[:10])
    procs: list[subprocess.Popen[bytes]] = field(default_factory=list)
    logs: Path = field(default_factory=lambda: Path(tempfile.mkdtemp(prefix="seakeep-load-")))
    database_url: str = ""
    base: str = ""

    @property
    def queue(self) -> str:
        return f"seakeep-bench-{self.name}"

    def env(self) -> dict[str, str]:
        inherited = {k: v for k, v in os.environ.items() if not k.startswith("SEAKEEP_")}
        return {**inherited, "PYTHONUNBUFFERED": "1", "SEAKEEP_HOME": str(self.logs / "home"),
                "SEAKEEP_DATABASE_URL": self.database_url, "SEAKEEP_BROKER_URL": self.redis_url,
                "SEAKEEP_QUEUE_NAME": self.queue, "SEAKEEP_EMBEDDED_WORKER": "false",
                "SEAKEEP_LOG_LEVEL": "warning"}

    def start(self) -> str:
        """Create and migrate the database, start the API and the workers; return an admin key."""
        from api.auth.keys import create_key
        from api.db.migrate import upgrade
        from api.db.session import session_scope
        from api.settings import Settings

        conn, user = admin_connection(self.pg_server)
        with conn:
            conn.execute(f'CREATE DATABASE "seakeep_bench_{self.name}"')
        self.database_url = f"postgresql+psycopg://{user}@{self.pg_server}/seakeep_bench_{self.name}"
        upgrade(self.database_url)
        settings = Settings(home=self.logs / "home", database_url=self.database_url, broker_url=self.redis_url,
                            queue_name=self.queue, embedded_worker=False)
        with session_scope(settings) as session:
            key = create_key(session, "bench", ["jobs:read", "jobs:write"], "load benchmark")
        port = free_port()
        self.base = f"http://127.0.0.1:{port}"
        self._spawn([sys.executable, "-m", "seakeep.cli", "serve", "--no-worker", "--port", str(port),
                     "--workers", str(self.api_workers)], "api")
        for n in range(self.n_workers):
            self._spawn([sys.executable, "-m", "seakeep.cli", "worker", "--pool", "solo", "--concurrency", "1",
                         "--loglevel", "warning", "--hostname", f"bench{n}-{self.name}@%h"], f"worker-{n}")
            if self.idle_workers:  # before the worker starts its threads: they inherit the policy
                os.sched_setscheduler(self.procs[-1].pid, os.SCHED_IDLE, os.sched_param(0))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if httpx.get(self.base + "/readyz", timeout=2).status_code == 200:
                    return key
            except httpx.HTTPError:
                pass
            if any(p.poll() is not None for p in self.procs):
                break
            time.sleep(0.2)
        raise SystemExit(f"the API did not become ready; logs in {self.logs}")

    def _spawn(self, argv: list[str], name: str) -> None:
        # A process group of its own (killed as a group), not a session: with the kernel's
        # sched_autogroup_enabled=1 a new session is a scheduling group of its own, and the
        # workers' nice (SEAKEEP_WORKER_NICE) would not lower them against the API across groups.
        log = open(self.logs / f"{name}.log", "ab")  # noqa: SIM115 - lives as long as the process
        self.procs.append(subprocess.Popen(argv, cwd=ROOT, env=self.env(), stdout=log, stderr=subprocess.STDOUT,
                                           stdin=subprocess.DEVNULL, process_group=0))

    def rows(self, sql: str) -> list[tuple[Any, ...]]:
        with psycopg.connect(self.database_url.replace("+psycopg", "")) as conn:
            return conn.execute(sql).fetchall()

    def close(self) -> None:
        for proc in self.procs:  # only the groups this script started, by pid
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGTERM)
        for proc in self.procs:
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        if self.database_url:
            from api.db.session import dispose_engines

            dispose_engines()
            conn, _ = admin_connection(self.pg_server)
            with conn:
                conn.execute(f'DROP DATABASE IF EXISTS "seakeep_bench_{self.name}" WITH (FORCE)')
        client = redis_lib.Redis.from_url(self.redis_url)
        client.delete(self.queue, f"_kombu.binding.{self.queue}")
        client.close()


# --- the clients ------------------------------------------------------------------------------

@dataclass
class Calls:
    """Latencies (s) and status codes of one kind of call."""

    seconds: list[float] = field(default_factory=list)
    codes: dict[str, int] = field(default_factory=dict)

    def add(self, seconds: float, code: str) -> None:
        self.seconds.append(seconds)
        self.codes[code] = self.codes.get(code, 0) + 1


async def timed(calls: Calls, request: Any) -> httpx.Response | None:
    start = time.perf_counter()
    try:
        response = await request
    except httpx.HTTPError as exc:
        calls.add(time.perf_counter() - start, type(exc).__name__)
        return None
    calls.add(time.perf_counter() - start, str(response.status_code))
    return response


async def submit(http: httpx.AsyncClient, post: Calls, mode: str, i: int, ids: dict[str, str]) -> httpx.Response | None:
    """POST case ``i`` (keyed mode: with an Idempotency-Key, then once more as a client retry that
    must replay the same job); its accepted answer, recorded in ``ids``, or None."""
    tag = f"{mode}-{i}"
    body = tiny_wigley(tag)
    headers = {"Idempotency-Key": f"bench-{tag}"} if mode == "keyed" else {}
    response = await timed(post, http.post("/v1/jobs", json=body, headers=headers))
    if response is None or response.status_code not in (200, 202):
        return None
    ids[tag] = response.json()["id"]
    if mode == "keyed":  # a client retry of the same request: must replay the same job
        again = await timed(post, http.post("/v1/jobs", json=copy.deepcopy(body), headers=headers))
        if again is not None and again.status_code in (200, 202) and again.json()["id"] != ids[tag]:
            ids[tag + "-retry"] = again.json()["id"]
    return response


#: Every call's client-side latency includes the time the clients' own event loop (one process, on
#: the same 2 CPUs as the API) took to get to it; this probe measures that lag so the report can
#: tell the API's tail from the client's.
LAG_PROBE_S = 0.01
#: Clients start one after another over this many seconds (``--ramp``; locust's spawn rate), as
#: users do: with all of them starting in the same millisecond every call of the first round
#: queues behind the others (20 POSTs at once: the last waits ~20 x 4 ms).
RAMP_S = 1.0


async def probe_lag(lag: Calls) -> None:
    """Record how late a ``LAG_PROBE_S`` sleep of the clients' event loop wakes, s, until cancelled."""
    while True:
        start = time.perf_counter()
        await asyncio.sleep(LAG_PROBE_S)
        lag.add(time.perf_counter() - start - LAG_PROBE_S, "lag")


async def run_clients(base: str, key: str, n_clients: int, n_jobs: int, deadline: float,
                      one_case: Callable[[httpx.AsyncClient, int], Awaitable[None]], ramp: float,
                      lag: Calls) -> float:
    """``n_clients`` clients, started one after another over ``ramp`` s, each taking the next of cases 0..``n_jobs``-1 and running
    ``one_case(http, i)`` for it until none is left (or the deadline); the wall time, s.
    The clients' event-loop lag meanwhile goes to ``lag``."""
    work = asyncio.Queue[int]()
    for i in range(n_jobs):
        work.put_nowait(i)

    async def client(http: httpx.AsyncClient, k: int) -> None:
        await asyncio.sleep(ramp * k / n_clients)
        while not work.empty() and time.monotonic() < deadline:
            await one_case(http, work.get_nowait())

    limits = httpx.Limits(max_connections=n_clients, max_keepalive_connections=n_clients)
    async with httpx.AsyncClient(base_url=base, headers={"Authorization": f"Bearer {key}"}, timeout=60,
                                 limits=limits) as http:
        probe = asyncio.create_task(probe_lag(lag))
        start = time.perf_counter()
        await asyncio.gather(*(client(http, k) for k in range(n_clients)))
        wall = time.perf_counter() - start
        probe.cancel()
        return wall


async def run_mode(base: str, key: str, mode: str, n_clients: int, n_jobs: int,
                   deadline: float, ramp: float, lag: Calls) -> tuple[Calls, Calls, float, dict[str, str]]:
    """Saturation: ``n_clients`` clients submit ``n_jobs`` cases back to back, each POST followed
    by one GET, no think time (a closed loop: every call waits for all the others')."""
    post, get = Calls(), Calls()
    ids: dict[str, str] = {}  # case tag -> job id of its first answer

    async def one_case(http: httpx.AsyncClient, i: int) -> None:
        response = await submit(http, post, mode, i, ids)
        if response is not None:
            await timed(get, http.get(f"/v1/jobs/{response.json()['id']}"))

    wall = await run_clients(base, key, n_clients, n_jobs, deadline, one_case, ramp, lag)
    return post, get, wall, ids


async def run_polling(base: str, key: str, mode: str, n_clients: int, n_jobs: int, deadline: float,
                      interval: float | None, ramp: float, lag: Calls) -> tuple[Calls, Calls, float, dict[str, str], dict[str, str]]:
    """The client model of the targets: each of ``n_clients`` clients submits a case, polls its
    status every ``interval`` s (None: the ``Retry-After`` the API sends with a job that is not
    final, else 0.5 s) until it is final, then submits the next; ``n_jobs`` cases in all.
    Returns the POST and GET calls, the wall time, the ids and each job's last status."""
    post, get = Calls(), Calls()
    ids: dict[str, str] = {}
    status: dict[str, str] = {}

    async def one_case(http: httpx.AsyncClient, i: int) -> None:
        response = await submit(http, post, mode, i, ids)
        if response is None:
            return
        job = response.json()
        while job["status"] not in FINAL and time.monotonic() < deadline:
            await asyncio.sleep(interval if interval is not None else float(response.headers.get("Retry-After", 0.5)))
            polled = await timed(get, http.get(f"/v1/jobs/{job['id']}"))
            if polled is not None and polled.status_code == 200:
                response, job = polled, polled.json()
        status[job["id"]] = job["status"]

    wall = await run_clients(base, key, n_clients, n_jobs, deadline, one_case, ramp, lag)
    return post, get, wall, ids, status


async def wait_final(base: str, key: str, ids: list[str], deadline: float, n_clients: int) -> tuple[Calls, dict[str, str]]:
    """Poll every job until it is final (or the deadline); its last status per id."""
    polls, status = Calls(), {i: "?" for i in ids}
    async with httpx.AsyncClient(base_url=base, headers={"Authorization": f"Bearer {key}"}, timeout=30) as http:
        sem = asyncio.Semaphore(n_clients)

        async def poll(job_id: str) -> None:
            while time.monotonic() < deadline:
                async with sem:
                    response = await timed(polls, http.get(f"/v1/jobs/{job_id}"))
                if response is not None and response.status_code == 200:
                    status[job_id] = response.json()["status"]
                    if status[job_id] in FINAL:
                        return
                await asyncio.sleep(0.5)

        await asyncio.gather(*(poll(i) for i in ids))
    return polls, status


# --- the report -------------------------------------------------------------------------------

#: The API's request-latency histogram (api.health.metrics), as scraped from /metrics.
HISTOGRAM = "seakeep_http_request_duration_seconds_bucket"
SERVER_ROUTES = (("POST", "/v1/jobs"), ("GET", "/v1/jobs/{job_id}"))


def server_buckets(base: str) -> dict[tuple[str, str, float], float]:
    """Cumulative counts of the API's own latency histogram per (method, route, upper bound s),
    all statuses together (one API process: with several, the scrape sees one of them)."""
    counts: dict[tuple[str, str, float], float] = {}
    for line in httpx.get(base + "/metrics", timeout=10).text.splitlines():
        if not line.startswith(HISTOGRAM + "{"):
            continue
        labels, value = line[len(HISTOGRAM) + 1:].rsplit("} ", 1)
        fields = dict(part.split("=", 1) for part in labels.split(","))
        fields = {k: v.strip('"') for k, v in fields.items()}
        key = (fields["method"], fields["route"], float(fields["le"]))
        counts[key] = counts.get(key, 0.0) + float(value)
    return counts


def server_row(before: dict[tuple[str, str, float], float], after: dict[tuple[str, str, float], float]) -> str:
    """Share of each route's requests the API itself answered within 5, 10, 25, 50 and 250 ms
    (its histogram's buckets; from the middleware's start to the last byte handed to uvicorn)."""
    parts = []
    for method, route in SERVER_ROUTES:
        delta = {le: after.get((m, r, le), 0.0) - before.get((m, r, le), 0.0)
                 for (m, r, le) in after if (m, r) == (method, route)}
        total = delta.get(float("inf"), 0.0)
        if total:
            shares = " ".join(f"<={1000 * le:g}ms {100 * delta.get(le, 0.0) / total:.1f}%"
                              for le in (0.005, 0.01, 0.025, 0.05, 0.25))
            parts.append(f"{method} {shares}")
    return "#   in the API (its histogram): " + "; ".join(parts)


def quantile(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    if len(values) == 1:
        return values[0]
    return statistics.quantiles(values, n=100, method="inclusive")[round(q * 100) - 1]


def row(name: str, calls: Calls, wall: float) -> str:
    codes = " ".join(f"{c}x{n}" for c, n in sorted(calls.codes.items()))
    return (f"{name:<22} {len(calls.seconds):>6} {len(calls.seconds) / wall:>8.1f} "
            f"{1000 * quantile(calls.seconds, 0.5):>9.1f} {1000 * quantile(calls.seconds, 0.99):>9.1f} "
            f"{1000 * max(calls.seconds, default=float('nan')):>9.1f}  {codes}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--clients", type=int, default=20, help="concurrent clients (default %(default)s)")
    parser.add_argument("--jobs", type=int, default=200, help="distinct cases per mode (default %(default)s)")
    parser.add_argument("--workers", type=int, default=2, help="Celery workers (default %(default)s)")
    parser.add_argument("--api-workers", type=int, default=1, help="API processes, seakeep serve --workers "
                        "(default %(default)s)")
    parser.add_argument("--modes", default="plain,keyed", help="plain, keyed or both (default %(default)s)")
    parser.add_argument("--model", choices=("poll", "saturate"), default="poll",
                        help="poll: each client submits, polls until final, then submits the next (the targets' "
                        "model); saturate: back-to-back POST + GET, no think time (default %(default)s)")
    parser.add_argument("--idle-workers", action="store_true",
                        help="run the workers under SCHED_IDLE (Linux): they take only CPU time no other process wants")
    parser.add_argument("--warmup", type=int, default=20,
                        help="cases submitted (poll model) before the measured modes, reported apart (default %(default)s)")
    parser.add_argument("--poll-interval", type=float, default=None,
                        help="poll model: s between status calls (default: the API's Retry-After)")
    parser.add_argument("--ramp", type=float, default=RAMP_S,
                        help="s over which the clients start, one after another (0: all at once; default %(default)s)")
    parser.add_argument("--pg", default=os.environ.get("SEAKEEP_TEST_PG_SERVER", "127.0.0.1:5432"))
    parser.add_argument("--redis", default="redis://127.0.0.1:6379/14")
    parser.add_argument("--time-limit", type=float, default=300.0, help="whole run bound, s (default %(default)s)")
    args = parser.parse_args(argv)

    deadline = time.monotonic() + args.time_limit
    stack = Stack(args.pg, args.redis, args.workers, api_workers=args.api_workers, idle_workers=args.idle_workers)
    try:
        key = stack.start()
        print(f"# model {args.model}"
              + (f" (poll every {args.poll_interval:g} s)" if args.poll_interval else " (poll at Retry-After)"
                 if args.model == "poll" else "")
              + f", {args.clients} clients, {args.jobs} jobs per mode, {args.workers} workers, "
              f"{args.api_workers} API process(es), clients started over {args.ramp:g} s, {os.cpu_count()} CPUs, "
              f"load average "
              f"{os.getloadavg()[0]:.2f} at the start; logs in {stack.logs}")
        print(f"# {machine_speed.describe()}")
        print(f"{'call':<22} {'n':>6} {'per s':>8} {'p50 ms':>9} {'p99 ms':>9} {'max ms':>9}  status codes")
        all_ids: dict[str, str] = {}
        status: dict[str, str] = {}
        if args.warmup:  # a process just started: connections, caches, the workers' first solves
            post, get, wall, ids, final = asyncio.run(run_polling(stack.base, key, "warmup", args.clients,
                                                                  args.warmup, deadline, args.poll_interval, args.ramp,
                                                                  Calls()))
            all_ids.update(ids)
            status.update(final)
            print(row("POST warm-up", post, wall) + "  (not in the figures below)")
            print(row("GET warm-up", get, wall))
        for mode in args.modes.split(","):
            before = server_buckets(stack.base)
            lag = Calls()  # the clients' event-loop lag during this mode
            if args.model == "poll":
                post, get, wall, ids, final = asyncio.run(run_polling(stack.base, key, mode, args.clients, args.jobs,
                                                                      deadline, args.poll_interval, args.ramp, lag))
                status.update(final)
            else:
                post, get, wall, ids = asyncio.run(run_mode(stack.base, key, mode, args.clients, args.jobs, deadline,
                                                        args.ramp, lag))
            all_ids.update(ids)
            print(row(f"POST /v1/jobs {mode}", post, wall))
            print(row(f"GET /v1/jobs/{{id}} {mode}", get, wall))
            print(f"# {mode}: offered {(len(post.seconds) + len(get.seconds)) / wall:.1f} requests/s over {wall:.1f} s")
            print(server_row(before, server_buckets(stack.base)))
            print(f"#   the clients' event loop woke late by p50 {1000 * quantile(lag.seconds, 0.5):.1f} ms, "
                  f"p99 {1000 * quantile(lag.seconds, 0.99):.1f} ms, max "
                  f"{1000 * max(lag.seconds, default=float('nan')):.1f} ms (part of every call above)")
        if args.model == "saturate":  # the clients did not wait for their jobs: poll them until final
            start = time.perf_counter()
            polls, status = asyncio.run(wait_final(stack.base, key, sorted(set(all_ids.values())), deadline,
                                                   args.clients))
            print(row("GET while draining", polls, max(time.perf_counter() - start, 1e-9)))
            print(f"# drained in {time.perf_counter() - start:.1f} s")
        report_integrity(stack, args, all_ids, status)
        print(f"# load average {os.getloadavg()[0]:.2f} at the end")
    finally:
        stack.close()
    return 0


def report_integrity(stack: Stack, args: argparse.Namespace, ids: dict[str, str], status: dict[str, str]) -> None:
    """Lost: a job answered 200/202 without a row; doubled: a body or key with more than one row."""
    expected = args.jobs * len(args.modes.split(",")) + args.warmup
    rows = stack.rows("SELECT id, spec->'hull'->>'name', idempotency_key FROM jobs")
    in_db = {job_id for job_id, _, _ in rows}
    per_name: dict[str, int] = {}
    per_key: dict[str, int] = {}
    for _, name, key in rows:
        per_name[name] = per_name.get(name, 0) + 1
        if key is not None:
            per_key[key] = per_key.get(key, 0) + 1
    statuses = dict(stack.rows("SELECT status, count(*) FROM jobs GROUP BY 1"))
    results = stack.rows("SELECT count(*), count(DISTINCT job_id) FROM results")[0]
    answered = {t: i for t, i in ids.items() if not t.endswith("-retry")}
    print(f"# {expected} cases sent, {len(answered)} answered 200/202, {len(rows)} job rows; "
          f"LOST (answered, no row) {len(set(answered.values()) - in_db)}; "
          f"DOUBLED bodies {sum(1 for n in per_name.values() if n > 1)}, keys {sum(1 for n in per_key.values() if n > 1)}, "
          f"retries answered another job {len(ids) - len(answered)}")
    print(f"# statuses {statuses}; results {results[0]} rows for {results[1]} jobs; "
          f"not final at the end {sum(1 for s in status.values() if s not in FINAL)}")

if __name__ == "__main__":
    raise SystemExit(main())
