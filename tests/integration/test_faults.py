"""Faults on a real stack that the test owns: nothing lost, nothing doubled, no opaque errors
(issue 13, "What it must show"; docs/OPERATIONS.md has the figures these tests print).

Every service is a process started here on a free loopback port and killed by its own pid
(``fault_support``): a PostgreSQL cluster under a temp folder (one per module; one test stops
and starts it), a Redis server per test (with or without AOF), the API as a uvicorn
subprocess, ``seakeep worker`` processes. Settings are the production defaults (heartbeat
2 s, stale after 12 s, a sweep every 3 s) unless a test says otherwise. Each test prints what
it measured (``pytest -s`` shows it).
"""
from __future__ import annotations

import threading
import time
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import func, select

from api.auth.keys import create_key
from api.db.migrate import upgrade
from api.db.models import Job, Result
from api.db.session import dispose_engines, session_scope
from api.settings import Settings
from fault_support import ApiServer, FaultWorker, PostgresCluster, RedisServer
from worker_support import Workers, box_case, wait_until

pytestmark = [pytest.mark.integration, pytest.mark.slow]

FINISHED = ("succeeded", "failed", "cancelled")
#: Issue 13 item 6: an idle worker takes over a killed worker's job within this, s.
RECOVERY_LIMIT_S = 20.0


@pytest.fixture(scope="module")
def pg() -> Iterator[PostgresCluster]:
    cluster = PostgresCluster()
    try:
        yield cluster.start()
    finally:
        dispose_engines()
        try:
            cluster.stop("immediate")
        finally:
            cluster.remove()


class Stack:
    """The test's own Redis + API + workers on a fresh database of the module's cluster."""

    def __init__(self, pg: PostgresCluster, folder: Path, aof: bool = False) -> None:
        self.pg = pg
        self.folder = folder
        self.redis = RedisServer(folder / "redis", aof=aof).start()
        self.database_url = pg.create_database(f"faults_{uuid.uuid4().hex[:10]}")
        upgrade(self.database_url)
        self.settings = Settings(home=folder, database_url=self.database_url, broker_url=self.redis.url,
                                 queue_name="faults", embedded_worker=False)
        self.env = {"SEAKEEP_DATABASE_URL": self.database_url, "SEAKEEP_BROKER_URL": self.redis.url,
                    "SEAKEEP_QUEUE_NAME": "faults", "SEAKEEP_HOME": str(folder),
                    "SEAKEEP_EMBEDDED_WORKER": "false"}
        self.api = ApiServer(self.env, folder / "api.log").start()
        self.workers = Workers(self.env, folder, process_class=FaultWorker)
        self.owner = f"faults-{uuid.uuid4().hex[:8]}"
        with session_scope(self.settings) as session:
            key = create_key(session, self.owner, ["jobs:read", "jobs:write"], "faults")
        self.http = httpx.Client(base_url=self.api.base_url, headers={"Authorization": f"Bearer {key}"},
                                 timeout=10.0)

    def submit(self, case: dict[str, Any], **headers: str) -> str:
        r = self.http.post("/v1/jobs", json={**case, "force": True}, headers=headers)
        assert r.status_code == 202, r.text
        return str(r.json()["id"])

    def row(self, job_id: str) -> Job:
        with session_scope(self.settings) as session:
            return session.get(Job, job_id)

    def finished(self, job_id: str) -> Job | None:
        job = self.row(job_id)
        return job if job.status in FINISHED else None

    def results(self, job_ids: list[str]) -> dict[str, int]:
        with session_scope(self.settings) as session:
            return dict(session.execute(select(Result.job_id, func.count()).where(Result.job_id.in_(job_ids))
                                        .group_by(Result.job_id)).all())

    def logs(self) -> str:
        return f"{self.workers.logs()}\n--- api\n{self.api.log()[-3000:]}"

    def close(self) -> None:
        self.http.close()
        self.workers.close()
        self.api.kill()
        self.redis.kill()
        dispose_engines()


@pytest.fixture
def make_stack(pg: PostgresCluster, tmp_path: Path) -> Iterator[Any]:
    stacks: list[Stack] = []

    def make(**kwargs: Any) -> Stack:
        stacks.append(Stack(pg, tmp_path / f"stack-{len(stacks)}", **kwargs))
        return stacks[-1]

    yield make
    for stack in stacks:
        stack.close()


