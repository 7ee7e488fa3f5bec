"""Job-row transitions of the worker (worker.lifecycle, worker.tasks, worker.sweeper).

Run on the embedded database (a migrated SQLite file), where no row lock exists and every
guarantee rests on the conditional UPDATEs: a finished job delivered again does nothing,
a job held by a live worker is left alone, a presumed-lost worker that comes back cannot
record a second result, and the sweeper re-queues or fails lost jobs by the rules of its
docstring. The same code on PostgreSQL is exercised by tests/integration/test_worker_*.py.
"""
from __future__ import annotations

import socket
import threading
import time
from datetime import timedelta

import pytest
from sqlalchemy import func, select, update

from api.db.migrate import upgrade
from api.db.models import Job, Result, utcnow
from api.db.session import dispose_engines, session_scope
from api.settings import Settings
from worker import lifecycle, pipeline
from worker.sweeper import requeue_queued_after_s, sweep
from worker.tasks import execute_job

from test_worker_solve import box_case


@pytest.fixture
def settings(tmp_path) -> Settings:
    s = Settings(home=tmp_path, database_url=f"sqlite:///{tmp_path}/seakeep.db",
                 heartbeat_interval_s=0.1, heartbeat_stale_s=1.0, max_attempts=2)
    upgrade(s.database_url)
    yield s
    dispose_engines()


def add_job(settings: Settings, **values) -> str:
    with session_scope(settings) as session:
        job = Job(owner="alice", kind="frequency_domain", spec=box_case(), spec_hash="h",
                  max_attempts=settings.max_attempts, enqueued_at=utcnow(), **values)
        session.add(job)
        session.flush()
        return job.id


def row(settings: Settings, job_id: str) -> Job:
    with session_scope(settings) as session:
        return session.get(Job, job_id)


def results(settings: Settings, job_id: str) -> int:
    with session_scope(settings) as session:
        return session.scalar(select(func.count()).select_from(Result).where(Result.job_id == job_id))


def set_row(settings: Settings, job_id: str, **values) -> None:
    with session_scope(settings) as session:
        session.execute(update(Job).where(Job.id == job_id).values(**values))


def test_a_queued_job_runs_once_and_a_second_delivery_does_nothing(settings):
    job_id = add_job(settings)
    assert execute_job(job_id, settings) == "succeeded"
    first = row(settings, job_id)
    assert (first.status, first.attempts, first.progress) == ("succeeded", 1, 1.0)
    assert first.finished_at is not None and first.worker

    assert execute_job(job_id, settings) == "skipped"  # redelivery of a finished job
    again = row(settings, job_id)
    assert (again.status, again.attempts, again.finished_at) == ("succeeded", 1, first.finished_at)
    assert results(settings, job_id) == 1


def test_a_job_held_by_a_live_worker_is_left_alone_and_a_stale_one_is_taken_over(settings):
    job_id = add_job(settings)
    with session_scope(settings) as session:
        assert lifecycle.claim(session, job_id, "host-a/1", settings=settings).attempts == 1
    with session_scope(settings) as session:
        assert lifecycle.claim(session, job_id, "host-b/2", settings=settings) is None
    assert row(settings, job_id).worker == "host-a/1"

    set_row(settings, job_id, heartbeat_at=utcnow() - timedelta(seconds=5))  # host-a went silent
    with session_scope(settings) as session:
        taken = lifecycle.claim(session, job_id, "host-b/2", settings=settings)
    assert (taken.attempts, taken.worker) == (2, "host-b/2")


def test_a_presumed_lost_worker_that_comes_back_cannot_record_a_second_result(settings):
    job_id = add_job(settings)
    with session_scope(settings) as session:
        lifecycle.claim(session, job_id, "host-a/1", settings=settings)  # attempt 1
    set_row(settings, job_id, heartbeat_at=utcnow() - timedelta(seconds=5))
    with session_scope(settings) as session:
        lifecycle.claim(session, job_id, "host-b/2", settings=settings)  # attempt 2

    assert lifecycle.heartbeat(job_id, 0.5, "late", attempt=1, settings=settings) is True  # stop
    assert lifecycle.succeed(job_id, {"from": "a"}, attempt=1, settings=settings) is False
    assert lifecycle.succeed(job_id, {"from": "b"}, attempt=2, settings=settings) is True
    assert lifecycle.succeed(job_id, {"from": "b"}, attempt=2, settings=settings) is False
    assert results(settings, job_id) == 1
    with session_scope(settings) as session:
        assert session.scalar(select(Result.document).where(Result.job_id == job_id)) == {"from": "b"}


