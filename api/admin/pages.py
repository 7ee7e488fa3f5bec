"""The admin dashboard: server-rendered pages under ``/admin`` (Jinja2, autoescaped) and the
JSON its little script polls (``/admin/api/...``). No asset comes from elsewhere: the CSS and
JS are served by the app at ``/admin/static``.

Access: every page needs the scope ``admin``, except the job page (and its plots, downloads,
progress and cancel), which a ``jobs:read`` key opens for its owner's jobs (engineers' view).
Callers sign in with a key into a session cookie (``api.admin.web_session``) or send
``Authorization: Bearer``. Forms that change state carry the session's CSRF token. The pages
call the same services as the JSON API (``api.jobs.service``, ``api.admin.service``).
Register with :func:`install` (routes, static files and the page error handlers).
"""
from __future__ import annotations

import typing
from pathlib import Path
from typing import Annotated, Any
from urllib.parse import parse_qs, quote, urlencode

from fastapi import APIRouter, Depends, FastAPI, Query, Request, Response
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse
from fastapi.staticfiles import StaticFiles
from jinja2 import Environment, FileSystemLoader, select_autoescape
from pydantic import ValidationError
from sqlalchemy import select

from api.admin import job_view, overview, service as admin_service, web_session
from api.admin.schemas import KeyIn
from api.admin.web_session import Caller, SignInRequired
from api.auth.keys import SCOPES
from api.db.models import Job
from api.deps import JobId, KeyPrefix, SessionDep, SettingsDep
from api.hulls.service import visible
from api.jobs import service as jobs_service
from api.pagination import CURSOR_MAX_LENGTH, CURSOR_PATTERN, MAX_LIMIT, page, paginate
from api.plots import cache as plot_cache
from api.plots import catalog
from api.problems import Problem, problem_response

HERE = Path(__file__).resolve().parent
KINDS = ("frequency_domain", "time_domain", "flare_study", "lookup_table")
STATUSES = ("queued", "running", "succeeded", "failed", "cancelled")
#: Milliseconds between two polls of the live list and of a running job's page.
POLL_MS = 2000

templates = Environment(loader=FileSystemLoader(HERE / "templates"), autoescape=select_autoescape(default=True),
                        trim_blocks=True, lstrip_blocks=True)
router = APIRouter(prefix="/admin", include_in_schema=False)


class PageProblem(Problem):
    """A refusal or error on a page: answered as an HTML page (problem+json to ``/admin/api``
    and to clients that do not accept HTML)."""

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem.status, problem.detail, slug=problem.slug, title=problem.title,
                         errors=problem.errors, headers=problem.headers, **problem.extra)


def _caller(request: Request, session: SessionDep) -> Caller:
    try:
        return web_session.caller(request, session)
    except Problem as exc:  # a bad Bearer key
        raise PageProblem(exc) from exc


CallerDep = Annotated[Caller, Depends(_caller)]


async def _form(request: Request) -> dict[str, str]:
    """The urlencoded form of a POST (first value of each field); no multipart."""
    body = (await request.body()).decode("utf-8", errors="replace")
    return {k: v[0] for k, v in parse_qs(body, keep_blank_values=True).items()}


FormDep = Annotated[dict[str, str], Depends(_form)]


def _need(who: Caller, scope: str) -> None:
    if not who.principal.has(scope):
        raise PageProblem(Problem(403, f"this page needs an API key with the scope {scope!r}; the key you "
                                  f"signed in with (owner {who.principal.owner!r}) has: "
                                  f"{', '.join(sorted(who.principal.scopes))}", slug="forbidden",
                                  required_scope=scope))


def _checked_post(request: Request, who: Caller, form: dict[str, str]) -> None:
    if not web_session.csrf_ok(request, who, form.get("csrf_token")):
        raise PageProblem(Problem(403, "request refused: it did not come from a dashboard page of this site "
                                  "(cross-site request, or a missing or stale form token); reload the page "
                                  "and try again", slug="csrf-refused", title="Cross-site request refused"))


