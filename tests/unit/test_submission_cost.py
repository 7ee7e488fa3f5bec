"""What one ``POST /v1/jobs`` costs the API (issue 13 item 10): the SQL statements and connection
checkouts of a keyed and an unkeyed submission have upper bounds (a regression that adds a
round trip fails here), the spec is encoded once for its hash and its row, and a hull geometry
that passed the submission check is not checked again.

Through the whole app (auth, admission, route, service) on the embedded SQLite; the same counts
on PostgreSQL, with its advisory lock, are in tests/integration/test_submission_cost_postgres.py.
"""
from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import event, select

from api.app import create_app
from api.auth.keys import create_key
from api.db.migrate import upgrade
from api.db.models import Job
from api.db.session import dispose_engines, get_engine, session_scope
from api.hulls import geometry as hulls  # the check and its memo (re-exported by api.hulls.service)
from api.jobs import service
from api.jsonutil import spec_hash
from api.schemas.case import CaseIn
from api.settings import Settings

CASE = json.loads((Path(__file__).resolve().parents[2] / "examples" / "wigley3-case.json").read_text())

#: Statements of one POST once the key is verified (cached), on SQLite: the job's INSERT ...
#: SELECT ... WHERE NOT EXISTS (the reuse check and the insert in one) and the enqueue's UPDATE ...
#: RETURNING; with a key also the key's SELECT, INSERT and the UPDATE of its recorded answer.
UNKEYED_MAX_STATEMENTS = 2
KEYED_MAX_STATEMENTS = 5


def count_calls(engine: Any) -> Callable[[], dict[str, int]]:
    """Counters of ``engine``'s statements and pool checkouts since the last call (then reset)."""
    seen = {"statements": 0, "checkouts": 0}

    def statement(*_: Any) -> None:
        seen["statements"] += 1

    def checkout(*_: Any) -> None:
        seen["checkouts"] += 1

    event.listen(engine, "before_cursor_execute", statement)
    event.listen(engine.pool, "checkout", checkout)

    def take() -> dict[str, int]:
        out = dict(seen)
        seen.update(statements=0, checkouts=0)
        return out

    return take


def case(omega: float, name: str = "wigley-III") -> dict[str, Any]:
    doc = json.loads(json.dumps(CASE))
    doc["hull"]["name"] = name
    doc["conditions"] = {"speeds": [1.085], "headings_deg": [180], "omegas": [omega]}
    return doc


@pytest.fixture
def app_on_sqlite(tmp_path, monkeypatch) -> Iterator[tuple[TestClient, dict[str, str], Settings]]:
    settings = Settings(home=tmp_path, database_url=f"sqlite:///{tmp_path}/seakeep.db", embedded_worker=False)
    upgrade(settings.database_url)
    monkeypatch.setattr(service, "enqueue", lambda job_id, settings: None)  # no broker in a unit test
    with session_scope(settings) as session:
        key = create_key(session, "alice", ["jobs:read", "jobs:write"])
    with TestClient(create_app(settings)) as client:
        yield client, {"Authorization": f"Bearer {key}"}, settings
    dispose_engines()


def test_one_post_sends_a_bounded_number_of_statements_on_one_connection(app_on_sqlite):
    client, auth, settings = app_on_sqlite
    calls = count_calls(get_engine(settings.database_url))
    assert client.post("/v1/jobs", json=case(1.0), headers=auth).status_code == 202  # verifies the key
    calls()
    assert client.post("/v1/jobs", json=case(1.1), headers=auth).status_code == 202
    unkeyed = calls()
    keyed_headers = {**auth, "Idempotency-Key": "k1"}
    assert client.post("/v1/jobs", json=case(1.2), headers=keyed_headers).status_code == 202
    keyed = calls()
    print(f"unkeyed POST {unkeyed}, keyed POST {keyed}")
    assert unkeyed["statements"] <= UNKEYED_MAX_STATEMENTS and unkeyed["checkouts"] == 1
    assert keyed["statements"] <= KEYED_MAX_STATEMENTS and keyed["checkouts"] == 1
    assert client.post("/v1/jobs", json=case(1.2), headers=keyed_headers).status_code == 202  # replayed
    assert calls()["statements"] <= 1  # the key's SELECT, nothing else


def test_the_stored_spec_is_the_text_its_hash_was_taken_of(app_on_sqlite):
    client, auth, settings = app_on_sqlite
    answer = client.post("/v1/jobs", json=case(1.3), headers=auth).json()
    with session_scope(settings) as session:
        job = session.scalar(select(Job).where(Job.id == answer["id"]))
    assert job.spec_hash == spec_hash(job.spec) == answer["spec_hash"]
    assert job.spec == service.inline_spec(CaseIn.model_validate(case(1.3)))


