"""Blocks of an axis sized by a byte budget, for intermediates that would otherwise grow with the grid.

The solver's kernels are vectorised over (section, speed, heading, frequency); a few of their
temporaries are many times the size of the outputs (the diffraction sums at the 2D grid
frequencies, Boese's waterline integrands). Those kernels loop over blocks of one axis, each
block still one vectorised numpy call, so that a temporary never exceeds ``budget`` bytes
(issue 13 item 5: worker memory proportional to the output). Every element is computed by the
same operations whatever the blocking, so the numbers do not depend on the budget.
"""
from __future__ import annotations

__all__ = ["BLOCK_BYTES", "blocks"]

#: Default bytes of the temporaries of one block (a few such blocks live at once).
BLOCK_BYTES = 32 * 2**20


def blocks(n: int, item_bytes: float, budget: float = BLOCK_BYTES) -> list[slice]:
    """Slices covering ``range(n)``, each of at most ``budget // item_bytes`` items (at least one).

    Parameters
    ----------
    n : length of the axis.
    item_bytes : bytes of the temporaries per item of the axis.
    budget : bytes allowed per block (``inf``: one block).
    """
    per_block = float(budget) / max(float(item_bytes), 1.0)
    size = n if per_block >= n else max(1, int(per_block))
    return [slice(start, min(start + size, n)) for start in range(0, n, size)]
