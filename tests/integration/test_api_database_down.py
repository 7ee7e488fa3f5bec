"""The API while its database is unreachable: 503 problem+json with Retry-After, in words that
name no host, user or password (issue 13, "What it must show"), never a 500 with a traceback."""
from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from api.app import create_app

pytestmark = pytest.mark.integration


def test_every_database_route_answers_503_problem_json_without_the_url(settings_pg, caplog):
    down = settings_pg.model_copy(update={"database_url": "postgresql+psycopg://seakeep:s3cret@127.0.0.1:1/nope"})
    with TestClient(create_app(down), raise_server_exceptions=False) as client:
        answers = [client.get("/v1/jobs", headers={"Authorization": "Bearer sk_x_y"}),
                   client.post("/v1/jobs", json={"hull_id": "h"}, headers={"Authorization": "Bearer sk_x_y"})]
    for r in answers:
        assert r.status_code == 503, r.text
        assert r.headers["content-type"].startswith("application/problem+json")
        assert r.headers["retry-after"] == "5"
        assert r.json()["type"] == "urn:seakeep:problem:database-unavailable"
        assert "127.0.0.1" not in r.text and "s3cret" not in r.text and "psycopg" not in r.text
    assert "database unavailable" in caplog.text and "Traceback" not in caplog.text
