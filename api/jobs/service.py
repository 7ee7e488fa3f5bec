"""Job submission, look-up, cancellation and results (the routes only call these)."""
from __future__ import annotations

import hashlib
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from sqlalchemy import bindparam, exists, insert, select, text, update
from sqlalchemy.orm import Session
from sqlalchemy.orm.attributes import set_committed_value

from api.auth.keys import Principal
from api.db.models import Job, Result, new_id, utcnow
from api.hulls import service as hulls
from api.jobs import idempotency
from api.jobs.inline import _checked, inline_spec  # noqa: F401 - inline_spec: part of this service
from api.jobs.views import job_body, job_out, poll_headers
from api.db.session import AUTOCOMMIT, EncodedJSON
from api.jsonutil import spec_json
from api.pagination import page, paginate
from api.problems import Problem, invalid
from api.queue import enqueue
from api.results import store as result_store
from api.schemas.case import CaseIn
from api.settings import Settings

#: Statuses of an earlier identical job that is returned instead of running the case again
#: (unless a cancel was requested for it).
REUSABLE = ("queued", "running", "succeeded")
#: progress_message of a job the broker could not take: no host, port or exception text reaches
#: clients (the reason is logged by ``api.queue.enqueue``).
BROKER_DOWN_MESSAGE = "queued; the broker is unreachable, the job will be sent again once it is back"

#: SQLite (the embedded default, one API process) has no advisory locks: one process lock
_SQLITE_SUBMIT = threading.Lock()
#: Looks at an Idempotency-Key before giving up with a 409: each retry follows a concurrent
#: request that recorded the same key first (its answer is then replayed).
KEY_ATTEMPTS = 3


@contextmanager
def _sqlite_serialised(session: Session) -> Iterator[None]:
    """On SQLite, one submission at a time in this process (reuse check, key look-up and insert
    are then atomic; SQLite has one writer anyway). A no-op on PostgreSQL, where row locks,
    the key's primary key and :func:`_serialise_identical` do it."""
    if session.get_bind().dialect.name != "sqlite":
        yield
        return
    with _SQLITE_SUBMIT:
        yield


def _serialise_identical(session: Session, owner: str, digest: str) -> None:
    """Make the reuse check and the insert of identical cases of one owner atomic on PostgreSQL:
    a transaction-scoped advisory lock on (owner, spec hash), released by the commit that inserts
    the job, so a concurrent identical submission waits and then finds that job (READ COMMITTED:
    its check sees the committed row). Without it, simultaneous identical POSTs without an
    Idempotency-Key each missed the other and created duplicate jobs."""
    if session.get_bind().dialect.name == "postgresql":
        key = int.from_bytes(hashlib.sha256(f"{owner}\x00{digest}".encode()).digest()[:8], "big", signed=True)
        session.connection().execute(_ADVISORY_LOCK, {"k": key})


_ADVISORY_LOCK = text("SELECT pg_advisory_xact_lock(:k)")


def build_spec(session: Session, who: Principal, case: CaseIn) -> tuple[dict[str, Any], str | None]:
    """The stored spec: hull_id resolved to the inline hull + mass, speeds converted to m/s."""
    if case.hull_id is None:
        return inline_spec(case), None
    spec = case.model_dump(mode="json", exclude_none=True)
    spec.pop("force", None)
    hull = hulls.find(session, who, case.hull_id)
    if hull is None:
        raise invalid("/hull_id", f"no registered hull {case.hull_id!r} for this API key's owner")
    spec["hull"], spec["mass"] = hull.spec["hull"], hull.spec["mass"]
    return _checked(spec, case), case.hull_id


def answer_body(job: Job, reused: bool = False) -> dict[str, Any]:
    """The JSON answer of ``POST /v1/jobs`` for ``job`` (what an Idempotency-Key replays)."""
    return job_body(job, reused=reused)


def answer_headers(body: dict[str, Any]) -> dict[str, str]:
    """Headers of a ``POST /v1/jobs`` answer ``body``: ``Location``, and ``Retry-After`` (when to
    poll) while the job is not final."""
    return {"Location": body["links"]["self"], **poll_headers(body["status"])}


def submit(session: Session, who: Principal, case: CaseIn, settings: Settings,
           idempotency_key: str | None = None) -> tuple[int, dict[str, Any]]:
    """Create (or reuse) the job of ``case``: (HTTP status, answer body).

    An identical case (same spec_hash) of the same owner that is queued, running or succeeded
    is returned with 200 and ``reused``, unless ``case.force``. Otherwise a new queued job is
    committed, then sent to the broker (202). With an ``idempotency_key`` the key's answer is
    committed in the same transaction as the job (``api.jobs.idempotency``), on this one session,
    and a key answered before is replayed. Everything runs on the request's one connection.
    """
    hulls.validate_limits(case, settings)
    request_hash = None if idempotency_key is None else idempotency.request_hash(case)
    for _ in range(KEY_ATTEMPTS):
        try:
            with _sqlite_serialised(session):
                status, body, job = _submit_once(session, who, case, settings, idempotency_key, request_hash)
        except idempotency.KeyTaken:
            session.rollback()  # a concurrent request recorded the key first: replay its answer
            continue
        if job is not None:
            body = _send(session, job, settings, idempotency_key, body)
        return status, body
    raise idempotency.in_flight(idempotency_key or "")


