"""/healthz, /readyz (database + broker), /metrics (jobs from the DB, latency by route template)."""
from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from api.app import create_app

pytestmark = pytest.mark.integration


def test_healthz_and_readyz_with_postgres_and_redis(api_client):
    assert api_client.get("/healthz").json() == {"status": "ok"}
    r = api_client.get("/readyz")
    assert r.status_code == 200 and r.json()["checks"] == {"database": "ok", "broker": "ok"}


def test_readyz_is_503_problem_when_the_broker_is_down(settings_pg):
    down = settings_pg.model_copy(update={"broker_url": "redis://127.0.0.1:1/0"})
    with TestClient(create_app(down)) as client:
        r = client.get("/readyz")
    assert r.status_code == 503 and r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["checks"]["database"] == "ok" and r.json()["checks"]["broker"] == "broker unreachable"
    assert "127.0.0.1" not in r.text and "Error" not in r.text  # no raw exception text on a public endpoint


def test_readyz_does_not_reveal_the_database_host_or_error_when_it_is_unreachable(settings_pg, caplog):
    down = settings_pg.model_copy(update={"database_url": "postgresql+psycopg://seakeep:s3cret@127.0.0.1:1/nope"})
    with TestClient(create_app(down)) as client:
        r = client.get("/readyz")
    assert r.status_code == 503 and r.json()["checks"]["database"] == "database unreachable"
    assert "127.0.0.1" not in r.text and "s3cret" not in r.text and "OperationalError" not in r.text
    assert "OperationalError" in caplog.text  # the operators still get the details


def test_readyz_is_503_when_the_database_is_not_migrated(settings_pg, empty_pg_url):
    with TestClient(create_app(settings_pg.model_copy(update={"database_url": empty_pg_url}))) as client:
        r = client.get("/readyz")
    assert r.status_code == 503 and "seakeep migrate" in r.json()["checks"]["database"]


def _at_revision(url: str, revision: str) -> None:
    """The database at ``url`` migrated to 0001, then stamped ``revision`` (as a newer build's
    ``seakeep migrate`` would leave it)."""
    from sqlalchemy import text

    from api.db.migrate import upgrade
    from api.db.session import make_engine

    upgrade(url, "0001")
    engine = make_engine(url)
    try:
        with engine.begin() as conn:
            conn.execute(text("UPDATE alembic_version SET version_num = :v"), {"v": revision})
    finally:
        engine.dispose()


def test_readyz_in_a_rolling_upgrade(settings_pg, empty_pg_url):
    """Review finding: /readyz wanted revision == head, so the old pods of a rolling deploy went
    503 as soon as the new release migrated. Behind (a revision this build ships): 503; a
    revision it does not know (newer): ready, the revision in checks."""
    from api.db.migrate import head

    settings = settings_pg.model_copy(update={"database_url": empty_pg_url})
    _at_revision(empty_pg_url, "0001")
    with TestClient(create_app(settings)) as client:
        r = client.get("/readyz")
    assert r.status_code == 503 and r.json()["checks"]["database"] == (
        f"not migrated (at 0001, need {head()}): run `seakeep migrate`")
    _at_revision(empty_pg_url, "9999_from_a_newer_build")
    with TestClient(create_app(settings)) as client:
        r = client.get("/readyz")
    assert r.status_code == 200 and r.json()["status"] == "ready", r.text
    assert "9999_from_a_newer_build" in r.json()["checks"]["database"] and r.json()["checks"]["broker"] == "ok"


def test_serve_starts_on_a_database_a_newer_build_migrated(settings_pg, empty_pg_url):
    from api import server

    _at_revision(empty_pg_url, "9999_from_a_newer_build")
    note = server.check_migrations(settings_pg.model_copy(update={"database_url": empty_pg_url}))
    assert "9999_from_a_newer_build" in note and "serving" in note


def test_submission_survives_a_broker_outage(settings_pg, make_key, make_case):
    down = settings_pg.model_copy(update={"broker_url": "redis://127.0.0.1:1/0"})
    with TestClient(create_app(down)) as client:
        r = client.post("/v1/jobs", json=make_case(), headers={"Authorization": f"Bearer {make_key()}"})
    assert r.status_code == 202
    job = r.json()
    assert job["status"] == "queued" and job["timings"]["enqueued_at"] is None  # the sweeper re-sends it
    assert "broker is unreachable" in job["progress_message"]
    # issue 13 item 8: neither host nor port nor the exception's text reaches the client
    assert ":1" not in job["progress_message"] and "Error" not in r.text and "127.0.0.1" not in r.text


