"""Recovery rules of the worker (issue 13 items 6 and 7) on the embedded SQLite database: a dead
pool child's job is queued again at once, the final write waits for the database, and a sweeper
leaves running jobs alone for one staleness period after it could not reach the database."""
from __future__ import annotations

import threading
import time

import pytest
from sqlalchemy.exc import OperationalError

from worker import lifecycle, sweeper
from worker.tasks import retry_while_unavailable

from test_worker_lifecycle import add_job, row, settings  # noqa: F401 - the fixture


def test_a_dead_pool_child_s_job_is_queued_again_then_failed_after_max_attempts(settings):  # noqa: F811
    job_id = add_job(settings)
    for attempt in (1, 2):
        with lifecycle.session_scope(settings) as session:
            assert lifecycle.claim(session, job_id, "host/41", settings=settings).attempts == attempt
        assert lifecycle.release_lost(job_id, "host/99", settings) is None  # another child: not its job
        expected = "queued" if attempt < settings.max_attempts else "failed"
        assert lifecycle.release_lost(job_id, "host/41", settings) == expected
    job = row(settings, job_id)
    assert (job.status, job.attempts, job.error["title"]) == ("failed", 2, "Worker lost")
    assert "died on each of its 2 attempts" in job.error["detail"]


def test_the_final_write_is_retried_while_the_database_is_unreachable_and_bounded(settings):  # noqa: F811
    down = OperationalError("INSERT", {}, Exception("connection refused"))
    tries = []

    def write() -> str:
        tries.append(time.monotonic())
        if len(tries) < 3:
            raise down
        return "stored"

    assert retry_while_unavailable(write, settings, "test") == "stored" and len(tries) == 3
    assert tries[1] - tries[0] == pytest.approx(0.5, abs=0.2)  # back-off 0.5 s, then 1 s
    assert tries[2] - tries[1] == pytest.approx(1.0, abs=0.2)
    with pytest.raises(ValueError):  # not a database outage: raised at once
        retry_while_unavailable(lambda: (_ for _ in ()).throw(ValueError("bad")), settings, "test")
    bounded = settings.model_copy(update={"final_write_retry_s": 1.0})
    started = time.monotonic()
    with pytest.raises(OperationalError):
        retry_while_unavailable(lambda: (_ for _ in ()).throw(down), bounded, "test")
    assert time.monotonic() - started < 2.0


def test_after_a_failed_pass_the_stale_rule_waits_one_staleness_period(settings, monkeypatch):  # noqa: F811
    calls: list[bool] = []
    fail_first = threading.Event()
    fail_first.set()

    def fake_sweep(_settings, send=None, *, stale_rule=True):
        calls.append(stale_rule)
        if fail_first.is_set():
            fail_first.clear()
            raise OperationalError("SELECT", {}, Exception("server closed the connection"))
        return {}

    monkeypatch.setattr(sweeper, "sweep", fake_sweep)
    thread = sweeper.SweeperThread(settings, interval_s=0.1)  # stale after 1.0 s
    thread.start()
    time.sleep(1.6)
    thread.stop()
    thread.join(2)
    assert calls[0] is True  # healthy at start: the rule applies
    after = calls[1:]
    # ~9 passes within the 1 s after the outage leave running jobs alone, then the rule is back
    assert after[:5] == [False] * 5 and after[-1] is True, calls
