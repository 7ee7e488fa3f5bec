"""Service settings, read from ``SEAKEEP_*`` environment variables (pydantic-settings).

One class for the API, the CLI and the worker. The defaults are the *embedded* mode: a
SQLite database and a SQLite-backed Celery transport (kombu's SQLAlchemy transport) under
``SEAKEEP_HOME`` (``./.seakeep``), so ``seakeep serve`` runs with no services installed.
Production points ``SEAKEEP_DATABASE_URL`` at PostgreSQL and ``SEAKEEP_BROKER_URL`` at Redis;
with ``SEAKEEP_ENVIRONMENT=production`` the embedded defaults are refused.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Literal

from pydantic import Field, SecretStr, model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

MIB = 1024 * 1024
#: The only brokers production accepts: the visibility timeout, the sweeper and the health
#: check are written for Redis (the embedded SQLite transport and others are refused).
PRODUCTION_BROKER_SCHEMES = ("redis://", "rediss://")
#: Shortest retention of an Idempotency-Key, s: well past the 120 s after which a claim left
#: unanswered is taken over (``api.jobs.idempotency.IN_FLIGHT_STALE_S``), so that a slow first
#: request never loses its key to a retry.
MIN_IDEMPOTENCY_TTL_S = 300.0


def postgres_url(host: str, port: int, user: str, password: str, database: str) -> str:
    """The SQLAlchemy URL of a PostgreSQL database (psycopg 3), every part URL-quoted."""
    from sqlalchemy.engine import URL

    return URL.create("postgresql+psycopg", username=user, password=password or None, host=host, port=port,
                      database=database).render_as_string(hide_password=False)


class Settings(BaseSettings):
    """All settings of the service; each field reads ``SEAKEEP_<FIELD NAME>``."""

    model_config = SettingsConfigDict(env_prefix="SEAKEEP_", extra="ignore")

    home: Path = Field(Path("./.seakeep"), description="state folder: embedded database, broker file, admin key")
    database_url: str = Field("", description="SQLAlchemy URL; default sqlite:///{home}/seakeep.db, or "
                              "the PostgreSQL URL made of the database_* parts below when database_host is set")
    # PostgreSQL by parts (docker-compose.yml): the URL is built here with each part URL-quoted, so a
    # password with @ : / # % works as it is (a URL typed by hand would need it percent-encoded)
    database_host: str = Field("", description="PostgreSQL host; with it the URL is built from the parts")
    database_port: int = Field(5432, gt=0, lt=65536, description="PostgreSQL port")
    database_user: str = Field("seakeep", description="PostgreSQL role")
    database_password: SecretStr = Field(SecretStr(""), description="its password, as it is (not URL-encoded)")
    database_name: str = Field("seakeep", description="PostgreSQL database")
    broker_url: str = Field("", description="Celery broker URL; default sqla+sqlite:///{home}/broker.db")
    queue_name: str = Field("seakeep", pattern=r"^[A-Za-z0-9_.:-]{1,100}$",
                            description="broker queue the API sends jobs to and the workers consume; "
                            "deployments (or test suites) sharing one Redis keep apart with their own name")
    environment: Literal["development", "production"] = "development"

    # request limits
    max_body_bytes: int = Field(1 * MIB, gt=0, description="largest accepted request body, bytes")
    max_lookup_query_bytes: int = Field(16 * MIB, gt=0, description="largest body of a lookup-table query "
                                        "(100 000 points), bytes")
    max_omegas: int = Field(500, gt=0, description="most wave frequencies (or wavelength ratios) per case")
    max_speeds: int = Field(50, gt=0, description="most forward speeds per case")
    max_headings: int = Field(73, gt=0, description="most wave headings per case")
    max_stations: int = Field(200, gt=0, description="most stations per hull")
    max_points_per_station: int = Field(200, gt=0, description="most offset points per station")
    max_cases_per_job: int = Field(200_000, gt=0, description="most speeds*headings*omegas per job")
    max_sea_states: int = Field(50, gt=0, description="most sea states per case")
    max_points: int = Field(50, gt=0, description="most points (motions, wetness, slamming) per case")
    max_sea_state_points: int = Field(500, gt=0, description="most sea states * points per case")
    max_result_bytes: int = Field(
        256 * MIB, gt=0, description="largest result a job may store, bytes (its arrays uncompressed, "
        "api.results.limits): a case whose grid (speeds x headings x frequencies, added-resistance methods, "
        "include_sections) is estimated larger is refused at submission with a 422")

    # job execution (read by the worker)
    job_time_limit_s: float = Field(1800.0, gt=0, description="soft time limit of one job, s")
    job_hard_time_limit_s: float = Field(1900.0, gt=0, description="hard time limit of one job, s")
    heartbeat_interval_s: float = Field(2.0, gt=0, description="worker heartbeat period, s")
    heartbeat_stale_s: float = Field(
        12.0, gt=0, description="heartbeat age after which a running job is lost, s: at least 3 heartbeat "
        "periods; a worker whose beats are late (a long GIL-holding step, a slow database) by more than "
        "this loses the job to another worker and stops at its next checkpoint (its result is refused)")
    max_attempts: int = Field(3, ge=1, description="deliveries of a job before it is failed")
    worker_nice: int = Field(
        10, ge=0, le=19, description="scheduling niceness a worker process adds to itself at start (POSIX "
        "nice): on a host shared with the API, solves yield the CPU to requests (20 clients on 2 cores with 2 "
        "busy workers: POST p99 715 ms at 0); the workers lose nothing when the API is idle. 0 = off")
    visibility_timeout_s: float = Field(7200.0, gt=0, description="broker visibility timeout, s (> hard limit)")
    requeue_queued_after_s: float | None = Field(
        None, gt=0, description="age of a still-queued job's last send after which the sweeper sends it "
        "again (a message the broker lost), s; default max(5 * heartbeat_stale_s, 300)")
    sweep_interval_s: float | None = Field(
        None, gt=0, description="period of the sweeper thread in each worker main process, s; "
        "default min(heartbeat_stale_s / 4, 30)")
    final_write_retry_s: float = Field(
        300.0, ge=0, description="how long a worker keeps retrying the final write of a job (result + "
        "status) while the database is unreachable, s (exponential back-off, at most 5 s apart); "
        "then the job is left to the sweeper")

    # idempotency (read by the API and the sweeper)
    idempotency_ttl_s: float = Field(
        86400.0, ge=MIN_IDEMPOTENCY_TTL_S,
        description="retention of an Idempotency-Key, s (default 24 h): a retry within it replays the first "
        "answer; once the key is older it is forgotten (a request with it is a new request) and the sweeper "
        f"deletes it; at least {MIN_IDEMPOTENCY_TTL_S:g} s, past the takeover of an unanswered claim. The API "
        "and every worker must have the same value: the sweepers in the workers delete with theirs")

    embedded_worker: bool = Field(True, description="serve starts a local worker with the embedded broker")
    plot_prerender_s: float = Field(30.0, ge=0, description="time a worker may spend drawing a succeeded job's "
                                    "plots into the plot cache, s, so its job page opens without drawing; 0: "
                                    "none (plots are drawn when first asked for)")
    keep_alive_s: int = Field(
        75, ge=1, le=3600, description="how long the API keeps an idle HTTP connection open for its next "
        "request, s (uvicorn's timeout_keep_alive; uvicorn's own default is 5 s). Keep it longer than the "
        "idle timeout of the proxy or load balancer in front (AWS ALB and nginx 60 s): the side that reuses "
        "a connection must give it up first, or a request sent just as the API closes it fails (a 502 from "
        "the proxy, a ReadError in a pooled client)")
    log_level: str = "info"

    @model_validator(mode="after")
    def _fill_and_check(self) -> "Settings":
        if self.database_host:
            built = postgres_url(self.database_host, self.database_port, self.database_user,
                                 self.database_password.get_secret_value(), self.database_name)
            # the same URL is accepted: serve hands its database to the embedded worker as a URL
            if self.database_url and self.database_url != built:
                raise ValueError("give SEAKEEP_DATABASE_URL or SEAKEEP_DATABASE_HOST (and the other "
                                 "SEAKEEP_DATABASE_* parts), not both")
            self.database_url = built
        if not self.database_url:
            self.database_url = f"sqlite:///{self.home}/seakeep.db"
        if not self.broker_url:
            self.broker_url = f"sqla+sqlite:///{self.home}/broker.db"
        if self.job_hard_time_limit_s <= self.job_time_limit_s:
            raise ValueError("job_hard_time_limit_s must be greater than job_time_limit_s")
        if self.visibility_timeout_s <= self.job_hard_time_limit_s:
            raise ValueError(
                "visibility_timeout_s must be greater than job_hard_time_limit_s, or the broker "
                "re-delivers jobs that are still running"
            )
        if self.heartbeat_stale_s < 3 * self.heartbeat_interval_s:
            raise ValueError("heartbeat_stale_s must be at least 3 * heartbeat_interval_s (one late or lost "
                             "beat must not make a live job look lost)")
        if self.environment == "production":
            if self.is_embedded_database:
                raise ValueError("SEAKEEP_DATABASE_URL must point at PostgreSQL in production, not SQLite")
            if not self.broker_url.startswith(PRODUCTION_BROKER_SCHEMES):
                scheme = self.broker_url.split("://", 1)[0] if "://" in self.broker_url else self.broker_url[:20]
                raise ValueError(f"SEAKEEP_BROKER_URL must point at Redis in production (redis:// or rediss://), "
                                 f"not {scheme!r}")
        return self

    @property
    def is_embedded_database(self) -> bool:
        """True for a SQLite database (the embedded default)."""
        return self.database_url.startswith("sqlite")

    @property
    def is_embedded_broker(self) -> bool:
        """True for kombu's SQLAlchemy transport (needs no server)."""
        return self.broker_url.startswith("sqla+")

    def ensure_home(self) -> Path:
        """Create ``home`` (the embedded database lives there) and return it."""
        self.home.mkdir(parents=True, exist_ok=True)
        return self.home


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process-wide settings (cached; ``reset_settings()`` clears the cache)."""
    return Settings()


def reset_settings() -> None:
    """Forget the cached settings (tests that change the environment call this)."""
    get_settings.cache_clear()
