"""The worker on the production stack: real ``seakeep worker`` processes consuming from Redis
(db 15) and writing to PostgreSQL, fed through the HTTP API (DESIGN.md section 1, "Jobs are
rows, not Celery state").

Heartbeats are made fast (0.2 s, stale after 1.5 s) so that a killed worker's job is rescued
by the sweeper's stale-heartbeat rule within seconds; Redis itself would redeliver the unacked
message only after the visibility timeout (2 h here, longer than any job), and that late
delivery then finds the job finished and does nothing (shown in-process below). Jobs are
slowed at their progress checkpoints by ``analysis.options.test_checkpoint_delay_s``
(worker_support) so that they can be killed, cancelled or timed out while running.
"""
from __future__ import annotations

import threading
import time

import pytest
from sqlalchemy import func, select

from api.db.models import Job, Result
from api.db.session import session_scope
from worker import pipeline
from worker.tasks import execute_job
from worker_support import Workers, box_case, service_env, slowed, wait_until

pytestmark = pytest.mark.integration

FAST_HEARTBEATS = {"SEAKEEP_HEARTBEAT_INTERVAL_S": "0.2", "SEAKEEP_HEARTBEAT_STALE_S": "1.5"}
FINISHED = ("succeeded", "failed", "cancelled")


@pytest.fixture
def workers(settings_pg, tmp_path):
    pool = Workers(service_env(settings_pg, tmp_path, **FAST_HEARTBEATS), tmp_path)
    yield pool
    pool.close()


@pytest.fixture
def http(api_client, auth):
    api_client.headers.update(auth)
    return api_client


def submit(http, case: dict) -> str:
    response = http.post("/v1/jobs", json={**case, "force": True})
    assert response.status_code == 202, response.text
    return response.json()["id"]


def job(http, job_id: str) -> dict:
    response = http.get(f"/v1/jobs/{job_id}")
    assert response.status_code == 200, response.text
    return response.json()


def finished(http, job_id: str) -> dict | None:
    body = job(http, job_id)
    return body if body["status"] in FINISHED else None


def result_rows(settings, job_ids: list[str]) -> dict[str, int]:
    with session_scope(settings) as session:
        rows = session.execute(select(Result.job_id, func.count()).where(Result.job_id.in_(job_ids))
                               .group_by(Result.job_id)).all()
    return dict(rows)


def test_a_case_posted_over_http_is_run_by_a_worker_from_redis_and_fetched_by_id(http, workers):
    workers.start()
    job_id = submit(http, box_case())
    done = wait_until(lambda: finished(http, job_id), 20, "the job to finish")
    assert done["status"] == "succeeded", workers.logs()
    assert (done["attempts"], done["progress"]) == (1, 1.0)
    result = http.get(f"/v1/jobs/{job_id}/result")
    assert result.status_code == 200
    hydro = result.json()["hydrostatics"]
    assert hydro["volume"] == pytest.approx(20.0)  # 10 m x 2 m x 1 m box, exact
    assert hydro["bm_t"] == pytest.approx(2.0**2 / 12.0)  # B^2 / (12 T)


def test_killing_the_worker_mid_job_runs_it_again_exactly_once_and_loses_nothing(
        http, workers, settings_pg):
    first = workers.start(pool="prefork")  # the production pool: parent + child process
    slow = submit(http, box_case(delay_s=0.8))  # 3 checkpoints: ~2.4 s
    others = [submit(http, box_case()) for _ in range(2)]
    wait_until(lambda: job(http, slow)["status"] == "running", 20, "the slow job to start")
    first.kill()  # SIGKILL to the whole process group, mid-job

    workers.start(pool="prefork")
    for job_id in [slow, *others]:
        done = wait_until(lambda: finished(http, job_id), 30, f"job {job_id} to finish")
        assert done["status"] == "succeeded", workers.logs()
    assert job(http, slow)["attempts"] == 2
    assert [job(http, j)["attempts"] for j in others] == [1, 1]
    assert result_rows(settings_pg, [slow, *others]) == {j: 1 for j in [slow, *others]}


def test_a_second_delivery_of_a_finished_or_running_job_does_nothing(http, settings_pg,
                                                                     monkeypatch):
    job_id = submit(http, box_case())  # no worker here: the task body runs in this process
    assert execute_job(job_id, settings_pg) == "succeeded"
    first = job(http, job_id)
    assert execute_job(job_id, settings_pg) == "skipped"
    again = job(http, job_id)
    assert (again["status"], again["attempts"], again["timings"]) == (
        "succeeded", 1, first["timings"])
    assert result_rows(settings_pg, [job_id]) == {job_id: 1}

    # a delivery while another live worker runs the job leaves it alone
    monkeypatch.setattr(pipeline, "run_case_arrays", slowed(pipeline.run_case_arrays))
    busy = submit(http, box_case(delay_s=0.5))
    started = threading.Event()
    runner = threading.Thread(target=lambda: (started.set(), execute_job(busy, settings_pg)))
    runner.start()
    started.wait(5)
    wait_until(lambda: job(http, busy)["status"] == "running", 10, "the job to run")
    assert execute_job(busy, settings_pg, name="another-host/1") == "skipped"
    runner.join(timeout=20)
    assert (job(http, busy)["status"], job(http, busy)["attempts"]) == ("succeeded", 1)
    assert result_rows(settings_pg, [busy]) == {busy: 1}


def test_cancelling_a_running_job_stops_it_at_the_next_checkpoint(http, workers, settings_pg):
    workers.start()
    job_id = submit(http, box_case(delay_s=1.0))  # ~3 s if it were left alone
    wait_until(lambda: job(http, job_id)["status"] == "running", 20, "the job to start")
    response = http.post(f"/v1/jobs/{job_id}/cancel")
    assert response.status_code == 202, response.text
    done = wait_until(lambda: finished(http, job_id), 5, "the cancellation to take effect")
    assert done["status"] == "cancelled", workers.logs()
    assert done["progress"] < 1.0  # it stopped before the end
    assert result_rows(settings_pg, [job_id]) == {}
    assert http.get(f"/v1/jobs/{job_id}/result").status_code != 200


@pytest.mark.parametrize("pool, delay_s", [
    # solo: no Celery time limits; the runner's clock check at the 2nd checkpoint (1.2 s) stops it
    ("solo", 0.6),
    # prefork: Celery's soft limit interrupts the first 5 s checkpoint sleep at 1 s
    ("prefork", 5.0),
])
def test_a_job_over_the_time_limit_fails_with_the_clear_error(http, workers, settings_pg, pool,
                                                              delay_s):
    workers.start(pool=pool, SEAKEEP_JOB_TIME_LIMIT_S="1", SEAKEEP_JOB_HARD_TIME_LIMIT_S="8")
    job_id = submit(http, box_case(delay_s=delay_s))
    wait_until(lambda: job(http, job_id)["status"] == "running", 20, "the job to start")
    started = time.monotonic()
    done = wait_until(lambda: finished(http, job_id), 20, "the job to finish")
    assert done["status"] == "failed", workers.logs()
    assert done["error"]["detail"] == "the analysis exceeded the time limit of 1 s"
    assert time.monotonic() - started < 4.0  # stopped well before its checkpoints would end
    assert result_rows(settings_pg, [job_id]) == {}
