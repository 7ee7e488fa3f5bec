"""Identical submissions at the same moment make one job on the embedded SQLite as well
(api.jobs.service.submit serialises them on a process lock there; PostgreSQL: an advisory
lock, tests/integration/test_api_jobs_concurrency.py, which reuses :func:`submit_at_once`)."""
from __future__ import annotations

import json
import threading
from pathlib import Path

from sqlalchemy import func, select

from api.auth.keys import Principal
from api.db.migrate import upgrade
from api.db.models import Job
from api.db.session import dispose_engines, session_scope
from api.jobs import service
from api.schemas.case import CaseIn
from api.settings import Settings

CASE = Path(__file__).resolve().parents[2] / "examples" / "box-barge-case.json"


def submit_at_once(settings: Settings, who: Principal, case: CaseIn, n: int) -> list[tuple[int, str]]:
    """``n`` threads submit ``case`` at the same instant, each in its own session: (status, job id)."""
    start, results, errors = threading.Barrier(n), [], []

    def post() -> None:
        try:
            start.wait()
            with session_scope(settings) as session:
                status, body = service.submit(session, who, case, settings)
                results.append((status, body["id"]))
        except Exception as exc:  # noqa: BLE001 - re-raised below
            errors.append(exc)

    threads = [threading.Thread(target=post) for _ in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not errors, errors
    return results


def test_simultaneous_identical_submissions_make_one_job_on_sqlite(tmp_path, monkeypatch):
    settings = Settings(home=tmp_path, database_url=f"sqlite:///{tmp_path}/seakeep.db", embedded_worker=False)
    upgrade(settings.database_url)
    monkeypatch.setattr(service, "enqueue", lambda job_id, s: None)  # no broker in a unit test
    who = Principal(key_id="k", prefix="p", owner="o", scopes=frozenset({"jobs:write"}))
    try:
        results = submit_at_once(settings, who, CaseIn.model_validate(json.loads(CASE.read_text())), 4)
        assert sorted(s for s, _ in results) == [200, 200, 200, 202]
        with session_scope(settings) as session:
            assert session.scalar(select(func.count()).select_from(Job)) == 1
    finally:
        dispose_engines()
