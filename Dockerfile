# seakeep service image: the API (`seakeep serve`), workers (`seakeep worker`) and the one-shot
# `seakeep migrate` all run from it (see docker-compose.yml).
# Pinned to the patch release the test suite and scripts/lock.sh ran on (a version tag: no
# digest is recorded here, none was looked up); requirements.lock is for this Python.
FROM python:3.11.7-slim-bookworm

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    SEAKEEP_HOME=/data

WORKDIR /app
# The exact versions first (their own layer, cached while only the code changes), installed
# without resolving: nothing unpinned enters the image. scripts/lock.sh regenerates the lock.
COPY requirements.lock /app/
RUN pip install --no-deps -r requirements.lock
# Only what the package is built from (.dockerignore keeps .venv, .seakeep, tests out too).
COPY pyproject.toml README.md /app/
COPY solver /app/solver
COPY api /app/api
COPY worker /app/worker
COPY seakeep /app/seakeep
COPY migrations /app/migrations
COPY openapi /app/openapi
RUN pip install --no-deps . \
    && pip check \
    && useradd --system --create-home --uid 10001 seakeep \
    && mkdir -p /data && chown seakeep /data

USER seakeep
EXPOSE 8000
# No HEALTHCHECK here: migrate and worker run from this image too and serve no HTTP; the
# compose file checks the api's /readyz with the image's Python (the slim image has no curl).
# The image default is the API; compose overrides the command for migrate and worker.
CMD ["seakeep", "serve", "--host", "0.0.0.0", "--port", "8000", "--no-worker"]
