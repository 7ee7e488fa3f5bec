"""The FastAPI application factory: ``create_app(settings) -> FastAPI`` (uvicorn ``--factory``)."""
from __future__ import annotations

import gc

from fastapi import FastAPI
from sqlalchemy.orm import sessionmaker

from api import problems
from api.db.admission import DatabaseAdmission
from api.db.session import get_engine
from api.middleware import BodyLimitMiddleware, MetricsMiddleware
from api import openapi_docs
from api.openapi_docs import DESCRIPTION
from api.settings import Settings, get_settings

#: The lookup-table query takes up to 100 000 points (api.lookups): its own body limit.
LOOKUP_QUERY_PATH = r"/v1/lookup-tables/[^/]+/query"


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the app for ``settings`` (default: from the environment)."""
    from seakeep import __version__
    from api.admin import pages as admin_pages
    from api.admin.router import router as admin_router
    from api.health.metrics import make_registry
    from api.health.router import router as health_router
    from api.hulls.router import router as hulls_router
    from api.jobs.router import router as jobs_router
    from api.lookups.router import router as lookups_router
    from api.plots.router import plots_router

    settings = settings or get_settings()
    app = FastAPI(title="seakeep", version=__version__, description=DESCRIPTION)
    app.state.settings = settings
    app.state.sessionmaker = sessionmaker(bind=get_engine(settings.database_url), expire_on_commit=False)
    app.state.metrics = make_registry(app)
    problems.install(app)
    openapi_docs.install(app)
    for router in (hulls_router, jobs_router, lookups_router, plots_router, admin_router, health_router):
        app.include_router(router)
    admin_pages.install(app)  # the dashboard under /admin (HTML, not in the OpenAPI description)
    # The middleware added last is the outermost: request latency includes the body check and the
    # wait for a database slot; the body limit answers 413 before a request takes a slot.
    app.add_middleware(DatabaseAdmission)
    app.add_middleware(BodyLimitMiddleware, max_bytes=settings.max_body_bytes,
                       larger=((LOOKUP_QUERY_PATH, settings.max_lookup_query_bytes, "SEAKEEP_MAX_LOOKUP_QUERY_BYTES"),))
    app.add_middleware(MetricsMiddleware, histogram=app.state.metrics.request_latency)
    return app


def create_served_app() -> FastAPI:
    """:func:`create_app` for a server process (``seakeep serve``'s uvicorn factory), its heap frozen.

    ``gc.freeze()`` moves the ~230 000 objects alive after start-up (modules, FastAPI's routes,
    pydantic's and SQLAlchemy's compiled machinery) to a permanent generation that the collector
    no longer traverses: a full collection, which a busy API process runs every few hundred
    requests, then scans only what requests made. Measured in process (docs/BENCHMARKS.md): one
    full collection of ~200 ms within 400 requests before, ~9 ms each after. CPython docs, ``gc.freeze``:
    collect first, so that garbage is not frozen with the live objects.
    """
    app = create_app()
    gc.collect()
    gc.freeze()
    return app
