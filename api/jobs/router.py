"""Routes of the jobs domain (thin: services do the work)."""
from __future__ import annotations

from typing import Annotated, Any, Literal

from fastapi import APIRouter, Header, Query, Response
from fastapi.responses import JSONResponse

from api.lean_route import lean
from api.deps import JobId, ReadKey, SessionDep, SettingsDep, WriteKey
from api.jobs import fast, idempotency, service
from api.jobs.schemas import JobOut, JobPage, JobStatus
from api.jobs.views import POLL_AFTER_S, job_answer, job_out
from api.openapi_docs import BODY_PROBLEMS, PROBLEM_RESPONSES, location_doc, problem_doc, problems
from api.pagination import CURSOR_MAX_LENGTH, CURSOR_PATTERN, DEFAULT_LIMIT, MAX_LIMIT
from api.results import views as result_views
from api.schemas.case import CaseIn

router = APIRouter(prefix="/v1/jobs", tags=["jobs"], responses=PROBLEM_RESPONSES)
Kind = Literal["frequency_domain", "time_domain", "flare_study", "lookup_table"]


def _answer(status: int, body: dict[str, Any]) -> JSONResponse:
    return JSONResponse(body, status_code=status, headers=service.answer_headers(body))


# The two calls clients make most are lean routes (api.lean_route): the plain successful request is
# answered by api.jobs.fast, anything else by the function declared here (its OpenAPI, its errors).
@lean(
    router, "POST", "", fast.submit, status_code=202, response_model=JobOut, summary="Submit a case",
    description="Queues the case (the v1 case document) and answers 202 with the job and a `Location` "
    "header. An identical case of the same owner that is queued, running or succeeded is returned "
    "instead with 200 and `reused: true`, unless `force: true`. With an `Idempotency-Key` header a "
    "retry with the same body replays the first answer (same status), also after the API crashed between "
    "creating the job and answering (the key is recorded in the job's own transaction); a concurrent "
    "request with the same key waits for the first one and replays its answer; the same key with another "
    "body answers 422. (409 with `Retry-After` only while a key claimed by an older release is unanswered, "
    f"for at most {idempotency.IN_FLIGHT_STALE_S:g} s.) A key is kept for `SEAKEEP_IDEMPOTENCY_TTL_S` "
    "(default 24 h): after that the same key "
    "is a new request. Cases the solver would refuse (shallow water, a time-domain run too short for its "
    "wave ramp; with sea states, repeated point names and unknown criteria) are a 422 here, not a failed "
    "job; what the solver does not read for the case's kind is not checked.",
    responses={**problems(*BODY_PROBLEMS),
               200: location_doc(JobOut, "an identical earlier job (reused: true)", "/v1/jobs/{id}"),
               202: location_doc(JobOut, "the job, queued", "/v1/jobs/{id}"),
               409: problem_doc("the Idempotency-Key is still claimed by an older release's unanswered request",
                                headers={"Retry-After": f"seconds after which to retry ({idempotency.RETRY_AFTER_S})"})},
)
def submit_job(
    case: CaseIn, who: WriteKey, session: SessionDep, settings: SettingsDep,
    idempotency_key: Annotated[str | None, Header(description="makes retries of this POST safe")] = None,
) -> JSONResponse:
    return _answer(*service.submit(session, who, case, settings, idempotency_key))


@lean(router, "GET", "/{job_id}", fast.get, response_model=JobOut,
      summary="Get a job (status, progress, attempts, timings)",
      description=f"While the job is queued or running the answer carries `Retry-After: {POLL_AFTER_S}`: "
      "seconds after which to poll again.", responses=problems(404, 422))
def get_job(job_id: JobId, who: ReadKey, session: SessionDep, response: Response) -> dict[str, Any]:
    body, headers = job_answer(service.view(session, who, job_id))
    response.headers.update(headers)
    return body


