"""Hydrostatics of a hull at its draft and trim, and the linear restoring coefficients.

Sectional properties are exact integrals over each station's piecewise-linear contour clipped
at the local waterline (:meth:`solver.hull.Hull.section_integrals`); they are integrated along
x with Simpson's rule on the (possibly uneven) station spacing (:mod:`solver.simpson`, the rule of
``scipy.integrate.simpson`` without its 0.6 s import),
which is exact for sectional curves that are cubic in x and accurate to O(h^4) otherwise.

Formulas: PNA Vol. I (Lewis ed., 1988), ch. II "Intact stability" sections 2-3
(BM = I / V, GM = KB + BM - KG) and Faltinsen (1990) "Sea loads on ships and offshore
structures", section 2.4 eq. (2.104)-(2.106) for the restoring coefficients, with heave
positive up and pitch positive bow down (DESIGN.md):

    C33 = rho g Awp
    C35 = C53 = -rho g int B (x - x_r) dx        = -rho g Awp (LCF - x_r)
    C55 = rho g [int B (x - x_r)^2 dx + V (KB - KG)] = rho g [I_L + Awp (LCF - x_r)^2 + V (KB - KG)]
    C44 = rho g V GM_T

The reference point x_r is the LCG when ``lcg`` is given, otherwise the LCF (then C35 = 0 and
C55 = rho g V GM_L). With trim, heights are measured in body axes (above the baseline) and the
waterplane is projected on the baseline plane: adequate for the small trims of seakeeping.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .errors import HullError
from .hull import Hull
from .simpson import simpson

__all__ = ["Hydrostatics", "hydrostatics", "integrate_along_x", "wetted_surface"]


def integrate_along_x(f: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Integral over x of sampled values (Simpson on uneven spacing; trapezoid for 2 points).

    ``f`` has x along its last axis.
    """
    if len(x) < 3:
        return np.trapezoid(f, x, axis=-1)
    return simpson(f, x=x, axis=-1)


@dataclass
class Hydrostatics:
    """Hydrostatic particulars (SI; x from the AP, z above base).

    Coefficients use Lpp, the maximum waterline breadth ``bwl`` and the mean draft; ``cm`` uses
    the section at Lpp/2. Restoring coefficients are about (x = ``x_ref``, z = ``kg``).
    """

    volume: float  # m^3
    displacement: float  # kg
    lcb: float  # m from AP
    kb: float  # m above base
    bm_t: float  # m
    bm_l: float  # m
    gm_t: float  # m
    gm_l: float  # m
    kg: float  # m, the VCG used
    awp: float  # m^2
    lcf: float  # m from AP
    lwl: float  # m, length of the waterline
    bwl: float  # m, max waterline breadth
    draft: float  # m, mean draft
    trim: float  # m, aft - fore
    cb: float
    cp: float
    cw: float
    cm: float
    wetted_surface: float  # m^2
    c33: float  # N/m
    c35: float  # N (= C53, N m/m)
    c55: float  # N m/rad
    c44: float  # N m/rad
    i_t: float  # m^4, transverse waterplane moment about the centreline
    i_l: float  # m^4, longitudinal waterplane moment about the LCF
    x_ref: float  # m from AP, point about which c35/c55 are given
    lpp: float  # m
    rho: float  # kg/m^3
    g: float  # m/s^2
    mid_area: float  # m^2, immersed area at Lpp/2
    warnings: list[str] = field(default_factory=list)  # hydrostatic remarks (not the hull's)

    def to_dict(self) -> dict:
        """Wire form (DESIGN.md result ``hydrostatics``): the field names as keys, plain floats.

        ``warnings`` is left out: it belongs to the result document's own ``warnings``."""
        return {k: float(v) for k, v in asdict(self).items() if k != "warnings"}


def _girth_points(hull: Hull, zw: np.ndarray, n_girth: int) -> np.ndarray:
    """Wetted contour points of all stations at common girth parameters, (n_st, n_par, 3).

    When every station has the same number of offsets (generated and resampled hulls), the
    parameter is the offset index (+ fraction along a segment), so offset j of one station
    meets offset j of the next and bilge corners or chines stay on one line; a station wetted
    to a lower index stops at its waterline point. Otherwise the parameter is the normalised
    wetted girth, sampled at ``n_girth`` steps plus every station's vertices.
    """
    n_st = hull.n_stations
    same_count = len({len(s.z) for s in hull.stations}) == 1
    if same_count:
        n = len(hull.stations[0].z)
        tau_c = np.empty(n_st)
        for i, s in enumerate(hull.stations):
            k = int(np.searchsorted(s.z, zw[i], side="left"))
            if k == 0:
                tau_c[i] = -1.0
            elif k == n:
                tau_c[i] = n - 1.0
            else:
                tau_c[i] = k - 1 + (zw[i] - s.z[k - 1]) / (s.z[k] - s.z[k - 1])
        top = max(tau_c.max(), 0.0)
        tau = np.unique(np.concatenate([np.arange(np.floor(top) + 1), np.linspace(0.0, top, n_girth), tau_c[tau_c > 0]]))
        pts = np.empty((n_st, len(tau), 3))
        ys, zs = hull._padded
        idx = np.arange(n)
        for i in range(n_st):
            pts[i, :, 0] = hull.x[i]
            if tau_c[i] < 0:
                pts[i, :, 1], pts[i, :, 2] = 0.0, zw[i]
                continue
            tt = np.minimum(tau, tau_c[i])
            pts[i, :, 1] = np.interp(tt, idx, ys[i])
            pts[i, :, 2] = np.interp(tt, idx, zs[i])
        return pts
    contours = hull.wetted_contours(zw, relative=False)
    girths = []
    for y, z in contours:
        girths.append(np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z))))) if len(y) > 1 else np.zeros(1))
    t = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_girth)] + [g / g[-1] for g in girths if g[-1] > 0]))
    pts = np.empty((n_st, len(t), 3))
    for i, ((y, z), g) in enumerate(zip(contours, girths)):
        pts[i, :, 0] = hull.x[i]
        if g[-1] <= 0:  # dry (or a single wetted point): collapse onto the waterline
            pts[i, :, 1] = y[0] if len(y) else 0.0
            pts[i, :, 2] = z[0] if len(z) else zw[i]
            continue
        pts[i, :, 1] = np.interp(t * g[-1], g, y)
        pts[i, :, 2] = np.interp(t * g[-1], g, z)
    return pts