def test_a_geometry_that_passed_is_not_checked_again_and_a_bad_one_always_is(monkeypatch):
    checks: list[str] = []
    real = hulls.check_geometry
    monkeypatch.setattr(hulls, "check_geometry", lambda hull, pointer="/hull": checks.append(hull.name) or real(hull, pointer))
    monkeypatch.setattr(hulls, "_checked_geometries", type(hulls._checked_geometries)())
    good = CaseIn.model_validate(case(1.0, name="first"))
    renamed = CaseIn.model_validate(case(1.0, name="second"))  # same numbers, another name
    service.inline_spec(good)
    service.inline_spec(renamed)
    assert checks == ["first"]
    bad_doc = case(1.0, name="bad")
    bad_doc["hull"]["stations"][3]["offsets"][5][1] = -1.0  # z decreases from keel to deck
    for _ in range(2):
        with pytest.raises(ValueError) as info:
            service.inline_spec(CaseIn.model_validate(bad_doc))
        assert getattr(info.value, "pointer", "").startswith("/hull/stations/3/offsets")
    assert checks == ["first", "bad", "bad"]
    moved = case(1.0, name="moved")
    moved["hull"]["stations"][3]["offsets"][5][0] += 1e-6  # any number changed: checked again
    service.inline_spec(CaseIn.model_validate(moved))
    assert checks[-1] == "moved"


def test_serve_runs_several_api_processes_on_postgresql_only(tmp_path, monkeypatch):
    from api.server import api_workers

    pg = Settings(home=tmp_path, database_url="postgresql+psycopg://u@db/seakeep", embedded_worker=False)
    sqlite = Settings(home=tmp_path, database_url=f"sqlite:///{tmp_path}/seakeep.db")
    monkeypatch.delenv("SEAKEEP_API_WORKERS", raising=False)
    assert api_workers(None, pg) == 1 and api_workers(3, pg) == 3
    monkeypatch.setenv("SEAKEEP_API_WORKERS", "2")
    assert api_workers(None, pg) == 2
    with pytest.raises(ValueError, match="embedded SQLite database is served by one API process"):
        api_workers(None, sqlite)
    assert api_workers(1, sqlite) == 1
    with pytest.raises(ValueError, match="at least 1"):
        api_workers(0, pg)


def test_a_job_claimed_before_the_enqueue_update_is_answered_as_it_is(app_on_sqlite, monkeypatch):
    """The job row is written by a Core INSERT (no ORM identity): when a worker claims the job
    between the commit and the enqueue's conditional UPDATE (which then matches no row), the
    answer reads the live columns from the row instead of showing the stale queued state."""
    from sqlalchemy import update

    from api.db.models import utcnow

    client, auth, settings = app_on_sqlite

    def claimed_at_once(job_id: str, _settings: Settings) -> None:
        with session_scope(settings) as other:  # another process: the sweeper sent it, a worker took it
            other.execute(update(Job).where(Job.id == job_id).values(
                status="running", worker="w-1", enqueued_at=utcnow(), started_at=utcnow(), attempts=1))

    monkeypatch.setattr(service, "enqueue", claimed_at_once)
    answer = client.post("/v1/jobs", json=case(1.4), headers=auth)
    assert answer.status_code == 202
    body = answer.json()
    assert (body["status"], body["worker"], body["attempts"]) == ("running", "w-1", 1)
    assert body["timings"]["enqueued_at"] is not None and body["timings"]["started_at"] is not None
    assert client.get(f"/v1/jobs/{body['id']}", headers=auth).json()["status"] == "running"


def test_the_fast_path_answers_as_the_declared_route(app_on_sqlite, monkeypatch):
    """POST and GET /v1/jobs go to api.jobs.fast first (a key verified lately, a body that
    validates); the same requests through the declared FastAPI route give the same answers."""
    from api.jobs.router import router
    from api.lean_route import LeanRoute

    client, auth, _ = app_on_sqlite
    client.get("/v1/jobs", headers=auth)  # verifies (and caches) the key: the fast paths take it
    served: list[str] = []
    for route in router.routes:
        if isinstance(route, LeanRoute):
            real, name = route.fast, route.name

            async def spy(request, real=real, name=name):  # type: ignore[no-untyped-def]
                answer = await real(request)
                served.append(name if answer is not None else f"{name}: declared")
                return answer

            monkeypatch.setattr(type(route), "fast", staticmethod(spy))
    first = client.post("/v1/jobs", json=case(1.5), headers=auth)
    polled = client.get(first.headers["Location"], headers=auth)
    bad = client.post("/v1/jobs", json={**case(1.6), "hull": {}}, headers=auth)
    unknown = client.get(first.headers["Location"], headers={"Authorization": "Bearer sk_x_y"})
    assert served == ["submit_job", "get_job", "submit_job: declared", "get_job: declared"]
    assert bad.status_code == 422 and bad.json()["errors"][0]["pointer"].startswith("/hull")
    assert unknown.status_code == 401  # an unknown key: the declared route's answer
    assert first.status_code == 202 and polled.status_code == 200
    assert polled.json() == {**first.json(), "reused": False}
    assert first.headers["Retry-After"] == polled.headers["Retry-After"] == "1"  # queued: poll again in 1 s


def test_a_final_job_has_no_retry_after(app_on_sqlite):
    from sqlalchemy import update

    from api.db.models import utcnow
    from api.jobs.views import POLL_AFTER_S

    client, auth, settings = app_on_sqlite
    job = client.post("/v1/jobs", json=case(1.7), headers=auth)
    assert job.headers["Retry-After"] == str(POLL_AFTER_S)
    with session_scope(settings) as session:
        session.execute(update(Job).where(Job.id == job.json()["id"]).values(status="failed", finished_at=utcnow()))
    answer = client.get(job.headers["Location"], headers=auth)
    assert answer.status_code == 200 and answer.json()["status"] == "failed"
    assert "Retry-After" not in answer.headers  # final: nothing to poll for
