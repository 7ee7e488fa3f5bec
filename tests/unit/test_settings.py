"""Settings: embedded defaults under SEAKEEP_HOME, env overrides, unsafe production refused."""
from __future__ import annotations

import re

from pathlib import Path

import pytest
from pydantic import ValidationError

from api.settings import Settings, get_settings, reset_settings


@pytest.fixture(autouse=True)
def _clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    for name in list(os.environ):
        if name.startswith("SEAKEEP_"):
            monkeypatch.delenv(name)
    reset_settings()


def test_embedded_defaults_live_under_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SEAKEEP_HOME", str(tmp_path))
    s = Settings()
    assert s.database_url == f"sqlite:///{tmp_path}/seakeep.db"
    assert s.broker_url == f"sqla+sqlite:///{tmp_path}/broker.db"
    assert s.is_embedded_database and s.is_embedded_broker and s.embedded_worker


def test_env_vars_override_fields(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SEAKEEP_DATABASE_URL", "postgresql+psycopg://u@db/seakeep")
    monkeypatch.setenv("SEAKEEP_BROKER_URL", "redis://redis:6379/0")
    monkeypatch.setenv("SEAKEEP_MAX_OMEGAS", "12")
    s = Settings()
    assert (s.database_url, s.broker_url, s.max_omegas) == (
        "postgresql+psycopg://u@db/seakeep", "redis://redis:6379/0", 12)
    assert not s.is_embedded_database and not s.is_embedded_broker


def test_production_refuses_sqlite_and_embedded_broker() -> None:
    with pytest.raises(ValidationError, match="PostgreSQL"):
        Settings(environment="production")
    with pytest.raises(ValidationError, match="Redis"):
        Settings(environment="production", database_url="postgresql+psycopg://u@db/x")
    ok = Settings(environment="production", database_url="postgresql+psycopg://u@db/x",
                  broker_url="redis://r:6379/0")
    assert ok.environment == "production"


@pytest.mark.parametrize("broker", ["amqp://guest@rabbit//", "memory://", "filesystem://", "sqs://",
                                    "sqla+postgresql://u@db/x", "redis+socket:///tmp/r.sock", "REDIS"])
def test_production_accepts_only_redis_brokers(broker: str) -> None:
    # the visibility timeout, sweeper and health check are written for Redis only
    with pytest.raises(ValidationError, match="redis:// or rediss://"):
        Settings(environment="production", database_url="postgresql+psycopg://u@db/x", broker_url=broker)
    for ok in ("redis://r:6379/0", "rediss://:pw@r:6380/1"):
        assert Settings(environment="production", database_url="postgresql+psycopg://u@db/x",
                        broker_url=ok).broker_url == ok


def test_sea_state_and_point_limits_are_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    assert (Settings().max_sea_states, Settings().max_points, Settings().max_sea_state_points) == (50, 50, 500)
    monkeypatch.setenv("SEAKEEP_MAX_SEA_STATE_POINTS", "7")
    assert Settings().max_sea_state_points == 7


def test_visibility_timeout_must_exceed_hard_time_limit() -> None:
    with pytest.raises(ValidationError, match="visibility_timeout_s"):
        Settings(job_hard_time_limit_s=1900, visibility_timeout_s=1800)


def test_get_settings_is_cached_until_reset(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SEAKEEP_MAX_SPEEDS", "3")
    first = get_settings()
    assert get_settings() is first and first.max_speeds == 3
    monkeypatch.setenv("SEAKEEP_MAX_SPEEDS", "4")
    reset_settings()
    assert get_settings().max_speeds == 4


def test_sweeper_periods_are_settings_with_derived_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    from worker.sweeper import requeue_queued_after_s, sweep_interval_s

    s = Settings(heartbeat_stale_s=100.0)
    assert (s.requeue_queued_after_s, s.sweep_interval_s) == (None, None)
    # unset: 5 stale periods (at least 5 min) and a quarter of a stale period (at most 30 s)
    assert (requeue_queued_after_s(s), sweep_interval_s(s)) == (500.0, 25.0)
    monkeypatch.setenv("SEAKEEP_REQUEUE_QUEUED_AFTER_S", "42")
    monkeypatch.setenv("SEAKEEP_SWEEP_INTERVAL_S", "1.5")
    s = Settings()
    assert (requeue_queued_after_s(s), sweep_interval_s(s)) == (42.0, 1.5)
    with pytest.raises(ValidationError, match="sweep_interval_s"):
        Settings(sweep_interval_s=0)


def test_compose_environment_is_valid_production_settings_and_the_services_are_ordered() -> None:
    """docker-compose.yml (no Docker engine in CI): its SEAKEEP_* names are Settings fields, they
    pass the production checks, migrate runs once before api and worker, the worker scales."""
    import yaml  # a test dependency (pyproject [test]): never skipped
    compose = yaml.safe_load((Path(__file__).resolve().parents[2] / "docker-compose.yml").read_text())
    services = compose["services"]
    env = services["api"]["environment"]
    assert env == services["worker"]["environment"] == services["migrate"]["environment"]
    names = {k.removeprefix("SEAKEEP_").lower() for k in env}
    assert names <= set(Settings.model_fields), names - set(Settings.model_fields)
    # compose interpolates ${VAR:-default} from the host environment: take the defaults
    s = Settings(**{k.removeprefix("SEAKEEP_").lower(): re.sub(r"\$\{\w+:-([^}]*)\}", r"\1", v)
                    for k, v in env.items()})
    assert s.queue_name == "seakeep"
    assert s.environment == "production" and not s.embedded_worker
    assert services["migrate"]["depends_on"]["postgres"]["condition"] == "service_healthy"
    for name in ("api", "worker"):
        assert services[name]["depends_on"]["migrate"]["condition"] == "service_completed_successfully"
        assert services[name]["depends_on"]["redis"]["condition"] == "service_healthy"
    assert "container_name" not in services["worker"] and "ports" not in services["worker"]
    # python:3.11-slim has no curl: the api's probe must use the image's Python
    probe = services["api"]["healthcheck"]["test"]
    assert probe[1] == "python" and "/readyz" in probe[-1]
