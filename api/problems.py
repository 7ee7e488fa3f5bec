"""RFC 9457 problem details (``application/problem+json``) for every error the API answers.

One module maps every failure to a problem document ``{type, title, status, detail, instance}``
(+ ``errors: [{"pointer", "detail"}]`` for invalid input, RFC 6901 pointers into the request
body, or ``{"parameter", "detail"}`` for query/path/header parameters):

- :class:`Problem` raised by services (404, 409, 422 limits, ...);
- FastAPI's ``RequestValidationError`` (malformed JSON -> 400, shape/range errors -> 422, in
  words a naval architect reads: "draft must be greater than 0 m (got -1)");
- Starlette ``HTTPException`` (404 unknown route, 405, ...);
- ``solver.errors.SolverError`` (422 with the solver's pointer: geometry semantics);
- the database unreachable (server down or restarting, pool exhausted:
  ``api.db.session.is_unavailable``) -> 503 ``database-unavailable`` with ``Retry-After``; the
  next request after it is back succeeds (the pool's pre-ping drops dead connections);
- anything else -> 500 without internals (the exception, which may name hosts, is logged).
"""
from __future__ import annotations

import logging
from collections.abc import Sequence
from http import HTTPStatus
from typing import TYPE_CHECKING, Any

from solver.errors import SolverError, join_pointer

if TYPE_CHECKING:  # the web stack is imported where a handler is built: seakeep solve and the
    # worker use the messages and Problem without FastAPI or SQLAlchemy (test_cold_start.py)
    from fastapi import FastAPI, Request
    from fastapi.responses import JSONResponse

log = logging.getLogger("seakeep.api")

MEDIA_TYPE = "application/problem+json"
TYPE_BASE = "urn:seakeep:problem:"
#: Seconds a client is told to wait (``Retry-After``) while the database is unavailable.
DATABASE_RETRY_AFTER_S = 5

#: Words and units for field names, used in validation messages.
FIELD_WORDS: dict[str, tuple[str, str]] = {
    "lpp": ("length between perpendiculars lpp", "m"),
    "draft": ("draft", "m"),
    "trim": ("trim (draft aft - draft fore)", "m"),
    "x": ("x (from the AP, forward positive)", "m"),
    "y": ("y (to port)", "m"),
    "z": ("z (above the baseline)", "m"),
    "offsets": ("offsets [half-breadth y, height z]", "m"),
    "stations": ("stations", ""),
    "lcg": ("LCG (from the AP)", "m"),
    "vcg": ("VCG (above the baseline)", "m"),
    "kxx": ("roll radius of gyration kxx", "m"),
    "kyy": ("pitch radius of gyration kyy", "m"),
    "kzz": ("yaw radius of gyration kzz", "m"),
    "mass": ("mass", "kg"),
    "rho": ("water density rho", "kg/m^3"),
    "g": ("gravity g", "m/s^2"),
    "depth": ("water depth", "m"),
    "speeds": ("speeds", "m/s"),
    "speeds_kn": ("speeds", "kn"),
    "froude_numbers": ("Froude numbers", ""),
    "headings_deg": ("wave headings beta (180 = head seas)", "deg"),
    "heading_deg": ("wave heading beta (180 = head seas)", "deg"),
    "omegas": ("wave frequencies omega", "rad/s"),
    "wavelength_ratios": ("wavelength ratios lambda/L", ""),
    "hs": ("significant wave height Hs", "m"),
    "tp": ("peak period Tp", "s"),
    "gamma": ("JONSWAP peak enhancement gamma", ""),
    "duration_s": ("duration", "s"),
    "freeboard": ("freeboard", "m"),
    "local_draft": ("local draft", "m"),
    "limit": ("limit", ""),
    "kind": ("kind", ""),
    # analysis.options (the options models of api.schemas.case, by kind)
    "amplitude": ("wave amplitude", "m"),
    "amplitudes": ("wave amplitudes", "m"),
    "omega": ("wave frequency omega", "rad/s"),
    "speed": ("forward speed", "m/s"),
    "duration": ("simulated duration", "s"),
    "dt": ("time step dt", "s"),
    "ramp_periods": ("wave ramp length, in encounter periods,", ""),
    "analysis_periods": ("number of analysed encounter periods", ""),
    "table_levels": ("number of levels of the section tables", ""),
    "table_range": ("draft table range, in wave amplitudes,", ""),
    "n_panels": ("number of panels per section", ""),
    "max_points": ("number of samples per reported history", ""),
    "flare_deg": ("bow flare angles", "deg"),
    "x_start": ("x where the flare starts (from the AP)", "m"),
    "x_full": ("x of full flare (from the AP)", "m"),
    "deck_z": ("deck height of the modified bow", "m"),
    "wave_amplitude": ("wave amplitude of the roll damping linearisation", "m"),
    "lateral_floor": ("lateral encounter frequency floor, in units of sqrt(g/Lpp),", ""),
    "frequency_refinement": ("frequency refinement of the sea-state integrals", ""),
    "fraction": ("fraction of critical roll damping", ""),
    "fraction_of_critical": ("fraction of critical roll damping", ""),
    "length": ("bilge keel length", "m"),
    "breadth": ("bilge keel breadth", "m"),
    "resistance": ("calm-water resistance", "N"),
    "eta_d": ("propulsive efficiency eta_D", ""),
    "section_method": ("section method", ""),
    "added_resistance_methods": ("added-resistance methods", ""),
}


