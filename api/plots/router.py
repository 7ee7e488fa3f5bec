"""Routes of the plots domain: the plot names of a job and each plot as SVG.

Same access rules as ``GET /v1/jobs/{id}/result`` (a ``jobs:read`` key, the owner's jobs only,
409 before the job has succeeded), through the jobs service. Register with
``app.include_router(plots_router)``.
"""
from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Path, Response
from pydantic import BaseModel, Field
from sqlalchemy.orm import Session

from api.auth.keys import Principal
from api.db.models import Job
from api.deps import JobId, ReadKey, SessionDep
from api.jobs import service
from api.openapi_docs import PROBLEM_RESPONSES, problem_doc, problems
from api.plots import cache as plot_cache
from api.plots import catalog
from api.problems import Problem

router = APIRouter(prefix="/v1/jobs", tags=["plots"], responses=PROBLEM_RESPONSES)

_FAMILIES = "\n".join(f"- `{name}`: {text}" for name, text in catalog.FAMILIES.items())
_CONVENTIONS = ("Axes carry units; beta = 180 deg is head seas, 0 deg following seas; amplitudes are per "
                "unit wave amplitude, rotations in deg/m. User-given names (points, sea states) are reduced "
                "to `[A-Za-z0-9._-]`.")


class PlotItem(BaseModel):
    name: str = Field(description="plot name, e.g. `rao-heave`, `added-resistance-150`")
    title: str = Field(description="what the plot shows")
    href: str = Field(description="path of the SVG")


class PlotList(BaseModel):
    job_id: str
    items: list[PlotItem] = Field(description="every plot this job's result can draw, in a stable order")


def _job_and_document(session: Session, who: Principal, job_id: str) -> tuple[Job, dict[str, Any]]:
    document = service.result_document(session, who, job_id)  # 404 / 409 as the result route
    return service.get(session, who, job_id), document


@router.get(
    "/{job_id}/plots", response_model=PlotList, summary="List the plots of a job",
    description="The names of the plots this succeeded job's result supports (409 problem before).\n\n"
    f"{_FAMILIES}\n\n{_CONVENTIONS}",
    responses={**problems(404, 422), 409: problem_doc("the job has not succeeded (yet)")},
)
def list_plots(job_id: JobId, who: ReadKey, session: SessionDep) -> dict[str, Any]:
    job, document = _job_and_document(session, who, job_id)
    return {"job_id": job.id, "items": [
        {"name": ref.name, "title": ref.title, "href": f"/v1/jobs/{job.id}/plots/{ref.name}.svg"}
        for ref in catalog.catalog(document, job.spec)]}


@router.get(
    "/{job_id}/plots/{name}.svg", response_class=Response, summary="Get one plot as SVG",
    description="An SVG figure of the succeeded job's result; `name` is one of those "
    "`GET /v1/jobs/{id}/plots` lists (an unknown name answers 404 with `available`).\n\n"
    f"{_FAMILIES}\n\n{_CONVENTIONS}",
    responses={**problems(422), 200: {"content": {"image/svg+xml": {}}, "description": "the plot (SVG 1.1)"},
               404: problem_doc("no such job for this key's owner, or no such plot for this job"),
               409: problem_doc("the job has not succeeded (yet)")},
)
def get_plot(
    job_id: JobId, who: ReadKey, session: SessionDep,
    name: Annotated[str, Path(description="a plot name from `GET /v1/jobs/{id}/plots`, e.g. `rao-heave`")],
) -> Response:
    job = service.get(session, who, job_id)  # 404 for another owner's job
    data = plot_cache.cached(session, job.id, name) if job.status == "succeeded" else None
    if data is not None:  # drawn before: no need to read the result
        return Response(data, media_type="image/svg+xml", headers={"Cache-Control": "private, max-age=3600"})
    job, document = _job_and_document(session, who, job_id)
    refs = catalog.catalog(document, job.spec)
    ref = next((r for r in refs if r.name == name), None)
    if ref is None:
        available = [r.name for r in refs]
        raise Problem(404, f"job {job.id} has no plot {name!r}; available: {', '.join(available) or 'none'}",
                      slug="plot-not-found", title="Plot not found", available=available)
    # A succeeded job's result never changes: drawn once (api.plots.cache), and the browser may keep it.
    return Response(plot_cache.svg(session, job, ref, document), media_type="image/svg+xml",
                    headers={"Cache-Control": "private, max-age=3600"})


plots_router = router