def _page(request: Request, name: str, who: Caller | None, status: int = 200, **context: Any) -> HTMLResponse:
    html = templates.get_template(name).render(request=request, who=who, poll_ms=POLL_MS, **context)
    return HTMLResponse(html, status_code=status, headers={
        "Cache-Control": "no-store", "X-Frame-Options": "DENY", "Referrer-Policy": "same-origin",
        # only this origin's script and styles; inline script never runs (the pages have none)
        "Content-Security-Policy": "default-src 'self'; img-src 'self'; script-src 'self'; style-src 'self'; "
                                   "frame-ancestors 'none'; form-action 'self'"})


def _back(path: str) -> RedirectResponse:
    return RedirectResponse(path, status_code=303)


def _safe_next(target: str | None) -> str:
    """Only a path of this dashboard (no ``//host``, no scheme): an open redirect otherwise."""
    if target and target.startswith("/admin") and not target.startswith("//") and "\\" not in target:
        return target
    return "/admin"


# ------------------------------------------------------------------ sign-in
@router.get("/login")
def login_page(request: Request, next: str | None = None, reason: str | None = None) -> HTMLResponse:
    return _page(request, "login.html", None, next=_safe_next(next), reason=reason or "")


@router.post("/login")
def login(request: Request, session: SessionDep, form: FormDep) -> Response:
    target = _safe_next(form.get("next"))
    if not web_session.same_origin(request):
        raise PageProblem(Problem(403, "sign-in refused: the form was not sent from this site", slug="csrf-refused",
                                  title="Cross-site request refused"))
    principal = web_session.login(session, form.get("key", ""))
    if principal is None:
        return _page(request, "login.html", None, status=401, next=target,
                     reason="that API key is not valid, revoked, or has neither the admin nor the jobs:read scope")
    token, _ = web_session.start(session, principal)
    response = _back(target if principal.is_admin or target != "/admin" else "/admin/mine")
    web_session.set_cookie(response, request, token)
    return response


@router.post("/logout")
def logout(request: Request, session: SessionDep, who: CallerDep, form: FormDep) -> Response:
    _checked_post(request, who, form)
    web_session.end(session, who)
    response = _back("/admin/login?reason=" + quote("signed out"))
    web_session.clear_cookie(response, request)
    return response


@router.get("/mine")
def mine(request: Request, session: SessionDep, who: CallerDep) -> HTMLResponse:
    """Where an engineer lands: the latest jobs of its owner, each a link to its job page."""
    _need(who, "jobs:read")
    jobs = session.scalars(visible(select(Job), Job, who.principal).where(Job.owner == who.principal.owner)
                           .order_by(Job.created_at.desc()).limit(50))
    return _page(request, "mine.html", who, jobs=[job_view.list_item(j) for j in jobs])


# ------------------------------------------------------------------ operators' pages
@router.get("")
def overview_page(request: Request, session: SessionDep, settings: SettingsDep, who: CallerDep) -> HTMLResponse:
    _need(who, "admin")
    return _page(request, "overview.html", who, o=overview.overview(session, settings))


@router.get("/jobs")
def jobs_page(request: Request, who: CallerDep) -> HTMLResponse:
    _need(who, "admin")
    return _page(request, "jobs.html", who, statuses=STATUSES, kinds=KINDS)


@router.get("/api/jobs")
def jobs_json(
    session: SessionDep, who: CallerDep,
    status: Annotated[typing.Literal[STATUSES] | None, Query()] = None,  # type: ignore[valid-type]
    kind: Annotated[typing.Literal[KINDS] | None, Query()] = None,  # type: ignore[valid-type]
    owner: Annotated[str | None, Query(max_length=200)] = None,
    cursor: Annotated[str | None, Query(max_length=CURSOR_MAX_LENGTH, pattern=CURSOR_PATTERN)] = None,
    limit: Annotated[int, Query(ge=1, le=MAX_LIMIT)] = 20,
) -> dict[str, Any]:
    """The live list's page: the jobs API's answers plus owner, hull name, wait, run time, error summary."""
    _need(who, "admin")
    stmt = select(Job)
    if status:
        stmt = stmt.where(Job.status == status)
    if kind:
        stmt = stmt.where(Job.kind == kind)
    if owner:
        stmt = stmt.where(Job.owner == owner)
    rows, next_cursor = page(list(session.scalars(paginate(stmt, Job, cursor, limit))), limit)
    return {"items": [job_view.list_item(j) for j in rows], "next_cursor": next_cursor}


