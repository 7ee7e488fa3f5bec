"""Strip theory and added resistance of a large grid, solved in blocks of headings.

The cases of one wave heading are independent of those of another (STF strip theory and every
added-resistance method are evaluated per case; the roll damping is linearised per case), so a
grid of speeds x headings x frequencies can be solved a block of headings (all speeds and
frequencies) at a time and the outputs put back along the heading axis. What this bounds is
the solver's per-case intermediates: sectional coefficients, potentials and exciting forces of
every (section, speed, heading, omega), ~40 times the size of the outputs. Blocks of headings,
not of speeds, because the speed-independent work (incident-wave terms, the diffraction sums at
the 2D grid frequencies: :mod:`solver.exciting`) depends on the heading through sin(beta):
split by headings it is done once in all, split by speeds it was done again in every block
(25-33 s instead of 11 s for the 12 x 73 x 140 container grid). Headings with the same
sin(beta) (beta and 180 - beta) go into the same block, as in one call, where they share it.

A grid of at most :data:`BLOCK_CASES` cases is one block, solved exactly as one call. In
blocks, the numbers differ from one call only through the roll-damping fixed point
(:func:`solver.motions.solve_with_roll_damping`), whose stopping test (1e-6) is over the
cases of a block.
"""
from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np

from solver.blocking import blocks

#: Most wave cases (speeds x headings x frequencies) in one strip-theory call: ~11 MB of
#: per-case intermediates per 1000 cases of the 25-station container ship.
BLOCK_CASES = 12_000

#: "<n> case(s)" (also "<n> following/quartering-sea case(s)") in a warning: counts that add up
#: over blocks.
_COUNT = re.compile(r"(\d+)( (?:[\w/-]+ )?case\(s\))")
#: "headings 0, 2.5, 5 deg" in a warning (stawave2): lists that join over blocks of headings.
_HEADINGS = re.compile(r"(headings )([-\d.e+]+(?:, [-\d.e+]+)*)( deg)")


def heading_blocks(headings_deg: Sequence[float], cases_per_heading: int,
                   block_cases: int | None = None) -> list[np.ndarray]:
    """Indices of the headings of each block, at most ``block_cases`` cases each (default
    :data:`BLOCK_CASES`; at least one heading), increasing within a block; headings with equal
    sin(beta) in the same block."""
    block_cases = BLOCK_CASES if block_cases is None else block_cases
    headings = np.asarray(headings_deg, dtype=float)
    n_h = headings.size
    if n_h * cases_per_heading <= block_cases:
        return [np.arange(n_h)]
    key = np.round(np.sin(np.radians(headings)), 12)
    order = np.lexsort((np.arange(n_h), key))  # by sin(beta), then in the case's order
    return [np.sort(order[part]) for part in blocks(n_h, cases_per_heading, block_cases)]


def encounter_frequencies(omegas: np.ndarray, speeds: np.ndarray, headings_deg: Any, g: float) -> np.ndarray:
    """omega_e = omega - k U cos(beta), k = omega^2 / g (deep water, DESIGN.md section 2), (s, h, w) rad/s."""
    beta = np.radians(np.asarray(headings_deg, dtype=float))
    k = np.asarray(omegas, dtype=float) ** 2 / g
    return omegas[None, None, :] - k[None, None, :] * speeds[:, None, None] * np.cos(beta)[None, :, None]


def _join_headings(lists: list[str]) -> str:
    values = {float(v): v for text in lists for v in text.split(", ")}
    return ", ".join(values[v] for v in sorted(values))


def merge_warnings(lists: Iterable[list[str]]) -> list[str]:
    """The warnings of all blocks as one run says them: the same text once, warnings that
    differ only in their "<n> case(s)" counts said once with the counts added up, and those that
    differ only in a "headings ... deg" list said once with the lists joined."""
    merged: dict[tuple[str, ...], list[list[str]]] = {}
    for warnings in lists:
        for text in warnings:
            parts = _HEADINGS.sub(r"\1{headings}\3", text)
            heads = [m.group(2) for m in _HEADINGS.finditer(text)]
            pieces = _COUNT.split(parts)
            # pieces = [text, n, " case(s)", text, n, " case(s)", ..., text]
            key = tuple(pieces[i] for i in range(len(pieces)) if i % 3 != 1)
            counts = [pieces[i] for i in range(1, len(pieces), 3)]
            merged.setdefault(key, []).append(counts + heads)
    out = []
    for key, seen in merged.items():
        n_counts = (len(key) - 1) // 2
        values = [str(sum(int(s[i]) for s in seen)) for i in range(n_counts)]
        text = key[0]
        for j, count in enumerate(values):
            text += f"{count}{key[1 + 2 * j]}{key[2 + 2 * j]}"
        for i in range(n_counts, len(seen[0])):
            text = text.replace("{headings}", _join_headings([s[i] for s in seen]), 1)
        out.append(text)
    return out