def test_a_queued_job_with_cancel_requested_is_cancelled_and_never_runs(settings):
    job_id = add_job(settings, cancel_requested=True)
    assert execute_job(job_id, settings) == "skipped"
    job = row(settings, job_id)
    assert (job.status, job.attempts) == ("cancelled", 0)
    assert results(settings, job_id) == 0


def test_cancelling_a_running_job_stops_it_at_the_next_checkpoint(settings, monkeypatch):
    reached: list[float] = []

    def slow_case(spec, progress):
        for i in range(200):
            progress(i / 200, f"step {i}")
            reached.append(i)
            time.sleep(0.02)
        return {"never": "stored"}

    monkeypatch.setattr(pipeline, "run_case_arrays", slow_case)
    job_id = add_job(settings)
    threading.Timer(0.3, set_row, (settings, job_id), {"cancel_requested": True}).start()
    assert execute_job(job_id, settings) == "cancelled"
    job = row(settings, job_id)
    assert job.status == "cancelled" and job.finished_at is not None
    assert results(settings, job_id) == 0
    # asked at ~0.3 s (step ~15); seen within one progress write (0.5 s) or heartbeat (0.1 s)
    assert 10 <= len(reached) < 60


def test_the_time_limit_fails_the_job_with_the_clear_error(settings, monkeypatch):
    def one_second_case(spec, progress):
        for i in range(50):
            progress(i / 50, f"step {i}")
            time.sleep(0.02)
        return {"never": "stored"}

    monkeypatch.setattr(pipeline, "run_case_arrays", one_second_case)
    limited = settings.model_copy(update={"job_time_limit_s": 0.2})
    job_id = add_job(settings)
    assert execute_job(job_id, limited) == "failed"
    job = row(settings, job_id)
    assert job.error["detail"] == "the analysis exceeded the time limit of 0.2 s"
    assert results(settings, job_id) == 0


def test_an_unexpected_error_fails_the_job_once_without_retry(settings, monkeypatch):
    def broken(spec, progress):
        raise RuntimeError("matrix is singular")

    monkeypatch.setattr(pipeline, "run_case_arrays", broken)
    job_id = add_job(settings)
    assert execute_job(job_id, settings) == "failed"
    job = row(settings, job_id)
    assert (job.status, job.attempts) == ("failed", 1)
    assert job.error["detail"] == ("internal error (RuntimeError) while running the analysis; "
                                   "the operators have the details")
    assert sweep(settings, send=lambda _id: pytest.fail("a failed job was re-sent")) == {
        "requeued_stale": 0, "failed_lost": 0, "cancelled": 0, "failed_time_limit": 0,
        "resent_queued": 0}


def test_a_result_over_the_size_cap_fails_the_job_saying_so_instead_of_leaving_it_running(
        settings, monkeypatch):
    """Review finding: a result the database refused escaped execute_job and left the row
    running (retried, then "worker lost"). The cap (Settings.max_result_bytes) is checked on
    the arrays' bytes plus the JSON of the rest."""
    settings = settings.model_copy(update={"max_result_bytes": 100})  # the box case's result is far larger
    job_id = add_job(settings)
    assert execute_job(job_id, settings) == "failed"
    job = row(settings, job_id)
    assert job.status == "failed" and results(settings, job_id) == 0
    assert job.error["detail"].startswith("the result could not be stored: the result document is ")


