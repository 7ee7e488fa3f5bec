"""docker-compose.yml's production details (no Docker engine in CI): pinned images, the worker's
health check, the database password passed by parts (never pasted into a URL)."""
from __future__ import annotations

import re
from pathlib import Path

import yaml

from api.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
COMPOSE = yaml.safe_load((ROOT / "docker-compose.yml").read_text())


def test_every_image_is_pinned_to_a_patch_release() -> None:
    for name, service in COMPOSE["services"].items():
        if "image" in service and "build" not in service:
            repo, _, tag = service["image"].partition(":")
            parts = 2 if repo == "postgres" else 3  # PostgreSQL >= 10 numbers its patch releases 16.4
            assert re.fullmatch(r"\d+" + r"\.\d+" * (parts - 1) + r"-[\w.-]+(@sha256:[0-9a-f]{64})?", tag), (name, tag)


def test_the_worker_has_a_health_check_that_pings_it() -> None:
    check = COMPOSE["services"]["worker"]["healthcheck"]
    assert check["test"][:4] == ["CMD", "python", "-m", "worker.health"]
    assert (ROOT / "worker" / "health.py").is_file()


def test_the_database_password_is_a_part_not_inside_a_url() -> None:
    env = COMPOSE["services"]["api"]["environment"]
    assert "SEAKEEP_DATABASE_URL" not in env and env["SEAKEEP_DATABASE_PASSWORD"] == "${POSTGRES_PASSWORD:-seakeep}"
    values = {k.removeprefix("SEAKEEP_").lower(): re.sub(r"\$\{\w+:-([^}]*)\}", r"\1", v) for k, v in env.items()}
    values["database_password"] = "p@ss:w/rd#%"  # what an operator may set POSTGRES_PASSWORD to
    assert Settings(**values).database_url == "postgresql+psycopg://seakeep:p%40ss%3Aw%2Frd%23%25@postgres:5432/seakeep"
