"""The sweeper's rules for the chunks of fanned-out jobs (worker.fanout), one pass at a time.

A fanned-out job (``lookup_table``, ``flare_study``) (one with ``lookup_chunks`` rows) is alive while its chunks
are: :func:`fanned_out` lets :func:`worker.sweeper.sweep` leave such a parent to these rules
instead of its stale and hung rules (the parent task ended after the fan-out; the chunks beat
for it). Per pass, as the job rules do, each change a compare-and-set on what was read:

- a **running** chunk whose heartbeat is older than ``heartbeat_stale_s`` lost its worker: back
  to ``queued`` and sent again (its next claim counts the attempt; the claim fails the job once
  the chunk has had ``max_attempts``);
- a **queued** chunk sent longer ago than ``requeue_queued_after_s`` (with the jobs' back-off,
  :func:`worker.sweeper.resend_due`), or any queued chunk after a broker reset, is sent again;
- a parent whose chunks are all ``done`` but still ``running`` (the worker of its last chunk
  died between the chunk's write and the assembly) is assembled;
- a parent whose cancellation was requested is ``cancelled`` with its unfinished chunks.
"""
from __future__ import annotations

import logging
from datetime import datetime, timedelta
from typing import Any, Callable

from sqlalchemy import exists, select, update

from api.db.models import Job, LookupChunk
from api.db.session import session_scope
from api.settings import Settings

log = logging.getLogger(__name__)


def fanned_out() -> Any:
    """SQL condition: the job has chunk rows (its liveness is its chunks')."""
    return exists().where(LookupChunk.job_id == Job.id)


def sweep_chunks(settings: Settings, now: datetime, *, broker_was_reset: bool = False,
                 send: Callable[[str, int], None] | None = None, stale_rule: bool = True) -> dict[str, int]:
    """One pass of the chunk rules; returns how many chunks (or jobs) each rule changed."""
    from worker.fanout import FANOUT_KINDS, assemble, send_chunks
    from worker.sweeper import requeue_queued_after_s, resend_due

    stale_before = now - timedelta(seconds=settings.heartbeat_stale_s)
    counts = {"chunks_requeued": 0, "chunks_resent": 0, "lookup_assembled": 0, "lookup_cancelled": 0}
    to_send: list[tuple[str, int]] = []
    with session_scope(settings) as session:
        parents = session.execute(select(Job.id, Job.cancel_requested)
                                  .where(Job.status == "running", Job.kind.in_(FANOUT_KINDS), fanned_out())).all()
        running = {job_id for job_id, cancel in parents if not cancel}
        for job_id, cancel in parents:
            if cancel and session.execute(update(Job).where(Job.id == job_id, Job.status == "running")
                                          .values(status="cancelled", finished_at=now, progress_message="cancelled")
                                          .execution_options(synchronize_session=False)).rowcount == 1:
                session.execute(update(LookupChunk).where(LookupChunk.job_id == job_id,
                                                          LookupChunk.status.in_(("queued", "running")))
                                .values(status="cancelled", finished_at=now)
                                .execution_options(synchronize_session=False))
                counts["lookup_cancelled"] += 1
        if running:
            chunks = session.execute(select(LookupChunk).where(LookupChunk.job_id.in_(running),
                                                               LookupChunk.status.in_(("queued", "running")))
                                     ).scalars().all()
            queued_before = now - timedelta(seconds=requeue_queued_after_s(settings))
            for c in chunks:
                seen = (LookupChunk.job_id == c.job_id, LookupChunk.chunk == c.chunk, LookupChunk.status == c.status,
                        LookupChunk.attempts == c.attempts)
                if c.status == "running":
                    if not stale_rule or (c.heartbeat_at is not None and c.heartbeat_at >= stale_before):
                        continue
                    rule, values = "chunks_requeued", {"status": "queued", "enqueued_at": now}
                elif broker_was_reset or c.enqueued_at is None or (
                        c.enqueued_at < queued_before and resend_due(settings, now, c.enqueued_at,
                                                                     c.started_at or c.enqueued_at)):
                    rule, values = "chunks_resent", {"enqueued_at": now}
                else:
                    continue
                if session.execute(update(LookupChunk).where(*seen).values(**values)
                                   .execution_options(synchronize_session=False)).rowcount == 1:
                    counts[rule] += 1
                    to_send.append((c.job_id, c.chunk))
                    log.warning("job %s: chunk %d (%s, worker %s, attempt %d): %s", c.job_id, c.chunk, c.status,
                                c.worker, c.attempts, rule)
    for job_id, chunk in to_send:
        send_chunks(job_id, [chunk], settings, send)
    for job_id in running:  # all chunks done but not assembled: the last chunk's worker died meanwhile
        if assemble(job_id, settings):
            counts["lookup_assembled"] += 1
    return counts
