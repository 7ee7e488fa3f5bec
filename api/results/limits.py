"""The size limit of a stored result, estimated at submission from the grid and checked on store.

A frequency-domain result is arrays over (speed, heading, omega) (:mod:`worker.pipeline`):
``omega_e``, amplitude and phase of six DOFs, two nondimensional rotations and the viscous roll
damping (16 float64 arrays), and per added-resistance method ``raw_per_zeta2``, ``sigma_aw``
(float64) and ``valid`` (bool): 17 bytes per method and case. ``include_sections`` adds eight
sectional coefficients per section and case. The estimate is what the store keeps
uncompressed; a case whose estimate exceeds ``Settings.max_result_bytes``
(``SEAKEEP_MAX_RESULT_BYTES``) is a 422 at submission, before any work.
"""
from __future__ import annotations

from typing import Any

from api.results.store import stored_size
from api.settings import MIB, Settings

#: float64 arrays over (speed, heading, omega) in ``raos`` (omega_e, 6 x amplitude + phase,
#: pitch and roll over k zeta, roll_damping.b44_viscous).
RAO_ARRAYS = 16
#: float64 arrays over (speed, heading, omega) of ``added_resistance.spread`` (min/max x raw/sigma, issue 15).
SPREAD_ARRAYS = 4
#: Bytes per case of one added-resistance method: raw_per_zeta2 and sigma_aw (float64) + valid (bool).
METHOD_BYTES = 17
#: Sectional coefficients kept with ``include_sections`` (a33_e ... b24_e).
SECTION_ARRAYS = 8
#: The added-resistance methods of a case that does not choose (solver.resistance.METHODS).
DEFAULT_METHODS = 7


class ResultTooLarge(Exception):
    """A result over ``Settings.max_result_bytes``."""


def estimate_result_bytes(n_speeds: int, n_headings: int, n_omegas: int, *, n_methods: int = DEFAULT_METHODS,
                          n_sections: int = 0) -> int:
    """Bytes the arrays of a frequency-domain result take (uncompressed), from its grid.

    ``n_sections`` is the number of stations when ``include_sections`` is asked (else 0).
    """
    cases = n_speeds * n_headings * n_omegas
    return cases * (8 * (RAO_ARRAYS + SPREAD_ARRAYS) + METHOD_BYTES * n_methods + 8 * SECTION_ARRAYS * n_sections)


def result_size_errors(n_speeds: int, n_headings: int, n_omegas: int, options: Any, n_stations: int,
                       settings: Settings) -> list[dict[str, str]]:
    """The problem ``errors`` item (pointer ``/conditions``) of a grid whose result would exceed
    the limit, else ``[]``."""
    options = options if isinstance(options, dict) else {}
    methods = options.get("added_resistance_methods")
    n_methods = len(set(methods)) + ("combined" in methods and "gerritsma_beukelman" not in methods) \
        if isinstance(methods, list) and methods else DEFAULT_METHODS
    sections = n_stations if options.get("include_sections") else 0
    size = estimate_result_bytes(n_speeds, n_headings, n_omegas, n_methods=n_methods, n_sections=sections)
    if size <= settings.max_result_bytes:
        return []
    what = f"{n_speeds} speeds x {n_headings} headings x {n_omegas} frequencies"
    if sections:
        what += f" with include_sections ({n_stations} stations)"
    return [{"pointer": "/conditions", "detail": (
        f"the result of {what} would take about {size / MIB:.0f} MiB, more than the "
        f"{settings.max_result_bytes / MIB:g} MiB a result may have (SEAKEEP_MAX_RESULT_BYTES); "
        "ask for fewer speeds, headings or frequencies" + (", or no include_sections" if sections else ""))}]


def check_result_size(document: dict[str, Any], settings: Settings) -> None:
    """Raise :class:`ResultTooLarge` when ``document`` would take more than the limit to store
    (the submission estimate makes this rare: kinds and members it does not count)."""
    size = stored_size(document)
    if size > settings.max_result_bytes:
        raise ResultTooLarge(f"the result document is {size / MIB:.1f} MiB, more than the "
                             f"{settings.max_result_bytes / MIB:g} MiB a result may have; "
                             "ask for fewer frequencies, headings, speeds or sea states")