class Problem(Exception):
    """An error answered as problem+json; raise it from services and dependencies.

    Parameters
    ----------
    status : HTTP status code.
    detail : what went wrong for this request, in plain words.
    slug : last part of the problem ``type`` URI (default: from the status phrase).
    errors : per-field items ``{"pointer"|"parameter": ..., "detail": ...}``.
    headers : extra response headers (e.g. ``WWW-Authenticate``).
    extra : further members of the problem document.
    """

    def __init__(
        self,
        status: int,
        detail: str,
        *,
        slug: str | None = None,
        title: str | None = None,
        errors: Sequence[dict[str, Any]] | None = None,
        headers: dict[str, str] | None = None,
        **extra: Any,
    ) -> None:
        super().__init__(detail)
        phrase = HTTPStatus(status).phrase
        self.status = status
        self.detail = detail
        self.slug = slug or phrase.lower().replace(" ", "-")
        self.title = title or phrase
        self.errors = list(errors) if errors else None
        self.headers = headers or {}
        self.extra = extra

    def document(self, instance: str) -> dict[str, Any]:
        doc: dict[str, Any] = {
            "type": TYPE_BASE + self.slug,
            "title": self.title,
            "status": self.status,
            "detail": self.detail,
            "instance": instance,
        }
        if self.errors:
            doc["errors"] = self.errors
        doc.update(self.extra)
        return doc


def invalid(pointer: str, detail: str, *, status: int = 422, title: str = "Invalid case") -> Problem:
    """A 422 problem about one field of the body."""
    return Problem(status, detail, slug="validation-error", title=title,
                   errors=[{"pointer": pointer, "detail": detail}])


def problem_type(slug: str) -> str:
    """The problem-type URI of ``slug`` (job errors use the same base as the API's answers)."""
    return TYPE_BASE + slug


def problem_response(problem: Problem, instance: str) -> JSONResponse:
    from fastapi.responses import JSONResponse

    return JSONResponse(problem.document(instance), status_code=problem.status,
                        media_type=MEDIA_TYPE, headers=problem.headers)


# ------------------------------------------------------------------ validation messages
def loc_to_pointer(loc: Sequence[Any]) -> str:
    """RFC 6901 pointer of a pydantic ``loc`` (its leading ``"body"`` dropped)."""
    return join_pointer("", *loc)


