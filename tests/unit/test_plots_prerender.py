"""The worker draws a succeeded job's plots into the plot cache (issue 12): ``worker.tasks``
calls ``api.plots.cache.prerender`` after the successful final write, within
``Settings.plot_prerender_s``; a failure there leaves the job succeeded. Embedded SQLite
database, the real pipeline and task body (``execute_job``), no broker."""
from __future__ import annotations

import logging

import pytest
from sqlalchemy import select

from api.db.migrate import upgrade
from api.db.models import Job, PlotCache, Result, new_id, utcnow
from api.db.session import session_scope
from api.plots import cache, catalog
from api.results import store as result_store
from api.settings import Settings
from tests.unit.test_plots import wigley_case


@pytest.fixture()
def settings(tmp_path):
    settings = Settings(home=tmp_path, embedded_worker=False)
    upgrade(settings.database_url)
    return settings


def _queued_job(settings: Settings, case: dict) -> str:
    job_id = new_id()
    with session_scope(settings) as session:
        session.add(Job(id=job_id, owner="o", kind="frequency_domain", status="queued", spec=case,
                        spec_hash="h", attempts=0, created_at=utcnow()))
    return job_id


def _cached_names(settings: Settings, job_id: str) -> list[str]:
    with session_scope(settings) as session:
        return sorted(session.scalars(select(PlotCache.name).where(PlotCache.job_id == job_id)))


def _status(settings: Settings, job_id: str) -> str:
    with session_scope(settings) as session:
        return session.get(Job, job_id).status


def test_a_succeeded_job_has_every_plot_cached_when_the_task_returns(settings):
    from worker.tasks import execute_job

    case = wigley_case()
    job_id = _queued_job(settings, case)
    assert execute_job(job_id, settings, name="test/1") == "succeeded"
    with session_scope(settings) as session:
        row = session.scalar(select(Result).where(Result.job_id == job_id))
        names = catalog.names(result_store.read(session, row).document(), case)
    assert len(names) >= 8
    assert _cached_names(settings, job_id) == sorted(names)
    with session_scope(settings) as session:  # nothing left to draw: a second call draws none
        assert cache.prerender(session, job_id) == 0


def test_the_prerender_stops_at_its_plot_count_and_time_budget(settings):
    from worker.tasks import execute_job

    job_id = _queued_job(settings, wigley_case())
    assert execute_job(job_id, settings.model_copy(update={"plot_prerender_s": 0.0}), name="t/1") == "succeeded"
    assert _cached_names(settings, job_id) == []  # 0 s: the worker draws nothing
    with session_scope(settings) as session:
        assert cache.prerender(session, job_id, budget_s=0.0) == 0
        assert cache.prerender(session, job_id, max_plots=3) == 3
    assert len(_cached_names(settings, job_id)) == 3


def test_a_job_that_is_not_succeeded_draws_nothing(settings):
    job_id = _queued_job(settings, wigley_case())
    with session_scope(settings) as session:
        assert cache.prerender(session, job_id) == 0
        assert cache.prerender(session, "no-such-job") == 0


def test_a_failure_to_draw_leaves_the_job_succeeded_and_is_logged(settings, monkeypatch, caplog):
    from worker.tasks import execute_job

    def broken(*_):
        raise RuntimeError("matplotlib broke")

    monkeypatch.setattr(cache, "render", broken)
    job_id = _queued_job(settings, wigley_case())
    with caplog.at_level(logging.WARNING, logger="worker.tasks"):
        assert execute_job(job_id, settings, name="t/1") == "succeeded"
    assert _status(settings, job_id) == "succeeded"
    assert _cached_names(settings, job_id) == []
    assert any("drawing its plots failed" in r.getMessage() for r in caplog.records)
