"""Texts and shared response descriptions of the OpenAPI document (conventions, problems)."""
from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field

DESCRIPTION = """\
Seakeeping analysis service: strip theory and a nonlinear time-domain solver behind a REST API.

**Conventions.** SI units everywhere (m, s, rad/s, kg, N). Degrees only in fields named `*_deg`;
knots only in fields named `*_kn` (`speeds` are m/s). Body axes: origin at the aft perpendicular
(AP) on the baseline, x forward, y to port, z up. Offsets: each station lists `[y, z]` =
[half-breadth >= 0, height above base] from keel to deck edge. `heading_deg` beta is the angle
from the ship's forward axis to the direction the waves travel: 180 = head seas, 0 = following
seas, 90 = waves travelling towards port (coming from starboard). RAO amplitudes are per unit
wave amplitude (m/m, rad/m); phases in degrees as phase lead relative to the incident crest.
Result arrays `[s][h][w]` are indexed by speed, heading, wave frequency.

**Auth.** `Authorization: Bearer sk_<prefix>_<secret>`. Scopes: `jobs:read` (GETs), `jobs:write`
(POST jobs and hulls, cancel), `admin` (all, every owner's rows). A key sees only its owner's rows;
another owner's id answers 404. Missing/invalid key: 401; missing scope: 403.

**Errors** are RFC 9457 problem details (`application/problem+json`): `type`, `title`, `status`,
`detail`, `instance`; invalid input adds `errors: [{"pointer": "/hull/stations/7/offsets/3/1",
"detail": "..."}]` with RFC 6901 pointers into the body (or `{"parameter", "in"}` for query
parameters). Malformed JSON: 400; NaN/Infinity, out-of-range values, unknown fields, size
limits, cases the solver would refuse: 422; body over the size limit: 413; a body that is not
JSON (Content-Type): 415. The title is "Invalid case" for the case document and "Invalid request"
for parameters and other bodies.

**Jobs** are asynchronous: `POST /v1/jobs` answers 202 with a `Location`; poll it. Send an
`Idempotency-Key` header to make retries safe: a retry replays the first answer while the key
is kept (`SEAKEEP_IDEMPOTENCY_TTL_S`, default 24 h), after that it is a new request; while the
first request is still being processed, 409 with `Retry-After`. An identical case by the same
owner returns the existing job (200, `reused: true`) unless `force: true`.
"""


class ProblemDoc(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(description="URI of the problem kind, e.g. urn:seakeep:problem:validation-error")
    title: str = Field(description="short summary of the problem kind")
    status: int = Field(description="HTTP status code")
    detail: str = Field(description="what went wrong with this request")
    instance: str = Field(description="path of the request")
    errors: list[dict[str, Any]] | None = Field(
        None, description='per-field errors: {"pointer": RFC 6901 pointer into the body, "detail"} or '
        '{"parameter", "in", "detail"} for query/path parameters')


class ReadinessProblemDoc(ProblemDoc):
    """The problem of ``/readyz`` when a dependency is down."""

    checks: dict[str, str] = Field(description='each dependency: "ok" or why not, e.g. {"database": "ok", '
                                   '"broker": "broker unreachable"}')


def header_doc(description: str) -> dict[str, Any]:
    return {"description": description, "schema": {"type": "string"}}


def problem_doc(description: str, model: type[ProblemDoc] = ProblemDoc,
                headers: dict[str, str] | None = None) -> dict[str, Any]:
    """An ``application/problem+json`` response (``headers``: name -> description)."""
    doc: dict[str, Any] = {"description": description, "model": model, "content": {
        "application/problem+json": {"schema": {"$ref": f"#/components/schemas/{model.__name__}"}}}}
    if headers:
        doc["headers"] = {name: header_doc(text) for name, text in headers.items()}
    return doc


#: The problems a route may answer, by status; each route lists the ones its code can give
#: (:func:`problems`), the routers those of every route behind a key (401, 403).
PROBLEMS: dict[int, dict[str, Any]] = {
    400: problem_doc("malformed JSON, or an invalid cursor or header"),
    401: problem_doc("missing or invalid API key", headers={
        "WWW-Authenticate": 'the scheme to use: Bearer realm="seakeep" (error="invalid_token" for an unknown, '
        'malformed or revoked key)'}),
    403: problem_doc("the key lacks the required scope"),
    404: problem_doc("no such resource for this key's owner"),
    413: problem_doc("request body over the size limit (SEAKEEP_MAX_BODY_BYTES)"),
    415: problem_doc("the body is not JSON: send Content-Type: application/json", headers={
        "Accept-Post": "the media type the route accepts: application/json"}),
    422: problem_doc("invalid input: errors[] point at the fields (pointer) or parameters (parameter)"),
    503: problem_doc("the database is unavailable (database-unavailable) or no connection came free in time "
                     "(busy); nothing was changed: retry after Retry-After",
                     headers={"Retry-After": "seconds after which to retry"}),
}
#: A JSON body: malformed (400), too large (413), not JSON (415), invalid (422).
BODY_PROBLEMS = (400, 413, 415, 422)


def problems(*codes: int) -> dict[int | str, dict[str, Any]]:
    """The :data:`PROBLEMS` of ``codes``, for a route's ``responses``."""
    return {code: PROBLEMS[code] for code in codes}


#: Every route behind a key reads the database: 401, 403 and 503 (api.problems, api.db.admission).
PROBLEM_RESPONSES = problems(401, 403, 503)


def location_doc(model: type[BaseModel], description: str, path: str) -> dict[str, Any]:
    """A response with a ``Location`` header naming the resource at ``path``."""
    return {"model": model, "description": description,
            "headers": {"Location": header_doc(f"path of the resource: {path}")}}


def install(app: Any) -> None:
    """Problem responses are ``application/problem+json`` only (FastAPI adds application/json)."""
    build = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            schema = build()
            for path in schema.get("paths", {}).values():
                for operation in path.values():
                    for code, response in operation.get("responses", {}).items():
                        content = response.get("content", {})
                        if "application/problem+json" in content:
                            content.pop("application/json", None)
            app.openapi_schema = schema
        return app.openapi_schema

    app.openapi = openapi
