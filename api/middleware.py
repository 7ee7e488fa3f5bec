"""ASGI middleware: request body size limit (413) and request latency metrics."""
from __future__ import annotations

import re
import time
from typing import Any

from fastapi import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from api.problems import Problem, problem_response


class BodyTooLarge(HTTPException):
    """Raised from ``receive`` once more than the limit has arrived (answered 413)."""

    def __init__(self, limit: int) -> None:
        super().__init__(413, f"the request body exceeds the limit of {limit} bytes (SEAKEEP_MAX_BODY_BYTES)")


class BodyLimitMiddleware:
    """Refuse bodies over ``max_bytes`` with 413, by ``Content-Length`` and by the streamed bytes.

    A client may lie about (or omit) ``Content-Length`` with chunked encoding, so the bytes
    actually received are counted too.
    """

    def __init__(self, app: ASGIApp, max_bytes: int, larger: tuple[tuple[str, int, str], ...] = ()) -> None:
        self.app = app
        self.max_bytes = max_bytes
        #: (path regex, limit, setting name): routes that take larger bodies (lookup-table queries)
        self.larger = tuple((re.compile(pattern), limit, name) for pattern, limit, name in larger)

    def _limit(self, scope: Scope) -> tuple[int, str]:
        path = scope.get("path", "")
        return next(((limit, name) for pattern, limit, name in self.larger if pattern.fullmatch(path)),
                    (self.max_bytes, "SEAKEEP_MAX_BODY_BYTES"))

    def _too_large(self, scope: Scope, size: str) -> Any:
        limit, setting = self._limit(scope)
        problem = Problem(413, f"the request body ({size}) exceeds the limit of {limit} bytes "
                          f"({setting})", slug="body-too-large", limit_bytes=limit)
        return problem_response(problem, scope.get("path", ""))

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        declared = headers.get(b"content-length")
        max_bytes = self._limit(scope)[0]
        if declared is not None and declared.isdigit() and int(declared) > max_bytes:
            await self._too_large(scope, f"{int(declared)} bytes")(scope, receive, send)
            return
        received = 0
        started = False

        async def counting_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > max_bytes:
                    raise BodyTooLarge(max_bytes)
            return message

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, counting_receive, tracking_send)
        except BodyTooLarge:
            if not started:
                await self._too_large(scope, f"more than {max_bytes} bytes")(scope, receive, send)


#: Methods that label the latency histogram as themselves; any other token is "other" (the
#: method comes from the client: an unbounded label would grow the registry without limit).
KNOWN_METHODS = frozenset({"GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"})


class MetricsMiddleware:
    """Observe request latency by method, route template and status (``/v1/jobs/{job_id}``)."""

    def __init__(self, app: ASGIApp, histogram: Any) -> None:
        self.app = app
        self.histogram = histogram

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        status = {"code": 500}

        async def send_wrapper(message: Message) -> None:
            if message["type"] == "http.response.start":
                status["code"] = message["status"]
            await send(message)

        start = time.perf_counter()
        try:
            await self.app(scope, receive, send_wrapper)
        finally:
            route = scope.get("route")
            template = getattr(route, "path", None) or "unmatched"
            method = scope.get("method", "")
            method = method if method in KNOWN_METHODS else "other"
            self.histogram.labels(method, template, str(status["code"])).observe(
                time.perf_counter() - start)