def wetted_surface(hull: Hull, waterline: float | np.ndarray | None = None, n_girth: int = 24) -> float:
    """Wetted surface area of both sides (m^2).

    The wetted contours of neighbouring stations are sampled at common girth parameters
    (see ``_girth_points``) and joined by quadrilaterals (area = half the cross product of the
    diagonals), so the longitudinal slope of the hull counts; the immersed areas of the first
    and last station are added as end faces (transom, barge ends). A dry station is a point
    on its waterline, so the surface closes between it and its wetted neighbour.
    """
    zw = hull._waterlines(waterline)
    pts = _girth_points(hull, zw, n_girth)
    d1 = pts[1:, 1:] - pts[:-1, :-1]
    d2 = pts[:-1, 1:] - pts[1:, :-1]
    quads = 0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1).sum()
    area = hull.section_area(zw)
    return float(2.0 * quads + area[0] + area[-1])


def hydrostatics(
    hull: Hull,
    *,
    vcg: float,
    rho: float = 1025.0,
    g: float = 9.80665,
    lcg: float | None = None,
) -> Hydrostatics:
    """Hydrostatics of ``hull`` at its draft and trim.

    Parameters
    ----------
    hull : Hull
        Geometry and loading (draft, trim).
    vcg : float
        Height of the centre of gravity above base, KG (m).
    rho : float
        Water density (kg/m^3).
    g : float
        Gravity (m/s^2).
    lcg : float, optional
        Longitudinal centre of gravity from the AP (m): the reference point of C35 and C55.
        Default: the LCF (C35 = 0, C55 = rho g V GM_L).

    Returns
    -------
    Hydrostatics
    """
    x = hull.x
    sec = hull.section_integrals()
    a, b, mz = sec["area"], sec["breadth"], sec["moment_z"]
    # Stack the curves so that one Simpson pass integrates all of them.
    curves = np.stack([a, x * a, mz, b, x * b, x * x * b, b**3 / 12.0])
    vol, mx_a, mz_a, awp, mx_b, mxx_b, i_t = integrate_along_x(curves, x)
    warnings: list[str] = []
    if vol <= 0 or awp <= 0:
        raise HullError("/hull", f"hull {hull.name!r} has no immersed volume (or no waterplane) at draft "
                        f"{hull.draft} m: check the offsets below the waterline and the draft")
    lcb = mx_a / vol
    kb = mz_a / vol
    lcf = mx_b / awp
    i_l = mxx_b - awp * lcf**2  # parallel-axis theorem: about the LCF
    bm_t = i_t / vol
    bm_l = i_l / vol
    gm_t = kb + bm_t - vcg
    gm_l = kb + bm_l - vcg
    x_ref = lcf if lcg is None else float(lcg)

    bwl = float(b.max())
    wet = np.flatnonzero(b > 0)
    # The waterline ends at the first/last station where the breadth has closed to zero
    # (or at the end station itself when it is still wide, e.g. an immersed transom).
    x_aft = x[wet[0] - 1] if wet[0] > 0 else x[0]
    x_fwd = x[wet[-1] + 1] if wet[-1] < len(x) - 1 else x[-1]
    lwl = float(x_fwd - x_aft)

    x_mid = 0.5 * hull.lpp
    mid_area = float(np.interp(x_mid, x, a))
    mid_breadth = float(np.interp(x_mid, x, b))
    t_mean = hull.draft
    cb = vol / (hull.lpp * bwl * t_mean)
    cm = mid_area / (mid_breadth * t_mean) if mid_breadth > 0 else float("nan")
    cp = vol / (mid_area * hull.lpp) if mid_area > 0 else float("nan")
    cw = awp / (hull.lpp * bwl)

    rg = rho * g
    c33 = rg * awp
    c35 = -rg * awp * (lcf - x_ref)
    c55 = rg * (i_l + awp * (lcf - x_ref) ** 2 + vol * (kb - vcg))
    c44 = rg * vol * gm_t
    if gm_t <= 0:
        warnings.append(f"the hull is unstable in roll: GM_T = {gm_t:.4g} m (KG = {vcg:.4g} m)")
    return Hydrostatics(
        volume=float(vol), displacement=float(rho * vol), lcb=float(lcb), kb=float(kb),
        bm_t=float(bm_t), bm_l=float(bm_l), gm_t=float(gm_t), gm_l=float(gm_l), kg=float(vcg),
        awp=float(awp), lcf=float(lcf), lwl=lwl, bwl=bwl, draft=hull.draft, trim=hull.trim,
        cb=float(cb), cp=float(cp), cw=float(cw), cm=float(cm),
        wetted_surface=wetted_surface(hull),
        c33=float(c33), c35=float(c35), c55=float(c55), c44=float(c44),
        i_t=float(i_t), i_l=float(i_l), x_ref=float(x_ref), lpp=hull.lpp, rho=float(rho), g=float(g),
        mid_area=mid_area, warnings=warnings,
    )