def holder_of(stack: Stack, job_id: str) -> FaultWorker:
    """The worker process (group) whose pool child runs the job (``jobs.worker`` = host/pid)."""
    import os

    pid = int(stack.row(job_id).worker.rsplit("/", 1)[1])
    group = os.getpgid(pid)
    return next(w for w in stack.workers.started if w.proc.pid == group)


def test_a_killed_worker_s_job_runs_again_on_an_idle_worker_within_20_s_exactly_once(make_stack):
    stack = make_stack()
    for _ in range(2):
        stack.workers.start(pool="prefork")  # the production pool: a main process + a child
    job_id = stack.submit(box_case(delay_s=1.5))  # 3 slowed checkpoints: 4.5 s a run
    wait_until(lambda: stack.row(job_id).status == "running", 20, "the job to start")
    time.sleep(1.0)  # mid-job, past a heartbeat
    holder = holder_of(stack, job_id)
    killed = time.monotonic()
    holder.kill()  # SIGKILL to the main process and its child: the machine is gone
    try:
        wait_until(lambda: stack.row(job_id).attempts == 2 and stack.row(job_id).status == "running",
                   RECOVERY_LIMIT_S + 10, "the job to run again")
    except AssertionError as exc:
        row = stack.row(job_id)
        raise AssertionError(f"{exc}: {row.status}, attempts {row.attempts}, {row.progress_message}\n"
                             f"{stack.logs()}") from None
    recovery = time.monotonic() - killed
    done = wait_until(lambda: stack.finished(job_id), 30, "the job to finish")
    print(f"\n[faults] worker SIGKILL mid-job: running again after {recovery:.1f} s "
          f"(limit {RECOVERY_LIMIT_S:g} s); status {done.status}, attempts {done.attempts}")
    assert done.status == "succeeded", stack.logs()
    assert done.attempts == 2 and stack.results([job_id]) == {job_id: 1}
    assert recovery < RECOVERY_LIMIT_S


def test_a_job_that_kills_its_worker_every_time_fails_after_max_attempts_with_a_clear_error(make_stack):
    stack = make_stack()
    worker = stack.workers.start(pool="prefork")
    case = box_case()
    case["analysis"]["options"]["test_kill_worker"] = True  # fault_support: SIGKILL at its first checkpoint
    started = time.monotonic()
    poison = stack.submit(case)
    done = wait_until(lambda: stack.finished(poison), 60, "the poison job to end")
    elapsed = time.monotonic() - started
    print(f"\n[faults] poison job: {done.status} after {done.attempts} attempts in {elapsed:.1f} s: "
          f"{done.error['detail']}")
    assert (done.status, done.attempts) == ("failed", 3), stack.logs()
    assert done.error["title"] == "Worker lost"
    assert "died on each of its 3 attempts" in done.error["detail"]
    assert stack.results([poison]) == {}
    # the worker's main process lived through it and runs the next job
    healthy = stack.submit(box_case())
    assert wait_until(lambda: stack.finished(healthy), 30, "a healthy job").status == "succeeded"
    assert worker.alive


@pytest.mark.parametrize("aof", [False, True], ids=["no-persistence", "aof"])
def test_a_redis_crash_while_jobs_are_queued_running_and_submitted_loses_and_doubles_nothing(make_stack, aof):
    stack = make_stack(aof=aof)
    stack.workers.start(pool="prefork")
    running = stack.submit(box_case(delay_s=1.5))
    wait_until(lambda: stack.row(running).status == "running", 20, "the first job to start")
    queued = [stack.submit(box_case()) for _ in range(5)]
    time.sleep(1.2)  # AOF fsyncs every second: what was acknowledged a second ago is on disk
    stack.redis.kill()
    during = [stack.submit(box_case()) for _ in range(3)]  # the broker is down: 202, sent later
    time.sleep(2.0)
    stack.redis.start()
    restarted = time.monotonic()
    jobs = [running, *queued, *during]
    wait_until(lambda: all(stack.finished(j) for j in jobs), 60, "every job to end")
    recovery = time.monotonic() - restarted
    rows = [stack.row(j) for j in jobs]
    print(f"\n[faults] Redis SIGKILL + restart ({'AOF' if aof else 'no persistence'}): "
          f"{len(jobs)} jobs (1 running, 5 queued, 3 submitted while down) all final "
          f"{recovery:.1f} s after the restart; statuses {sorted({r.status for r in rows})}, "
          f"attempts {sorted(r.attempts for r in rows)}")
    assert [r.status for r in rows] == ["succeeded"] * len(jobs), stack.logs()
    assert stack.results(jobs) == {j: 1 for j in jobs}