def _along_headings(arrays: list[Any], index: list[np.ndarray], axis: int) -> np.ndarray:
    """The blocks' arrays put back along the heading ``axis`` at their headings' indices."""
    first = np.asarray(arrays[0])
    shape = list(first.shape)
    shape[axis] = sum(len(i) for i in index)
    out = np.empty(shape, first.dtype)
    for a, i in zip(arrays, index):
        out[(slice(None),) * axis + (i,)] = a
    return out


def merge_strips(strips: list[Any], index: list[np.ndarray], keep_sections: bool) -> Any:
    """One ``StripResult`` over all headings from per-block results (headings ``index`` of each).
    Only what the result document and the sea states read is kept (motions, encounter
    frequencies, roll damping; the sectional coefficients when ``keep_sections``); the added
    mass, damping and exciting-force arrays are dropped (None): the added resistance was
    computed per block."""
    if len(strips) == 1:
        return strips[0]
    first = strips[0]

    def cat(name: str, axis: int) -> np.ndarray:
        return _along_headings([getattr(s, name) for s in strips], index, axis)

    return dataclasses.replace(
        first,
        heading_deg=cat("heading_deg", 0), omega_e=cat("omega_e", 1), motions=cat("motions", 2),
        roll_damping_b44=cat("roll_damping_b44", 1), roll_amplitude=cat("roll_amplitude", 1),
        A=None, B=None, F=None, f3_e=None,
        sectional={name: _along_headings([s.sectional[name] for s in strips], index, 2) for name in first.sectional}
        if keep_sections else {},
        warnings=merge_warnings(s.warnings for s in strips),
        lateral_model=merge_warnings([s.lateral_model] for s in strips)[0],
        surge_model=merge_warnings([s.surge_model] for s in strips)[0],
    )


def merge_resistances(results: list[Any], index: list[np.ndarray]) -> Any:
    """One ``AddedResistanceResult`` over all headings from per-block results."""
    if len(results) == 1:
        return results[0]
    first = results[0]

    def cat(name: str) -> dict[str, np.ndarray]:
        return {m: _along_headings([getattr(r, name)[m] for r in results], index, 1) for m in getattr(first, name)}

    return dataclasses.replace(
        first,
        heading_deg=_along_headings([r.heading_deg for r in results], index, 0),
        methods=cat("methods"), sigma_aw=cat("sigma_aw"), valid=cat("valid"),
        parts={m: {p: _along_headings([r.parts[m][p] for r in results], index, 1) for p in first.parts[m]}
               for m in first.parts},
        spread={b: {q: _along_headings([r.spread[b][q] for r in results], index, 1) for q in first.spread[b]}
                for b in first.spread},
        warnings=merge_warnings(r.warnings for r in results),
    )


def drop_intermediates(strip: Any, keep_sections: bool) -> Any:
    """``strip`` without the arrays no later stage reads (kept: see :func:`merge_strips`)."""
    return dataclasses.replace(strip, A=None, B=None, F=None, f3_e=None,
                               sectional=strip.sectional if keep_sections else {})


def solve_in_blocks(
    solve: Callable[[list[float], float | None, Callable[[float, str], None]], Any],
    resist: Callable[[Any], Any],
    speeds: Sequence[float],
    headings_deg: Sequence[float],
    omegas: np.ndarray,
    g: float,
    keep_sections: bool,
    progress: Callable[[float, str], None],
) -> tuple[Any, Any]:
    """Strip theory and added resistance of the whole grid, a block of headings at a time.

    Parameters
    ----------
    solve : ``solve(headings_deg, section_omega_max, progress)`` -> StripResult of all speeds and
        frequencies at those headings (``solver.strip.solve_strip``); ``section_omega_max`` (rad/s)
        is the whole grid's largest |omega_e| (None for one block), so that every block
        interpolates the same 2D solution (one cache entry).
    resist : ``resist(strip)`` -> AddedResistanceResult.
    progress : called with 0..1 of this stage and a message.
    """
    headings = list(headings_deg)
    index = heading_blocks(headings, len(speeds) * omegas.size)
    omega_max = None if len(index) == 1 else float(np.abs(encounter_frequencies(
        omegas, np.asarray(speeds, dtype=float), headings, g)).max())
    strips, resistances = [], []
    for j, part in enumerate(index):
        start, span = j / len(index), 1.0 / len(index)
        strip = solve([headings[i] for i in part], omega_max,
                      lambda f, m, a=start, b=0.8 * span: progress(a + b * float(f), m))
        progress(start + 0.8 * span, "added resistance" if len(index) == 1
                 else f"added resistance, headings block {j + 1} of {len(index)}")
        resistances.append(resist(strip))
        strips.append(strip if len(index) == 1 else drop_intermediates(strip, keep_sections))
        del strip  # the next block's intermediates replace this one's
    return merge_strips(strips, index, keep_sections), merge_resistances(resistances, index)
