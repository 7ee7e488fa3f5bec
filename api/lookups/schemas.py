"""Wire models of the lookup-table routes (docs and answers; the query body is parsed by
:mod:`api.lookups.query` with numpy, one array at a time, for 100 000-point batches)."""
from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, Field

#: Most points in one query.
MAX_QUERY_POINTS = 100_000


class LookupTableOut(BaseModel):
    """A table: grid, units, conventions, method and provenance."""

    id: str
    job_id: str
    version: int = Field(description="1 for the owner's first table of this hull, then 2, 3, ...")
    hull_id: str | None
    hull_name: str
    hull_hash: str = Field(description="sha256 of the hull and mass the table was built for")
    spec_hash: str
    solver_version: str
    method: str = Field(description="the added-resistance method queries answer by default (the table's; the "
                        "recommended one unless the job chose another)")
    created_at: datetime
    table: dict[str, Any] = Field(description="grid (speed m/s, heading_deg, tp s), methods, recommended, spread "
                                  "(the methods the spread is over: those defined at each node), sea (spectrum, "
                                  "gamma, spreading), units, conventions, calm_water")
    links: dict[str, str]


class LookupTablePage(BaseModel):
    items: list[LookupTableOut]
    next_cursor: str | None


class QueryIn(BaseModel):
    """Equal-length arrays, one item per point (documentation of the body; aliases in brackets)."""

    speed: list[float] | None = Field(None, description="ship speed (m/s); or speed_kn")
    speed_kn: list[float] | None = Field(None, description="ship speed (knots), instead of speed")
    hs: list[float] | None = Field(None, description="significant wave height Hs >= 0 (m) [VHM0, swh]")
    tp: list[float] | None = Field(None, description="peak period (s) [VTPK, pp1d]")
    heading_deg: list[float] | None = Field(None, description="relative wave heading beta (deg): 180 = head "
                                            "seas, 0 = following seas, 90 = waves from starboard")
    course_deg: list[float] | None = Field(None, description="ship's course, clockwise from North (deg), with "
                                           "wave_from_deg instead of heading_deg")
    wave_from_deg: list[float] | None = Field(None, description="direction the waves come FROM, clockwise from "
                                              "North (deg) [VMDR, mwd]")
    power: list[float] | None = Field(None, description="delivered power (W) for the attainable speed; default "
                                      "the calm-water power at each point's speed (tables with calm_water)")
    method: str | None = Field(None, description="a method the table holds; default the table's")
    extrapolate: Literal["error", "clamp"] = Field("error", description="outside the grid: 422 naming the first "
                                                   "point (error) or the nearest grid value (clamp)")


class QueryOut(BaseModel):
    table_id: str
    method: str
    n: int
    r_aw: list[float | None] = Field(description="mean added resistance (N) per point; null where the method "
                                     "is not defined")
    r_aw_min: list[float | None] | None = Field(None, description="smallest mean added resistance (N) per point of "
                                                "the methods defined there (the spread; tables built since issue 15)")
    r_aw_max: list[float | None] | None = Field(None, description="largest mean added resistance (N) per point of "
                                                "the methods defined there")
    delta_power: list[float | None] | None = Field(None, description="added delivered power R_aw U / eta_D (W)")
    attainable_speed: list[float | None] | None = Field(None, description="speed reached in these waves at the "
                                                        "power (m/s)")