def _label(loc: Sequence[Any]) -> tuple[str, str]:
    if len(loc) >= 5 and loc[-3] == "offsets" and loc[-5] == "stations":
        part = ("half-breadth y", "height z")[loc[-1]] if loc[-1] in (0, 1) else "value"
        return f"station {loc[-4]} offset point {loc[-2]}: {part}", "m"
    if len(loc) == 2 and loc[0] == "points" and isinstance(loc[1], str):  # options.points {name: x}
        return f"point {loc[1]} of options.points: x (from the AP)", "m"
    names = [p for p in loc if isinstance(p, str)]
    name = names[-1] if names else "value"
    # An element of a list is named by the list: offsets/3/1 -> "offsets".
    words, unit = FIELD_WORDS.get(name, (name, ""))
    last = len(loc) - 1 - list(reversed(loc)).index(name) if name in loc else len(loc)
    index = list(loc[last + 1:])  # /mass/mass is the field "mass", not "mass item mass"
    if index:
        words = f"{words} item {'/'.join(str(i) for i in index)}"
    return words, unit


def _with_unit(value: Any, unit: str) -> str:
    return f"{value} {unit}".strip() if unit and unit != "deg" else (f"{value} deg" if unit else f"{value}")


def _got(error: dict[str, Any]) -> str:
    value = error.get("input")
    if isinstance(value, (dict, list)):
        return ""
    return f" (got {value!r})" if isinstance(value, str) else f" (got {value})"


def _allowed_fields(loc: Sequence[Any], model: type | None) -> str:
    from api.schemas.case import allowed_fields  # the wire schemas know their own names

    names = allowed_fields(loc, model)
    return f"; allowed here: {', '.join(names)}" if names else ""


def validation_message(error: dict[str, Any], model: type | None = None) -> str:
    """A pydantic error dict in naval-architecture words; ``model`` is the model validated
    (default the case, ``api.schemas.case.CaseIn``), whose names an unknown field is told."""
    kind = error.get("type", "")
    loc = tuple(error.get("loc", ()))
    ctx = error.get("ctx") or {}
    if kind == "case_error":  # our own model validators word their message (and carry a pointer)
        return str(error.get("msg", "invalid value"))
    if not loc:  # the body as a whole
        if kind == "missing":
            return "the request body is required: a JSON object (send Content-Type: application/json)"
        return "the request body must be a JSON object"
    words, unit = _label(loc)
    if kind == "missing":
        return f"{words} is required" + (f" ({unit})" if unit else "")
    if kind == "extra_forbidden":
        return f"unknown field {loc[-1]!r}{_allowed_fields(loc[:-1], model)}"
    if kind == "finite_number":
        return f"{words} must be a finite number: NaN and Infinity are not allowed{_got(error)}"
    bounds = {"greater_than": "greater than", "greater_than_equal": "at least",
              "less_than": "less than", "less_than_equal": "at most"}
    if kind in bounds:
        limit = next(iter(ctx.values())) if ctx else "?"
        return f"{words} must be {bounds[kind]} {_with_unit(limit, unit)}{_got(error)}"
    if kind in {"float_parsing", "float_type"}:
        return f"{words} must be a number{_got(error)}"
    if kind in {"int_parsing", "int_type", "int_from_float"}:
        return f"{words} must be a whole number{_got(error)}"
    if kind == "literal_error":
        return f"{words} must be one of {ctx.get('expected', '?')}{_got(error)}"
    if kind == "too_short":
        return f"{words} needs at least {ctx.get('min_length')} item(s) (got {ctx.get('actual_length')})"
    if kind == "too_long":
        return f"{words} has too many items: at most {ctx.get('max_length')} (got {ctx.get('actual_length')})"
    if kind in {"list_type", "tuple_type"}:
        return f"{words} must be an array"
    if kind in {"model_type", "dict_type", "model_attributes_type"}:
        return f"{words} must be an object"
    if kind == "string_too_short":
        n = ctx.get("min_length", 1)
        return f"{words} must not be empty" if n == 1 else f"{words} needs at least {n} characters"
    if kind == "string_too_long":
        return f"{words} is too long: at most {ctx.get('max_length')} characters"
    if kind == "string_pattern_mismatch" and "x00-" in str(ctx.get("pattern", "")):
        return f"{words} must not contain control characters (NUL, tab, newline, ...)"
    if kind == "string_pattern_mismatch":
        return f"{words} is not in the expected form{_got(error) if len(str(error.get('input'))) <= 80 else ''}"
    if kind == "string_unicode":
        return f"{words} must be valid unicode text (a lone surrogate escape was sent)"
    if kind == "string_type":
        return f"{words} must be a string"
    if kind == "bool_type" or kind == "bool_parsing":
        return f"{words} must be true or false"
    return str(error.get("msg", "invalid value")).removeprefix("Value error, ")


