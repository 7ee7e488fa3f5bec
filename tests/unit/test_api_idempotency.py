"""``Idempotency-Key``: the key is recorded in the job's own transaction (api.jobs.idempotency),
so a crash between the job's commit and the answer replays that job, a concurrent request with
the same key replays the first one's answer, and a request needs one connection only. Expired
keys are ignored, taken over by compare-and-set and deleted by the sweeper.

The scenarios run on the embedded SQLite here and on PostgreSQL in
tests/integration/test_api_idempotency_races.py (the same functions, loaded from this file)."""
from __future__ import annotations

import json
from datetime import timedelta
from pathlib import Path

import pytest
from pydantic import ValidationError
from sqlalchemy import func, select

from api.auth.keys import Principal
from api.db.migrate import upgrade
from api.db.models import IdempotencyKey, Job, utcnow
from api.db.session import dispose_engines, get_sessionmaker, session_scope
from api.jobs import idempotency, service
from api.problems import Problem
from api.schemas.case import CaseIn
from api.settings import MIN_IDEMPOTENCY_TTL_S, Settings
from worker.sweeper import sweep

TTL = 3600.0
CASE = json.loads((Path(__file__).resolve().parents[2] / "examples" / "box-barge-case.json").read_text())


@pytest.fixture
def settings(tmp_path, monkeypatch) -> Settings:
    s = Settings(home=tmp_path, database_url=f"sqlite:///{tmp_path}/seakeep.db", idempotency_ttl_s=TTL,
                 embedded_worker=False)
    upgrade(s.database_url)
    monkeypatch.setattr(service, "enqueue", lambda job_id, settings: None)  # no broker in a unit test
    yield s
    dispose_engines()


def principal(owner: str) -> Principal:
    return Principal(key_id="k", prefix="p", owner=owner, scopes=frozenset({"jobs:write"}))


def case(force: bool = False, omega: float | None = None) -> CaseIn:
    doc = json.loads(json.dumps(CASE))
    if omega is not None:
        doc["conditions"]["omegas"] = [omega]
    return CaseIn.model_validate({**doc, "force": force})


def post(settings: Settings, owner: str, key: str | None, body: CaseIn) -> tuple[int, dict]:
    """One ``POST /v1/jobs`` as the route runs it: one session, committed at the end."""
    with session_scope(settings) as session:
        return service.submit(session, principal(owner), body, settings, key)


def jobs_of(settings: Settings, owner: str) -> int:
    with session_scope(settings) as session:
        return session.scalar(select(func.count()).select_from(Job).where(Job.owner == owner))


def _answered(settings: Settings, key: str, age_s: float, request_hash: str = "h1", owner: str = "alice") -> None:
    with session_scope(settings) as session:
        session.add(IdempotencyKey(owner=owner, key=key, request_hash=request_hash, job_id="j1",
                                   response_status=202, response_body={"id": "j1"},
                                   created_at=utcnow() - timedelta(seconds=age_s)))


def _keys(settings: Settings) -> set[str]:
    with session_scope(settings) as session:
        return set(session.scalars(select(IdempotencyKey.key)))


# -- scenarios shared with PostgreSQL ------------------------------------------------------------

def retry_after_a_crash_replays_the_job(settings: Settings, owner: str) -> None:
    """The API dies after committing the job (and its key) but before answering or sending it to
    the broker: the retry, ``force: true`` included, answers that job; no second job exists."""
    for force in (False, True):
        key = f"crash-{force}"
        with session_scope(settings) as session:  # the request up to its commit, then the process dies
            status, first, job = service._submit_once(session, principal(owner), case(force), settings, key,
                                                      idempotency.request_hash(case(force)))
        assert status == 202 and job is not None
        before = jobs_of(settings, owner)
        status, again = post(settings, owner, key, case(force))
        assert (status, again["id"]) == (202, first["id"])
        assert jobs_of(settings, owner) == before


def concurrent_request_with_the_same_key_replays(settings: Settings, owner: str) -> None:
    """B looks at the key, A records it and commits, B then records: B gets KeyTaken, rolls back
    and replays A's answer (submit's retry loop); one job."""
    who, body = principal(owner), case(force=True)
    digest = idempotency.request_hash(body)
    make = get_sessionmaker(settings)
    b = make()
    try:
        slot = idempotency.look(b, settings, owner, "race", digest)
        assert isinstance(slot, idempotency.Slot)
        b.rollback()  # B's read ends; on SQLite the reader would otherwise hold its snapshot
        status_a, first = post(settings, owner, "race", body)  # A, start to end
        with pytest.raises(idempotency.KeyTaken):
            idempotency.record(b, slot, "job-of-b", 202, {"id": "job-of-b"})
        b.rollback()
    finally:
        b.close()
    assert post(settings, owner, "race", body) == (status_a, first)
    assert jobs_of(settings, owner) == 1 and who.owner == owner


