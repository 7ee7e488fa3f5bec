"""A lookup-table job on the embedded default (issue 11): SQLite database + kombu's SQL transport
+ the one local worker that ``seakeep serve`` spawns (``seakeep worker --pool solo``). The parent
fans out into chunk tasks on the same SQLite broker, the worker runs them one after the other,
the last one assembles the table, and the query answers from it: the same code path as
production, with no Redis and no PostgreSQL.
"""
from __future__ import annotations

import numpy as np
import pytest
from sqlalchemy import select

from api.auth.keys import create_key
from api.db.models import LookupChunk
from api.db.session import session_scope
from solver.resistance import RECOMMENDED
from test_lookup_faults import lookup_case
from test_worker_embedded import client, finished, home, settings, submit, workers  # noqa: F401 - fixtures
from worker_support import wait_until

pytestmark = pytest.mark.integration


def test_a_lookup_table_job_completes_on_the_embedded_worker_and_answers_queries(client, workers, settings):
    from worker.pipeline import run_case

    workers.start()
    case = lookup_case()
    case["analysis"]["options"].pop("test_checkpoint_delay_s")
    job_id = submit(client, case)
    done = wait_until(lambda: finished(client, job_id), 120, "the lookup table job to finish", interval=0.3)
    assert done["status"] == "succeeded", (done, workers.logs())
    with session_scope(settings) as session:
        rows = session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id)).all()
        reader = create_key(session, "alice", ["lookups:read"], name="embedded router")
    assert len(rows) == 3 and {c.status for c in rows} == {"done"} and len({c.worker for c in rows}) == 1
    table = client.get(f"/v1/jobs/{job_id}/result").json()["lookup_table"]
    one = run_case(case)["lookup_table"]["r_aw_per_hs2"][RECOMMENDED]
    np.testing.assert_allclose(np.asarray(table["r_aw_per_hs2"][RECOMMENDED]), np.asarray(one), rtol=1e-12, atol=0.0)
    answer = client.post(f"/v1/lookup-tables/{table['id']}/query", headers={"Authorization": f"Bearer {reader}"},
                         json={"speed": [1.0], "hs": [2.0], "tp": [7.0], "heading_deg": [180.0]})
    assert answer.status_code == 200, answer.text
    node = one[1][1][1]  # speed 1 m/s, heading 180, Tp 7 s: a grid node, R_aw = Hs^2 * node
    assert answer.json()["r_aw"] == [pytest.approx(4.0 * node, rel=1e-12)]
