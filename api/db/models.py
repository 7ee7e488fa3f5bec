"""SQLAlchemy 2.0 typed ORM models: the tables of the service contract.

The ``jobs`` table is the source of truth for a job (status, progress, attempts, heartbeat,
timings, error); Celery only delivers "run job X". The schema itself is created only by
the Alembic migrations in ``migrations/versions`` (this module must stay in step with them;
``tests/integration/test_migrations.py`` compares the two).
"""
from __future__ import annotations

import uuid
from datetime import datetime, timezone
from typing import Any

from sqlalchemy import (
    JSON,
    Boolean,
    CheckConstraint,
    DateTime,
    Float,
    ForeignKey,
    Index,
    Integer,
    LargeBinary,
    MetaData,
    String,
    Text,
    TypeDecorator,
)
from sqlalchemy.dialects.postgresql import JSONB
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

#: Explicit constraint names, so migrations can drop and alter them by name on every backend.
NAMING_CONVENTION = {
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}

#: Job states; ``FINISHED`` ones never change again.
JOB_STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
FINISHED_STATUSES = frozenset({"succeeded", "failed", "cancelled"})

#: JSON everywhere, stored as JSONB on PostgreSQL.
JSONType = JSON().with_variant(JSONB(), "postgresql")


class UTCDateTime(TypeDecorator[datetime]):
    """Timezone-aware UTC datetime on every backend.

    PostgreSQL keeps ``timestamptz``; SQLite stores naive text, so values are normalised to
    UTC on the way in and tagged UTC on the way out.
    """

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: datetime | None, dialect: Any) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime given: use datetime.now(timezone.utc)")
        value = value.astimezone(timezone.utc)
        return value.replace(tzinfo=None) if dialect.name == "sqlite" else value

    def process_result_value(self, value: datetime | None, dialect: Any) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            return value.replace(tzinfo=timezone.utc)
        return value.astimezone(timezone.utc)


def utcnow() -> datetime:
    """The current time, timezone-aware UTC."""
    return datetime.now(timezone.utc)


def new_id() -> str:
    """A new primary key: canonical UUID4 string."""
    return str(uuid.uuid4())


class Base(DeclarativeBase):
    metadata = MetaData(naming_convention=NAMING_CONVENTION)


class ApiKey(Base):
    """An API key; the secret is stored only as its sha256 hex digest."""

    __tablename__ = "api_keys"

    id: Mapped[str] = mapped_column(String(36), primary_key=True, default=new_id)
    prefix: Mapped[str] = mapped_column(String(32), unique=True)
    secret_hash: Mapped[str] = mapped_column(String(64))
    owner: Mapped[str] = mapped_column(String(200))
    scopes: Mapped[list[str]] = mapped_column(JSONType, default=list)
    name: Mapped[str] = mapped_column(String(200), default="")
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    last_used_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    revoked_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)


class Hull(Base):
    """A registered hull: the posted ``{"hull", "mass"}`` and its hydrostatics."""

    __tablename__ = "hulls"
    __table_args__ = (Index("ix_hulls_owner_created_at", "owner", "created_at"),)

    id: Mapped[str] = mapped_column(String(36), primary_key=True, default=new_id)
    owner: Mapped[str] = mapped_column(String(200))
    name: Mapped[str] = mapped_column(String(200), default="")
    spec: Mapped[dict[str, Any]] = mapped_column(JSONType)
    hydrostatics: Mapped[dict[str, Any]] = mapped_column(JSONType)
    spec_hash: Mapped[str] = mapped_column(String(64))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class Job(Base):
    """One analysis job; its row is the truth about its state."""

    __tablename__ = "jobs"
    __table_args__ = (
        CheckConstraint(
            "status IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')", name="status"
        ),
        CheckConstraint("progress >= 0 AND progress <= 1", name="progress"),
        Index("ix_jobs_owner_created_at", "owner", "created_at"),
        Index("ix_jobs_status", "status"),
        Index("ix_jobs_owner_spec_hash", "owner", "spec_hash"),
    )

    id: Mapped[str] = mapped_column(String(36), primary_key=True, default=new_id)
    owner: Mapped[str] = mapped_column(String(200))
    kind: Mapped[str] = mapped_column(String(40))
    status: Mapped[str] = mapped_column(String(20), default="queued")
    progress: Mapped[float] = mapped_column(Float, default=0.0)
    progress_message: Mapped[str] = mapped_column(Text, default="")
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    max_attempts: Mapped[int] = mapped_column(Integer, default=3)
    worker: Mapped[str | None] = mapped_column(String(200), nullable=True)
    heartbeat_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    enqueued_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    cancel_requested: Mapped[bool] = mapped_column(Boolean, default=False)
    error: Mapped[dict[str, Any] | None] = mapped_column(JSONType, nullable=True)
    spec: Mapped[dict[str, Any]] = mapped_column(JSONType)
    spec_hash: Mapped[str] = mapped_column(String(64))
    hull_id: Mapped[str | None] = mapped_column(
        String(36), ForeignKey("hulls.id", ondelete="SET NULL"), nullable=True
    )
    idempotency_key: Mapped[str | None] = mapped_column(String(200), nullable=True)

    @property
    def is_finished(self) -> bool:
        return self.status in FINISHED_STATUSES