def _submit_once(session: Session, who: Principal, case: CaseIn, settings: Settings, key: str | None,
                 request_hash: str | None) -> tuple[int, dict[str, Any], Job | None]:
    """One attempt: (status, body, the new job to send to the broker or None), committed."""
    slot = None
    if key is not None and request_hash is not None:
        found = idempotency.look(session, settings, who.owner, key, request_hash)
        if isinstance(found, idempotency.Replay):
            session.commit()
            return found.status, found.body, None
        slot = found
        if slot.earlier_job is not None:  # an older release's dead claim that did make its job
            body = answer_body(slot.earlier_job)
            idempotency.record(session, slot, slot.earlier_job.id, 202, body)
            session.commit()
            return 202, body, None
    spec, hull_id = build_spec(session, who, case)
    # encoded once (jsonutil.spec_json): the hash (= jsonutil.spec_hash: the spec has no "force") and the stored row
    spec = EncodedJSON.of(spec, spec_json(spec))
    digest = hashlib.sha256(spec.text.encode()).hexdigest()
    values = dict(id=new_id(), owner=who.owner, kind=case.analysis.kind, status="queued", progress=0.0,
                  progress_message="queued", attempts=0, max_attempts=settings.max_attempts,
                  cancel_requested=False, spec=spec, spec_hash=digest, hull_id=hull_id, created_at=utcnow(),
                  idempotency_key=key)
    connection = session.connection()
    if not case.force:
        _serialise_identical(session, who.owner, digest)
        # the reuse check and the insert in one statement (the lock above makes it atomic against
        # an identical concurrent submission); the earlier job is read only when there is one
        if connection.execute(_INSERT_UNLESS_REUSABLE, values).rowcount == 0:
            earlier = session.scalar(select(Job).where(*_reusable(who.owner, digest))
                                     .order_by(Job.created_at.desc()).limit(1))
            if earlier is not None:
                body = answer_body(earlier, reused=True)
                if slot is not None:
                    idempotency.record(session, slot, earlier.id, 200, body)
                session.commit()  # ends the transaction: releases the advisory lock
                return 200, body, None
            connection.execute(_INSERT_JOB, values)  # it stopped being reusable in between
    else:
        connection.execute(_INSERT_JOB, values)
    # Core INSERTs of the values known here, not the ORM's unit of work (its flush cost ~1 ms of
    # API CPU a POST, docs/BENCHMARKS.md); the Job object, never added to the session, carries
    # them to the answer
    job = Job(**values)
    body: dict[str, Any] = {}  # the answer is made once the job is sent (_send)
    if slot is not None:
        body = answer_body(job)
        idempotency.record(session, slot, job.id, 202, body)
    session.commit()  # job and key together, before any worker can hear of the job (and the lock is released)
    return 202, body, job


def _reusable(owner: Any, digest: Any) -> tuple[Any, ...]:
    """Conditions of an earlier job of ``owner`` with spec hash ``digest`` that answers a new
    identical submission (values or bound parameters)."""
    return (Job.owner == owner, Job.spec_hash == digest, Job.status.in_(REUSABLE),
            Job.cancel_requested.is_(False))  # a job being cancelled will not deliver


_JOBS = Job.__table__
_INSERT_JOB = insert(_JOBS)
#: The columns a submission writes (the others keep their null / server defaults).
_INSERTED = ("id", "owner", "kind", "status", "progress", "progress_message", "attempts", "max_attempts",
             "cancel_requested", "spec", "spec_hash", "hull_id", "created_at", "idempotency_key")
#: INSERT ... SELECT <the values> WHERE NOT EXISTS (a reusable identical job): built once, so each
#: execution is a hit of SQLAlchemy's compiled cache; the parameters are the insert's values.
_INSERT_UNLESS_REUSABLE = insert(_JOBS).from_select(
    _INSERTED,
    select(*(bindparam(name, type_=_JOBS.c[name].type) for name in _INSERTED))
    .where(~exists().where(*_reusable(bindparam("owner"), bindparam("spec_hash"))))
).execution_options(preserve_rowcount=True)  # an INSERT's rowcount is not kept by default

#: Job columns that change after the insert (by this request, a worker or the sweeper)
LIVE_COLUMNS = (Job.status, Job.progress, Job.progress_message, Job.attempts, Job.worker, Job.heartbeat_at,
                Job.enqueued_at, Job.started_at, Job.finished_at, Job.error, Job.cancel_requested)


#: The enqueue's record (prebuilt, as the inserts): the send's time, or the broker-down message; the
#: columns a worker or the sweeper may have changed meanwhile come back with the UPDATE (no SELECT
#: of the row, and of its spec, for the answer).
_SENT = (update(Job).where(Job.id == bindparam("job_id"), Job.enqueued_at.is_(None))
         .values(enqueued_at=bindparam("now")).returning(*LIVE_COLUMNS))