@router.get("", response_model=JobPage, summary="List jobs (newest first)", responses=problems(400, 422))
def list_jobs(
    who: ReadKey, session: SessionDep,
    status: Annotated[JobStatus | None, Query(description="only jobs in this state")] = None,
    kind: Annotated[Kind | None, Query(description="only jobs of this analysis kind")] = None,
    cursor: Annotated[str | None, Query(max_length=CURSOR_MAX_LENGTH, pattern=CURSOR_PATTERN,
                                        description="next_cursor of the previous page")] = None,
    limit: Annotated[int, Query(ge=1, le=MAX_LIMIT, description="page size")] = DEFAULT_LIMIT,
) -> dict[str, Any]:
    rows, next_cursor = service.list_page(session, who, status, kind, cursor, limit)
    return {"items": [job_out(j) for j in rows], "next_cursor": next_cursor}


@router.post(
    "/{job_id}/cancel", response_model=JobOut, summary="Cancel a job",
    description="A queued job is cancelled at once and never runs (200). A running job gets "
    "`cancel_requested: true` (202); its worker stops at the next progress checkpoint. A finished "
    "job answers 409.",
    responses={**problems(404, 422), 202: {"model": JobOut, "description": "cancel requested of a running job"},
               409: problem_doc("the job has already finished")},
)
def cancel_job(job_id: JobId, who: WriteKey, session: SessionDep, response: Response) -> dict[str, Any]:
    status, job = service.cancel(session, who, job_id)
    response.status_code = status
    return job_out(job)


@router.get(
    "/{job_id}/result", summary="Get the result document (JSON, long-form CSV or netCDF)",
    description="The v1 result document of a succeeded job (409 problem before), streamed. "
    "`?format=csv` answers a long-form table, one row per array element: section, quantity, coordinates "
    "(speed in m/s, heading_deg, omega in rad/s, ...), value (SI). `?format=netcdf` answers the CF-1.8 "
    "netCDF-4 file of `/result.nc`: one variable per array on the dimensions speed, heading_deg, omega (...), with units. "
    "`?include=raos.heave,added_resistance` answers only those members (dotted paths into the document; "
    "raos.speed, raos.heading_deg and raos.omega always come along), in any format; an unknown name is a "
    "422 listing the allowed ones. See docs/RESULTS.md.",
    responses={**problems(404, 422), 200: {"content": {"application/json": {}, "text/csv": {},
                                                       "application/x-netcdf": {}}},
               409: problem_doc("the job has not succeeded (yet)")},
)
def get_result(
    job_id: JobId, who: ReadKey, session: SessionDep,
    format: Annotated[Literal["json", "csv", "netcdf"], Query(description="json (default), csv or netcdf")] = "json",
    include: Annotated[str | None, Query(max_length=2000, description="comma-separated dotted paths of the "
                                         "members to answer, e.g. `raos.heave,added_resistance` (default: all)")] = None,
) -> Response:
    return result_views.answer(session, service.result_row(session, who, job_id), job_id, format, include)


@router.get(
    "/{job_id}/result.nc", summary="The result as CF-1.8 netCDF-4 (the file of ?format=netcdf)",
    description="One dataset: the RAOs (amplitude, phase_deg) and added-resistance curves on the dimensions "
    "speed, heading_deg, omega (lookup tables: speed, heading_deg, tp), with units and long names; readable by "
    "`xarray.open_dataset`. `?include=` as for the result. See docs/RESULTS.md.",
    responses={**problems(404, 422), 200: {"content": {"application/x-netcdf": {}}},
               409: problem_doc("the job has not succeeded (yet)")},
)
def get_result_netcdf(
    job_id: JobId, who: ReadKey, session: SessionDep,
    include: Annotated[str | None, Query(max_length=2000, description="comma-separated dotted paths of the "
                                         "members to answer (default: all)")] = None,
) -> Response:
    return result_views.answer(session, service.result_row(session, who, job_id), job_id, "netcdf", include)
