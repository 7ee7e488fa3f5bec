"""The statement bounds of tests/unit/test_submission_cost.py on PostgreSQL (issue 13 item 10):
one connection per POST, and one statement more than on SQLite, the advisory lock that makes the
reuse check and the insert of identical cases atomic."""
from __future__ import annotations

import pytest
from unit_scenarios import load_unit_module

from api.db.session import get_engine

pytestmark = pytest.mark.integration
cost = load_unit_module("test_submission_cost.py")  # the same counters and cases as the SQLite test

UNKEYED_MAX_STATEMENTS = cost.UNKEYED_MAX_STATEMENTS + 1  # + pg_advisory_xact_lock
KEYED_MAX_STATEMENTS = cost.KEYED_MAX_STATEMENTS + 1


def test_one_post_sends_a_bounded_number_of_statements_on_one_connection_on_postgresql(api_client, auth,
                                                                                       settings_pg):
    calls = cost.count_calls(get_engine(settings_pg.database_url))
    assert api_client.post("/v1/jobs", json=cost.case(2.0), headers=auth).status_code == 202  # verifies the key
    calls()
    assert api_client.post("/v1/jobs", json=cost.case(2.1), headers=auth).status_code == 202
    unkeyed = calls()
    assert api_client.post("/v1/jobs", json=cost.case(2.2), headers={**auth, "Idempotency-Key": "pg-1"}).status_code == 202
    keyed = calls()
    print(f"PostgreSQL: unkeyed POST {unkeyed}, keyed POST {keyed}")
    assert unkeyed["statements"] <= UNKEYED_MAX_STATEMENTS and unkeyed["checkouts"] == 1
    assert keyed["statements"] <= KEYED_MAX_STATEMENTS and keyed["checkouts"] == 1