def test_a_postgresql_restart_answers_503_meanwhile_and_the_worker_s_final_write_waits_for_it(
        make_stack, pg):
    stack = make_stack()
    worker = stack.workers.start()
    job_id = stack.submit(box_case(delay_s=1.0))  # 3 s of work
    wait_until(lambda: stack.row(job_id).status == "running", 20, "the job to start")
    dispose_engines()  # this process's pooled connections are about to die with the server
    pg.stop()  # fast shutdown: every connection dropped; the job finishes while it is down
    try:
        r = stack.http.get(f"/v1/jobs/{job_id}")
        assert r.status_code == 503, r.text
        assert r.headers["content-type"].startswith("application/problem+json")
        assert r.json()["type"] == "urn:seakeep:problem:database-unavailable"
        assert str(pg.port) not in r.text and "postgres" not in r.text and "Traceback" not in r.text
        wait_until(lambda: "final write: the database is unreachable" in worker.log(), 20,
                   "the worker to retry its final write")
    finally:
        pg.start()
    back = time.monotonic()
    wait_until(lambda: stack.http.get(f"/v1/jobs/{job_id}").status_code == 200, 20, "the API to recover")
    api_recovery = time.monotonic() - back
    done = wait_until(lambda: stack.finished(job_id), 30, "the result to be written")
    write_recovery = time.monotonic() - back
    print(f"\n[faults] PostgreSQL stop/start: API 503 problem+json while down, 200 again {api_recovery:.1f} s "
          f"after the start; the job's final write retried and stored {write_recovery:.1f} s after it "
          f"(status {done.status}, attempts {done.attempts})")
    assert (done.status, done.attempts) == ("succeeded", 1), stack.logs()
    assert stack.results([job_id]) == {job_id: 1}


def test_api_killed_during_keyed_submissions_makes_no_duplicate_job(make_stack):
    """Clients retry each request (same Idempotency-Key) until they get an answer while the API
    is SIGKILLed and restarted twice: one job per key, whatever ``force`` says."""
    stack = make_stack()  # no worker: the jobs only have to exist once
    keys = [f"k-{i}-{uuid.uuid4().hex[:8]}" for i in range(32)]
    answers: dict[str, set[str]] = {k: set() for k in keys}
    retries = [0]
    lock = threading.Lock()

    def client(part: list[str]) -> None:
        with httpx.Client(base_url=stack.api.base_url, headers=stack.http.headers, timeout=5.0) as http:
            for key in part:
                n = keys.index(key)
                body = {**box_case(), "force": n % 2 == 0}
                body["conditions"]["omegas"] = [0.5, 1.0 + 0.01 * n]  # one case per key: no reuse
                deadline = time.monotonic() + 60
                while True:
                    try:
                        r = http.post("/v1/jobs", json=body, headers={"Idempotency-Key": key})
                        if r.status_code in (200, 201, 202):
                            with lock:
                                answers[key].add(r.json()["id"])
                            break
                        assert r.status_code in (409, 500, 502, 503), r.text  # in flight / crashed
                    except httpx.TransportError:
                        pass
                    with lock:
                        retries[0] += 1
                    assert time.monotonic() < deadline, f"no answer for {key}"
                    time.sleep(0.1)

    threads = [threading.Thread(target=client, args=(keys[i::4],)) for i in range(4)]
    for t in threads:
        t.start()
    for _ in range(2):
        time.sleep(0.6)
        stack.api.kill()
        stack.api.start()
    for t in threads:
        t.join(timeout=90)
    with session_scope(stack.settings) as session:
        jobs = session.scalars(select(Job.id).where(Job.owner == stack.owner)).all()
    print(f"\n[faults] API SIGKILL x2 during {len(keys)} keyed submissions (half force: true): "
          f"{len(jobs)} jobs, {retries[0]} client retries")
    assert all(len(ids) == 1 for ids in answers.values()), answers  # every retry: the same job
    # no job that a killed attempt made and its retry did not find: one job per key
    assert sorted(jobs) == sorted(next(iter(ids)) for ids in answers.values())
    assert len(jobs) == len(keys)