def test_an_error_while_storing_the_result_fails_the_job_without_leaking_the_message(settings, monkeypatch):
    def refused(*args, **kwargs):
        raise RuntimeError("value too long for index on db-internal.example")

    monkeypatch.setattr(lifecycle, "succeed", refused)
    job_id = add_job(settings)
    assert execute_job(job_id, settings) == "failed"
    job = row(settings, job_id)
    assert job.status == "failed" and "db-internal" not in job.error["detail"]
    assert job.error["detail"] == ("the result could not be stored: internal error (RuntimeError); "
                                   "the operators have the details")


def test_sweeper_requeues_a_stale_running_job_then_fails_it_after_max_attempts(settings):
    sent: list[str] = []
    job_id = add_job(settings)
    fresh = add_job(settings)
    for attempt, worker in enumerate(("host-a/1", "host-b/2"), start=1):
        with session_scope(settings) as session:
            assert lifecycle.claim(session, job_id, worker, settings=settings).attempts == attempt
        set_row(settings, job_id, heartbeat_at=utcnow() - timedelta(seconds=5))  # worker killed
        counts = sweep(settings, send=sent.append)
        if attempt < settings.max_attempts:
            assert counts["requeued_stale"] == 1 and sent == [job_id]
            job = row(settings, job_id)
            assert (job.status, job.attempts) == ("queued", attempt)  # attempts kept
    assert counts["failed_lost"] == 1 and sent == [job_id]  # not sent a second time
    job = row(settings, job_id)
    assert job.status == "failed"
    assert job.error["detail"] == ("the worker running the job died on each of its 2 attempts (killed, out of "
                                "memory or crashed); it is not tried again")
    assert row(settings, fresh).status == "queued"  # a job just enqueued is not touched


def test_sweeper_sends_never_sent_and_long_queued_jobs_and_leaves_live_ones(settings):
    sent: list[str] = []
    unsent = add_job(settings)
    set_row(settings, unsent, enqueued_at=None, created_at=utcnow() - timedelta(seconds=10))
    lost_message = add_job(settings)
    set_row(settings, lost_message, enqueued_at=utcnow() - timedelta(hours=1))
    live = add_job(settings)
    with session_scope(settings) as session:
        lifecycle.claim(session, live, "host-a/1", settings=settings)

    counts = sweep(settings, send=sent.append)
    assert sorted(sent) == sorted([unsent, lost_message])
    assert counts["resent_queued"] == 2
    assert row(settings, live).status == "running"
    assert sweep(settings, send=sent.append)["resent_queued"] == 0  # enqueued_at renewed


