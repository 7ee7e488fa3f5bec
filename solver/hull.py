"""Hull model from station offsets: validation, wetted sections, resampling.

Conventions (DESIGN.md section 2): x from the aft perpendicular (AP) forward, half-breadth
y >= 0, z above the baseline; each station lists (y, z) points from the keel/centreline up to
the deck edge, including the part above the waterline. Drafts are linear in x:
``T(x) = draft + trim * (0.5 - x / lpp)`` (``draft`` is the mean draft at Lpp/2, ``trim`` =
draft aft - draft fore, so positive trim is by the stern).

Sectional integrals are exact for the piecewise-linear contour through the offsets (trapezoid
in z along the contour); resampling (:meth:`Hull.resampled`) uses monotone cubic (PCHIP,
Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17:238) interpolation so that coarse or uneven
offsets become smooth without overshoot: z stays non-decreasing and y stays >= 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from .errors import HullError, join_pointer

__all__ = [
    "Station",
    "Hull",
    "build_hull",
    "hull_from_dict",
    "hull_to_dict",
    "resample_contour",
    "pchip",
]


#: Relative round-off of geometric comparisons: heights and half-breadths closer than
#: ``ROUND_OFF * max(Lpp, depth)`` are the same (:func:`length_tolerance`). A station whose
#: deck edge is at the draft up to round-off (z = 0.9999999999999999 with draft 1 m) is at
#: the draft, whether the waterline came from the draft or from the draft and trim.
ROUND_OFF = 1e-9


def length_tolerance(lpp: float, stations: Sequence["Station"]) -> float:
    """Tolerance (m) of height and half-breadth comparisons: ``ROUND_OFF * max(Lpp, depth)``.

    ``depth`` is the hull's height from the lowest keel point to the highest deck edge (m);
    non-finite inputs give 0 (the validation refuses them with their own message).
    """
    z = [v for st in stations for v in (st.z[:1].tolist() + st.z[-1:].tolist()) if math.isfinite(v)]
    depth = (max(z) - min(z)) if z else 0.0
    scale = max(abs(lpp) if math.isfinite(lpp) else 0.0, depth)
    return ROUND_OFF * scale


def _fmt(value: float) -> str:
    """Short number for messages: 12.5, 0.1875, 1.2e-05."""
    return f"{value:.6g}"


@dataclass(frozen=True, eq=False)
class Station:
    """One transverse station: half contour from keel to deck edge.

    Attributes
    ----------
    x : float
        Longitudinal position from the AP, forward positive (m).
    y : ndarray
        Half-breadths, >= 0 (m), keel -> deck.
    z : ndarray
        Heights above the baseline (m), non-decreasing keel -> deck.
    """

    x: float
    y: np.ndarray
    z: np.ndarray

    def __post_init__(self) -> None:
        y = np.array(self.y, dtype=float).reshape(-1)
        z = np.array(self.z, dtype=float).reshape(-1)
        if y.shape != z.shape:
            raise ValueError("Station y and z must have the same length")
        y.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "x", float(self.x))
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)

    @property
    def keel_z(self) -> float:
        """Height of the lowest contour point above base (m)."""
        return float(self.z[0])

    @property
    def deck_z(self) -> float:
        """Height of the deck edge (last contour point) above base (m)."""
        return float(self.z[-1])


@dataclass(frozen=True, eq=False)
class Hull:
    """Hull geometry at a loading condition (mean draft and trim).

    Attributes
    ----------
    name : str
        Label.
    lpp : float
        Length between perpendiculars (m); the FP is at x = lpp.
    draft : float
        Mean draft at Lpp/2 (m).
    trim : float
        Draft aft minus draft fore (m), positive by the stern.
    stations : tuple of Station
        Stations ordered aft -> forward (strictly increasing x).
    warnings : tuple of str
        Non-fatal remarks of the validation (e.g. dry end stations).
    """

    name: str
    lpp: float
    draft: float
    trim: float
    stations: tuple[Station, ...]
    warnings: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "stations", tuple(self.stations))
        object.__setattr__(self, "warnings", tuple(self.warnings))
        object.__setattr__(self, "lpp", float(self.lpp))
        object.__setattr__(self, "draft", float(self.draft))
        object.__setattr__(self, "trim", float(self.trim))

    # ------------------------------------------------------------------ geometry arrays
    @cached_property
    def x(self) -> np.ndarray:
        """Station positions from the AP (m), shape (n_stations,)."""
        x = np.array([s.x for s in self.stations], dtype=float)
        x.setflags(write=False)
        return x

    @cached_property
    def _padded(self) -> tuple[np.ndarray, np.ndarray]:
        """Contours as (n_stations, max_points) arrays, short ones padded with their deck point.

        Padding repeats the last point, so the padded segments have zero length and add
        nothing to any sectional integral; this lets every section be handled at once.
        """
        m = max(len(s.z) for s in self.stations)
        n = len(self.stations)
        ys = np.empty((n, m))
        zs = np.empty((n, m))
        for i, s in enumerate(self.stations):
            k = len(s.z)
            ys[i, :k], ys[i, k:] = s.y, s.y[-1]
            zs[i, :k], zs[i, k:] = s.z, s.z[-1]
        return ys, zs

    @property
    def n_stations(self) -> int:
        return len(self.stations)

    @cached_property
    def tolerance(self) -> float:
        """Round-off tolerance of height comparisons (m), :func:`length_tolerance`."""
        return length_tolerance(self.lpp, self.stations)

    def waterline_z(self, x: float | np.ndarray | None = None) -> float | np.ndarray:
        """Local calm waterline height above base (m) at ``x`` (m from the AP; default: stations)."""
        xx = self.x if x is None else np.asarray(x, dtype=float)
        zw = self.draft + self.trim * (0.5 - xx / self.lpp)
        return float(zw) if np.ndim(zw) == 0 else zw

    def depth_at(self, i: int) -> float:
        """Deck-edge height above base of station ``i`` (m)."""
        return self.stations[i].deck_z

    def _waterlines(self, waterline: float | np.ndarray | None) -> np.ndarray:
        """Per-station waterline heights above base (m): default calm waterline, scalar broadcast."""
        if waterline is None:
            return np.asarray(self.waterline_z(), dtype=float)
        zw = np.asarray(waterline, dtype=float)
        return np.broadcast_to(zw, (self.n_stations,)).astype(float)

    # ------------------------------------------------------------------ wetted sections
    def wetted_contour(self, i: int, waterline: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Half contour of station ``i`` from the keel up to the waterline.

        Parameters
        ----------
        i : int
            Station index.
        waterline : float, optional
            Local waterline height above base (m); default the calm waterline at the station.

        Returns
        -------
        y, z : ndarray
            Points keel -> waterline, z above base (m), the last point interpolated on the
            waterline. Empty arrays when the station is dry (keel at or above the waterline).
            When the waterline is above the deck the whole contour is returned (it then ends
            below the waterline, at the deck edge).
        """
        s = self.stations[i]
        zw = self.waterline_z(s.x) if waterline is None else float(waterline)
        return _clip_contour(s.y, s.z, zw, self.tolerance)

    def wetted_contours(
        self, waterline: float | np.ndarray | None = None, *, relative: bool = True
    ) -> list[tuple[np.ndarray, np.ndarray]]:
        """Wetted half contours of all stations (the section solver's input).

        Parameters
        ----------
        waterline : float or ndarray (n_stations,), optional
            Local waterline heights above base (m); default the calm waterline.
        relative : bool
            If True, z is measured from the local waterline (z <= 0, last point at z = 0);
            otherwise z is above base.

        Returns
        -------
        list of (y, z)
            One pair per station; empty arrays for dry stations.
        """
        zw = self._waterlines(waterline)
        out = []
        for s, w in zip(self.stations, zw):
            y, z = _clip_contour(s.y, s.z, float(w), self.tolerance)
            out.append((y, z - w if relative else z))
        return out

    def section_integrals(self, waterline: float | np.ndarray | None = None) -> dict[str, np.ndarray]:
        """Immersed sectional properties of all stations at once.

        Exact integrals over the piecewise-linear contour clipped at the waterline.

        Returns
        -------
        dict of ndarray (n_stations,)
            ``area`` immersed area (m^2, both sides), ``moment_z`` its first moment about the
            baseline (m^3), ``breadth`` full waterline breadth (m), ``girth`` wetted girth of
            both sides (m).
        """
        ys, zs = self._padded
        zw = self._waterlines(waterline)[:, None]
        y0, y1 = ys[:, :-1], ys[:, 1:]
        z0, z1 = zs[:, :-1], zs[:, 1:]
        dz = z1 - z0
        wet = z0 < zw
        zc = np.where(wet, np.minimum(z1, zw), z0)
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = np.where(dz > 0, (zc - z0) / dz, 1.0)
        frac = np.where(wet, np.clip(frac, 0.0, 1.0), 0.0)
        yc = y0 + frac * (y1 - y0)
        h = zc - z0  # 0 where dry
        area = np.sum((y0 + yc) * h, axis=1)  # 2 * trapezoid
        # 2 * int y z dz over a linear piece: h/3 * (y0 (2 z0 + zc) + yc (z0 + 2 zc))
        moment_z = np.sum(h / 3.0 * (y0 * (2.0 * z0 + zc) + yc * (z0 + 2.0 * zc)), axis=1)
        girth = 2.0 * np.sum(np.hypot(yc - y0, h), axis=1)
        crossing = wet & (z1 >= zw) & (dz > 0)
        half_b = np.sum(np.where(crossing, yc, 0.0), axis=1)
        deck_under = zs[:, -1] < zw[:, 0]
        half_b = np.where(deck_under, ys[:, -1], half_b)
        return {"area": area, "moment_z": moment_z, "breadth": 2.0 * half_b, "girth": girth}

    def section_breadth(self, waterline: float | np.ndarray | None = None) -> np.ndarray:
        """Full waterline breadths B(x) of all stations (m), 0 where dry."""
        return self.section_integrals(waterline)["breadth"]

    def section_area(self, waterline: float | np.ndarray | None = None) -> np.ndarray:
        """Immersed section areas of all stations (m^2, both sides), 0 where dry."""
        return self.section_integrals(waterline)["area"]

    # ------------------------------------------------------------------ derived hulls
    def with_draft(self, draft: float, trim: float | None = None) -> "Hull":
        """The same geometry at another mean draft (m) and trim (m; default unchanged).

        Raises
        ------
        HullError
            If the new waterline is above a deck or wets a station in the middle of the hull.
        """
        return build_hull(self.name, self.lpp, draft, self.trim if trim is None else trim, self.stations)

    def resampled(self, n_stations: int | None = None, n_points: int | None = None) -> "Hull":
        """Hull with smooth, regularly spaced stations and/or contour points.

        Parameters
        ----------
        n_stations : int, optional
            Number of equally spaced stations between the first and the last station.
            Each contour is first resampled to ``n_points`` points equally spaced in
            normalised arc length, then every contour point's (y, z) is interpolated along x
            with PCHIP (the same normalised girth position on every station).
        n_points : int, optional
            Points per contour. Without ``n_stations`` each contour is resampled along its
            arc length with PCHIP, keeping the original offsets as points (corners such as a
            bilge or chine stay exact).

        Returns
        -------
        Hull
            Validated hull at the same draft and trim.
        """
        if n_stations is None and n_points is None:
            return self
        if n_stations is None:
            stations = [Station(s.x, *resample_contour(s.y, s.z, int(n_points))) for s in self.stations]
            return build_hull(self.name, self.lpp, self.draft, self.trim, stations)
        if n_stations < 3:
            raise HullError("", f"cannot resample to {n_stations} stations: at least 3 are needed")
        m = int(n_points) if n_points is not None else max(40, max(len(s.z) for s in self.stations))
        t = np.linspace(0.0, 1.0, m)
        ys = np.empty((self.n_stations, m))
        zs = np.empty((self.n_stations, m))
        for i, s in enumerate(self.stations):
            ys[i], zs[i] = _contour_at_fraction(s.y, s.z, t)
        x_new = np.linspace(self.x[0], self.x[-1], int(n_stations))
        yz = pchip(self.x, np.concatenate([ys, zs], axis=1), x_new)
        y_new = np.clip(yz[:, :m], 0.0, None)
        # PCHIP keeps each point's z between its neighbours' values along x, but two points of
        # one contour may swap order (they follow different curves): restore keel -> deck order.
        z_new = np.maximum.accumulate(yz[:, m:], axis=1)
        stations = [Station(x, y, z) for x, y, z in zip(x_new, y_new, z_new)]
        return build_hull(self.name, self.lpp, self.draft, self.trim, stations)


