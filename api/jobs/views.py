"""A job row as its JSON answer (one function, so every route answers the same shape)."""
from __future__ import annotations

from typing import Any

from api.db.models import FINISHED_STATUSES, Job
from api.jobs.schemas import JobOut

#: ``Retry-After`` (s) of the answer of a job that is not final yet (queued or running): when a
#: client polling its status should ask again (a hint; RFC 9110 10.2.3, delay-seconds).
POLL_AFTER_S = 1


def _seconds(later: Any, earlier: Any) -> float | None:
    return None if later is None or earlier is None else round((later - earlier).total_seconds(), 6)


def job_body(job: Any, reused: bool = False) -> dict[str, Any]:
    """The JSON answer for ``job`` (a ``Job`` or a row of its columns), as the ``JobOut`` response
    model gives it: JSON types only (datetimes as ISO 8601 text)."""
    return JobOut.model_validate(job_out(job, reused=reused)).model_dump(mode="json")


def poll_headers(status: str) -> dict[str, str]:
    """``Retry-After`` for a job in ``status`` that is not final; none for a final one."""
    return {} if status in FINISHED_STATUSES else {"Retry-After": str(POLL_AFTER_S)}


def job_answer(job: Any) -> tuple[dict[str, Any], dict[str, str]]:
    """(body, headers) of ``GET /v1/jobs/{id}`` for ``job``."""
    return job_body(job), poll_headers(job.status)


def job_out(job: Any, reused: bool = False) -> dict[str, Any]:
    base = f"/v1/jobs/{job.id}"
    return {
        "id": job.id, "status": job.status, "kind": job.kind, "progress": job.progress,
        "progress_message": job.progress_message, "attempts": job.attempts,
        "max_attempts": job.max_attempts, "cancel_requested": job.cancel_requested,
        "reused": reused, "hull_id": job.hull_id, "spec_hash": job.spec_hash, "worker": job.worker,
        "error": job.error,
        "timings": {
            "created_at": job.created_at, "enqueued_at": job.enqueued_at, "started_at": job.started_at,
            "finished_at": job.finished_at, "heartbeat_at": job.heartbeat_at,
            "queue_wait_s": _seconds(job.started_at, job.created_at),
            "run_s": _seconds(job.finished_at, job.started_at),
        },
        "links": {"self": base, "result": f"{base}/result", "result_csv": f"{base}/result?format=csv",
                  "cancel": f"{base}/cancel"},
    }
