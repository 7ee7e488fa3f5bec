"""Spread of the added-resistance methods per point (issue 15): where the methods disagree.

Beside the recommended value every result carries the smallest and largest value of the methods
valid at each point (regular waves: ``added_resistance.spread``; sea states:
``mean_added_resistance_spread``), so that a routing user sees the model uncertainty.
"""
from __future__ import annotations

import numpy as np

__all__ = ["SPREAD_EXCLUDED", "method_spread"]

#: methods left out of the spread: a short-wave asymptote (reflection only), not an estimate over
#: the whole wave-length range, would set the minimum to ~0 wherever the motions matter
SPREAD_EXCLUDED = frozenset({"faltinsen_short_wave"})


def method_spread(raw: dict[str, np.ndarray], valid: dict[str, np.ndarray], recommended: str,
                  scale: float) -> dict[str, dict[str, np.ndarray]]:
    """Min and max over the valid methods per point (issue 15: where the methods disagree).

    Every computed method except :data:`SPREAD_EXCLUDED` counts where its ``valid`` mask is True;
    a point where none is valid gets the recommended value for both. Returns
    {"min", "max"} -> {"raw_per_zeta2" (N/m^2), "sigma_aw" (-)}.
    """
    names = [m for m in raw if m not in SPREAD_EXCLUDED] or [recommended]
    values = np.stack([raw[m] for m in names])
    ok = np.stack([np.broadcast_to(valid[m], raw[m].shape) for m in names])
    any_ok = ok.any(axis=0)
    lo = np.where(any_ok, np.where(ok, values, np.inf).min(axis=0), raw[recommended])
    hi = np.where(any_ok, np.where(ok, values, -np.inf).max(axis=0), raw[recommended])
    return {"min": {"raw_per_zeta2": lo, "sigma_aw": lo / scale}, "max": {"raw_per_zeta2": hi, "sigma_aw": hi / scale}}
