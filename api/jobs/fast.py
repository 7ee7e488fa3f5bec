"""Fast paths of ``POST /v1/jobs`` and ``GET /v1/jobs/{id}`` (``api.lean_route``).

Each answers the plain successful request itself, with the same services as the declared route
(``api.jobs.router``), and returns None for anything else, which the declared route then answers
(and refuses with its own 400/401/403/415/422). What the fast path saves (docs/BENCHMARKS.md):
FastAPI's dependency solving and its thread hand-offs (one hop here), ``json.loads`` + a second
validation pass of the 13 kB case (``CaseIn.model_validate_json`` of the raw body), the response
model's validation, ``json.dumps`` of the answer.
"""
from __future__ import annotations

import re

from fastapi import Request, Response
from pydantic import ValidationError

from api.deps import ID_MAX_LENGTH, ID_PATTERN
from api.jobs import service
from api.jobs.views import job_answer
from api.lean_route import bearer_principal, in_session, json_answer
from api.schemas.case import CaseIn

_ID = re.compile(ID_PATTERN)


def _plain_json(content_type: str | None) -> bool:
    """``application/json`` (parameters such as ``charset`` allowed): the one body the fast path reads."""
    return content_type is not None and content_type.split(";", 1)[0].strip().lower() == "application/json"


async def submit(request: Request) -> Response | None:
    """``POST /v1/jobs`` of a case that validates, by a recently verified key with ``jobs:write``."""
    who = bearer_principal(request, "jobs:write")
    if who is None or not _plain_json(request.headers.get("content-type")):
        return None
    try:
        case = CaseIn.model_validate_json(await request.body())
    except ValidationError:  # the declared route answers it, with FastAPI's error locations
        return None
    key = request.headers.get("idempotency-key")
    settings = request.app.state.settings
    status, body = await in_session(request, lambda session: service.submit(session, who, case, settings, key))
    return json_answer(body, status, service.answer_headers(body))


async def get(request: Request) -> Response | None:
    """``GET /v1/jobs/{id}`` by a recently verified key with ``jobs:read``."""
    who = bearer_principal(request, "jobs:read")
    job_id = request.path_params.get("job_id", "")
    if who is None or len(job_id) > ID_MAX_LENGTH or not _ID.fullmatch(job_id):
        return None
    row = await in_session(request, lambda session: service.view(session, who, job_id), autocommit=True)
    body, headers = job_answer(row)
    return json_answer(body, 200, headers)
