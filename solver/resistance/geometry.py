"""Hull particulars and waterline geometry used by the added-resistance methods.

The empirical formulas (SNNM, STAwave-2) need a few particulars (Lpp, B, T, C_B, entrance
and run lengths); the short-wave asymptote needs the calm waterline as a closed polyline.
Both are derived here once from a :class:`solver.hull.Hull`, so every method sees the same
numbers.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import i1e, k1e

from ..hull import pchip  # scipy's PchipInterpolator slopes without scipy.interpolate's 0.5 s import

__all__ = ["ShipParticulars", "Waterline", "particulars", "waterline", "waterline_from_offsets", "draft_coefficient", "sigma_scale"]


@dataclass(frozen=True)
class ShipParticulars:
    """Main particulars (SI) in the form the semi-empirical formulas use.

    Attributes
    ----------
    lpp, beam, draft : float
        Length between perpendiculars, maximum waterline breadth, mean draft (m).
    draft_fore, draft_aft : float
        Drafts at the FP and AP (m).
    cb : float
        Block coefficient volume / (Lpp B T).
    length_entrance, length_run : float
        Distances (m) from the forward (aft) end of the waterline to the first station where
        the half-breadth reaches 99 % of B/2 (Liu & Papanikolaou 2020, definition of E1, E2).
    """

    lpp: float
    beam: float
    draft: float
    draft_fore: float
    draft_aft: float
    cb: float
    length_entrance: float
    length_run: float


@dataclass(frozen=True)
class Waterline:
    """The calm waterline as a closed polyline (both sides), split into straight segments.

    Attributes
    ----------
    mid : ndarray (n_seg, 2)
        Segment midpoints (x from the AP, y to port) (m).
    tangent : ndarray (n_seg, 2)
        Unit tangents, running anticlockwise seen from above (aft along starboard is not
        used: the order is port side aft -> fwd, then starboard fwd -> aft, then closures).
    normal : ndarray (n_seg, 2)
        Unit outward normals (pointing into the water).
    length : ndarray (n_seg,)
        Segment lengths (m).
    """

    mid: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray
    length: np.ndarray


def _half_breadth_curve(hull) -> tuple[np.ndarray, np.ndarray]:
    """Station x (m) and waterline half-breadths (m), wet stations only."""
    x = np.asarray(hull.x, dtype=float)
    y = 0.5 * np.asarray(hull.section_breadth(), dtype=float)
    return x, y


def waterline(hull, n_points: int = 401) -> Waterline:
    """Closed calm-waterline polyline of ``hull`` (see :func:`waterline_from_offsets`)."""
    x, y = _half_breadth_curve(hull)
    return waterline_from_offsets(x, y, n_points)


def waterline_from_offsets(x: np.ndarray, half_breadth: np.ndarray, n_points: int = 401) -> Waterline:
    """Closed waterline polyline through half-breadths ``half_breadth`` (m) at ``x`` (m, increasing).

    PCHIP keeps the half-breadth monotone where the offsets are, so the entrance angle is
    not polluted by overshoot. A transom (non-zero half-breadth at the aftmost station) or a
    blunt stem is closed by a transverse segment, which is where a transom meets following
    waves (Faltinsen et al. 1980 integrate over the whole non-shadow waterline).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(half_breadth, dtype=float)
    xf = np.union1d(np.linspace(x[0], x[-1], n_points), x)  # keep the offsets' own points (corners)
    yf = np.clip(pchip(x, y, xf), 0.0, None)
    # port side aft -> fwd, stem closure, starboard fwd -> aft, transom closure
    pts = [np.column_stack([xf, yf])]
    if yf[-1] > 0:
        pts.append(np.array([[xf[-1], 0.0]]))
    pts.append(np.column_stack([xf[::-1], -yf[::-1]]))
    if yf[0] > 0:
        pts.append(np.array([[xf[0], 0.0]]))
    poly = np.vstack(pts + [pts[0][:1]])
    d = np.diff(poly, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 1e-12
    d, length = d[keep], length[keep]
    start = poly[:-1][keep]
    tangent = d / length[:, None]
    # the polygon runs clockwise seen from above (port aft->fwd first): outward = tangent rotated +90 deg
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    mid = start + 0.5 * d
    # make sure the normals point outward (away from the centreline) whatever the orientation
    if np.sum(normal[:, 1] * mid[:, 1]) < 0:
        normal = -normal
    return Waterline(mid=mid, tangent=tangent, normal=normal, length=length)


def particulars(hull) -> ShipParticulars:
    """Particulars of ``hull`` at its loading condition (see :class:`ShipParticulars`)."""
    x, y = _half_breadth_curve(hull)
    area = np.asarray(hull.section_area(), dtype=float)
    volume = float(np.trapezoid(area, x))
    beam = 2.0 * float(np.max(y))
    lpp = float(hull.lpp)
    draft = float(hull.draft)
    cb = volume / (lpp * beam * draft)
    xf = np.linspace(x[0], x[-1], 2001)
    yf = pchip(x, y, xf)
    full = np.flatnonzero(yf >= 0.99 * 0.5 * beam)
    wet = np.flatnonzero(yf > 1e-9 * beam)
    x_fwd, x_aft = xf[wet[-1]], xf[wet[0]]
    le = max(float(x_fwd - xf[full[-1]]), 1e-6 * lpp)
    lr = max(float(xf[full[0]] - x_aft), 1e-6 * lpp)
    trim = float(hull.trim)
    return ShipParticulars(
        lpp=lpp, beam=beam, draft=draft, draft_fore=draft - 0.5 * trim, draft_aft=draft + 0.5 * trim,
        cb=cb, length_entrance=le, length_run=lr,
    )


def draft_coefficient(kd: np.ndarray) -> np.ndarray:
    """Fujii & Takahashi (1975) draft coefficient alpha_d = pi^2 I1^2 / (pi^2 I1^2 + K1^2) of k*d.

    The share of the incident wave energy a vertical wall of draft d reflects (-> 1 in short
    waves, -> 0 in long waves). Written with the exponentially scaled Bessel functions so that
    it neither overflows for large k d nor loses precision.

    Parameters
    ----------
    kd : array_like
        Wave number times draft (-), >= 0.
    """
    x = np.maximum(np.asarray(kd, dtype=float), 1e-12)
    ratio = (k1e(x) / (np.pi * i1e(x))) ** 2 * np.exp(-4.0 * x)  # K1^2 / (pi^2 I1^2)
    return 1.0 / (1.0 + ratio)


def sigma_scale(rho: float, g: float, beam: float, lpp: float) -> float:
    """rho g B^2 / L (N/m^2 per m^2 of zeta_a^2): sigma_aw = R_aw / (zeta_a^2 * this)."""
    return rho * g * beam**2 / lpp
