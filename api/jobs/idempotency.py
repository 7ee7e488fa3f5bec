"""``Idempotency-Key`` for ``POST /v1/jobs``: a retried request gets the first answer again.

Per owner and key: the same body replays the first answer (same status code and body); a
different body answers 422. The key's row is written **in the job's own transaction**, with the
job id and the answer, on the request's one database connection (:func:`record`): either both
the job and its key are committed or neither is. So

- a crash of the API between committing the job and answering leaves a key that names the job:
  the client's retry replays it instead of creating a second job (with ``force: true`` too);
- a request never needs a second connection while it holds its own (15 concurrent keyed POSTs
  used to exhaust a pool of 5 + 10 waiting for each other's claim transactions);
- a concurrent request with the same key waits for the first one's commit (PostgreSQL: the
  unique primary key; SQLite: the submission lock of ``api.jobs.service``), finds the key taken
  (:class:`KeyTaken`), rolls back and replays the committed answer.

Keys are kept for ``Settings.idempotency_ttl_s`` (default 24 h) from their first answer: an older
key is ignored (a request with it is a new request, whatever its body, and takes the row over by
compare-and-set on its time) and the sweeper deletes it (:func:`delete_expired`, from
``worker.sweeper.sweep``, in bounded batches).

Rows without an answer are written only by releases before 0.2 (which claimed a key in a
transaction of its own before creating the job). During a rolling upgrade such a claim is
honoured: 409 with ``Retry-After`` while it is fresh; once it is ``IN_FLIGHT_STALE_S`` old its
request counts as dead and the job it may have made (``jobs.idempotency_key``) is the answer.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any

from pydantic import BaseModel
from sqlalchemy import delete, select, tuple_, update
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from api.db.models import IdempotencyKey, Job, utcnow
from api.db.session import session_scope
from api.jsonutil import sha256_of
from api.problems import Problem
from api.settings import Settings

log = logging.getLogger(__name__)

#: Age (s) of an unanswered claim (of a release before 0.2) after which its request counts as dead.
IN_FLIGHT_STALE_S = 120.0
MAX_KEY_LENGTH = 200
#: ``Retry-After`` (s) of the 409 while an older release's first request is being processed.
RETRY_AFTER_S = 1
#: Expired keys deleted per transaction by :func:`delete_expired`, and transactions per call (a
#: sweeper pass): a backlog is worked off over several passes, each lock held briefly.
DELETE_BATCH = 1000
DELETE_BATCHES_PER_PASS = 10


@dataclass(frozen=True)
class Replay:
    """The answer recorded for the key: sent again as it was."""

    status: int
    body: dict[str, Any]


@dataclass(frozen=True)
class Slot:
    """Where this request's answer goes: a new row (``taken_from`` None), or the row of an
    expired or dead key, taken over only while its time is still ``taken_from`` (compare-and-set).
    ``earlier_job`` is the job a dead claim of an older release made, if it made one."""

    owner: str
    key: str
    request_hash: str
    taken_from: datetime | None = None
    earlier_job: Job | None = None


class KeyTaken(Exception):
    """Another request recorded this key first (between :func:`look` and :func:`record`): roll
    back and look again (its answer is then replayed, or its body differs: 422)."""


def expired_before(settings: Settings, now: datetime | None = None) -> datetime:
    """Keys recorded before this time are expired (``Settings.idempotency_ttl_s``)."""
    return (now or utcnow()) - timedelta(seconds=settings.idempotency_ttl_s)


def request_hash(body: BaseModel) -> str:
    """The digest a key's request body is compared by (the validated body, so that key order and
    number formatting of the JSON text do not matter)."""
    return sha256_of(body.model_dump(mode="json"))


def check_key(key: str) -> None:
    """400 for a key that is empty, too long or not printable (NUL cannot be stored in PostgreSQL)."""
    if not key or len(key) > MAX_KEY_LENGTH:
        raise Problem(400, f"Idempotency-Key must be 1..{MAX_KEY_LENGTH} characters", slug="invalid-idempotency-key",
                      errors=[{"parameter": "Idempotency-Key", "in": "header",
                               "detail": f"{len(key)} characters; 1..{MAX_KEY_LENGTH} allowed"}])
    if not key.isprintable():
        raise Problem(400, "Idempotency-Key must be printable text", slug="invalid-idempotency-key",
                      errors=[{"parameter": "Idempotency-Key", "in": "header", "detail": "control characters"}])


def _reused(key: str) -> Problem:
    return Problem(422, f"Idempotency-Key {key!r} was already used with a different request body; "
                   "use a new key for a new request", slug="idempotency-key-reused", title="Idempotency key reused",
                   errors=[{"parameter": "Idempotency-Key", "in": "header",
                            "detail": "already used with a different request body"}])


def in_flight(key: str) -> Problem:
    return Problem(409, f"a request with Idempotency-Key {key!r} is still being processed; retry shortly",
                   slug="idempotency-key-in-flight", title="Request in progress",
                   headers={"Retry-After": str(RETRY_AFTER_S)})


def look(session: Session, settings: Settings, owner: str, key: str, request_hash: str) -> Replay | Slot:
    """The recorded answer of ``key`` (a :class:`Replay`), or the :class:`Slot` this request's
    answer will take; 422 when the key was used with another body, 409 while an older release's
    claim of it is fresh. Reads in ``session`` (the request's transaction), writes nothing."""
    check_key(key)
    row = session.get(IdempotencyKey, (owner, key), populate_existing=True)
    if row is None:
        return Slot(owner, key, request_hash)
    now = utcnow()
    if row.created_at <= expired_before(settings, now):  # a new request, whatever its body
        return Slot(owner, key, request_hash, taken_from=row.created_at)
    if row.request_hash != request_hash:
        raise _reused(key)
    if row.response_status is not None:
        return Replay(row.response_status, dict(row.response_body or {}))
    if now - row.created_at < timedelta(seconds=IN_FLIGHT_STALE_S):
        raise in_flight(key)
    earlier = session.scalar(select(Job).where(Job.owner == owner, Job.idempotency_key == key,
                                               Job.created_at >= row.created_at)
                             .order_by(Job.created_at).limit(1))
    return Slot(owner, key, request_hash, taken_from=row.created_at, earlier_job=earlier)


def record(session: Session, slot: Slot, job_id: str, status: int, body: dict[str, Any]) -> None:
    """Write the answer of ``slot`` in the job's transaction (flushed, not committed).

    Raises :class:`KeyTaken` when another request recorded the key since :func:`look` (the
    insert hit the primary key, or the row taken over changed): the caller rolls back."""
    values = dict(request_hash=slot.request_hash, job_id=job_id, response_status=status, response_body=body)
    if slot.taken_from is None:
        session.add(IdempotencyKey(owner=slot.owner, key=slot.key, created_at=utcnow(), **values))
        try:
            session.flush()  # PostgreSQL: waits here for a concurrent first request's commit
        except IntegrityError as exc:
            raise KeyTaken(slot.key) from exc
        return
    taken = session.execute(
        update(IdempotencyKey)
        .where(IdempotencyKey.owner == slot.owner, IdempotencyKey.key == slot.key,
               IdempotencyKey.created_at == slot.taken_from)
        .values(created_at=utcnow(), **values)
        .execution_options(synchronize_session=False))
    if taken.rowcount != 1:
        raise KeyTaken(slot.key)


def refresh_answer(session: Session, owner: str, key: str, job_id: str, body: dict[str, Any]) -> None:
    """Replace the recorded body of ``key`` by the answer actually sent (the job once it was handed
    to the broker), in the request's session; only while the key still names ``job_id``."""
    session.execute(update(IdempotencyKey)
                    .where(IdempotencyKey.owner == owner, IdempotencyKey.key == key, IdempotencyKey.job_id == job_id)
                    .values(response_body=body).execution_options(synchronize_session=False))


def lookup(settings: Settings, owner: str, key: str) -> IdempotencyKey | None:
    """The row of ``key``, None when there is none or it has expired."""
    with session_scope(settings) as session:
        return session.scalar(select(IdempotencyKey).where(
            IdempotencyKey.owner == owner, IdempotencyKey.key == key,
            IdempotencyKey.created_at > expired_before(settings)))


def delete_expired(settings: Settings, now: datetime | None = None, *, batch: int = DELETE_BATCH,
                   max_batches: int = DELETE_BATCHES_PER_PASS) -> int:
    """Delete keys older than ``Settings.idempotency_ttl_s``, oldest first, ``batch`` rows per
    transaction and at most ``max_batches`` transactions (what is left goes on the next call);
    returns how many. The age cut is on the DELETE itself, not only in its sub-select, so a key
    that a request took over in between (its time renewed) is kept."""
    cutoff = expired_before(settings, now)
    expired = IdempotencyKey.created_at <= cutoff
    deleted = 0
    for _ in range(max_batches):
        oldest = (select(IdempotencyKey.owner, IdempotencyKey.key).where(expired)
                  .order_by(IdempotencyKey.created_at).limit(batch))
        with session_scope(settings) as session:
            n = session.execute(
                delete(IdempotencyKey)
                .where(expired, tuple_(IdempotencyKey.owner, IdempotencyKey.key).in_(oldest))
                .execution_options(synchronize_session=False)
            ).rowcount
        deleted += n
        if n < batch:
            break
    return deleted