def _sample(text: str, name: str, **labels: str) -> float:
    want = ",".join(f'{k}="{v}"' for k, v in labels.items())
    for line in text.splitlines():
        if line.startswith(f"{name}{{") and all(f'{k}="{v}"' in line for k, v in labels.items()):
            return float(line.rsplit(" ", 1)[1])
        if not labels and line.startswith(f"{name} "):
            return float(line.rsplit(" ", 1)[1])
    raise AssertionError(f"no sample {name}{{{want}}}")


def test_metrics_count_jobs_from_the_database_and_time_requests_by_route(api_client, auth, make_case):
    before = _sample(api_client.get("/metrics").text, "seakeep_jobs", status="cancelled")
    job_id = api_client.post("/v1/jobs", json=make_case(omegas=[0.42]), headers=auth).json()["id"]
    api_client.post(f"/v1/jobs/{job_id}/cancel", headers=auth)
    api_client.get(f"/v1/jobs/{job_id}", headers=auth)
    text = api_client.get("/metrics").text
    assert _sample(text, "seakeep_jobs", status="cancelled") == before + 1
    # the route template, never the raw id, labels the latency histogram
    assert _sample(text, "seakeep_http_request_duration_seconds_count",
                   route="/v1/jobs/{job_id}", method="GET", status="200") >= 1
    assert job_id not in text
    assert "seakeep_job_queue_wait_seconds_bucket" in text and "seakeep_job_run_seconds_count" in text


def test_queue_wait_and_run_time_histograms_are_built_from_the_job_rows(api_client, settings_pg, owner):
    """A job that waited 3 s and ran 5 s lands in the (2, 5] bucket of both histograms and adds
    3 s / 5 s to their sums (Prometheus buckets are cumulative: le=5 counts it, le=2 does not)."""
    from datetime import timedelta

    from api.db.models import Job, utcnow
    from api.db.session import session_scope

    def samples() -> dict[str, float]:
        text = api_client.get("/metrics").text
        out = {}
        for name in ("seakeep_job_queue_wait_seconds", "seakeep_job_run_seconds"):
            for le in ("2.0", "5.0"):
                out[f"{name}:{le}"] = _sample(text, f"{name}_bucket", le=le)
            out[f"{name}:sum"] = _sample(text, f"{name}_sum")
        return out

    before = samples()
    now = utcnow()
    with session_scope(settings_pg) as session:
        session.add(Job(owner=owner, kind="frequency_domain", status="succeeded", spec={}, spec_hash="0" * 64,
                        created_at=now - timedelta(seconds=10), started_at=now - timedelta(seconds=7),
                        finished_at=now - timedelta(seconds=2)))
    after = samples()
    for name, wait in (("seakeep_job_queue_wait_seconds", 3.0), ("seakeep_job_run_seconds", 5.0)):
        assert after[f"{name}:2.0"] == before[f"{name}:2.0"]
        assert after[f"{name}:5.0"] == before[f"{name}:5.0"] + 1
        assert after[f"{name}:sum"] == pytest.approx(before[f"{name}:sum"] + wait, abs=1e-3)


def test_latency_labels_stay_bounded_for_unknown_routes_and_methods(api_client, auth):
    for i in range(3):
        api_client.get(f"/v1/no-such-route-{i}", headers=auth)
    api_client.request("PROPFIND", "/v1/jobs", headers=auth)
    text = api_client.get("/metrics").text
    assert "no-such-route" not in text and 'route="unmatched"' in text
    assert 'method="PROPFIND"' not in text and 'method="other"' in text


def test_serve_refuses_an_unreachable_database_in_one_line_without_the_password(monkeypatch, capsys, tmp_path):
    """Review finding: `seakeep serve` printed a raw traceback for a database it could not reach."""
    from api import server
    from api.settings import Settings

    down = Settings(home=tmp_path, database_url="postgresql+psycopg://seakeep:s3cret@127.0.0.1:1/seakeep",
                    broker_url="redis://127.0.0.1:1/0")
    monkeypatch.setattr(server, "get_settings", lambda: down)
    assert server.main(["--no-worker"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and "s3cret" not in err
    assert err.startswith("seakeep serve: refusing to start: cannot use the database "
                          "postgresql+psycopg://seakeep:***@127.0.0.1:1/seakeep")
