"""Arrays for the plots, read from a v1 result document (and the job's case spec).

Pure numpy: no drawing here, so the catalog and the tests can use it without matplotlib.
The document's nested lists ``[s][h][w]`` become float arrays (``null`` -> NaN); the complex
RAOs are rebuilt from ``amplitude`` and ``phase_deg`` (phase lead, DESIGN.md section 2).
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from solver.points import Point, point_responses, points_from_dicts

__all__ = ["DOFS", "ROTATIONS", "G_DEFAULT", "NOISE_FRACTION", "floats", "silent_headings", "gravity", "lpp", "wavelength_ratio", "wave_number",
           "complex_rao", "motions", "lcg_vcg", "points", "relative_motion", "head_sea_index"]

#: DOF order of the motion vector (1 surge ... 6 yaw, DESIGN.md section 2).
DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
ROTATIONS = frozenset({"roll", "pitch", "yaw"})
G_DEFAULT = 9.80665
#: An RAO below this fraction of its scale (1 m/m for a translation; for a rotation the steepest
#: wave slope of the case, k_max in rad/m) is round-off of a zero: sway, roll and yaw in head or
#: following seas vanish by port-starboard symmetry but come out of the solver as ~1e-17 rad/m.
#: Real responses are many orders above it (roll of the container ship at 150 deg ~1e-2 rad/m).
NOISE_FRACTION = 1e-8


def floats(value: Any) -> np.ndarray:
    """Nested lists of numbers (``None`` allowed) as a float array with NaN for ``None``."""
    return np.array(value, dtype=float)


def gravity(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> float:
    """g (m/s^2): the case's environment, else the hydrostatics', else 9.80665."""
    env = (spec or {}).get("environment") or {}
    g = env.get("g", (document.get("hydrostatics") or {}).get("g"))
    return float(g) if g is not None else G_DEFAULT


def lpp(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> float | None:
    """Length between perpendiculars (m): the case's hull, else the hydrostatics' (None if neither)."""
    value = ((spec or {}).get("hull") or {}).get("lpp", (document.get("hydrostatics") or {}).get("lpp"))
    return None if value is None else float(value)


def wavelength_ratio(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> np.ndarray | None:
    """lambda/L per wave frequency: ``raos.wavelength_ratio``, else deep water
    lambda = 2 pi g / omega^2 (None when L is unknown)."""
    raos = document["raos"]
    if raos.get("wavelength_ratio") is not None:
        return floats(raos["wavelength_ratio"])
    length = lpp(document, spec)
    if length is None:
        return None
    omega = floats(raos["omega"])
    return 2.0 * math.pi * gravity(document, spec) / (omega**2 * length)


def wave_number(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> np.ndarray:
    """k (rad/m) per wave frequency: 2 pi / lambda from ``wavelength_ratio`` (which carries the
    finite-depth dispersion of the solver), else deep water k = omega^2 / g."""
    raos = document["raos"]
    length = lpp(document, spec)
    if raos.get("wavelength_ratio") is not None and length is not None:
        return 2.0 * math.pi / (floats(raos["wavelength_ratio"]) * length)
    return floats(raos["omega"]) ** 2 / gravity(document, spec)


def complex_rao(entry: Mapping[str, Any]) -> np.ndarray:
    """``{"amplitude", "phase_deg"}`` [s][h][w] -> complex amplitude A e^{i phase}."""
    return floats(entry["amplitude"]) * np.exp(1j * np.radians(floats(entry["phase_deg"])))


def motions(raos: Mapping[str, Any]) -> np.ndarray:
    """(6, s, h, w) complex RAOs about the CG; a DOF absent from the document is zero."""
    shape = floats(raos["omega_e"]).shape
    return np.stack([complex_rao(raos[d]) if d in raos else np.zeros(shape, complex) for d in DOFS])


def lcg_vcg(document: Mapping[str, Any], spec: Mapping[str, Any] | None) -> tuple[float, float] | None:
    """Centre of gravity (m from the AP, m above base): the result's ``mass``, else the case's
    (``vcg`` defaults to the draft as in the pipeline); None when the LCG is unknown."""
    for source in (document.get("mass"), (spec or {}).get("mass")):
        if source and source.get("lcg") is not None:
            vcg = source.get("vcg", ((spec or {}).get("hull") or {}).get("draft", 0.0))
            return float(source["lcg"]), float(vcg)
    return None


def points(spec: Mapping[str, Any] | None, g: float = G_DEFAULT) -> list[Point]:
    """The case's points of interest (validated as the solver does; none when absent)."""
    return points_from_dicts((spec or {}).get("points"), g=g)


def relative_motion(document: Mapping[str, Any], spec: Mapping[str, Any] | None, point: Point) -> np.ndarray:
    """Vertical relative motion RAO at ``point``, complex [s][h][w] (m/m).

    ``r = C_sw (s3 - zeta_P)``, s3 from the rigid-body motions about the CG and zeta_P the
    incident wave at the point relative to its crest at the CG (PNA Vol. III section 5.3, eq.
    210; :func:`solver.points.point_responses`). Positive when the point rises out of the water.
    """
    raos = document["raos"]
    cg = lcg_vcg(document, spec)
    if cg is None:
        raise ValueError("the LCG is needed for relative motions")
    g = gravity(document, spec)
    omega_e = floats(raos["omega_e"])
    heading = floats(raos["heading_deg"])[None, :, None]
    responses = point_responses(motions(raos), omega_e, wave_number(document, spec), heading, point,
                                lcg=cg[0], vcg=cg[1], g=g)
    return responses["relative_motion"]


def silent_headings(document: Mapping[str, Any], spec: Mapping[str, Any] | None, dof: str) -> np.ndarray:
    """Per heading, whether the |RAO| of ``dof`` is zero up to round-off at every speed and
    frequency (below :data:`NOISE_FRACTION` of its scale). Such a panel is drawn as zero, and a
    plot with nothing else is not offered (api.plots.catalog)."""
    amplitude = np.abs(floats(document["raos"][dof]["amplitude"]))
    scale = float(np.nanmax(wave_number(document, spec))) if dof in ROTATIONS else 1.0
    with np.errstate(invalid="ignore"):
        peak = np.nanmax(np.where(np.isfinite(amplitude), amplitude, 0.0), axis=(0, 2))
    return peak < NOISE_FRACTION * scale


def head_sea_index(headings_deg: np.ndarray) -> int:
    """Index of the heading the main added-resistance plot shows: 180 deg if present, else the
    heading nearest to head seas among those with waves against the ship (cos beta < 0),
    else the first."""
    h = np.asarray(headings_deg, dtype=float)
    exact = np.flatnonzero(np.isclose(np.mod(h, 360.0), 180.0))
    if exact.size:
        return int(exact[0])
    ahead = np.flatnonzero(np.cos(np.radians(h)) < 0.0)
    if ahead.size:
        return int(ahead[np.argmin(np.cos(np.radians(h[ahead])))])
    return 0