def validation_items(errors: Sequence[dict[str, Any]], model: type | None = None) -> list[dict[str, Any]]:
    """Problem ``errors`` items from pydantic/FastAPI error dicts (``model``: of the body)."""
    items = []
    for error in errors:
        loc = list(error.get("loc", ()))
        source = loc.pop(0) if loc and loc[0] in {"body", "query", "path", "header", "cookie"} else "body"
        ctx = error.get("ctx") or {}
        detail = validation_message({**error, "loc": tuple(loc)}, model)
        if source == "body":
            pointer = loc_to_pointer(loc) + str(ctx.get("pointer", ""))
            items.append({"pointer": pointer, "detail": detail})
        else:
            items.append({"parameter": ".".join(str(p) for p in loc), "in": source, "detail": detail})
    return items


def _is_case_body(model: type | None) -> bool:
    from api.schemas.case import CaseIn, HullRegistrationIn

    return model is None or model in (CaseIn, HullRegistrationIn)


def from_validation_errors(errors: Sequence[dict[str, Any]], model: type | None = None) -> Problem:
    """One problem for a list of pydantic errors (malformed JSON -> 400, else 422).

    ``model`` is the model of the request body (default: the case). The title says what was
    invalid: "Invalid case" for the case document and its hull + mass part (``POST /v1/jobs``,
    ``POST /v1/hulls``, ``seakeep solve``), "Invalid request" for query and path parameters and
    the other bodies (``POST /v1/admin/keys``).
    """
    json_errors = [e for e in errors if e.get("type") == "json_invalid"]
    if json_errors:
        e = json_errors[0]
        position = (e.get("loc") or (None, "?"))[-1]
        reason = (e.get("ctx") or {}).get("error", "invalid JSON")
        return Problem(400, f"the request body is not valid JSON: {reason} at character {position}",
                       slug="malformed-json", title="Malformed JSON")
    items = validation_items(errors, model)
    if len(items) == 1:
        where = items[0].get("pointer", items[0].get("parameter"))
        detail = f"{where}: {items[0]['detail']}" if where else items[0]["detail"]
    else:
        detail = f"{len(items)} fields are invalid; see errors"
    case = _is_case_body(model) and all("pointer" in item for item in items)
    return Problem(422, detail, slug="validation-error", title="Invalid case" if case else "Invalid request",
                   errors=items)


def _body_model(request: Request) -> type | None:
    """The model of the matched route's JSON body (None: the route takes no body)."""
    field = getattr(request.scope.get("route"), "body_field", None)
    return getattr(getattr(field, "field_info", None), "annotation", None)


def _is_json(content_type: str) -> bool:
    """``application/json`` or ``application/<anything>+json`` (what FastAPI parses as JSON)."""
    media = content_type.split(";", 1)[0].strip().lower()
    return media == "application/json" or (media.startswith("application/") and media.endswith("+json"))


def unsupported_media_type(request: Request) -> Problem | None:
    """415 for a body route sent something else than JSON: a Content-Type that is not JSON, or a
    body without any Content-Type (FastAPI reads only JSON bodies, so validation failed)."""
    content_type = request.headers.get("content-type")
    if content_type is None:
        has_body = request.headers.get("content-length", "0") != "0" or "transfer-encoding" in request.headers
        if not has_body:
            return None  # no body at all: "the request body is required" (422)
    elif _is_json(content_type):
        return None
    sent = f"Content-Type {content_type.split(';', 1)[0].strip()!r}" if content_type else "no Content-Type"
    return Problem(415, f"{request.method} {request.url.path} takes a JSON body: {sent} was sent; send "
                   "Content-Type: application/json", slug="unsupported-media-type",
                   headers={"Accept-Post": "application/json"} if request.method == "POST" else None)


