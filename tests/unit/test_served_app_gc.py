"""The server's app factory freezes the start-up heap (``api.app.create_served_app``, docs/BENCHMARKS.md)."""
from __future__ import annotations

import gc

from fastapi import FastAPI


def test_served_app_freezes_the_startup_heap(tmp_path, monkeypatch) -> None:
    from api.app import create_served_app
    from api.settings import reset_settings

    monkeypatch.setenv("SEAKEEP_HOME", str(tmp_path))
    monkeypatch.setenv("SEAKEEP_DATABASE_URL", f"sqlite:///{tmp_path / 'db.sqlite'}")
    reset_settings()
    gc.unfreeze()
    try:
        app = create_served_app()
        assert isinstance(app, FastAPI)
        # the modules, routes and compiled schemas alive after start-up: well over 10 000 objects
        assert gc.get_freeze_count() > 10_000
    finally:
        gc.unfreeze()  # the rest of the test session collects as usual
        reset_settings()


def test_serve_runs_the_freezing_factory() -> None:
    import inspect

    from api import server

    assert '"api.app:create_served_app", factory=True' in inspect.getsource(server)
