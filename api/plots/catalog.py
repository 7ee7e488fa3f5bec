"""Which plots a result document supports, and their stable names.

:func:`catalog` lists a :class:`PlotRef` per plot the document (with the job's case spec, for
the points) can draw; :func:`find` resolves a name. No matplotlib here: listing is cheap.
Names are URL path segments: user-given names (points, sea states) are reduced to
``[A-Za-z0-9._-]`` and made unique with a ``-2``, ``-3`` ... suffix.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from api.plots import series
from solver.errors import SolverError

__all__ = ["FAMILIES", "RAO_DOFS", "PlotRef", "catalog", "names", "find", "slug", "heading_label"]

#: The DOFs with an ``rao-<dof>`` plot, in the order they are listed.
RAO_DOFS = ("heave", "pitch", "roll", "sway", "yaw", "surge")

#: Name pattern -> what it draws (the OpenAPI description of the plot routes is built from it).
FAMILIES: dict[str, str] = {
    "rao-<dof>": "RAO amplitude of heave, pitch, roll, sway, yaw or surge (those in `raos`) vs lambda/L, "
                 "one line per speed, one panel per heading (at most 6); translations in m/m, rotations in deg/m; "
                 "a response zero by symmetry (roll, sway, yaw in head or following seas) is drawn as zero, and "
                 "not offered at all when it is zero at every heading",
    "rao-pitch-nondimensional": "pitch amplitude per wave slope, pitch/(k zeta_a), vs lambda/L",
    "added-resistance": "sigma_aw = R_aw/(rho g zeta_a^2 B^2/L) vs lambda/L, one line per method (the "
                        "recommended one bold), one panel per speed, at the head-sea heading (180 deg if computed)",
    "added-resistance-<heading>": "the same at each other computed heading (deg, e.g. `added-resistance-150`)",
    "relative-motion-<point>": "vertical relative motion |s3 - zeta| per unit wave amplitude at a point of the "
                               "case vs lambda/L, one line per speed, one panel per heading (PNA Vol. III Fig. 84)",
    "time-domain": "heave, pitch and F_A(t) histories of a time_domain job",
    "flare-study": "increase of the quasi-mean added resistance (%) vs bow-flare change, per wave amplitude "
                   "and frequency, of a flare_study job",
    "sea-state-<name>": "significant amplitudes of the motions per speed in a sea state of the case",
}


@dataclass(frozen=True)
class PlotRef:
    """One available plot: its ``name``, the ``family`` that draws it and that family's ``key``
    (DOF name, heading index, point, sea-state index or None), and a ``title``."""

    name: str
    family: str
    key: Any
    title: str


def slug(text: str) -> str:
    """A URL-safe name part: runs of other characters than ``[A-Za-z0-9._-]`` become ``-``."""
    return re.sub(r"[^A-Za-z0-9._-]+", "-", str(text)).strip("-") or "unnamed"


def heading_label(heading_deg: float) -> str:
    """``150`` for 150.0 deg, ``157.5`` for 157.5 deg (the name part of a heading)."""
    return f"{float(heading_deg):g}"


def _unique(base: str, taken: set[str]) -> str:
    name, n = base, 2
    while name in taken:
        name, n = f"{base}-{n}", n + 1
    taken.add(name)
    return name


def _has(mapping: Any, *keys: str) -> bool:
    return isinstance(mapping, Mapping) and all(mapping.get(k) is not None for k in keys)


def _frequency_domain(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> list[PlotRef]:
    raos = document.get("raos")
    if not _has(raos, "speed", "heading_deg", "omega", "omega_e"):
        return []
    # a DOF that is zero by symmetry at every computed heading (roll in head seas) has nothing to show
    out = [PlotRef(f"rao-{dof}", "rao", dof, f"{dof} RAO") for dof in RAO_DOFS
           if _has(raos.get(dof), "amplitude") and not series.silent_headings(document, spec, dof).all()]
    if _has(raos.get("pitch"), "amplitude"):
        out.insert(2, PlotRef("rao-pitch-nondimensional", "rao-pitch-nondimensional", None,
                              "pitch RAO per wave slope"))
    methods = (document.get("added_resistance") or {}).get("methods")
    if methods:
        headings = np.asarray(raos["heading_deg"], dtype=float)
        main = series.head_sea_index(headings)
        out.append(PlotRef("added-resistance", "added-resistance", main, "added resistance"))
        taken = {"added-resistance"}
        for i, h in enumerate(headings):
            if i != main:
                name = _unique(f"added-resistance-{heading_label(h)}", taken)
                out.append(PlotRef(name, "added-resistance", i, f"added resistance at {h:g} deg"))
    if _has(raos.get("heave"), "amplitude", "phase_deg") and series.lcg_vcg(document, spec) is not None:
        try:
            points = series.points(spec, series.gravity(document, spec))
        except SolverError:  # a stored spec passed the solver, so this is a foreign document
            points = []
        taken = set()
        for p in points:
            out.append(PlotRef(_unique(f"relative-motion-{slug(p.name)}", taken), "relative-motion", p,
                               f"relative motion at {p.name}"))
    return out


def _sea_states(document: Mapping[str, Any]) -> list[PlotRef]:
    out: list[PlotRef] = []
    taken: set[str] = set()
    for i, state in enumerate(document.get("sea_states") or []):
        motions = state.get("motions") if isinstance(state, Mapping) else None
        if _has(state, "speed") and isinstance(motions, Mapping) and any(d in motions for d in series.DOFS):
            name = _unique(f"sea-state-{slug(state.get('name', i))}", taken)
            out.append(PlotRef(name, "sea-state", i, f"sea state {state.get('name', i)}"))
    return out


def catalog(document: Mapping[str, Any], spec: Mapping[str, Any] | None = None) -> list[PlotRef]:
    """Every plot ``document`` supports, in a stable order (frequency domain, time domain, flare study).

    Parameters
    ----------
    document : the v1 result document of a succeeded job.
    spec : the job's stored case spec (its ``points``, ``hull.lpp``, ``environment.g``), optional.
    """
    out = _frequency_domain(document, spec) + _sea_states(document)
    if _has(document.get("time_domain"), "t", "heave", "pitch", "added_resistance"):
        out.append(PlotRef("time-domain", "time-domain", None, "time-domain histories"))
    if _has(document.get("flare_study"), "flare_deg", "amplitudes", "omegas", "increase_pct"):
        out.append(PlotRef("flare-study", "flare-study", None, "bow-flare study"))
    return out


def names(document: Mapping[str, Any], spec: Mapping[str, Any] | None = None) -> list[str]:
    """The names of :func:`catalog`."""
    return [ref.name for ref in catalog(document, spec)]


def find(name: str, document: Mapping[str, Any], spec: Mapping[str, Any] | None = None) -> PlotRef | None:
    """The plot called ``name``, or None when the document does not support it."""
    return next((ref for ref in catalog(document, spec) if ref.name == name), None)