def from_solver_error(exc: SolverError) -> Problem:
    """A solver input error (geometry semantics) as a 422 with the solver's pointer."""
    return invalid(exc.pointer, exc.message)


# ------------------------------------------------------------------ handlers
def allowed_methods(request: Request) -> list[str]:
    """The methods the OpenAPI description gives for the request's path (Starlette's own 405
    names only the first matching route's, e.g. ``POST`` for ``/v1/jobs`` that also has ``GET``)."""
    from starlette.routing import compile_path

    app = request.app
    table = getattr(app.state, "allowed_methods", None)
    if table is None:  # compiled once per app from its own description
        table = app.state.allowed_methods = [
            (compile_path(path)[0], sorted(m.upper() for m in operations))
            for path, operations in app.openapi().get("paths", {}).items()]
    return sorted({m for regex, methods in table if regex.match(request.url.path) for m in methods})


def install(app: FastAPI) -> None:
    """Register the handlers on ``app`` (one place for every error)."""
    from fastapi.exceptions import RequestValidationError
    from sqlalchemy.exc import DBAPIError
    from sqlalchemy.exc import TimeoutError as PoolTimeout
    from starlette.exceptions import HTTPException as StarletteHTTPException

    @app.exception_handler(Problem)
    async def _problem(request: Request, exc: Problem) -> JSONResponse:
        return problem_response(exc, request.url.path)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        model = _body_model(request)
        problem = unsupported_media_type(request) if model is not None else None
        return problem_response(problem or from_validation_errors(exc.errors(), model), request.url.path)

    @app.exception_handler(SolverError)
    async def _solver(request: Request, exc: SolverError) -> JSONResponse:
        return problem_response(from_solver_error(exc), request.url.path)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail if isinstance(exc.detail, str) else HTTPStatus(exc.status_code).phrase
        if exc.status_code == 400 and detail == "There was an error parsing the body":
            detail = "the request body could not be parsed as JSON (malformed, or nested too deeply)"
        if exc.status_code == 404 and detail == "Not Found":
            detail = f"no route {request.url.path}"
        slug = "body-too-large" if exc.status_code == 413 else None
        headers = dict(exc.headers or {})
        if exc.status_code == 405:  # RFC 9110 15.5.6: say which methods the resource has
            allowed = allowed_methods(request)
            headers["Allow"] = ", ".join(allowed)
            detail = f"{request.method} is not allowed on {request.url.path}; allowed: {', '.join(allowed)}"
        problem = Problem(exc.status_code, detail, slug=slug, headers=headers)
        return problem_response(problem, request.url.path)

    @app.exception_handler(DBAPIError)
    @app.exception_handler(PoolTimeout)
    async def _database(request: Request, exc: Exception) -> JSONResponse:
        return problem_response(server_problem(request, exc), request.url.path)

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
        return problem_response(server_problem(request, exc), request.url.path)


def server_problem(request: Request, exc: Exception) -> Problem:
    """503 when the database is unavailable (logged in one line: an outage is not a bug), else
    the 500 of an unexpected error (logged with its traceback). Neither says more to the client."""
    from api.db.session import is_unavailable

    if is_unavailable(exc):
        log.warning("database unavailable on %s %s: %s", request.method, request.url.path,
                    str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        return Problem(503, "the database is unavailable; retry in a few seconds", slug="database-unavailable",
                       title="Service Unavailable", headers={"Retry-After": str(DATABASE_RETRY_AFTER_S)})
    log.exception("unhandled error on %s %s", request.method, request.url.path, exc_info=exc)
    return Problem(500, "an internal error occurred; it has been logged", slug="internal-error")
