"""Errors the solver raises for bad user input.

Every error names the offending field of the case document by an RFC 6901 JSON pointer
(``/hull/stations/7/offsets/3``) so that the API can point a client at it, and says what is
wrong in naval-architecture words. Array indices in pointers and messages are the 0-based
indices of the JSON arrays.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np


class SolverError(ValueError):
    """Invalid input to the solver.

    Parameters
    ----------
    pointer : str
        RFC 6901 JSON pointer into the case document ("" = the whole document).
    message : str
        Human-readable explanation; ``str(error)`` is this message.
    """

    def __init__(self, pointer: str, message: str) -> None:
        super().__init__(message)
        self.pointer = pointer
        self.message = message

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return f"{type(self).__name__}(pointer={self.pointer!r}, message={self.message!r})"


class HullError(SolverError):
    """Invalid hull geometry or loading (offsets, draft, trim)."""


class NonFiniteError(SolverError):
    """A solver stage produced NaN or infinity from input the validation accepted.

    Raised by the stage that computed the numbers (:func:`first_non_finite` finds them), with
    the stage and the station in the message and the station's pointer, so that a client
    learns where, instead of a result that cannot be stored or an internal error.
    """


def first_non_finite(values: Mapping[str, object]) -> tuple[str, tuple[int, ...]] | None:
    """Name and index of the first NaN or infinite element among named arrays, None if all finite.

    ``values`` maps a quantity name to an array (complex allowed; None entries are skipped);
    the index is that of the element in its own array (e.g. ``(section, omega)``).
    """
    for name, value in values.items():
        if value is None:
            continue
        a = np.asarray(value)
        if a.dtype.kind not in "fc":
            continue
        bad = ~np.isfinite(a)
        if bad.any():
            return name, tuple(int(i) for i in np.unravel_index(int(np.flatnonzero(bad)[0]), a.shape))
    return None


def escape_pointer_token(token: str | int) -> str:
    """Escape one JSON-pointer reference token (RFC 6901 section 3: ``~`` -> ``~0``, ``/`` -> ``~1``)."""
    return str(token).replace("~", "~0").replace("/", "~1")


def join_pointer(base: str, *tokens: str | int) -> str:
    """Append reference tokens to a JSON pointer: ``join_pointer("/hull", "stations", 3)``."""
    return base + "".join("/" + escape_pointer_token(t) for t in tokens)


def require_finite(stage: str, values: Mapping[str, object], pointer: str = "/hull") -> None:
    """Raise :class:`NonFiniteError` at ``pointer`` if an array of ``values`` holds NaN or infinity.

    For stages whose numbers come from the whole hull (the strip theory's motions, the roll
    damping of its midship section); stages that know the station name it themselves
    (:func:`solver.sections.compute_sections`, the draft tables).
    """
    bad = first_non_finite(values)
    if bad is not None:
        name, index = bad
        raise NonFiniteError(pointer, f"{stage} gave a non-finite {name} (NaN or infinity, at index "
                             f"{list(index)}) for this hull: its stations lie outside what the method can "
                             "represent (e.g. a pinched or nearly flat section); check the offsets")
