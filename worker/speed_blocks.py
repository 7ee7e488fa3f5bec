"""Strip theory and added resistance of a large grid, solved in blocks of speeds.

The cases of one forward speed are independent of those of another (STF strip theory and every
added-resistance method are evaluated per speed; the roll damping is linearised per case), so a
grid of speeds x headings x frequencies can be solved a block of speeds at a time and the
outputs concatenated along the speed axis. What this bounds is the solver's intermediates:
sectional coefficients, potentials and exciting forces of every (section, speed, heading,
omega), several times the size of the outputs. The 12 x 73 x 140 container grid peaked at
3.1 GiB in one call; in blocks of :data:`BLOCK_CASES` it is one block's intermediates plus the
kept outputs (motions, encounter frequencies, the added-resistance arrays).

A grid of at most :data:`BLOCK_CASES` cases is one block, solved exactly as one call.
"""
from __future__ import annotations

import dataclasses
import re
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

Progress = Callable[[float, str], None]

#: Most wave cases (speeds x headings x frequencies) in one strip-theory call.
BLOCK_CASES = 40_000

#: "<n> case(s)" (also "<n> following/quartering-sea case(s)") in a warning: counts that add up
#: over blocks of speeds.
_COUNT = re.compile(r"(\d+)( (?:[\w/-]+ )?case\(s\))")


def speed_blocks(n_speeds: int, cases_per_speed: int, block_cases: int = BLOCK_CASES) -> list[slice]:
    """Slices of the speed axis with at most ``block_cases`` cases each (at least one speed)."""
    size = max(1, block_cases // max(1, cases_per_speed))
    return [slice(start, min(start + size, n_speeds)) for start in range(0, n_speeds, size)]


def encounter_frequencies(omegas: np.ndarray, speeds: np.ndarray, headings_deg: Any, g: float) -> np.ndarray:
    """omega_e = omega - k U cos(beta), k = omega^2 / g (deep water, DESIGN.md section 2), (s, h, w) rad/s."""
    beta = np.radians(np.asarray(headings_deg, dtype=float))
    k = np.asarray(omegas, dtype=float) ** 2 / g
    return omegas[None, None, :] - k[None, None, :] * speeds[:, None, None] * np.cos(beta)[None, :, None]


def merge_warnings(lists: Iterable[list[str]]) -> list[str]:
    """The warnings of all blocks as one run says them: the same text once, and warnings that
    differ only in their "<n> case(s)" counts said once with the counts added up."""
    merged: dict[tuple[str, ...], list[int]] = {}
    for warnings in lists:
        for text in warnings:
            parts = _COUNT.split(text)
            # parts = [text, n, " case(s)", text, n, " case(s)", ..., text]
            key = tuple(parts[i] for i in range(len(parts)) if i % 3 != 1)
            counts = [int(parts[i]) for i in range(1, len(parts), 3)]
            if key in merged:
                merged[key] = [a + b for a, b in zip(merged[key], counts)]
            else:
                merged[key] = counts
    out = []
    for key, counts in merged.items():
        text = key[0]
        for j, count in enumerate(counts):
            text += f"{count}{key[1 + 2 * j]}{key[2 + 2 * j]}"
        out.append(text)
    return out


def _along_speed(arrays: list[Any], axis: int) -> Any:
    return np.concatenate([np.asarray(a) for a in arrays], axis=axis)


def merge_strips(strips: list[Any], keep_sections: bool) -> Any:
    """One ``StripResult`` over all speeds from per-block results. Only what the result document
    and the sea states read is kept (motions, encounter frequencies, roll damping; the sectional
    coefficients when ``keep_sections``); the added mass, damping and exciting-force arrays are
    dropped (None): the added resistance was computed per block."""
    if len(strips) == 1:
        return strips[0]
    first = strips[0]
    return dataclasses.replace(
        first,
        speed=_along_speed([s.speed for s in strips], 0),
        omega_e=_along_speed([s.omega_e for s in strips], 0),
        motions=_along_speed([s.motions for s in strips], 1),
        roll_damping_b44=_along_speed([s.roll_damping_b44 for s in strips], 0),
        roll_amplitude=_along_speed([s.roll_amplitude for s in strips], 0),
        A=None, B=None, F=None, f3_e=None,
        sectional={name: _along_speed([s.sectional[name] for s in strips], 1) for name in first.sectional}
        if keep_sections else {},
        warnings=merge_warnings(s.warnings for s in strips),
    )


def merge_resistances(results: list[Any]) -> Any:
    """One ``AddedResistanceResult`` over all speeds from per-block results."""
    if len(results) == 1:
        return results[0]
    first = results[0]

    def cat(name: str) -> dict[str, np.ndarray]:
        return {m: _along_speed([getattr(r, name)[m] for r in results], 0) for m in getattr(first, name)}

    return dataclasses.replace(
        first,
        speed=_along_speed([r.speed for r in results], 0),
        methods=cat("methods"), sigma_aw=cat("sigma_aw"), valid=cat("valid"),
        parts={m: {p: _along_speed([r.parts[m][p] for r in results], 0) for p in first.parts[m]}
               for m in first.parts},
        warnings=merge_warnings(r.warnings for r in results),
    )


def drop_intermediates(strip: Any, keep_sections: bool) -> Any:
    """``strip`` without the arrays no later stage reads (kept: see :func:`merge_strips`)."""
    return dataclasses.replace(strip, A=None, B=None, F=None, f3_e=None,
                               sectional=strip.sectional if keep_sections else {})