# ------------------------------------------------------------------ one job (engineers too)
def _job(session: SessionDep, who: Caller, job_id: str) -> Job:
    _need(who, "jobs:read")
    try:
        return jobs_service.get(session, who.principal, job_id)  # another owner's job is a 404
    except Problem as exc:
        raise PageProblem(exc) from exc


def _result(session: SessionDep, who: Caller, job: Job) -> dict[str, Any] | None:
    if job.status != "succeeded":
        return None
    try:
        return jobs_service.result_document(session, who.principal, job.id)
    except Problem:
        return None


def _formats() -> tuple[str, ...]:
    """The result formats ``GET /v1/jobs/{id}/result`` serves (json, csv, netcdf once it exists)."""
    from api.jobs import router as jobs_router

    hint = typing.get_type_hints(jobs_router.get_result, include_extras=True).get("format")
    literal = typing.get_args(hint)[0] if typing.get_origin(hint) is Annotated else hint
    return tuple(typing.get_args(literal)) or ("json",)


@router.get("/jobs/{job_id}")
def job_page(request: Request, job_id: JobId, session: SessionDep, who: CallerDep) -> HTMLResponse:
    job = _job(session, who, job_id)
    document = _result(session, who, job)
    plots = catalog.catalog(document, job.spec) if document is not None else []
    if plots:  # draw the ones not cached yet in page order while the browser shows the first ones
        plot_cache.warm(request.app.state.sessionmaker, job, plots, document)
    return _page(request, "job.html", who, job=job_view.list_item(job), spec=job.spec,
                 case=job_view.case_summary(job.spec or {}), error=job.error,
                 peaks=job_view.peak_raos(document) if document else [],
                 resistance=job_view.resistance_peak(document) if document else None,
                 sea_states=job_view.sea_state_rows(document) if document else [],
                 warnings=(document or {}).get("warnings") or [], plots=plots, formats=_formats(),
                 can_cancel=who.principal.has("jobs:write") and job.status in ("queued", "running"),
                 can_retry=who.principal.is_admin and job.status in admin_service.RETRYABLE)


@router.get("/api/jobs/{job_id}")
def job_json(job_id: JobId, session: SessionDep, who: CallerDep) -> dict[str, Any]:
    return job_view.list_item(_job(session, who, job_id))


@router.get("/jobs/{job_id}/plots/{name}.svg")
def job_plot(job_id: JobId, name: str, session: SessionDep, who: CallerDep) -> Response:
    job = _job(session, who, job_id)
    data = plot_cache.cached(session, job.id, name) if job.status == "succeeded" else None
    if data is not None:
        return Response(data, media_type="image/svg+xml", headers={"Cache-Control": "private, max-age=3600"})
    document = _result(session, who, job)
    ref = catalog.find(name, document, job.spec) if document is not None else None
    if ref is None:
        raise PageProblem(Problem(404, f"job {job.id} has no plot {name!r}", slug="plot-not-found"))
    return Response(plot_cache.svg(session, job, ref, document), media_type="image/svg+xml",
                    headers={"Cache-Control": "private, max-age=3600"})


@router.get("/jobs/{job_id}/result")
def job_result(job_id: JobId, session: SessionDep, who: CallerDep, format: str = "json") -> Response:
    """The downloads of the job page: the API's own result route, called with the signed-in key."""
    from api.jobs import router as jobs_router

    job = _job(session, who, job_id)
    if format not in _formats():
        raise PageProblem(Problem(422, f"format must be one of {', '.join(_formats())}", slug="validation-error",
                                  errors=[{"parameter": "format", "in": "query", "detail": "unknown format"}]))
    try:
        response = jobs_router.get_result(job_id=job.id, who=who.principal, session=session, format=format)
    except Problem as exc:
        raise PageProblem(exc) from exc
    if "content-disposition" not in response.headers:
        response.headers["Content-Disposition"] = f'attachment; filename="{job.id}.{format}"'
    return response


