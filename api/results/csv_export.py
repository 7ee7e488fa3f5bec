"""Long-form CSV of a v1 result document, with the axes of each quantity declared per section.

One row per array element: ``section, quantity, <coordinates...>, value``. ``section`` is the
top-level key (``raos``, ``added_resistance``, ``sea_states``, ...), ``quantity`` the dotted path
below it (``heave.amplitude``, ``methods.gerritsma_beukelman.raw_per_zeta2``; items of a list of
objects are named by their ``name`` when they have one). The axes of each quantity come from
:data:`api.results.axes.SECTION_AXES` (DESIGN.md section 2 names them): ``raos`` arrays are
[speed][heading][omega] and ``wavelength_ratio`` is [omega]; ``added_resistance.methods.*`` are
[s][h][w] on the ``raos`` axes; ``sea_states`` per-speed arrays are [s]; ``flare_study`` arrays
are [flare][amplitude][omega] and ``original.*`` [amplitude][omega]; ``time_domain`` histories
[t]; ``sections`` (``include_sections``) [x][s][h][w]. Axes are never guessed from array lengths.
Anything undeclared, or whose shape does not fit its declared axes, gets an ``index`` column.
Scalars (``hydrostatics.volume``) are rows without coordinates. Booleans are 1/0, ``null`` an
empty cell. Text cells that a spreadsheet would run as a formula (a user's name starting with
``= + - @``) are quoted with ``'``.

:func:`iter_csv` yields the text piecewise (one block of rows at a time, the rows of an array
formatted with numpy), so a 100 000-case result streams without one huge Python object.
"""
from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from api.results.axes import AXES, SECTION_AXES, Leaf, as_array, walk

__all__ = ["AXES", "SECTION_AXES", "FORMULA_START", "iter_csv", "to_csv", "result_rows"]

#: First characters that make a spreadsheet read a cell as a formula (OWASP CSV injection).
FORMULA_START = ("=", "+", "-", "@")
#: Rows formatted per yielded block.
BLOCK_ROWS = 20_000

Row = tuple[str, str, dict[str, float], float]


def _coord_names(leaf: Leaf) -> tuple[str, ...]:
    if leaf.axes is not None:
        return tuple(name for name, _ in leaf.axes)
    return () if as_array(leaf.value) is None else ("index",)


def _columns(leaves: list[Leaf]) -> list[str]:
    """Coordinate columns in order of first appearance, sorted by :data:`AXES` (``index`` last)."""
    names: list[str] = []
    for leaf in leaves:
        for name in _coord_names(leaf):
            if name not in names:
                names.append(name)
    names.sort(key=lambda n: AXES.index(n) if n in AXES else len(AXES))
    return names


def _text_cells(section: str, quantity: str) -> str:
    out = io.StringIO()
    csv.writer(out, lineterminator="").writerow([_text(section), _text(quantity)])
    return out.getvalue()


def _fmt_all(values: np.ndarray) -> list[str]:
    return [_fmt(v) for v in values.tolist()]


def _leaf_lines(leaf: Leaf, columns: list[str]) -> Iterator[str]:
    """The CSV lines of one leaf, in blocks of :data:`BLOCK_ROWS`."""
    head = _text_cells(leaf.section, leaf.quantity)
    if not isinstance(leaf.value, (list, np.ndarray)):
        if math.isfinite(float(leaf.value)):
            yield head + "," * len(columns) + "," + _fmt(float(leaf.value)) + "\n"
        return
    arr = as_array(leaf.value)
    assert arr is not None
    flat = arr.reshape(-1)
    if leaf.axes is None:
        axes: list[tuple[str, np.ndarray]] = [("index", np.arange(flat.size, dtype=float))]
    else:
        axes = list(leaf.axes)
    # each coordinate's text once; the rows index them with the array's unravelled indices
    texts = {name: _fmt_all(values) for name, values in axes}
    shape = tuple(len(values) for _, values in axes)
    for start in range(0, flat.size, BLOCK_ROWS):
        stop = min(start + BLOCK_ROWS, flat.size)
        index = np.unravel_index(np.arange(start, stop), shape)
        cols = [[""] * (stop - start) if name not in texts else
                [texts[name][i] for i in index[[n for n, _ in axes].index(name)].tolist()] for name in columns]
        values = _fmt_all(flat[start:stop])
        yield "".join(head + "," + ",".join(cells) + "\n" for cells in zip(*cols, values))


def iter_csv(document: dict[str, Any]) -> Iterator[str]:
    """The long-form CSV of ``document`` (columns: section, quantity, coordinates, value), piecewise.

    ``document`` may hold nested lists or numpy arrays (a stored result read back).
    """
    leaves = list(walk(document))
    columns = _columns(leaves)
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerow(["section", "quantity", *columns, "value"])
    yield out.getvalue()
    for leaf in leaves:
        yield from _leaf_lines(leaf, columns)


def to_csv(document: dict[str, Any]) -> str:
    """The long-form CSV text of a result document (all of :func:`iter_csv`)."""
    return "".join(iter_csv(document))


def result_rows(document: dict[str, Any]) -> Iterator[Row]:
    """Every numeric element of ``document`` with its coordinates (finite scalars only)."""
    for leaf in walk(document):
        if not isinstance(leaf.value, (list, np.ndarray)):
            if math.isfinite(float(leaf.value)):
                yield leaf.section, leaf.quantity, {}, float(leaf.value)
            continue
        arr = as_array(leaf.value)
        assert arr is not None
        axes = leaf.axes or (("index", np.arange(arr.size, dtype=float)),)
        grids = np.meshgrid(*[a for _, a in axes], indexing="ij")
        names = [n for n, _ in axes]
        coords = np.stack([g.reshape(-1) for g in grids], axis=1)
        for point, v in zip(coords.tolist(), arr.reshape(-1).tolist()):
            yield leaf.section, leaf.quantity, dict(zip(names, point)), v


def _text(cell: str) -> str:
    """``cell`` made inert for spreadsheets: a leading = + - @ would start a formula."""
    return "'" + cell if cell.startswith(FORMULA_START) else cell


def _fmt(value: float | None) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))
