"""The named axes of every array in a v1 result document: ONE registry for storage, CSV and netCDF.

A result is a set of arrays over named dimensions (DESIGN.md section 1). The document names the
coordinates (``raos.speed``, ``raos.heading_deg``, ``raos.omega``, ``flare_study.flare_deg``,
``time_domain.t``, ...) and nests the arrays beside them; :data:`SECTION_AXES` declares, per
top-level section, which axes each quantity has (axes are never guessed from array lengths: two
axes of the same length swapped coordinates before). :func:`walk` visits every numeric leaf with
its declared axes resolved to coordinate arrays, looked up in the nearest enclosing object that
holds them, then in ``raos``. Arrays may be nested lists or numpy arrays (the worker hands numpy
arrays to the store; a stored result is read back as numpy arrays).
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fnmatch import fnmatchcase
from typing import Any

import numpy as np

#: Per section, (pattern of the quantity path, axis names in array order); the first matching
#: pattern wins. In patterns an item of a list of objects (a sea state) is ``[]``.
SECTION_AXES: dict[str, tuple[tuple[str, tuple[str, ...]], ...]] = {
    "raos": (("wavelength_ratio", ("omega",)), ("*", ("speed", "heading_deg", "omega"))),
    "added_resistance": (("methods.*", ("speed", "heading_deg", "omega")),
                         ("spread.*", ("speed", "heading_deg", "omega"))),
    "sections": (("*", ("x", "speed", "heading_deg", "omega")),),
    "sea_states": (("[].operability.operable", ("speed", "heading_deg")),
                   ("[].operability.*", ()), ("[].spectrum.*", ()), ("[].*", ("speed",))),
    "flare_study": (("original.*", ("amplitudes", "omegas")), ("*", ("flare_deg", "amplitudes", "omegas"))),
    "time_domain": (("harmonics.*", ()), ("elevation_at_*", ("x",)), ("*", ("t",))),
    "lookup_table": (("r_aw_per_hs2.*", ("speed", "heading_deg", "tp")), ("defined.*", ("speed", "heading_deg", "tp")),
                     ("r_aw_per_hs2_spread.*", ("speed", "heading_deg", "tp")), ("*", ())),
}
#: Names of arrays that are coordinates in the sections above (not quantities themselves).
AXES = ("speed", "heading_deg", "omega", "flare_deg", "amplitudes", "omegas", "t", "x", "tp")
#: Top-level members that are not arrays over axes (text and bookkeeping).
NOT_DATA = frozenset({"provenance", "warnings"})


@dataclass(frozen=True)
class Leaf:
    """One numeric leaf of a document.

    ``path`` : the keys (and list indices) from the root, e.g. ``("raos", "heave", "amplitude")``;
    ``quantity`` : the dotted name below the section with list items named by their ``name``
    (the CSV's ``quantity`` column: ``hs5-tp10.motions.heave.m0``);
    ``value`` : a finite-or-not number (scalar) or an array (list or numpy);
    ``axes`` : the declared axes as (name, coordinates) in array order, or None when the array
    has none declared or its shape does not fit them (then it is indexed 0, 1, ...).
    """

    path: tuple[str | int, ...]
    quantity: str
    value: Any
    axes: tuple[tuple[str, np.ndarray], ...] | None

    @property
    def section(self) -> str:
        return str(self.path[0])


def numeric_1d(value: Any) -> np.ndarray | None:
    """``value`` as a float vector if it is a non-empty list (or 1-D numpy array) of numbers."""
    if isinstance(value, np.ndarray):
        return value.astype(float) if value.ndim == 1 and value.size and value.dtype.kind in "iuf" else None
    if not isinstance(value, list) or not value:
        return None
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return None
    return np.asarray(value, dtype=float)


def as_array(value: Any) -> np.ndarray | None:
    """A rectangular numeric array (booleans as 0/1, ``None`` as NaN); None for ragged lists,
    strings, objects and empty arrays."""
    if isinstance(value, np.ndarray):
        arr = value.astype(float) if value.dtype.kind in "biuf" else None
    else:
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return None
    return arr if arr is not None and arr.ndim >= 1 and arr.size else None


def declared_axes(section: str, pattern_path: str) -> tuple[str, ...]:
    """The axis names :data:`SECTION_AXES` declares for a quantity (``()`` if none)."""
    for pattern, axes in SECTION_AXES.get(section, ()):
        if fnmatchcase(pattern_path, pattern):
            return axes
    return ()


def _resolve(names: tuple[str, ...], shape: tuple[int, ...],
             scopes: list[dict[str, Any]]) -> tuple[tuple[str, np.ndarray], ...] | None:
    """The declared axes as arrays from the innermost scope holding each; None if they do not fit."""
    if not names or len(names) != len(shape):
        return None
    axes = []
    for name, n in zip(names, shape):
        arr = next((a for scope in reversed(scopes) if (a := numeric_1d(scope.get(name))) is not None), None)
        if arr is None or len(arr) != n:
            return None
        axes.append((name, arr))
    return tuple(axes)


def _shape(value: Any) -> tuple[int, ...] | None:
    if isinstance(value, np.ndarray):
        return value.shape
    arr = as_array(value)
    return None if arr is None else arr.shape


def _walk(section: str, path: tuple[str | int, ...], names: list[str], pattern: list[str], value: Any,
          scopes: list[dict[str, Any]]) -> Iterator[Leaf]:
    if isinstance(value, dict):
        inner = scopes + [value]
        for key, item in value.items():
            if key in AXES and numeric_1d(item) is not None and section in SECTION_AXES:
                continue  # a coordinate of its siblings, not a quantity
            yield from _walk(section, path + (key,), names + [str(key)], pattern + [str(key)], item, inner)
        return
    if isinstance(value, (bool, np.bool_)) or value is None or isinstance(value, str):
        return
    if isinstance(value, (int, float, np.integer, np.floating)):
        yield Leaf(path, ".".join(names), value, None)
        return
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        for i, item in enumerate(value):
            yield from _walk(section, path + (i,), names + [str(item.get("name", i))], pattern + ["[]"],
                             item, scopes)
        return
    shape = _shape(value)
    if shape is None:
        return
    axes = _resolve(declared_axes(section, ".".join(pattern)), shape, scopes)
    yield Leaf(path, ".".join(names), value, axes)


def walk(document: dict[str, Any]) -> Iterator[Leaf]:
    """Every numeric leaf of ``document`` (sections in document order; provenance and warnings
    are not data), with its axes."""
    raos = document.get("raos")
    base = [raos] if isinstance(raos, dict) else []  # the [s][h][w] axes the other sections share
    for section, value in document.items():
        if section in NOT_DATA:
            continue
        yield from _walk(section, (section,), [], [], value, list(base))