_NOT_SENT = (update(Job).where(Job.id == bindparam("job_id"), Job.status == "queued")
             .values(progress_message=BROKER_DOWN_MESSAGE).returning(*LIVE_COLUMNS))
_LIVE = select(*LIVE_COLUMNS).where(Job.id == bindparam("job_id"))


def _send(session: Session, job: Job, settings: Settings, key: str | None, body: dict[str, Any]) -> dict[str, Any]:
    """Hand the committed ``job`` to the broker and record that; the answer to send."""
    failure = enqueue(job.id, settings)
    # each of the statements below is complete by itself (a crash between them leaves what a crash
    # before them would: the sweeper re-sends, the key replays the first body): autocommit, no
    # BEGIN and COMMIT round trips
    connection = session.connection(execution_options=AUTOCOMMIT)
    row = connection.execute(*((_SENT, {"job_id": job.id, "now": utcnow()}) if failure is None
                               else (_NOT_SENT, {"job_id": job.id}))).one_or_none()
    if row is None:  # the row had moved on (enqueued by the sweeper, claimed): read it
        row = connection.execute(_LIVE, {"job_id": job.id}).one()
    for column, value in zip(LIVE_COLUMNS, row):
        set_committed_value(job, column.key, value)
    body = answer_body(job)
    if key is not None:  # replays then show what this answer shows (a crash before this replays the first body)
        idempotency.refresh_answer(session, job.owner, key, job.id, body)
    session.commit()
    return body


#: What a job's answer shows (``api.jobs.views.job_out``): every column but the spec, whose 13 kB
#: of JSON a status call would otherwise decode each time.
VIEW_COLUMNS = (Job.id, Job.owner, Job.kind, Job.max_attempts, Job.spec_hash, Job.hull_id, Job.created_at,
                *LIVE_COLUMNS)


def view(session: Session, who: Principal, job_id: str) -> Any:
    """The answer's columns of job ``job_id`` (a row with the ``Job`` attribute names); 404 when
    the caller cannot see it."""
    row = session.execute(hulls.visible(select(*VIEW_COLUMNS).where(Job.id == job_id), Job, who)).one_or_none()
    if row is None:
        raise Problem(404, f"no job {job_id!r}", slug="not-found")
    return row


def get(session: Session, who: Principal, job_id: str) -> Job:
    stmt = hulls.visible(select(Job).where(Job.id == job_id), Job, who)
    job = session.scalar(stmt)
    if job is None:
        raise Problem(404, f"no job {job_id!r}", slug="not-found")
    return job


def list_page(session: Session, who: Principal, status: str | None, kind: str | None,
              cursor: str | None, limit: int) -> tuple[list[Job], str | None]:
    stmt = hulls.visible(select(Job), Job, who)
    if status:
        stmt = stmt.where(Job.status == status)
    if kind:
        stmt = stmt.where(Job.kind == kind)
    return page(list(session.scalars(paginate(stmt, Job, cursor, limit))), limit)


def cancel(session: Session, who: Principal, job_id: str) -> tuple[int, Job]:
    """Queued -> cancelled at once (200); running -> cancel requested (202); finished -> 409.

    Conditional UPDATEs, so a worker claiming the job at the same moment cannot slip between
    the check and the change.
    """
    job = get(session, who, job_id)
    now = utcnow()
    done = session.execute(update(Job).where(Job.id == job.id, Job.status == "queued").values(
        status="cancelled", cancel_requested=True, finished_at=now, progress_message="cancelled before it ran"))
    if done.rowcount == 1:
        session.commit()
        session.refresh(job)
        return 200, job
    asked = session.execute(update(Job).where(Job.id == job.id, Job.status == "running").values(cancel_requested=True))
    session.commit()
    session.refresh(job)
    if asked.rowcount == 1:
        return 202, job
    raise Problem(409, f"job {job.id} is already {job.status}; only queued or running jobs can be cancelled",
                  slug="job-finished", title="Job already finished", job_status=job.status)


def result_document(session: Session, who: Principal, job_id: str) -> dict[str, Any]:
    """The v1 result document of a succeeded job, its arrays as numpy arrays; 409 while it is not."""
    return result_store.read(session, result_row(session, who, job_id)).document()


def result_row(session: Session, who: Principal, job_id: str) -> Result:
    """The ``results`` row of a succeeded job (:mod:`api.results.store` reads it); 409 while it is not."""
    job = get(session, who, job_id)
    if job.status != "succeeded":
        extra: dict[str, Any] = {"job_status": job.status}
        if job.error:
            extra["job_error"] = job.error
        raise Problem(409, f"job {job.id} is {job.status}: a result exists only once it has succeeded",
                      slug="result-not-ready", title="Result not available", **extra)
    row = session.scalar(select(Result).where(Result.job_id == job.id))
    if row is None:
        raise Problem(409, f"job {job.id} succeeded but its result is missing", slug="result-missing")
    return row


__all__ = ["inline_spec", "build_spec", "submit", "get", "list_page", "cancel", "result_document", "result_row", "job_out"]