@router.post("/jobs/{job_id}/cancel")
def cancel(request: Request, job_id: JobId, session: SessionDep, who: CallerDep, form: FormDep) -> Response:
    _checked_post(request, who, form)
    _need(who, "jobs:write")
    try:
        jobs_service.cancel(session, who.principal, job_id)
    except Problem as exc:
        raise PageProblem(exc) from exc
    return _back(f"/admin/jobs/{job_id}")


@router.post("/jobs/{job_id}/retry")
def retry(request: Request, job_id: JobId, session: SessionDep, settings: SettingsDep, who: CallerDep,
          form: FormDep) -> Response:
    _checked_post(request, who, form)
    _need(who, "admin")
    try:
        admin_service.retry(session, job_id, settings)
    except Problem as exc:
        raise PageProblem(exc) from exc
    return _back(f"/admin/jobs/{job_id}")


# ------------------------------------------------------------------ keys
def _keys_page(request: Request, session: SessionDep, who: Caller, status: int = 200, **context: Any) -> HTMLResponse:
    return _page(request, "keys.html", who, status=status, keys=admin_service.list_keys(session), scopes=SCOPES,
                 **context)


@router.get("/keys")
def keys_page(request: Request, session: SessionDep, who: CallerDep) -> HTMLResponse:
    _need(who, "admin")
    return _keys_page(request, session, who)


@router.post("/keys")
def create_key(request: Request, session: SessionDep, who: CallerDep, form: FormDep) -> HTMLResponse:
    _checked_post(request, who, form)
    _need(who, "admin")
    scopes = [s for s in SCOPES if form.get(f"scope_{s}")]
    try:
        body = KeyIn(owner=form.get("owner", ""), scopes=scopes, name=form.get("name", ""))
    except ValidationError as exc:
        fields = ", ".join(str(e["loc"][0]) for e in exc.errors())
        return _keys_page(request, session, who, status=422, form_error=f"check the field(s): {fields} "
                          "(an owner is needed, owner and name without control characters, at least one scope)")
    key, row = admin_service.new_key(session, body)
    return _keys_page(request, session, who, new_key=key, new_prefix=row.prefix)


@router.post("/keys/{prefix}/revoke")
def revoke_key(request: Request, prefix: KeyPrefix, session: SessionDep, who: CallerDep, form: FormDep) -> Response:
    _checked_post(request, who, form)
    _need(who, "admin")
    try:
        admin_service.revoke(session, prefix, who.principal)
    except Problem as exc:
        raise PageProblem(exc) from exc
    return _back("/admin/keys")


# ------------------------------------------------------------------ install
def _wants_html(request: Request) -> bool:
    return not request.url.path.startswith("/admin/api/") and "text/html" in request.headers.get("accept", "")


def install(app: FastAPI) -> None:
    """Add the pages, ``/admin/static`` and the handlers that answer refusals as pages."""
    app.include_router(router)
    app.mount("/admin/static", StaticFiles(directory=HERE / "static"), name="admin-static")

    @app.exception_handler(PageProblem)
    async def _page_problem(request: Request, exc: PageProblem) -> Response:
        if not _wants_html(request):
            return problem_response(exc, request.url.path)
        who = None
        try:  # the refusal page shows who is signed in (and an engineer's own jobs)
            with request.app.state.sessionmaker() as session:
                token = request.cookies.get(web_session.COOKIE)
                who = web_session.from_cookie(session, token) if token else None
        except Exception:  # noqa: BLE001 - the refusal is shown anyway
            who = None
        return _page(request, "error.html", who, status=exc.status, problem=exc.document(request.url.path))

    @app.exception_handler(SignInRequired)
    async def _sign_in(request: Request, exc: SignInRequired) -> Response:
        if not _wants_html(request) or request.method != "GET":
            problem = Problem(401, exc.reason or "sign in at /admin/login, or send 'Authorization: Bearer <key>'",
                              slug="unauthorized")
            response: Response = problem_response(problem, request.url.path)
        else:
            query = {"next": str(request.url.path)} | ({"reason": exc.reason} if exc.reason else {})
            response = _back("/admin/login?" + urlencode(query))
        if request.cookies.get(web_session.COOKIE):
            web_session.clear_cookie(response, request)
        return response


__all__ = ["install", "router", "PageProblem"]