def expired_key_is_taken_over_once(settings: Settings, owner: str) -> None:
    """Two requests take over one expired key: the compare-and-set on its time lets one through."""
    _answered(settings, "old", age_s=settings.idempotency_ttl_s + 60, owner=owner)
    make = get_sessionmaker(settings)
    first, second = make(), make()
    try:
        slots = [idempotency.look(s, settings, owner, "old", "h2") for s in (first, second)]
        assert all(isinstance(s, idempotency.Slot) and s.taken_from is not None for s in slots)
        first.rollback(), second.rollback()
        idempotency.record(first, slots[0], "j2", 202, {"id": "j2"})
        first.commit()
        with pytest.raises(idempotency.KeyTaken):
            idempotency.record(second, slots[1], "j3", 202, {"id": "j3"})
        second.rollback()
    finally:
        first.close(), second.close()
    with session_scope(settings) as session:
        row = session.get(IdempotencyKey, (owner, "old"))
        assert (row.job_id, row.response_body) == ("j2", {"id": "j2"})
        assert utcnow() - row.created_at < timedelta(seconds=60)  # the retention starts again


# -- SQLite ---------------------------------------------------------------------------------------

def test_a_retry_after_a_crash_between_commit_and_answer_replays_the_job(settings):
    retry_after_a_crash_replays_the_job(settings, "alice")


def test_a_concurrent_request_with_the_same_key_replays_the_first_answer(settings):
    concurrent_request_with_the_same_key_replays(settings, "alice")


def test_an_expired_key_is_taken_over_by_one_request_only(settings):
    expired_key_is_taken_over_once(settings, "alice")


def test_a_retry_replays_the_answer_sent_and_another_body_is_422(settings):
    status, first = post(settings, "alice", "k", case())
    assert status == 202 and first["timings"]["enqueued_at"] is not None  # the answer after the send
    assert post(settings, "alice", "k", case()) == (202, first)
    with pytest.raises(Problem) as info:
        post(settings, "alice", "k", case(omega=0.7))
    assert info.value.status == 422 and info.value.slug == "idempotency-key-reused"
    assert jobs_of(settings, "alice") == 1


def test_keys_are_per_owner(settings):
    a = post(settings, "alice", "k", case())[1]
    b = post(settings, "bob", "k", case())[1]
    assert a["id"] != b["id"]


def test_a_refused_request_records_no_key(settings):
    doc = {k: v for k, v in CASE.items() if k not in ("hull", "mass")}
    with pytest.raises(Problem) as info:  # refused at submission, after the key was looked at
        post(settings, "alice", "k", CaseIn.model_validate({**doc, "hull_id": "no-such-hull"}))
    assert info.value.status == 422
    assert _keys(settings) == set()
    assert post(settings, "alice", "k", case())[0] == 202  # a corrected retry with the same key runs


def test_a_reused_job_is_recorded_as_the_answer_of_its_key(settings):
    first = post(settings, "alice", None, case())[1]
    status, reused = post(settings, "alice", "k", case())
    assert (status, reused["id"], reused["reused"]) == (200, first["id"], True)
    assert post(settings, "alice", "k", case()) == (200, reused)


def test_an_older_releases_fresh_claim_answers_409_with_retry_after(settings):
    digest = idempotency.request_hash(case())
    with session_scope(settings) as session:
        session.add(IdempotencyKey(owner="alice", key="k", request_hash=digest, created_at=utcnow()))
    with pytest.raises(Problem) as info:
        post(settings, "alice", "k", case())
    assert info.value.status == 409 and info.value.headers == {"Retry-After": "1"}


@pytest.mark.parametrize("made_its_job", [True, False])
def test_an_older_releases_dead_claim_answers_with_the_job_it_made(settings, made_its_job):
    digest = idempotency.request_hash(case(force=True))
    claimed = utcnow() - timedelta(seconds=idempotency.IN_FLIGHT_STALE_S + 10)
    with session_scope(settings) as session:
        session.add(IdempotencyKey(owner="alice", key="k", request_hash=digest, created_at=claimed))
        if made_its_job:
            session.add(Job(id="made-before-the-crash", owner="alice", kind="frequency_domain", spec={},
                            spec_hash="x", idempotency_key="k", created_at=claimed + timedelta(seconds=1)))
    status, body = post(settings, "alice", "k", case(force=True))
    assert status == 202
    assert (body["id"] == "made-before-the-crash") is made_its_job
    assert jobs_of(settings, "alice") == 1
    assert post(settings, "alice", "k", case(force=True)) == (status, body)


