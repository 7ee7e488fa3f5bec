"""``Idempotency-Key`` on PostgreSQL (READ COMMITTED, real connections): the scenarios of
tests/unit/test_api_idempotency.py (SQLite there), loaded from that file so that both databases
run the same steps, and many keyed POSTs at once through the app on one connection pool.

Issue 13, defect 1: a keyed POST used to hold its request's connection while claiming the key on
a second one; 15 or more at once (pool 5 + 10) waited out the pool timeout (46 x 500 in 200).
Defect 2: a retry after an API crash between the job's commit and the key's answer made a second
job. Both are shown here against the real database."""
from __future__ import annotations

import asyncio
import time
from datetime import timedelta

import httpx
import pytest
from sqlalchemy import func, select
from unit_scenarios import load_unit_module

from api.db.models import IdempotencyKey, Job
from api.db.session import session_scope
from api.jobs import idempotency

pytestmark = pytest.mark.integration

races = load_unit_module("test_api_idempotency.py")  # the same steps as the SQLite test

#: Concurrent keyed POSTs: twice the 15 connections of the default pool (5 + 10 overflow).
CLIENTS = 30


def test_a_retry_after_a_crash_between_commit_and_answer_replays_the_job_on_postgresql(settings_pg, owner):
    races.retry_after_a_crash_replays_the_job(settings_pg, owner)


def test_a_concurrent_request_with_the_same_key_replays_the_first_answer_on_postgresql(settings_pg, owner):
    races.concurrent_request_with_the_same_key_replays(settings_pg, owner)


def test_an_expired_key_is_taken_over_by_one_request_only_on_postgresql(settings_pg, owner):
    races.expired_key_is_taken_over_once(settings_pg, owner)


def test_many_concurrent_keyed_posts_share_the_pool_without_waiting_for_each_other(settings_pg, owner, auth,
                                                                                   make_case):
    """30 keyed POSTs at once (25 keys, 5 of them sent twice at the same moment) and 30 GETs: every
    POST answers 202 with one job per key, the repeated keys replay it; nothing waits for the pool
    timeout (30 s), GETs answer meanwhile."""
    from api.app import create_app

    app = create_app(settings_pg)
    keys = [f"k-{i}" for i in range(CLIENTS - 5)] + [f"k-{i}" for i in range(5)]

    async def run() -> tuple[list[httpx.Response], list[httpx.Response], float]:
        transport = httpx.ASGITransport(app=app)
        async with httpx.AsyncClient(transport=transport, base_url="http://seakeep", timeout=60) as client:
            first = await client.post("/v1/jobs", json={**make_case(), "force": True}, headers=auth)
            started = time.perf_counter()
            posts = [client.post("/v1/jobs", json={**make_case(), "force": True},
                                 headers={**auth, "Idempotency-Key": key}) for key in keys]
            gets = [client.get(f"/v1/jobs/{first.json()['id']}", headers=auth) for _ in range(CLIENTS)]
            answers = await asyncio.gather(*posts, *gets)
            return answers[:len(posts)], answers[len(posts):], time.perf_counter() - started

    async def lifespan_run():
        async with app.router.lifespan_context(app):
            return await run()

    posts, gets, elapsed = asyncio.run(lifespan_run())
    print(f"\n{len(posts)} keyed POSTs + {len(gets)} GETs at once: {elapsed:.2f} s in all")
    assert [r.status_code for r in posts] == [202] * len(posts), [r.text for r in posts if r.status_code != 202]
    assert all(r.status_code == 200 for r in gets)
    by_key: dict[str, set[str]] = {}
    for key, r in zip(keys, posts):
        by_key.setdefault(key, set()).add(r.json()["id"])
    assert all(len(ids) == 1 for ids in by_key.values())  # a repeated key answered with the same job
    with session_scope(settings_pg) as session:
        jobs = session.scalar(select(func.count()).select_from(Job).where(Job.owner == owner))
        answered = session.scalar(select(func.count()).select_from(IdempotencyKey).where(
            IdempotencyKey.owner == owner, IdempotencyKey.response_status == 202))
    assert (jobs, answered) == (len(by_key) + 1, len(by_key))
    assert elapsed < 20.0  # the pool timeout is 30 s: nothing waited for it (measured ~2 s here)


def test_the_sweeper_deletes_expired_keys_in_batches_on_postgresql(settings_pg, owner):
    for key, age in (("old-1", 10.0), ("old-2", 20.0), ("old-3", 30.0), ("fresh", -60.0)):
        with session_scope(settings_pg) as session:
            session.add(IdempotencyKey(owner=owner, key=key, request_hash="h",
                                       created_at=idempotency.expired_before(settings_pg) - timedelta(seconds=age)))
    for _ in range(100):  # other tests' expired keys share the table: pass after pass, 2 rows each
        if idempotency.delete_expired(settings_pg, batch=2, max_batches=1) < 2:
            break
    with session_scope(settings_pg) as session:
        assert set(session.scalars(select(IdempotencyKey.key).where(IdempotencyKey.owner == owner))) == {"fresh"}
