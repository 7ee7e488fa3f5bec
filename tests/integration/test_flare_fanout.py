"""A flare study (issue 14) fanned out over two real worker processes on PostgreSQL + Redis
(worker.fanout, worker.flare_chunks): the same result document as a one-process run.

The paper's ship (examples/fang2013-flare-study-case.json) with 3 flare changes at one
amplitude and 3 frequencies: 4 hulls x 3 = 12 runs, chunks of 9 runs: 2 chunks.
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
from sqlalchemy import func, select

from api.db.models import Job, LookupChunk, ResultArray
from api.db.session import session_scope
from worker_support import Workers, service_env, wait_until

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[2]
CASE = json.loads((ROOT / "examples/fang2013-flare-study-case.json").read_text())
CASE["analysis"]["options"].update(flare_deg=[3.0, 7.0, 15.0], amplitudes=[1.0], omegas=[0.384, 0.478, 0.638])


def _leaves(doc, path=""):
    """(path, value) of every leaf of a JSON document."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _leaves(v, f"{path}/{k}")
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _leaves(v, f"{path}/{i}")
    else:
        yield path, doc


def test_fanned_out_flare_study_equals_a_one_process_run_and_both_workers_took_part(settings_pg, tmp_path, api_client):
    from api.auth.keys import create_key
    from worker.pipeline import run_case

    pool = Workers(service_env(settings_pg, tmp_path), tmp_path)
    with session_scope(settings_pg) as session:
        key = create_key(session, "flare-owner", ["jobs:read", "jobs:write"], "writer")
    headers = {"Authorization": f"Bearer {key}"}
    try:
        pool.start(wait=False), pool.start(wait=False)
        for w in pool.started:
            w.wait_ready(timeout=60)
        started = time.monotonic()
        answer = api_client.post("/v1/jobs", json={**CASE, "force": True}, headers=headers)
        assert answer.status_code == 202, answer.text
        job_id = answer.json()["id"]

        def finished():
            job = api_client.get(f"/v1/jobs/{job_id}", headers=headers).json()
            return job if job["status"] in ("succeeded", "failed", "cancelled") else None

        job = wait_until(finished, 240, "the flare study job", interval=0.3)
        assert job["status"] == "succeeded", (job, pool.logs())
        print(f"\nflare study of 12 runs by 2 workers in {time.monotonic() - started:.1f} s")
        fanned = api_client.get(f"/v1/jobs/{job_id}/result", headers=headers).json()
    finally:
        pool.close()
    with session_scope(settings_pg) as session:
        chunks = session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id)).all()
        spec = session.get(Job, job_id).spec  # as stored (validated, speeds in m/s)
        scratch = session.scalar(select(func.count()).select_from(ResultArray).where(ResultArray.job_id == job_id))
    assert len(chunks) == 2 and all(c.status == "done" for c in chunks)
    assert len({c.worker for c in chunks}) == 2, [c.worker for c in chunks]
    assert scratch == 0  # the per-run arrays are dropped once assembled
    assert [c["runs"] for c in fanned["provenance"].pop("chunks")] == [[0, 9], [9, 12]]

    local = json.loads(json.dumps(run_case(spec)))  # what one process gives (seakeep solve), as JSON
    for doc in (local, fanned):
        doc["provenance"].pop("elapsed_s")
    a, b = dict(_leaves(local)), dict(_leaves(fanned))
    assert a.keys() == b.keys()
    numbers = [p for p, v in a.items() if isinstance(v, float)]
    assert {p: v for p, v in a.items() if p not in numbers} == {p: v for p, v in b.items() if p not in numbers}
    # the same runs, each chunk advancing up to 9 of them together instead of 12: equal to round-off
    np.testing.assert_allclose([b[p] for p in numbers], [a[p] for p in numbers], rtol=1e-12, atol=0.0)
    assert len(fanned["flare_study"]["increase_pct"]) == 3