def test_the_retention_defaults_to_a_day_and_outlasts_an_unanswered_claim():
    assert Settings.model_fields["idempotency_ttl_s"].default == 86400.0
    assert MIN_IDEMPOTENCY_TTL_S > idempotency.IN_FLIGHT_STALE_S
    with pytest.raises(ValidationError):
        Settings(idempotency_ttl_s=60.0)


@pytest.mark.parametrize("request_hash", ["h1", "h2"])
def test_an_expired_key_is_a_new_request_whatever_its_body(settings, request_hash):
    _answered(settings, "k", age_s=TTL + 60)
    assert idempotency.lookup(settings, "alice", "k") is None
    with session_scope(settings) as session:
        slot = idempotency.look(session, settings, "alice", "k", request_hash)  # no replay, no 422
    assert isinstance(slot, idempotency.Slot) and slot.taken_from is not None


def test_a_key_within_its_retention_replays_and_refuses_another_body(settings):
    _answered(settings, "k", age_s=TTL - 60)
    with session_scope(settings) as session:
        assert idempotency.look(session, settings, "alice", "k", "h1") == idempotency.Replay(202, {"id": "j1"})
        with pytest.raises(Problem) as info:
            idempotency.look(session, settings, "alice", "k", "h2")
    assert info.value.status == 422
    assert idempotency.lookup(settings, "alice", "k") is not None


@pytest.mark.parametrize("key", ["", "x" * 201, "a\x00b"])
def test_a_malformed_key_is_a_400_naming_the_header(settings, key):
    with pytest.raises(Problem) as info:
        post(settings, "alice", key, case())
    assert info.value.status == 400 and info.value.errors[0]["parameter"] == "Idempotency-Key"


def test_the_sweeper_deletes_the_expired_keys_only(settings):
    _answered(settings, "old", age_s=TTL + 1)
    _answered(settings, "older", age_s=10 * TTL)
    _answered(settings, "fresh", age_s=TTL - 60)
    with session_scope(settings) as session:  # an older release's claim past the retention
        session.add(IdempotencyKey(owner="bob", key="lost", request_hash="h", created_at=utcnow() - timedelta(days=2)))
    sweep(settings, send=lambda job_id: pytest.fail("no job to send"))
    assert _keys(settings) == {"fresh"}
    assert idempotency.delete_expired(settings) == 0  # nothing left to delete


def test_the_sweeper_deletes_in_bounded_batches_oldest_first(settings):
    for i in range(7):
        _answered(settings, f"old-{i}", age_s=TTL + 100 - i)  # old-0 is the oldest
    _answered(settings, "fresh", age_s=TTL - 60)
    assert idempotency.delete_expired(settings, batch=2, max_batches=2) == 4  # bounded: 2 x 2 per pass
    assert _keys(settings) == {"old-4", "old-5", "old-6", "fresh"}
    assert idempotency.delete_expired(settings, batch=2, max_batches=2) == 3  # the rest on the next pass
    assert _keys(settings) == {"fresh"}


def test_a_key_taken_over_before_the_sweep_is_kept(settings):
    _answered(settings, "k", age_s=TTL + 60)
    post(settings, "alice", "k", case())
    assert idempotency.delete_expired(settings) == 0 and _keys(settings) == {"k"}


def test_a_failing_key_deletion_leaves_the_keys_and_the_jobs_pass_done(settings, monkeypatch):
    # the keys go in a transaction of their own, after the jobs' one has committed
    _answered(settings, "old", age_s=TTL + 1)
    with session_scope(settings) as session:  # a lost job out of attempts: the sweep fails it
        session.add(Job(owner="alice", kind="frequency_domain", spec={}, spec_hash="h", status="running",
                        attempts=1, max_attempts=1, heartbeat_at=utcnow() - timedelta(hours=1)))

    def failing_delete(statement):
        raise RuntimeError("database went away")

    monkeypatch.setattr(idempotency, "delete", failing_delete)
    with pytest.raises(RuntimeError):
        sweep(settings, send=lambda job_id: None)
    assert _keys(settings) == {"old"}
    with session_scope(settings) as session:
        assert session.scalar(select(func.count()).select_from(Job).where(Job.status == "failed")) == 1


def test_compose_gives_the_api_and_the_workers_one_retention():
    # the API replays keys for its value, the workers' sweepers delete with theirs: one shared value
    import yaml

    compose = yaml.safe_load((Path(__file__).resolve().parents[2] / "docker-compose.yml").read_text())
    services = compose["services"]
    assert services["api"]["environment"] is services["worker"]["environment"]  # the one anchor
    assert services["api"]["environment"]["SEAKEEP_IDEMPOTENCY_TTL_S"] == "${SEAKEEP_IDEMPOTENCY_TTL_S:-86400}"
    assert Settings.model_fields["idempotency_ttl_s"].default == 86400.0