def _sends_over_two_hours(settings: Settings, monkeypatch) -> int:
    """Sweep every 30 s of a simulated 2 h while one job stays queued; count its sends."""
    from worker import sweeper

    start = utcnow()
    job_id = add_job(settings)
    set_row(settings, job_id, created_at=start, enqueued_at=start)
    sent: list[str] = []
    for step in range(1, 2 * 3600 // 30 + 1):
        monkeypatch.setattr(sweeper, "utcnow", lambda t=start + timedelta(seconds=30 * step): t)
        sweep(settings, send=sent.append)
    assert set(sent) == {job_id}
    return len(sent)


def test_a_job_waiting_in_a_redis_backlog_is_re_sent_with_exponential_back_off(settings, monkeypatch):
    """Review finding: every pass re-sent every job queued > 300 s, multiplying a backlog's
    messages. Redis with acks_late loses none, so the re-sends back off: each interval is at
    least as long as the job had been queued at its last send (~330, 360, 720, 1440, 2880 s
    on a 30 s sweep grid), i.e. 5 sends in 2 h instead of 21."""
    redis = settings.model_copy(update={"broker_url": "redis://127.0.0.1:1/0"})  # never contacted
    assert requeue_queued_after_s(redis) == 300.0
    assert _sends_over_two_hours(redis, monkeypatch) == 5


def test_on_the_embedded_sql_broker_a_queued_job_is_re_sent_every_requeue_interval(settings, monkeypatch):
    # kombu's SQL transport never redelivers the message of a killed worker: no back-off there;
    # a send is due once strictly older than 300 s, i.e. at the 330 s pass of the 30 s grid
    assert settings.is_embedded_broker
    assert _sends_over_two_hours(settings, monkeypatch) == 2 * 3600 // 330


def test_sweeper_fails_a_job_still_running_past_the_hard_time_limit(settings):
    # solo/threads pools enforce no hard limit: a job that keeps beating but never ends
    # (stuck in one long call) is failed once it has run longer than hard limit + staleness.
    job_id = add_job(settings)
    with session_scope(settings) as session:
        lifecycle.claim(session, job_id, "host-a/1", settings=settings)
    long_ago = utcnow() - timedelta(seconds=settings.job_hard_time_limit_s + 2 * settings.heartbeat_stale_s)
    set_row(settings, job_id, started_at=long_ago)  # heartbeat_at stays fresh
    assert sweep(settings, send=lambda _id: pytest.fail("re-sent"))["failed_time_limit"] == 1
    job = row(settings, job_id)
    assert job.status == "failed"
    assert job.error["detail"] == f"the analysis exceeded the time limit of {settings.job_time_limit_s:g} s"


def _hard_timeout_in_parent(monkeypatch, settings, job_id: str, child_pid: int) -> None:
    """What the prefork parent does when it kills child ``child_pid`` at task_time_limit:
    ``Request.on_timeout(soft=False)`` of the task's request class (Celery's own part, which
    marks the result backend and acks, is stubbed)."""
    from celery.worker.request import Request

    from worker import tasks

    assert tasks.run_job.Request is tasks.JobRequest
    monkeypatch.setattr(tasks, "get_settings", lambda: settings)
    monkeypatch.setattr(Request, "on_timeout", lambda self, soft, timeout: None)
    request = object.__new__(tasks.JobRequest)
    request._args, request.worker_pid = (job_id,), child_pid
    request.on_timeout(False, settings.job_hard_time_limit_s)


def test_a_hard_time_limit_kill_of_the_pool_child_fails_the_job_with_the_same_error(
        settings, monkeypatch):
    job_id = add_job(settings)
    with session_scope(settings) as session:
        lifecycle.claim(session, job_id, f"{socket.gethostname()}/4242", settings=settings)
    _hard_timeout_in_parent(monkeypatch, settings, job_id, child_pid=4242)
    job = row(settings, job_id)
    assert job.status == "failed"
    assert job.error["detail"] == f"the analysis exceeded the time limit of {settings.job_time_limit_s:g} s"


def test_a_hard_time_limit_kill_does_not_fail_the_run_that_re_claimed_the_job(settings, monkeypatch):
    """Review finding: the handler failed the row with no fence, so a killed old run failed the
    run that had taken the job over after the old one was presumed lost."""
    job_id = add_job(settings)
    with session_scope(settings) as session:
        lifecycle.claim(session, job_id, f"{socket.gethostname()}/4242", settings=settings)
    set_row(settings, job_id, heartbeat_at=utcnow() - timedelta(seconds=10))  # presumed lost
    with session_scope(settings) as session:
        new = lifecycle.claim(session, job_id, "host-b/7", settings=settings)
    assert new is not None
    _hard_timeout_in_parent(monkeypatch, settings, job_id, child_pid=4242)
    job = row(settings, job_id)
    assert (job.status, job.worker, job.error) == ("running", "host-b/7", None)


def test_a_redelivery_after_the_last_attempt_was_lost_fails_the_job_instead_of_running_it(settings):
    job_id = add_job(settings)
    for worker in ("host-a/1", "host-b/2"):  # max_attempts = 2, both workers lost
        with session_scope(settings) as session:
            assert lifecycle.claim(session, job_id, worker, settings=settings) is not None
        set_row(settings, job_id, heartbeat_at=utcnow() - timedelta(seconds=5))
    with session_scope(settings) as session:
        assert lifecycle.claim(session, job_id, "host-c/3", settings=settings) is None
    job = row(settings, job_id)
    assert (job.status, job.attempts) == ("failed", 2)
    assert job.error["detail"] == ("the worker running the job died on each of its 2 attempts (killed, out of "
                                "memory or crashed); it is not tried again")