# ---------------------------------------------------------------------- contour helpers
def _clip_contour(y: np.ndarray, z: np.ndarray, zw: float, tol: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Part of a contour (z non-decreasing) below the level ``zw``, ending on it.

    A point within ``tol`` (m) of the level is on it: it becomes the last point, at exactly
    ``zw`` (no sliver segment of round-off length, no deck edge "below" the waterline by 1e-16).
    """
    k = int(np.searchsorted(z, zw - tol, side="left"))  # points below the waterline by more than tol
    if k == 0:  # the keel is at or above the waterline: dry
        return np.empty(0), np.empty(0)
    if k < len(z) and z[k] <= zw + tol:   # a point on the waterline (up to round-off)
        return y[: k + 1].copy(), np.append(z[:k], zw)
    if k == len(z):
        return y.copy(), z.copy()
    z0, z1 = z[k - 1], z[k]
    f = (zw - z0) / (z1 - z0)
    yc = y[k - 1] + f * (y[k] - y[k - 1])
    return np.append(y[:k], yc), np.append(z[:k], zw)


def pchip(x: np.ndarray, v: np.ndarray, xq: np.ndarray) -> np.ndarray:
    """Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson 1980) of columns.

    The same slopes as ``scipy.interpolate.PchipInterpolator`` (weighted harmonic mean inside,
    the shape-preserving three-point formula at the ends; Moler, "Numerical Computing with
    MATLAB", section 3.4), in plain numpy: the resampling calls it once per station and
    scipy's per-object set-up would cost more than the arithmetic.

    Parameters
    ----------
    x : ndarray (m,)
        Strictly increasing knots, m >= 2.
    v : ndarray (m,) or (m, k)
        Values at the knots.
    xq : ndarray (q,)
        Query points inside [x[0], x[-1]].
    """
    v = np.asarray(v, float)
    vv = v.reshape(len(x), -1)
    h = np.diff(x)[:, None]
    delta = np.diff(vv, axis=0) / h
    d = np.zeros_like(vv)
    if len(x) == 2:
        d[:] = delta[0]
    else:
        w1 = 2 * h[1:] + h[:-1]
        w2 = h[1:] + 2 * h[:-1]
        same = (np.sign(delta[1:]) * np.sign(delta[:-1])) > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            hm = (w1 + w2) / (w1 / delta[:-1] + w2 / delta[1:])
        d[1:-1] = np.where(same, hm, 0.0)
        for end, (h0, h1, d0, d1) in ((0, (h[0], h[1], delta[0], delta[1])), (-1, (h[-1], h[-2], delta[-1], delta[-2]))):
            de = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
            de = np.where(np.sign(de) != np.sign(d0), 0.0, de)
            de = np.where((np.sign(d0) != np.sign(d1)) & (np.abs(de) > np.abs(3 * d0)), 3 * d0, de)
            d[end] = de
    k = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, len(x) - 2)
    hk = h[k]
    t = ((xq - x[k])[:, None]) / hk
    h00 = (1 + 2 * t) * (1 - t) ** 2
    h10 = t * (1 - t) ** 2
    h01 = t**2 * (3 - 2 * t)
    h11 = t**2 * (t - 1)
    out = h00 * vv[k] + h10 * hk * d[k] + h01 * vv[k + 1] + h11 * hk * d[k + 1]
    return out.reshape((len(xq),) + v.shape[1:])


def _pchip_contour(s: np.ndarray, y: np.ndarray, z: np.ndarray, ss: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """y(s), z(s) by PCHIP at ``ss``, with y >= 0 and z non-decreasing enforced against round-off."""
    yz = pchip(s, np.column_stack([y, z]), ss)
    return np.clip(yz[:, 0], 0.0, None), np.maximum.accumulate(yz[:, 1])


def _arc_length(y: np.ndarray, z: np.ndarray) -> np.ndarray:
    return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))))


def _distinct(y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Drop repeated points (zero-length segments) and return (y, z, arc length)."""
    s = _arc_length(y, z)
    keep = np.concatenate(([True], np.diff(s) > 1e-12 * max(s[-1], 1.0)))
    y, z = y[keep], z[keep]
    return y, z, _arc_length(y, z)


def _contour_at_fraction(y: np.ndarray, z: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(y, z) of a contour at normalised arc-length positions ``t`` in [0, 1] (PCHIP)."""
    y, z, s = _distinct(np.asarray(y, float), np.asarray(z, float))
    if len(s) == 1:  # a single point: degenerate station
        return np.full_like(t, y[0]), np.full_like(t, z[0])
    return _pchip_contour(s, y, z, t * s[-1])


def resample_contour(y: Sequence[float], z: Sequence[float], n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Resample a half contour to ``n_points`` points along its arc length (PCHIP).

    When ``n_points`` is at least the number of distinct offsets, the offsets are kept and the
    extra points are shared among the segments in proportion to their length (largest
    remainder), so corners stay exact; otherwise the points are equally spaced in arc length.

    Returns
    -------
    y, z : ndarray (n_points,)
        Keel -> deck, z non-decreasing, y >= 0.
    """
    if n_points < 3:
        raise HullError("", f"cannot resample a contour to {n_points} points: at least 3 are needed")
    y, z, s = _distinct(np.asarray(y, float), np.asarray(z, float))
    n_knots = len(s)
    if n_knots < 2 or n_points < n_knots:
        return _contour_at_fraction(y, z, np.linspace(0.0, 1.0, n_points))
    extra = n_points - n_knots
    seg = np.diff(s)
    share = extra * seg / s[-1]
    counts = np.floor(share).astype(int)
    left = extra - counts.sum()
    if left:
        counts[np.argsort(counts - share)[:left]] += 1
    pieces = [np.linspace(s[j], s[j + 1], c + 2)[:-1] for j, c in enumerate(counts)]
    ss = np.concatenate(pieces + [s[-1:]])
    return _pchip_contour(s, y, z, ss)


# ---------------------------------------------------------------------- validation
def build_hull(
    name: str,
    lpp: float,
    draft: float,
    trim: float,
    stations: Iterable[Station],
    *,
    pointer: str = "/hull",
) -> Hull:
    """Validate geometry and loading and return the :class:`Hull` (with its warnings).

    Checks (each failure raises :class:`HullError` with the JSON pointer of the bad field):
    finite numbers; lpp > 0, draft > 0; at least 3 stations, strictly increasing x; at least
    3 points per station, y >= 0, z non-decreasing keel -> deck; no station contour folding
    back on itself (:func:`_check_folds`); the waterline below the deck at every station; a
    positive waterline breadth and immersed area somewhere; only end stations dry at the
    draft (those are listed in ``warnings``). Heights and half-breadths are compared with the
    round-off tolerance :func:`length_tolerance` (a deck edge at the draft up to round-off is
    at the draft; y = -1e-17 is 0). Keel points listed outboard-then-inboard at the keel
    height are put in order from the centreline, with a warning.
    """
    stations = tuple(stations)
    for key, value in (("lpp", lpp), ("draft", draft), ("trim", trim)):
        if not math.isfinite(value):
            raise HullError(join_pointer(pointer, key), f"{key} must be a finite number (got {value})")
    if lpp <= 0:
        raise HullError(join_pointer(pointer, "lpp"), f"length between perpendiculars lpp must be positive (got {_fmt(lpp)} m)")
    if draft <= 0:
        raise HullError(join_pointer(pointer, "draft"), f"draft must be positive (got {_fmt(draft)} m)")
    if len(stations) < 3:
        raise HullError(
            join_pointer(pointer, "stations"),
            f"a hull needs at least 3 stations (got {len(stations)})",
        )
    tol = length_tolerance(lpp, stations)
    checked, warnings = [], []
    for i, s in enumerate(stations):
        s = _check_station(i, s, pointer, tol, warnings)
        checked.append(s)
        if i and s.x <= stations[i - 1].x:
            raise HullError(
                join_pointer(pointer, "stations", i, "x"),
                f"station {i} (x = {_fmt(s.x)} m) is not forward of station {i - 1} "
                f"(x = {_fmt(stations[i - 1].x)} m): stations must be listed from aft to forward "
                "with strictly increasing x",
            )
    stations = tuple(checked)
    hull = Hull(name, lpp, draft, trim, stations)
    zw = np.asarray(hull.waterline_z())
    what = "draft" if trim == 0 else "waterline (draft and trim)"
    bad_field = "draft" if trim == 0 else "trim"
    for i, s in enumerate(stations):
        if zw[i] > s.deck_z + tol:
            raise HullError(
                join_pointer(pointer, bad_field),
                f"the {what} is above the deck at station {i} (x = {_fmt(s.x)} m): "
                f"waterline z = {_fmt(zw[i])} m, deck edge z = {_fmt(s.deck_z)} m",
            )
    dry = np.array([s.keel_z >= w - tol for s, w in zip(stations, zw)])
    if dry.all():
        raise HullError(
            join_pointer(pointer, "draft"),
            f"every station is dry at the draft {_fmt(draft)} m (the keel is above the waterline)",
        )
    # A contour with y = 0 everywhere (or wetted only along the centreline) has zero waterline
    # breadth and zero immersed area: no buoyancy, no waterplane, nothing to compute.
    if not (hull.section_breadth() > 0).any() or not (hull.section_area() > 0).any():
        raise HullError(
            join_pointer(pointer, "stations"),
            f"the hull has no waterline breadth at the draft {_fmt(draft)} m: every station's "
            "half-breadth y is 0 below the waterline (give the port half contour with y > 0)",
        )
    wet_idx = np.flatnonzero(~dry)
    first, last = wet_idx[0], wet_idx[-1]
    for i in np.flatnonzero(dry):
        s = stations[i]
        if first < i < last:
            raise HullError(
                join_pointer(pointer, "stations", int(i)),
                f"station {i} (x = {_fmt(s.x)} m) is dry at the draft (keel z = {_fmt(s.keel_z)} m "
                f"is not below the waterline z = {_fmt(zw[i])} m) between wetted stations: "
                "only stations at the ends of the hull may be out of the water",
            )
        warnings.append(
            f"station {i} (x = {_fmt(s.x)} m) is dry at the draft (keel z = {_fmt(s.keel_z)} m, "
            f"waterline z = {_fmt(zw[i])} m): it carries no buoyancy"
        )
    # A wetted station of no immersed area (y = 0 below the waterline: a stem or stern post)
    # may end the hull, but between stations that float it would cut the hull in two: the
    # midship coefficient and the prismatic coefficient of such a hull were NaN.
    area = hull.section_area()
    afloat = np.flatnonzero(area > 0)
    if len(afloat) < 2:
        # found by the contour property test: one wetted end station floats no length of hull
        # (zero volume by the strip integrals; the time domain's result was NaN)
        raise HullError(
            join_pointer(pointer, "draft"),
            f"only {len(afloat)} station has immersed area at the draft {_fmt(draft)} m: a hull needs "
            "at least 2 wetted stations (a length in the water)",
        )
    for i in np.flatnonzero((area <= 0) & ~dry):
        if afloat[0] < i < afloat[-1]:
            s = stations[i]
            raise HullError(
                join_pointer(pointer, "stations", int(i), "offsets"),
                f"station {i} (x = {_fmt(s.x)} m) has no immersed area at the draft (its half-breadth y "
                "is 0 below the waterline) between stations that have: only stations at the ends of the "
                "hull may have no breadth (stem, stern post)",
            )
    return Hull(name, lpp, draft, trim, stations, tuple(warnings))


def _check_station(i: int, s: Station, pointer: str, tol: float, warnings: list[str]) -> Station:
    """Check one station; return it with round-off repaired (y >= -tol clipped to 0, z
    decreasing by at most tol made non-decreasing) and its keel points put in order."""
    # pointers and words are made only for a message: formatting them for every station ahead
    # of time was a quarter of the submission check of a valid hull (~25 us a station)
    def sp(*tokens: str | int) -> str:
        return join_pointer(pointer, "stations", i, *tokens)

    def where() -> str:
        return f"station {i} (x = {_fmt(s.x)} m)" if math.isfinite(s.x) else f"station {i}"

    if not math.isfinite(s.x):
        raise HullError(sp("x"), f"station {i}: x must be a finite number (got {s.x})")
    n = len(s.z)
    if n < 3:
        raise HullError(
            sp("offsets"),
            f"{where()} has {n} offset point{'s' if n != 1 else ''}: at least 3 [y, z] points "
            "from keel to deck are needed",
        )
    finite = np.isfinite(s.y) & np.isfinite(s.z)
    if not finite.all():
        j = int(np.flatnonzero(~finite)[0])
        raise HullError(
            sp("offsets", j),
            f"{where()}: point {j} must have finite half-breadth and height (got y = {s.y[j]}, z = {s.z[j]})",
        )
    neg = s.y < -tol
    if neg.any():
        j = int(np.flatnonzero(neg)[0])
        raise HullError(
            sp("offsets", j),
            f"{where()}: half-breadth must not be negative (point {j} y = {_fmt(s.y[j])} m); "
            "give the port half contour, y >= 0",
        )
    dec = np.diff(s.z) < -tol
    if dec.any():
        j = int(np.flatnonzero(dec)[0]) + 1
        raise HullError(
            sp("offsets", j),
            f"{where()}: z must not decrease from keel to deck (point {j} z = {_fmt(s.z[j])} m "
            f"is below point {j - 1} z = {_fmt(s.z[j - 1])} m)",
        )
    y, z = np.maximum(s.y, 0.0), np.maximum.accumulate(s.z)
    _check_folds(y, z, tol, lambda: sp("offsets"), where)
    keel = np.flatnonzero(z <= z[0] + tol)[-1] + 1   # the points at the keel height
    order = np.argsort(y[:keel], kind="stable")
    if np.any(order != np.arange(keel)):
        warnings.append(
            f"{where()}: the keel points at z = {_fmt(z[0])} m were listed outboard-then-inboard "
            "(as a deck-to-keel listing sorted by height gives), a contour folded back along the "
            "bottom: put in order from the centreline outboard"
        )
        y = np.concatenate([y[:keel][order], y[keel:]])
        z = np.concatenate([np.full(keel, z[0]), z[keel:]])
    if np.array_equal(y, s.y) and np.array_equal(z, s.z):
        return s
    return Station(s.x, y, z)


def _check_folds(y: np.ndarray, z: np.ndarray, tol: float, pointer: Callable[[], str],
                 where: Callable[[], str]) -> None:
    """Refuse a contour that doubles back on itself along a horizontal run of points.

    With z non-decreasing, two segments can only overlap or cross where several consecutive
    points share one height (to ``tol``): along such a run the half-breadth must go one way,
    outboard or inboard. A run that turns back (out then in, or in then out) lays the contour
    over itself: a folded, self-intersecting section with no inside. The run at the keel
    height is put in order by :func:`_check_station` instead (it starts at the centreline).
    ``pointer`` and ``where`` give the offsets' pointer and the station's words, for a message.
    """
    n = len(z)
    j = int(np.flatnonzero(z <= z[0] + tol)[-1]) + 1   # skip the keel run
    if j >= n - 1 or bool(np.all(np.diff(z[j:]) > tol)):
        return  # no two points share a height above the keel: no horizontal run, nothing to fold
    while j < n:
        k = j
        while k + 1 < n and z[k + 1] - z[j] <= tol:
            k += 1
        steps = np.diff(y[j : k + 1])
        moving = np.flatnonzero(np.abs(steps) > tol)      # zero-length steps go neither way
        signs = np.sign(steps[moving])
        back = moving[signs != signs[0]] if moving.size else moving
        if back.size:
            turn = j + int(back[0]) + 1
            raise HullError(
                join_pointer(pointer(), turn),
                f"{where()}: the contour folds back on itself at z = {_fmt(z[j])} m: point {turn} "
                f"(y = {_fmt(y[turn])} m) turns back {'inboard' if signs[0] > 0 else 'outboard'} along the "
                f"horizontal run of points {j}..{k}, over the contour already drawn (a self-intersecting "
                "section). List the offsets in order along the girth from keel to deck",
            )
        j = k + 1


# ---------------------------------------------------------------------- JSON form
def _number(value: Any, ptr: str, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise HullError(ptr, f"{what} must be a number (got {json_type(value)})")
    v = float(value)
    if not math.isfinite(v):
        raise HullError(ptr, f"{what} must be a finite number (got {value})")
    return v


def json_type(value: Any) -> str:
    """JSON type name of a Python value, for messages."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, (list, tuple)):
        return "an array"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def hull_from_dict(doc: dict, pointer: str = "/hull") -> Hull:
    """Parse and validate the case document's ``hull`` object.

    Parameters
    ----------
    doc : dict
        ``{"name", "lpp", "draft", "trim", "stations": [{"x", "offsets": [[y, z], ...]}, ...]}``
        (SI units; ``name`` and ``trim`` optional).
    pointer : str
        JSON pointer of ``doc`` inside the case document, used in error pointers.

    Raises
    ------
    HullError
        With the pointer of the first bad field.
    """
    if not isinstance(doc, dict):
        raise HullError(pointer, f"the hull must be an object (got {json_type(doc)})")
    name = doc.get("name", "hull")
    if not isinstance(name, str):
        raise HullError(join_pointer(pointer, "name"), f"name must be a string (got {json_type(name)})")
    for key in ("lpp", "draft", "stations"):
        if key not in doc:
            raise HullError(join_pointer(pointer, key), f"the hull needs '{key}'")
    lpp = _number(doc["lpp"], join_pointer(pointer, "lpp"), "lpp")
    draft = _number(doc["draft"], join_pointer(pointer, "draft"), "draft")
    trim = _number(doc.get("trim", 0.0), join_pointer(pointer, "trim"), "trim")
    raw = doc["stations"]
    sp = join_pointer(pointer, "stations")
    if not isinstance(raw, list):
        raise HullError(sp, f"stations must be an array (got {json_type(raw)})")
    stations = []
    for i, st in enumerate(raw):
        ip = join_pointer(sp, i)
        if not isinstance(st, dict):
            raise HullError(ip, f"station {i} must be an object {{\"x\", \"offsets\"}} (got {json_type(st)})")
        if "x" not in st:
            raise HullError(join_pointer(ip, "x"), f"station {i} needs 'x' (m from the AP)")
        x = _number(st["x"], join_pointer(ip, "x"), f"station {i}: x")
        offsets = st.get("offsets")
        op = join_pointer(ip, "offsets")
        if not isinstance(offsets, list):
            raise HullError(op, f"station {i} (x = {_fmt(x)} m): offsets must be an array of [y, z] points (got {json_type(offsets)})")
        pts = np.empty((len(offsets), 2))
        for j, p in enumerate(offsets):
            pp = join_pointer(op, j)
            if not isinstance(p, (list, tuple)) or len(p) != 2:
                raise HullError(pp, f"station {i} (x = {_fmt(x)} m): point {j} must be a pair [y, z] (half-breadth, height above base)")
            pts[j, 0] = _number(p[0], pp, f"station {i} (x = {_fmt(x)} m): point {j} half-breadth y")
            pts[j, 1] = _number(p[1], pp, f"station {i} (x = {_fmt(x)} m): point {j} height z")
        stations.append(Station(x, pts[:, 0], pts[:, 1]))
    return build_hull(name, lpp, draft, trim, stations, pointer=pointer)


def hull_to_dict(hull: Hull) -> dict:
    """The case document's JSON form of a hull (inverse of :func:`hull_from_dict`)."""
    return {
        "name": hull.name,
        "lpp": hull.lpp,
        "draft": hull.draft,
        "trim": hull.trim,
        "stations": [
            {"x": s.x, "offsets": [[float(y), float(z)] for y, z in zip(s.y, s.z)]} for s in hull.stations
        ],
    }
