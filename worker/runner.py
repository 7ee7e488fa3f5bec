"""Run one case and map how it ended to a job outcome: THE one place that does so.

Both paths that execute a case go through :func:`run_spec`: the Celery task
(``worker.tasks``, which stores the outcome in the job row) and ``seakeep solve`` (which
prints it). Neither touches the database here. How a run ends:

- returns normally -> ``succeeded`` with the result document;
- ``solver.errors.SolverError`` -> ``failed``, invalid-case, with the error's JSON ``pointer``;
- ``worker.pipeline.Cancelled`` (raised by the progress callback) -> ``cancelled``, no result;
- the time limit (ours, checked at each checkpoint, or Celery's ``SoftTimeLimitExceeded`` /
  ``TimeLimitExceeded``) -> ``failed``, time-limit: "the analysis exceeded the time limit
  of N s";
- a result that is not strict JSON (NaN, infinity) -> ``failed``, internal-error, saying so;
- anything else -> ``failed``, internal-error, naming only the exception class: its message
  may hold paths or host names, so it goes to the log (with the traceback), not to clients.

Unexpected errors are not retried: the same spec would fail the same way. Only a lost
worker earns another attempt (redelivery / the sweeper, up to ``max_attempts``).
"""
from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

# Only what a run needs: ``seakeep solve`` imports this module, so no database layer
# (api.results.store, worker.lifecycle), no Celery/billiard at import (tests/unit/test_cold_start.py).
from api.problems import problem_type
from api.results.arrays import check_strict_json
from solver.errors import SolverError

log = logging.getLogger(__name__)

Progress = Callable[[float, str], None]
RunCase = Callable[[dict[str, Any], Progress], dict[str, Any]]


class JobTimeLimitExceeded(Exception):
    """The run passed its (soft) time limit; raised at the next progress checkpoint."""

    def __init__(self, limit_s: float) -> None:
        super().__init__(time_limit_detail(limit_s))
        self.limit_s = limit_s


@dataclass(frozen=True)
class Outcome:
    """How a run ended: the status, and the result document or the error (the document's
    large members may be numpy arrays: ``worker.pipeline.run_case_arrays``)."""

    status: Literal["succeeded", "failed", "cancelled"]
    document: dict[str, Any] | None = None
    error: dict[str, Any] | None = None


def time_limit_detail(limit_s: float) -> str:
    return f"the analysis exceeded the time limit of {limit_s:g} s"


def time_limit_error(limit_s: float) -> dict[str, Any]:
    """The job error for a run stopped by its time limit."""
    return {"type": problem_type("time-limit"), "title": "Time limit exceeded",
            "detail": time_limit_detail(limit_s)}


def outcome_for_exception(exc: BaseException, *, time_limit_s: float | None = None) -> Outcome:
    """Map an exception that ended a run to its :class:`Outcome` (table in the module doc)."""
    from billiard.exceptions import SoftTimeLimitExceeded, TimeLimitExceeded

    from worker.pipeline import Cancelled

    if isinstance(exc, Cancelled):
        return Outcome("cancelled")
    if isinstance(exc, SolverError):
        return Outcome("failed", error={
            "type": problem_type("invalid-case"), "title": "Invalid case",
            "detail": str(exc), "pointer": exc.pointer,
        })
    if isinstance(exc, JobTimeLimitExceeded):
        return Outcome("failed", error=time_limit_error(exc.limit_s))
    if isinstance(exc, (SoftTimeLimitExceeded, TimeLimitExceeded)):
        limit = time_limit_s if time_limit_s is not None else _limit_from(exc)
        return Outcome("failed", error=time_limit_error(limit))
    log.error("unexpected error in the analysis", exc_info=exc)
    return Outcome("failed", error=internal_error(
        f"internal error ({type(exc).__name__}) while running the analysis; the operators have the details"))


def internal_error(detail: str) -> dict[str, Any]:
    """The job error of a run that failed through no fault of the case."""
    return {"type": problem_type("internal-error"), "title": "Internal error", "detail": detail}


#: Detail of a result document that is not strict JSON.
NOT_STRICT_JSON = ("the result contains a value that is not a finite number (NaN or infinity) "
                   "and cannot be stored")


def _limit_from(exc: BaseException) -> float:
    # billiard puts the limit (s) as the first argument of TimeLimitExceeded
    try:
        return float(exc.args[0])
    except (IndexError, TypeError, ValueError):
        return float("nan")


def run_spec(spec: dict[str, Any], progress: Progress | None = None, *,
             time_limit_s: float | None = None, run_case: RunCase | None = None) -> Outcome:
    """Run the case ``spec`` through the pipeline and return how it ended.

    Parameters
    ----------
    spec : the case document (validated by the wire schema).
    progress : ``progress(fraction, message)`` at each pipeline checkpoint; it may raise
        ``worker.pipeline.Cancelled`` to stop the run there.
    time_limit_s : soft time limit, s, checked at every checkpoint (so it holds in every
        Celery pool, solo and threads included, where Celery's own soft limit does not).
    run_case : the pipeline entry point (default ``worker.pipeline.run_case``, looked up at
        call time).
    """
    if run_case is None:
        from worker import pipeline

        run_case = pipeline.run_case
    started = time.monotonic()

    def checkpoint(fraction: float, message: str) -> None:
        if time_limit_s is not None and time.monotonic() - started > time_limit_s:
            raise JobTimeLimitExceeded(time_limit_s)
        if progress is not None:
            progress(fraction, message)

    try:
        document = run_case(spec, checkpoint)
    except Exception as exc:  # noqa: BLE001 - this is the one place that maps them all
        return outcome_for_exception(exc, time_limit_s=time_limit_s)
    # The result must be strict JSON (no NaN/Infinity) to be stored and served: a document
    # that is not fails here, as an internal error, not later in the database.
    try:
        check_strict_json(document)
    except ValueError:
        log.exception("result document is not strict JSON")
        return Outcome("failed", error=internal_error(NOT_STRICT_JSON))
    except Exception as exc:  # noqa: BLE001 - e.g. a non-serialisable object in the document
        return outcome_for_exception(exc, time_limit_s=time_limit_s)
    return Outcome("succeeded", document=document)