class Result(Base):
    """The v1 result document of a succeeded job (at most one per job)."""

    __tablename__ = "results"

    id: Mapped[str] = mapped_column(String(36), primary_key=True, default=new_id)
    job_id: Mapped[str] = mapped_column(
        String(36), ForeignKey("jobs.id", ondelete="CASCADE"), unique=True
    )
    document: Mapped[dict[str, Any]] = mapped_column(JSONType)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    size_bytes: Mapped[int] = mapped_column(Integer, default=0)
    #: "document": ``document`` is the whole v1 document (rows written before migration 0003);
    #: "arrays": ``document`` is the skeleton and the arrays are ``result_arrays`` rows
    #: (api.results.store).
    storage: Mapped[str] = mapped_column(String(20), default="document", server_default="document")


class ResultArray(Base):
    """One chunk of one named array of a job's result (api.results.store).

    ``dims`` names the dimensions (``["speed", "heading_deg", "omega"]``), ``shape`` and
    ``dtype`` (NumPy ``dtype.str``) describe the chunk, ``data`` is its ``codec`` bytes
    (``npy+zlib``). A chunk holds rows ``start``.. of the first dimension; chunk 0 at start 0 is
    the whole array unless the array was written in chunks.
    """

    __tablename__ = "result_arrays"

    job_id: Mapped[str] = mapped_column(String(36), ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(300), primary_key=True)
    chunk: Mapped[int] = mapped_column(Integer, primary_key=True, default=0)
    start: Mapped[int] = mapped_column(Integer, default=0)
    dims: Mapped[list[str]] = mapped_column(JSONType)
    shape: Mapped[list[int]] = mapped_column(JSONType)
    dtype: Mapped[str] = mapped_column(String(20))
    codec: Mapped[str] = mapped_column(String(20))
    data: Mapped[bytes] = mapped_column(LargeBinary)


class IdempotencyKey(Base):
    """An ``Idempotency-Key`` seen for an owner, with the first answer given to it.

    ``response_status`` is null while the first request is still being processed. Rows older
    than ``Settings.idempotency_ttl_s`` are expired (ignored, and deleted by the sweeper by
    ``created_at``, hence its index).
    """

    __tablename__ = "idempotency_keys"
    __table_args__ = (Index("ix_idempotency_keys_created_at", "created_at"),)

    owner: Mapped[str] = mapped_column(String(200), primary_key=True)
    key: Mapped[str] = mapped_column(String(200), primary_key=True)
    request_hash: Mapped[str] = mapped_column(String(64))
    job_id: Mapped[str | None] = mapped_column(String(36), nullable=True)
    response_status: Mapped[int | None] = mapped_column(Integer, nullable=True)
    response_body: Mapped[dict[str, Any] | None] = mapped_column(JSONType, nullable=True)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


