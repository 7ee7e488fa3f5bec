"""Lookup-table chunks on a stack the test owns (issue 11: "whatever survives a worker killed
mid-chunk: the chunk is redone, the table still completes exactly once").

The stack of ``test_faults`` (its own PostgreSQL cluster, Redis, API and prefork workers, each
killed by its own pid). A small box-barge table of 3 speeds (3 chunks) whose chunks are slowed by
the ``test_checkpoint_delay_s`` seam of ``worker_support`` so that a kill lands mid-chunk:

- the pool child running a chunk is SIGKILLed: its main process releases the chunk at once
  (``worker.lookup_chunks.ChunkRequest``) and it runs again well before its heartbeat is stale;
- a whole worker (main process and child) is SIGKILLed: the other worker's sweeper requeues the
  stale chunk.

Either way: every chunk done, the killed one at attempt 2, one result and one table row for the
job, and the table equal to a one-process build (``seakeep solve``'s) to 1e-12. Each test prints
what it measured.
"""
from __future__ import annotations

import os
import signal
import time
from typing import Any

import numpy as np
import pytest
from sqlalchemy import func, select

from api.db.models import LookupChunk, LookupTable
from api.db.session import session_scope
from solver.resistance import RECOMMENDED
from test_faults import Stack, make_stack, pg  # noqa: F401 - the fault tests' stack and its fixtures
from worker_support import box_case, wait_until

pytestmark = [pytest.mark.integration, pytest.mark.slow]

#: Seconds per slowed checkpoint of a chunk (3 slowed checkpoints: ~4.5 s a chunk run).
DELAY_S = 1.5


def lookup_case() -> dict[str, Any]:
    case = box_case(delay_s=DELAY_S)
    del case["conditions"]
    case["analysis"] = {"kind": "lookup_table", "options": {
        "speeds": [0.0, 1.0, 2.0], "headings_deg": [150.0, 180.0], "tp": [5.0, 7.0],
        "omegas": [0.6, 0.9, 1.2, 1.6, 2.2], "test_checkpoint_delay_s": DELAY_S}}
    return case


def chunks(stack: Stack, job_id: str) -> list[LookupChunk]:
    with session_scope(stack.settings) as session:
        return list(session.scalars(select(LookupChunk).where(LookupChunk.job_id == job_id)
                                    .order_by(LookupChunk.chunk)))


def running_chunk(stack: Stack, job_id: str) -> LookupChunk | None:
    """A chunk that has been running for a second (past its first heartbeat: mid-chunk)."""
    from api.db.models import utcnow

    now = utcnow()
    return next((c for c in chunks(stack, job_id) if c.status == "running" and c.started_at is not None
                 and (now - c.started_at).total_seconds() > 1.0), None)


def start_and_catch_a_chunk(stack: Stack) -> tuple[str, LookupChunk]:
    """Two prefork workers, the table submitted; (job id, a chunk mid-run)."""
    for _ in range(2):
        stack.workers.start(pool="prefork")
    job_id = stack.submit(lookup_case())
    return job_id, wait_until(lambda: running_chunk(stack, job_id), 30, "a chunk to be running")


def redone(stack: Stack, job_id: str, chunk: LookupChunk, timeout: float) -> LookupChunk:
    return wait_until(lambda: next((c for c in chunks(stack, job_id) if c.chunk == chunk.chunk and c.attempts == 2),
                                   None), timeout, "the killed chunk to run again")


def check_completed_once(stack: Stack, job_id: str, killed: LookupChunk) -> None:
    from worker.pipeline import run_case

    done = wait_until(lambda: stack.finished(job_id), 90, "the lookup table job to finish")
    assert done.status == "succeeded", (done.error, stack.logs())
    rows = {c.chunk: c for c in chunks(stack, job_id)}
    assert all(c.status == "done" for c in rows.values()), [(c.chunk, c.status) for c in rows.values()]
    assert rows[killed.chunk].attempts == 2, rows[killed.chunk].attempts  # the killed run, then the redo
    assert stack.results([job_id]) == {job_id: 1}
    with session_scope(stack.settings) as session:
        assert session.scalar(select(func.count()).select_from(LookupTable).where(LookupTable.job_id == job_id)) == 1
    table = stack.http.get(f"/v1/jobs/{job_id}/result").json()["lookup_table"]["r_aw_per_hs2"][RECOMMENDED]
    case = lookup_case()
    case["analysis"]["options"].pop("test_checkpoint_delay_s")
    one = run_case(case)["lookup_table"]["r_aw_per_hs2"][RECOMMENDED]
    np.testing.assert_allclose(np.asarray(table), np.asarray(one), rtol=1e-12, atol=0.0)


def test_a_pool_child_killed_mid_chunk_has_its_chunk_redone_at_once_and_the_table_completes_once(make_stack):
    stack = make_stack()
    job_id, chunk = start_and_catch_a_chunk(stack)
    killed = time.monotonic()
    os.kill(int(chunk.worker.rsplit("/", 1)[1]), signal.SIGKILL)  # the child only: its main process lives
    again = redone(stack, job_id, chunk, 30)
    recovery = time.monotonic() - killed
    print(f"\n[lookup faults] pool child SIGKILLed mid-chunk {chunk.chunk}: the chunk ran again after "
          f"{recovery:.1f} s (heartbeat stale after {stack.settings.heartbeat_stale_s:g} s) on {again.worker}")
    assert recovery < stack.settings.heartbeat_stale_s  # released by the main process, not by the sweeper
    check_completed_once(stack, job_id, chunk)


def test_a_worker_killed_mid_chunk_has_its_chunk_redone_by_the_other_and_the_table_completes_once(make_stack):
    stack = make_stack()
    job_id, chunk = start_and_catch_a_chunk(stack)
    pid = int(chunk.worker.rsplit("/", 1)[1])
    holder = next(w for w in stack.workers.started if w.proc.pid == os.getpgid(pid))
    killed = time.monotonic()
    holder.kill()  # SIGKILL to the main process and its child: the machine is gone
    redone(stack, job_id, chunk, stack.settings.heartbeat_stale_s + 30)
    recovery = time.monotonic() - killed
    print(f"\n[lookup faults] worker SIGKILLed mid-chunk {chunk.chunk}: the chunk ran again after {recovery:.1f} s "
          f"(heartbeat stale after {stack.settings.heartbeat_stale_s:g} s, then the other worker's sweep)")
    check_completed_once(stack, job_id, chunk)
