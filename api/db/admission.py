"""Admit at most as many requests at once as the database pool has connections.

Why: FastAPI runs a sync route in steps (each dependency, the route, the response validation),
each step on a thread of anyio's pool (40 threads). A request holds its session's connection
from its first query to the session's teardown, across steps, and waits for a thread between
them. With more requests in flight than connections, every thread can end up waiting for a
connection (``QueuePool limit ... timed out`` after 30 s) while the requests that hold the
connections wait for a thread: 30 keyed POSTs at once did exactly that. Requests admitted here
(at most ``POOL_SIZE + POOL_MAX_OVERFLOW``, each using one connection) never wait for a
connection; the others wait in the event loop, costing no thread, and get a 503 problem with
``Retry-After`` if no room frees within ``ADMISSION_TIMEOUT_S``.

Liveness, metrics and the API description use no database and are never held back.
"""
from __future__ import annotations

import asyncio

from starlette.types import ASGIApp, Receive, Scope, Send

from api.db.session import POOL_MAX_OVERFLOW, POOL_SIZE
from api.problems import Problem, problem_response

#: Longest wait for a free connection slot before answering 503, s (below common client timeouts).
ADMISSION_TIMEOUT_S = 20.0
#: Paths that never touch the database.
EXEMPT_PREFIXES = ("/healthz", "/metrics", "/docs", "/redoc", "/openapi.json")


class DatabaseAdmission:
    """ASGI middleware: a semaphore of ``capacity`` around every request that may use the database."""

    def __init__(self, app: ASGIApp, capacity: int = POOL_SIZE + POOL_MAX_OVERFLOW,
                 timeout_s: float = ADMISSION_TIMEOUT_S) -> None:
        self.app = app
        self.capacity = capacity
        self.timeout_s = timeout_s
        self._slots: asyncio.Semaphore | None = None  # made in the server's event loop

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("path", "").startswith(EXEMPT_PREFIXES):
            await self.app(scope, receive, send)
            return
        if self._slots is None:
            self._slots = asyncio.Semaphore(self.capacity)
        try:
            await asyncio.wait_for(self._slots.acquire(), self.timeout_s)
        except TimeoutError:
            problem = Problem(503, f"the service is busy: no database connection came free within "
                              f"{self.timeout_s:g} s; retry shortly", slug="busy", title="Service busy",
                              headers={"Retry-After": "1"})
            await problem_response(problem, scope.get("path", ""))(scope, receive, send)
            return
        try:
            await self.app(scope, receive, send)
        finally:
            self._slots.release()