class AdminSession(Base):
    """A dashboard login (api.admin.web_session): the cookie's token is stored only as its sha256.

    Ended by logout (row deleted), by ``expires_at``, and by its key: a revoked key's sessions
    are refused (the look-up joins ``api_keys``), a deleted key's rows go with it.
    """

    __tablename__ = "admin_sessions"
    __table_args__ = (Index("ix_admin_sessions_expires_at", "expires_at"),)

    token_hash: Mapped[str] = mapped_column(String(64), primary_key=True)
    key_id: Mapped[str] = mapped_column(String(36), ForeignKey("api_keys.id", ondelete="CASCADE"))
    csrf_token: Mapped[str] = mapped_column(String(64))
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
    expires_at: Mapped[datetime] = mapped_column(UTCDateTime())


class PlotCache(Base):
    """The rendered SVG of one plot of a succeeded job (api.plots.cache), zlib-compressed.

    Keyed by job, plot name and solver version; never invalidated (a job's result does not
    change), deleted with its job.
    """

    __tablename__ = "plot_cache"

    job_id: Mapped[str] = mapped_column(String(36), ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    name: Mapped[str] = mapped_column(String(300), primary_key=True)
    solver_version: Mapped[str] = mapped_column(String(40), primary_key=True)
    svg_zlib: Mapped[bytes] = mapped_column(LargeBinary)
    render_s: Mapped[float] = mapped_column(Float)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)


#: States of a lookup-table chunk (``done`` once its arrays are stored).
CHUNK_STATUSES = ("queued", "running", "done", "failed", "cancelled")


class LookupChunk(Base):
    """One chunk (a block of speeds) of a ``lookup_table`` job (worker.lookup_chunks).

    The columns of a job's lifecycle: ``attempts`` is the chunk run's fencing token, the
    heartbeat tells the sweeper it is alive (worker.lookup_sweep). Its arrays are
    ``result_arrays`` rows of the job with ``chunk`` = this index, ``start`` = ``speed_start``.
    """

    __tablename__ = "lookup_chunks"
    __table_args__ = (
        CheckConstraint("status IN ('queued', 'running', 'done', 'failed', 'cancelled')", name="status"),
        Index("ix_lookup_chunks_status", "status"),
    )

    job_id: Mapped[str] = mapped_column(String(36), ForeignKey("jobs.id", ondelete="CASCADE"), primary_key=True)
    chunk: Mapped[int] = mapped_column(Integer, primary_key=True)
    speed_start: Mapped[int] = mapped_column(Integer)
    speed_stop: Mapped[int] = mapped_column(Integer)
    status: Mapped[str] = mapped_column(String(20), default="queued")
    attempts: Mapped[int] = mapped_column(Integer, default=0)
    worker: Mapped[str | None] = mapped_column(String(200), nullable=True)
    heartbeat_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    enqueued_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    started_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    finished_at: Mapped[datetime | None] = mapped_column(UTCDateTime(), nullable=True)
    elapsed_s: Mapped[float | None] = mapped_column(Float, nullable=True)
    error: Mapped[dict[str, Any] | None] = mapped_column(JSONType, nullable=True)


class LookupTable(Base):
    """An assembled added-resistance lookup table (api.lookups): grid, conventions, provenance.

    The arrays are the ``result_arrays`` of ``job_id``; ``version`` counts the owner's tables of
    the same hull (``hull_hash``: sha256 of the hull and mass), 1 for the first.
    """

    __tablename__ = "lookup_tables"
    __table_args__ = (Index("ix_lookup_tables_owner_created_at", "owner", "created_at"),)

    id: Mapped[str] = mapped_column(String(36), primary_key=True, default=new_id)
    job_id: Mapped[str] = mapped_column(String(36), ForeignKey("jobs.id", ondelete="CASCADE"), unique=True)
    owner: Mapped[str] = mapped_column(String(200))
    hull_id: Mapped[str | None] = mapped_column(String(36), nullable=True)
    hull_name: Mapped[str] = mapped_column(String(200), default="")
    hull_hash: Mapped[str] = mapped_column(String(64))
    spec_hash: Mapped[str] = mapped_column(String(64))
    solver_version: Mapped[str] = mapped_column(String(40))
    version: Mapped[int] = mapped_column(Integer, default=1)
    method: Mapped[str] = mapped_column(String(40))
    description: Mapped[dict[str, Any]] = mapped_column(JSONType)
    created_at: Mapped[datetime] = mapped_column(UTCDateTime(), default=utcnow)
