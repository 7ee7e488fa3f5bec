"""Added-resistance lookup tables for weather routing: build over (speed, heading, Tp), interpolate.

A table holds the mean added resistance in irregular seas per unit Hs^2 (N/m^2),

    T(U, beta, Tp) = R_aw(U, beta, Hs, Tp) / Hs^2,

exact in linear theory: the mean second-order force is quadratic in the wave amplitudes, and a
spectrum of a given shape scales with Hs^2 (PNA Vol. III section 5; DESIGN.md section 3). Each
node is the spectral integral of :func:`solver.resistance.irregular.mean_added_resistance` with
the spectrum of Hs = 1 m and the node's Tp, over the spread directions of
:mod:`solver.spreading` about the node's heading; the regular-wave R_aw / zeta_a^2 are interpolated
to those directions by :func:`solver.seastates.interpolate_heading` (0-360 circle, port/starboard
mirror). These are the functions and the frequency refinement the pipeline's sea states use, so a
table node equals the ``mean_added_resistance_per_hs2`` of a direct run of that sea state.

Uncertainty (issue 15, :func:`table_spread`): beside the table of its own method(s) a table carries
per node the smallest and largest table value of the added-resistance methods defined there
(each method's own spectral mean, as a sea state's ``mean_added_resistance_spread``), leaving out
:data:`solver.resistance.spread.SPREAD_EXCLUDED`, so a routing user sees where the methods disagree.

Interpolation (:class:`Table`): linear in speed and in heading, monotone cubic (PCHIP, Fritsch &
Carlson 1980, scipy's ``PchipInterpolator``) or linear in Tp; headings folded into 0-180 deg for
the symmetric hulls of this solver (beta -> 360 - beta is the mirror image). Metocean directions
are turned into the heading beta by :func:`heading_from_course` (DESIGN.md section 2: 180 = head
seas, 90 = waves coming from starboard).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator

from .resistance.irregular import mean_added_resistance
from .resistance.spread import SPREAD_EXCLUDED, method_spread
from .seastates import interpolate_heading
from .spectra import spectrum_from_dict
from .spreading import spreading_from_dict

__all__ = ["KNOT", "DEFAULT_SPEEDS_KN", "DEFAULT_HEADINGS_DEG", "DEFAULT_TP", "default_omegas",
           "table_per_hs2", "table_spread", "spread_methods", "heading_from_course", "Table", "OutsideGrid"]

KNOT = 1852.0 / 3600.0  # m/s per knot
#: Defaults a routing user can take without reading theory: 0-25 kn in 1 kn, 0-180 deg in 15 deg,
#: Tp 3-20 s in 1 s.
DEFAULT_SPEEDS_KN = tuple(float(v) for v in range(0, 26))
DEFAULT_HEADINGS_DEG = tuple(float(v) for v in range(0, 181, 15))
DEFAULT_TP = tuple(float(v) for v in range(3, 21))
#: Frequency refinement of the spectral integral (that of the pipeline's sea states).
REFINEMENT = 8


def default_omegas(tp: np.ndarray, lpp: float, g: float, n: int = 40) -> np.ndarray:
    """Wave frequencies (rad/s) for the regular-wave runs behind a table over peak periods ``tp``.

    From 0.6 omega_p of the longest Tp (JONSWAP holds < 0.1 % of its energy below) to 3 omega_p
    of the shortest (< 1 % above), and no shorter than lambda = 0.01 Lpp (short waves there are
    all reflection, which the combined method's asymptote gives), geometrically spaced: the
    spectra of short periods are as wide in log omega as those of long ones.
    """
    w_lo = 0.6 * 2.0 * np.pi / float(np.max(tp))
    w_hi = min(3.0 * 2.0 * np.pi / float(np.min(tp)), np.sqrt(2.0 * np.pi * g / (0.01 * lpp)))
    return np.geomspace(w_lo, max(w_hi, 1.5 * w_lo), n)


def table_per_hs2(raw_per_zeta2: np.ndarray, valid: np.ndarray | None, headings_deg: np.ndarray,
                  omega: np.ndarray, tp: np.ndarray, *, spectrum: str = "jonswap", gamma: float = 3.3,
                  spreading: Mapping[str, Any] | None = None, g: float = 9.80665,
                  refinement: int = REFINEMENT) -> tuple[np.ndarray, np.ndarray]:
    """Mean added resistance per Hs^2 over (speed, heading, Tp).

    Parameters
    ----------
    raw_per_zeta2 : (n_s, n_h, n_w) regular-wave R_aw / zeta_a^2 (N/m^2) on ``headings_deg`` x ``omega``.
    valid : bool (n_s, n_h, n_w) or None: where the method is defined.
    headings_deg : (n_h,) the table's headings beta (deg, 180 = head seas), also the main headings.
    omega : (n_w,) wave frequencies (rad/s), increasing.
    tp : (n_t,) peak periods (s).
    spectrum : "jonswap" (``gamma``) or "ittc" (Bretschneider);  spreading : wire form (None = long-crested).

    Returns
    -------
    table : (n_s, n_h, n_t) N/m^2 (0 where undefined);  defined : bool (n_s, n_h, n_t).
    """
    raw = np.asarray(raw_per_zeta2, dtype=float)
    headings = np.asarray(headings_deg, dtype=float)
    spread = spreading_from_dict(spreading, "/analysis/options/spreading")
    n_s, n_h, _ = raw.shape
    table = np.zeros((n_s, n_h, len(tp)))
    defined = np.ones((n_s, n_h, len(tp)), dtype=bool)
    for ih, beta in enumerate(headings):  # a few directions each; the Tp loop below is the cheap part
        dirs = beta + spread.offsets_deg
        r_i, _ = interpolate_heading(raw[None], headings, dirs, np.ones(1))
        v_i = None if valid is None else interpolate_heading(
            np.asarray(valid, dtype=float)[None], headings, dirs, np.ones(1))[0][0]
        for it, period in enumerate(tp):
            doc = {"spectrum": spectrum, "hs": 1.0, "tp": float(period)}
            if spectrum == "jonswap":
                doc["gamma"] = gamma
            density = spectrum_from_dict(doc, "/analysis/options", g).density
            mean, ok = mean_added_resistance(r_i[0], omega, density, weights=spread.weights, valid=v_i,
                                             refinement=refinement)
            table[:, ih, it] = np.where(ok, mean, 0.0)
            defined[:, ih, it] = ok
    return table, defined


def spread_methods(methods: Any) -> list[str]:
    """The methods of ``methods`` that count in a table's spread (all but :data:`SPREAD_EXCLUDED`)."""
    return [m for m in methods if m not in SPREAD_EXCLUDED]


def table_spread(raw_per_zeta2: Mapping[str, np.ndarray], valid: Mapping[str, np.ndarray | None], method: str,
                 headings_deg: np.ndarray, omega: np.ndarray, tp: np.ndarray, **sea: Any
                 ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Every method's table (:func:`table_per_hs2`) and the spread of the methods per node.

    Parameters
    ----------
    raw_per_zeta2, valid : method -> (n_s, n_h, n_w) regular-wave R_aw / zeta_a^2 (N/m^2) and its
        defined mask (broadcastable, or None: defined everywhere), as :func:`table_per_hs2` takes them.
    method : the table's method, whose value the spread takes at a node where no counted method is
        defined (as :func:`solver.resistance.spread.method_spread` does per regular wave).
    headings_deg, omega, tp, sea : as :func:`table_per_hs2` (``spectrum``, ``gamma``, ``spreading``, ``g``).

    Returns
    -------
    tables, defined : method -> (n_s, n_h, n_t) N/m^2 (0 where undefined) and bool mask;
    spread : {"min", "max"} -> (n_s, n_h, n_t) N/m^2.
    """
    names = list(raw_per_zeta2)
    raw = [np.asarray(raw_per_zeta2[m], dtype=float) for m in names]
    n_s = raw[0].shape[0]
    ok = [np.broadcast_to(True if valid.get(m) is None else np.asarray(valid[m], dtype=bool), r.shape)
          for m, r in zip(names, raw)]
    # the methods stacked along the speed axis: one pass of the heading and Tp loops for all
    table, defined = table_per_hs2(np.concatenate(raw), np.concatenate(ok), headings_deg, omega, tp, **sea)
    tables = {m: table[i * n_s:(i + 1) * n_s] for i, m in enumerate(names)}
    masks = {m: defined[i * n_s:(i + 1) * n_s] for i, m in enumerate(names)}
    bounds = method_spread(tables, masks, method, 1.0)
    return tables, masks, {b: bounds[b]["raw_per_zeta2"] for b in ("min", "max")}


def heading_from_course(course_deg: np.ndarray, wave_from_deg: np.ndarray) -> np.ndarray:
    """Heading beta (deg, 0-360) of waves coming FROM ``wave_from_deg`` for a ship on ``course_deg``
    (both clockwise from North, the metocean convention of Copernicus ``VMDR`` / ERA5 ``mwd``).

    The waves travel towards wave_from + 180; beta is measured from the bow counter-clockwise seen
    from above (x forward, y to port), compass bearings clockwise: beta = course - wave_from - 180.
    Course 90 with waves from 90 gives 180 (head seas); waves from the starboard beam give 90.
    """
    return np.mod(np.asarray(course_deg, dtype=float) - np.asarray(wave_from_deg, dtype=float) - 180.0, 360.0)


class OutsideGrid(ValueError):
    """A query point outside the table's grid: ``index`` of the first one, ``field`` that is out."""

    def __init__(self, index: int, field: str, value: float, low: float, high: float) -> None:
        super().__init__(f"point {index}: {field} = {value:g} is outside the table's range {low:g} to {high:g}")
        self.index, self.field = index, field


def _cell(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Left index and fraction of ``x`` in the cells of increasing ``grid`` (x within the grid)."""
    if grid.size == 1:
        return np.zeros(x.shape, dtype=int), np.zeros(x.shape)
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


@dataclass
class Table:
    """A decoded table, ready for vectorised queries.

    ``values`` (n_s, n_h, n_t) N/m^2 on ``speed`` (m/s), ``heading_deg`` (0..180 deg), ``tp`` (s),
    all increasing. ``tp_method`` "pchip" (default) or "linear".
    """

    speed: np.ndarray
    heading_deg: np.ndarray
    tp: np.ndarray
    values: np.ndarray
    tp_method: str = "pchip"

    def __post_init__(self) -> None:
        self.speed, self.heading_deg, self.tp = (np.asarray(a, dtype=float) for a in (self.speed, self.heading_deg, self.tp))
        self.values = np.asarray(self.values, dtype=float)
        if self.tp.size >= 2 and self.tp_method == "pchip":
            # local cubic coefficients per Tp cell: c[k, cell, s, h], value = sum c_k dt^(3-k)
            self._coef = PchipInterpolator(self.tp, self.values, axis=2).c
        else:
            self._coef = None

    def _along_tp(self, i_s: np.ndarray, i_h: np.ndarray, i_t: np.ndarray, dt: np.ndarray,
                  f_t: np.ndarray) -> np.ndarray:
        if self._coef is None:
            if self.tp.size == 1:
                return self.values[i_s, i_h, 0]
            return self.values[i_s, i_h, i_t] * (1.0 - f_t) + self.values[i_s, i_h, i_t + 1] * f_t
        c = self._coef[:, i_t, i_s, i_h]
        return ((c[0] * dt + c[1]) * dt + c[2]) * dt + c[3]

    def fold(self, heading_deg: np.ndarray) -> np.ndarray:
        """Headings (any real, deg) folded into 0-180 (mirror symmetry of the hull)."""
        h = np.mod(np.asarray(heading_deg, dtype=float), 360.0)
        return np.where(h > 180.0, 360.0 - h, h)

    def check(self, speed: np.ndarray, heading: np.ndarray, tp: np.ndarray, clamp: bool,
              tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The points within the grid (clamped onto it when ``clamp``), else :class:`OutsideGrid`
        for the first point out (``speed``, ``heading_deg`` folded, ``tp``)."""
        out = []
        for name, grid, x in (("speed", self.speed, speed), ("heading_deg", self.heading_deg, heading),
                              ("tp", self.tp, tp)):
            lo, hi = grid[0], grid[-1]
            if clamp:
                out.append(np.clip(x, lo, hi))
                continue
            bad = (x < lo - tol * max(1.0, abs(lo))) | (x > hi + tol * max(1.0, abs(hi)))
            if bad.any():
                i = int(np.argmax(bad))
                raise OutsideGrid(i, name, float(x[i]), float(lo), float(hi))
            out.append(np.clip(x, lo, hi))
        return out[0], out[1], out[2]

    def __call__(self, speed: np.ndarray, heading_deg: np.ndarray, tp: np.ndarray, *,
                 clamp: bool = False) -> np.ndarray:
        """Table value (N/m^2) at each point; linear in speed and heading, PCHIP/linear in Tp."""
        u, h, t = self.check(np.asarray(speed, dtype=float), self.fold(heading_deg),
                             np.asarray(tp, dtype=float), clamp)
        i_s, f_s = _cell(self.speed, u)
        i_h, f_h = _cell(self.heading_deg, h)
        i_t, f_t = _cell(self.tp, t)
        dt = t - self.tp[i_t]
        j_s = np.minimum(i_s + 1, self.speed.size - 1)
        j_h = np.minimum(i_h + 1, self.heading_deg.size - 1)
        v00 = self._along_tp(i_s, i_h, i_t, dt, f_t)
        v01 = self._along_tp(i_s, j_h, i_t, dt, f_t)
        v10 = self._along_tp(j_s, i_h, i_t, dt, f_t)
        v11 = self._along_tp(j_s, j_h, i_t, dt, f_t)
        return ((v00 * (1.0 - f_h) + v01 * f_h) * (1.0 - f_s)
                + (v10 * (1.0 - f_h) + v11 * f_h) * f_s)

    def at_speeds(self, heading_deg: np.ndarray, tp: np.ndarray) -> np.ndarray:
        """Values (N/m^2) at every grid speed for each point's heading and Tp (clamped onto the
        grid): (n_points, n_speeds). With :meth:`along_speed`, the table along the speed axis of
        many points, e.g. for the attainable speed's root search, at one interpolation's cost."""
        h = np.clip(self.fold(heading_deg), self.heading_deg[0], self.heading_deg[-1])
        t = np.clip(np.asarray(tp, dtype=float), self.tp[0], self.tp[-1])
        i_h, f_h = _cell(self.heading_deg, h)
        i_t, f_t = _cell(self.tp, t)
        dt = t - self.tp[i_t]
        j_h = np.minimum(i_h + 1, self.heading_deg.size - 1)
        out = np.empty((h.size, self.speed.size))
        for i in range(self.speed.size):
            s = np.full(h.shape, i)
            out[:, i] = (self._along_tp(s, i_h, i_t, dt, f_t) * (1.0 - f_h)
                         + self._along_tp(s, j_h, i_t, dt, f_t) * f_h)
        return out

    def along_speed(self, nodes: np.ndarray, speed: np.ndarray) -> np.ndarray:
        """Linear interpolation in speed (clamped) of :meth:`at_speeds`'s ``nodes`` at one speed per point."""
        u = np.clip(np.asarray(speed, dtype=float), self.speed[0], self.speed[-1])
        i, f = _cell(self.speed, u)
        if self.speed.size == 1:
            return nodes[:, 0]
        rows = np.arange(u.size)
        return nodes[rows, i] * (1.0 - f) + nodes[rows, i + 1] * f
