# Production shape of seakeep: PostgreSQL + Redis + a one-shot migration + the API + N workers.
#
#   docker compose up -d --build                # API on http://localhost:8000
#   docker compose up -d --scale worker=4       # more workers (any number, any host)
#   docker compose run --rm api seakeep keys create --scopes admin --owner ops   # first key
#
# Settings come from SEAKEEP_* variables (api/settings.py). SEAKEEP_ENVIRONMENT=production
# refuses the embedded defaults (SQLite, the SQLite broker). Set POSTGRES_PASSWORD in the
# environment or an .env file; "seakeep" is only a local default. The password is passed as it
# is (SEAKEEP_DATABASE_PASSWORD, not inside a URL): @ : / # % need no encoding.
# Images are pinned to a patch release (tags, no digests); Python packages to requirements.lock.
name: seakeep

x-seakeep-env: &seakeep-env
  SEAKEEP_ENVIRONMENT: production
  # the settings build the URL from the parts, URL-quoting each (api/settings.py postgres_url)
  SEAKEEP_DATABASE_HOST: postgres
  SEAKEEP_DATABASE_USER: seakeep
  SEAKEEP_DATABASE_PASSWORD: ${POSTGRES_PASSWORD:-seakeep}
  SEAKEEP_DATABASE_NAME: seakeep
  SEAKEEP_BROKER_URL: redis://redis:6379/0
  SEAKEEP_QUEUE_NAME: ${SEAKEEP_QUEUE_NAME:-seakeep}  # the API and every worker share it
  # the API replays keys for this long and the workers' sweepers delete them after it: one value for all
  SEAKEEP_IDEMPOTENCY_TTL_S: ${SEAKEEP_IDEMPOTENCY_TTL_S:-86400}
  SEAKEEP_HOME: /data
  SEAKEEP_EMBEDDED_WORKER: "false"

x-seakeep-image: &seakeep-image
  image: seakeep:latest
  build:
    context: .
    dockerfile: Dockerfile

services:
  postgres:
    image: postgres:16.4-bookworm
    environment:
      POSTGRES_USER: seakeep
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-seakeep}
      POSTGRES_DB: seakeep
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U seakeep -d seakeep"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  redis:
    image: redis:7.2.5-bookworm
    # Append-only file: queued messages survive a Redis restart (the sweeper covers the rest).
    command: ["redis-server", "--appendonly", "yes"]
    volumes:
      - redisdata:/data
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped

  migrate:
    <<: *seakeep-image
    command: ["seakeep", "migrate"]
    environment: *seakeep-env
    depends_on:
      postgres:
        condition: service_healthy
    restart: "no"

  api:
    <<: *seakeep-image
    command: ["seakeep", "serve", "--host", "0.0.0.0", "--port", "8000", "--no-worker"]
    environment: *seakeep-env
    ports:
      - "8000:8000"
    depends_on:
      postgres:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      # python:3.11-slim has no curl: the image's own Python asks /readyz (non-2xx -> exit 1)
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/readyz', timeout=4)"]
      interval: 10s
      timeout: 5s
      retries: 6
      start_period: 10s
    restart: unless-stopped

  worker:
    <<: *seakeep-image
    # No container_name: scale with `docker compose up --scale worker=N` (or deploy.replicas).
    command: ["seakeep", "worker", "--pool", "prefork", "--concurrency", "2"]
    environment: *seakeep-env
    deploy:
      replicas: 2
    depends_on:
      postgres:
        condition: service_healthy
      migrate:
        condition: service_completed_successfully
      redis:
        condition: service_healthy
    healthcheck:
      # a remote-control ping through Redis answered by this container's worker (its consumer is
      # alive and connected to the broker); the prefork main process answers while jobs run
      test: ["CMD", "python", "-m", "worker.health", "--timeout", "5"]
      interval: 30s
      timeout: 10s
      retries: 3
      start_period: 20s
    # Warm shutdown lets a running job reach a checkpoint; an interrupted job is re-delivered
    # (acks late) or re-sent by the sweeper when its heartbeat goes stale.
    stop_grace_period: 60s
    restart: unless-stopped

volumes:
  pgdata:
  redisdata:
