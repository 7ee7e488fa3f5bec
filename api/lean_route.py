"""Lean routes: the hot path of a route served by hand, every other request by FastAPI.

Why: a sync FastAPI route with five dependencies costs ~3 ms of API CPU before it does any work
(dependency solving, a thread-pool hand-off per sync dependency, the body's ``json.loads`` and a
second validation pass, the response model's validation; docs/BENCHMARKS.md), and under 20
concurrent clients each hand-off is also a wait for the GIL. ``POST /v1/jobs`` and
``GET /v1/jobs/{id}`` are the calls clients make most, so they get a *fast path*:

- a :class:`LeanRoute` is an ordinary ``APIRoute``: its OpenAPI operation, its dependencies, its
  validation errors are built from the declared signature as before;
- each request is first offered to the route's fast function ``fast(request)``, which answers
  only the plain successful case (a JSON body that validates, a key verified in the last
  minute with the scope, ...) and returns ``None`` for anything else; the request then goes to
  FastAPI's own handler, so every error (401, 403, 400, 415, 422 with its JSON pointers) is the
  one the declared route gives, byte for byte;
- the fast function does its database work in **one** hop to anyio's thread pool
  (:func:`in_session`), on the request's one session (:func:`api.db.session.transaction`,
  committed at the end, rolled back on an exception); exceptions it raises (a ``Problem``, a
  database outage) reach the app's handlers exactly as the route's own would.
"""
from __future__ import annotations

from collections.abc import Awaitable, Callable, Coroutine
from typing import Any, TypeVar

import orjson
from anyio import to_thread
from fastapi import Request, Response
from fastapi.routing import APIRoute, APIRouter
from sqlalchemy.orm import Session

from api.auth.keys import Principal, cached_principal
from api.db.session import AUTOCOMMIT, request_session, transaction

T = TypeVar("T")
E = TypeVar("E", bound=Callable[..., Any])
Fast = Callable[[Request], Awaitable[Response | None]]


class LeanRoute(APIRoute):
    """An ``APIRoute`` whose requests go to :attr:`fast` first (set by :func:`lean_route`)."""

    fast: Fast | None = None

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        declared = super().get_route_handler()
        route_class = type(self)  # its fast function is looked up per request (a test may replace it)

        async def handler(request: Request) -> Response:
            fast = route_class.fast
            answer = None if fast is None else await fast(request)
            return answer if answer is not None else await declared(request)

        return handler


def lean_route(fast: Fast) -> type[APIRoute]:
    """A :class:`LeanRoute` class serving ``fast`` (``router.post(..., route_class_override=...)``)."""
    return type(f"LeanRoute_{fast.__name__}", (LeanRoute,), {"fast": staticmethod(fast)})


def lean(router: APIRouter, method: str, path: str, fast: Fast, **options: Any) -> Callable[[E], E]:
    """Decorator: ``router.<method>(path, **options)`` as a :class:`LeanRoute` serving ``fast`` first."""

    def register(endpoint: E) -> E:
        router.add_api_route(path, endpoint, methods=[method], route_class_override=lean_route(fast), **options)
        return endpoint

    return register


def bearer_principal(request: Request, scope: str) -> Principal | None:
    """The caller of ``request`` when its ``Authorization: Bearer`` key was verified recently and
    has ``scope``; None otherwise (the declared route then answers 401/403, or verifies the key
    against the database and caches it). Reads no database."""
    header = request.headers.get("authorization")
    if header is None:
        return None
    scheme, _, credentials = header.partition(" ")
    if scheme.lower() != "bearer" or not credentials:
        return None
    principal = cached_principal(request.app.state.sessionmaker.kw["bind"].url, credentials)
    return principal if principal is not None and principal.has(scope) else None


async def in_session(request: Request, work: Callable[[Session], T], *, autocommit: bool = False) -> T:
    """``work(session)`` on a thread of anyio's pool, in the request's one session (committed when
    ``work`` returns, rolled back when it raises): one thread hand-off for all the database work.

    ``autocommit``: each statement commits by itself (no BEGIN and COMMIT round trips), for work
    that is a single statement, e.g. a read. On a machine whose cores are busy (workers solving)
    every round trip waits to be scheduled twice, the database's process and this one, so a
    request costs about as many scheduling delays as it has round trips (docs/BENCHMARKS.md)."""
    make = request.app.state.sessionmaker

    def run() -> T:
        with transaction(lambda: request_session(make)) as session:
            if autocommit:
                session.connection(execution_options=AUTOCOMMIT)
            return work(session)

    return await to_thread.run_sync(run)


def json_answer(body: Any, status: int = 200, headers: dict[str, str] | None = None) -> Response:
    """``body`` (JSON types, datetimes as ISO 8601) as an ``application/json`` response, encoded
    by orjson (~10x faster than ``json.dumps`` for the same document)."""
    return Response(orjson.dumps(body), status_code=status, headers=headers, media_type="application/json")
