"""Section coefficients tabulated over the local draft, for the nonlinear time domain.

In the nonlinear strip method of Fang, Lee & Huang (2013, Ocean Eng. 57:34-48, section 2.2)
every strip's hydrodynamic coefficients follow its instantaneous wetted section. Recomputing a
2D radiation problem per strip and per Runge-Kutta stage is far too slow, so each section is
solved once on a grid of waterline levels at the encounter frequency and the time loop
interpolates (the grid converges to direct recomputation: tests/unit/test_timedomain_tables.py).

Grid: waterline levels ``delta`` (m) relative to each station's calm local waterline,
``delta = h * j`` for integer ``j`` (the calm waterline is always a node, so the linearised
problem uses exact coefficients). Tabulated per (station, level):

``area``, ``breadth``   immersed area (m^2) and waterline breadth (m), exact (Hull.section_integrals)
``a33``, ``b33``        2D heave added mass (kg/m) and damping (kg/(m s)) at omega_e
``smith``               Froude-Krylov attenuation S = (1/B) int_C e^{k z} dy, both sides, z from
                        the waterline (exact for the piecewise-linear contour); the linear
                        Froude-Krylov heave force of a strip is rho g B S zeta (Salvesen, Tuck &
                        Faltinsen 1970, eq. 33, head/following seas) and S = e^{-kT} for a box
``swell_re/im``         -(i omega_e) phi_wl (m^2/s^2 per m/s): g times the ratio of the radiated +
                        diffracted wave elevation at the hull side to the relative vertical
                        velocity, from the waterline value of the heave radiation potential,
                        eta = -(i omega_e / g) phi_wl V (linear free surface, eta = -(1/g) dphi/dt)
``diff_re/im``          sectional STF diffraction heave force per unit orbital-velocity amplitude
                        (kg/(m s)), see :func:`default_section_solver`

Areas are interpolated with cubic Hermite polynomials using dA/d delta = B (exact at the
nodes); everything else linearly. Outside the grid values are held at the end levels and the
caller is told (:attr:`DraftTable.levels` spans the range it was asked for).

Deck edge (issue 14): a level above a station's deck edge is capped there, i.e. the station is
wetted up to its deck edge and no further. Water above the deck edge is green water on the
deck, which this strip model does not carry (no buoyancy, no added mass of its own), so every
quantity keeps its deck-edge value and the area stops growing (the Hermite slope is 0 at a
capped level: :attr:`DraftTable.capped`). :func:`capped_levels` says where; the time domain
warns when a run gets there. A dry level (waterline at or below the keel) has zero area and
zero coefficients (sections shallower than ``_MIN_DRAFT_FRACTION`` of the draft count as dry).

Cost: the 2D solves (~2.5 ms per contour on one core) are the table's price, so a table may be
built with only part of its levels solved (``solve_range``, e.g. the range the linear response
reaches) and solves the others on demand, the first time a lookup lands in one of their cells
(:meth:`DraftTable.ensure`). The levels are the same grid either way, so the interpolated values
are those of the fully solved table. :func:`default_section_solver` with a cache keys the
solutions per contour, so stations that two hull variants share (the aft body of a flare
study) are solved once.
"""
from __future__ import annotations

import hashlib
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .errors import NonFiniteError
from .hull import Hull

__all__ = [
    "QUANTITIES",
    "DraftTable",
    "DirectSections",
    "build_draft_table",
    "section_quantities",
    "section_quantities_batch",
    "smith_factor",
    "capped_levels",
]

#: Order of the linearly interpolated quantities along the first axis of ``DraftTable.values``.
QUANTITIES = ("a33", "b33", "breadth", "smith", "swell_re", "swell_im", "diff_re", "diff_im")

_MIN_DRAFT_FRACTION = 1e-3  # sections shallower than this fraction of the draft count as dry


def smith_factor(y: np.ndarray, z: np.ndarray, k: float) -> float:
    """Froude-Krylov attenuation of one wetted half contour (dimensionless).

    S = (1/b) int e^{k z} dy along the contour keel -> waterline, with b the half breadth at
    the waterline and z <= 0 measured from it: the incident-wave pressure ``rho g zeta e^{kz}``
    integrated over the section's vertical projection (Salvesen, Tuck & Faltinsen 1970, eq. 33
    with beta = 0 or 180 deg). Exact for straight segments.

    Parameters
    ----------
    y, z : ndarray
        Half contour (m), z from the waterline (<= 0).
    k : float
        Wave number (rad/m).
    """
    if len(y) < 2 or y[-1] <= 0.0:
        return 0.0
    dy = np.diff(y)
    z0, z1 = z[:-1], z[1:]
    dz = z1 - z0
    kd = k * dz
    with np.errstate(invalid="ignore", divide="ignore"):
        # int e^{kz} dy over a straight piece = dy e^{k z0} (e^{k dz} - 1) / (k dz)
        ratio = np.where(np.abs(kd) > 1e-9, np.expm1(kd) / kd, 1.0 + 0.5 * kd)
    return float(np.sum(dy * np.exp(k * z0) * ratio) / y[-1])


SectionSolver = Callable[[list, float, float], dict]


#: per-contour solutions kept beside each SectionCache (contours of the draft tables)
_CONTOUR_STORES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()
_CONTOUR_STORE_SIZE = 50_000  # entries (~0.3 kB each): the flare study needs a few thousand
_SOLVE_BATCH = 64  # contours per compute_sections call (S175 table: 0.85 s; 0.89 s at 128, 1.02 s at 200)


def _contour_store(cache) -> OrderedDict:
    store = _CONTOUR_STORES.get(cache)
    if store is None:
        store = _CONTOUR_STORES[cache] = OrderedDict()
    return store


def default_section_solver(
    *, rho: float, g: float, method: str = "frank", n_panels: int | None = None, cache=None
) -> SectionSolver:
    """Heave coefficients of wetted contours by :func:`solver.sections.compute_sections`.

    ``cache`` (a :class:`solver.sections.SectionCache`) reuses the solution of every contour
    solved before at the same omega_e and k (keyed per contour, not per batch), e.g. the
    stations that hull variants share (the aft body of a flare study) and the levels below the
    waterline of variants that differ above it only. Only the contours not found are solved,
    in one batch.

    Returns a function ``(contours, omega_e, k) -> dict`` of arrays (n_sec,):

    ``a33``, ``b33``
        2D heave added mass (kg/m) and damping (kg/(m s)) at omega_e.
    ``swell`` (complex, m^2/s^2 per m/s)
        -(i omega_e) phi_wl: the radiated + diffracted elevation at the hull side is
        ``swell V_rel / g`` (eta = -(1/g) d phi/dt), phi_wl the heave potential per unit velocity
        at the port panel next to the waterline.
    ``diffraction`` (complex, kg/(m s))
        D = -i omega_e rho int_C psi_3 e^{kz} n_3 dl over the full contour: the sectional STF
        diffraction heave force per unit incident orbital velocity amplitude (STF 1970 eq. 37-38
        with Green's theorem, head/following seas). With e^{kz} ~ S it is S (i omega_e a33 + b33).
    """
    from .sections import compute_sections  # the section solver of the strip theory

    def solve_all(contours: list, omega_e: float, k: float) -> np.ndarray:
        if len(contours) > _SOLVE_BATCH:  # larger batches run slower (influence arrays out of cache)
            return np.concatenate([solve_all(contours[i : i + _SOLVE_BATCH], omega_e, k)
                                   for i in range(0, len(contours), _SOLVE_BATCH)])
        # checked by _hydro_quantities, which knows each contour's station and waterline
        res = compute_sections(contours, np.array([omega_e]), rho=rho, g=g, method=method, n_panels=n_panels,
                               check_finite=False)
        psi = res.phi[1, :, 0, :]  # heave, (n_sec, 2 n_panels): port half then starboard mirror
        n = res.n_panels
        weight = np.exp(k * res.zm) * res.nz * res.length
        return np.stack([
            np.asarray(res.a33, dtype=float)[:, 0] + 0j,
            np.asarray(res.b33, dtype=float)[:, 0] + 0j,
            -1j * omega_e * psi[:, n - 1],
            -1j * omega_e * rho * np.sum(psi * weight, axis=-1),
        ], axis=1)

    def solve(contours: list, omega_e: float, k: float) -> dict:
        if cache is None:
            out = solve_all(contours, omega_e, k)
        else:
            store = _contour_store(cache)
            head = repr((float(rho), float(g), str(method), n_panels, float(omega_e), float(k))).encode()
            keys = []
            for y, z in contours:
                h = hashlib.sha256(head)
                h.update(np.ascontiguousarray(y, dtype=float).tobytes())
                h.update(b"|")
                h.update(np.ascontiguousarray(z, dtype=float).tobytes())
                keys.append(h.digest())
            out = np.empty((len(contours), 4), complex)
            todo = [m for m, key in enumerate(keys) if key not in store]
            for m, key in enumerate(keys):
                if key in store:
                    out[m] = store[key]
                    store.move_to_end(key)
            if todo:
                new = solve_all([contours[m] for m in todo], omega_e, k)
                out[todo] = new
                for m, row in zip(todo, new):
                    store[keys[m]] = row
                while len(store) > _CONTOUR_STORE_SIZE:
                    store.popitem(last=False)
        return {"a33": out[:, 0].real, "b33": out[:, 1].real, "swell": out[:, 2], "diffraction": out[:, 3]}

    return solve


def section_quantities(
    hull: Hull,
    delta: np.ndarray,
    *,
    omega_e: float,
    k: float,
    section_solver: SectionSolver,
) -> dict[str, np.ndarray]:
    """All tabulated quantities of every station at waterline offsets ``delta`` (m), directly.

    Parameters
    ----------
    hull : Hull
    delta : ndarray (n_stations,)
        Waterline above each station's calm local waterline (m).
    omega_e : float
        Encounter frequency (rad/s) of the 2D problems.
    k : float
        Incident wave number (rad/m) of the Froude-Krylov attenuation.
    section_solver : callable
        ``(contours, omega_e, k) -> dict``, see :func:`default_section_solver`.

    Returns
    -------
    dict of ndarray (n_stations,)
        ``area`` and the :data:`QUANTITIES`.
    """
    return section_quantities_batch(hull, np.asarray(delta, dtype=float)[None, :], omega_e=omega_e, k=k,
                                    section_solver=section_solver)[0]


def section_quantities_batch(
    hull: Hull,
    deltas: np.ndarray,
    *,
    omega_e: float,
    k: float,
    section_solver: SectionSolver,
) -> list[dict[str, np.ndarray]]:
    """:func:`section_quantities` for several rows of offsets ``deltas`` (n_rows, n_stations),
    with one call of the section solver for all their wetted contours."""
    zw0 = np.asarray(hull.waterline_z(), dtype=float)
    n = hull.n_stations
    deltas = np.atleast_2d(np.asarray(deltas, dtype=float))
    zw = capped_levels(hull, (zw0[None, :] + deltas).T)[0].T  # capped at the deck edges, as the tables
    props = [hull.section_integrals(row) for row in zw]
    breadth = np.array([p["breadth"] for p in props])
    stations = np.tile(np.arange(n), len(zw))
    hydro = _hydro_quantities(hull, stations, zw.ravel(), breadth.ravel(), omega_e=omega_e, k=k,
                              section_solver=section_solver).reshape(len(_HYDRO), len(zw), n)
    rows = []
    for r, p in enumerate(props):
        out = {"area": p["area"], "breadth": p["breadth"]}
        out.update({q: hydro[m, r] for m, q in enumerate(_HYDRO)})
        rows.append({q: out[q] for q in ("area", *QUANTITIES)})
    return rows


#: the quantities that need the 2D solution of the wetted contour (area and breadth are exact integrals)
_HYDRO = tuple(q for q in QUANTITIES if q != "breadth")
_HYDRO_ROWS = np.array([QUANTITIES.index(q) for q in _HYDRO])


def _hydro_quantities(
    hull: Hull, stations: np.ndarray, zw: np.ndarray, breadth: np.ndarray, *, omega_e: float, k: float,
    section_solver: SectionSolver,
) -> np.ndarray:
    """The :data:`_HYDRO` quantities (len(_HYDRO), m) of stations ``stations[m]`` with their waterline
    at ``zw[m]`` (m above base) and waterline breadth ``breadth[m]`` (m); zeros for dry sections.
    One call of the section solver for all the wetted contours."""
    out = np.zeros((len(_HYDRO), len(stations)))
    contours, owners = [], []
    i_smith = _HYDRO.index("smith")
    for m, (i, w) in enumerate(zip(stations, zw)):
        y, z = hull.wetted_contour(int(i), float(w))
        z = z - w  # from the local waterline
        depth = -z[0] if len(z) else 0.0
        if depth > _MIN_DRAFT_FRACTION * hull.draft and breadth[m] > 0.0:
            contours.append((y, z))
            owners.append(m)
            out[i_smith, m] = smith_factor(y, z, k)
    if contours:
        res = section_solver(contours, omega_e, k)
        sw, df = np.asarray(res["swell"]), np.asarray(res["diffraction"])
        for q, v in (("a33", res["a33"]), ("b33", res["b33"]), ("swell_re", sw.real), ("swell_im", sw.imag),
                     ("diff_re", df.real), ("diff_im", df.imag)):
            out[_HYDRO.index(q), owners] = v
    bad = ~np.isfinite(out)
    if bad.any():
        q, m = (int(v[0]) for v in np.nonzero(bad))
        i = int(stations[m])
        st = hull.stations[i]
        raise NonFiniteError(
            f"/hull/stations/{i}/offsets",
            f"draft tables of the time domain: station {i} (x = {st.x:.6g} m) gave a non-finite "
            f"{_HYDRO[q]} with the waterline at z = {zw[m]:.6g} m (omega_e = {omega_e:.4g} rad/s): its wetted "
            "contour at that draft touches or folds onto itself; check the station's offsets from keel to deck",
        )
    return out


def capped_levels(hull: Hull, waterline_z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Waterlines ``waterline_z`` (n_stations, ...) (m above base) capped at each station's deck
    edge, and where they were (True above the deck edge, beyond the hull's tolerance)."""
    deck = np.array([s.deck_z for s in hull.stations], dtype=float)
    deck = deck.reshape(deck.shape + (1,) * (np.ndim(waterline_z) - 1))
    above = np.asarray(waterline_z, dtype=float) > deck + hull.tolerance
    return np.where(above, deck, waterline_z), above


def _cell_rows(area: np.ndarray, values: np.ndarray, h: float, capped: np.ndarray | None = None) -> np.ndarray:
    """Per-cell interpolation rows (n, n_lev - 1, 4 + 2 nq) of areas (n, n_lev) and values
    (nq, n, n_lev): Hermite coefficients of the area in the cell's coordinate f in [0, 1] (slope
    h B, 0 at levels ``capped`` at the deck edge), then the linear start values and increments."""
    a0, a1 = area[:, :-1], area[:, 1:]
    bi = QUANTITIES.index("breadth")
    slope = values[bi] if capped is None else np.where(capped, 0.0, values[bi])
    s0, s1 = h * slope[:, :-1], h * slope[:, 1:]
    herm = np.stack([a0, s0, 3 * (a1 - a0) - 2 * s0 - s1, 2 * (a0 - a1) + s0 + s1], axis=-1)
    v0 = np.moveaxis(values[:, :, :-1], 0, -1)
    dv = np.moveaxis(values[:, :, 1:] - values[:, :, :-1], 0, -1)
    return np.concatenate([herm, v0, dv], axis=-1)


@dataclass(frozen=True)
class DraftTable:
    """Section quantities of every station on a grid of waterline levels.

    Attributes
    ----------
    levels : ndarray (n_levels,)
        Waterline offsets from the calm local waterline (m), uniform step, 0 is a node.
    area : ndarray (n_stations, n_levels)
        Immersed area (m^2).
    values : ndarray (len(QUANTITIES), n_stations, n_levels)
        The linearly interpolated quantities, in the order of :data:`QUANTITIES` (NaN at
        levels not solved yet, see ``solved``).
    omega_e, k : float
        Encounter frequency (rad/s) and wave number (rad/m) of the table.
    solved : ndarray (n_stations, 2) of int, optional
        First and last level index solved per station (a contiguous range); None = all. The
        other levels are solved by ``solver`` when a lookup first needs them (:meth:`ensure`).
    solver : callable, optional
        ``(stations, level_index) -> (len(_HYDRO), m)`` quantities of the given (station, level)
        pairs (:func:`build_draft_table` makes it).
    """

    levels: np.ndarray
    area: np.ndarray
    values: np.ndarray
    omega_e: float
    k: float
    solved: np.ndarray | None = None
    solver: Callable | None = field(default=None, repr=False, compare=False)
    #: (n_stations, n_levels) True where the level is above the station's deck edge (capped
    #: there: deck-edge values, no area growth); None = nowhere
    capped: np.ndarray | None = field(default=None, repr=False, compare=False)
    _cells: np.ndarray = field(init=False, repr=False)
    _ready: np.ndarray = field(init=False, repr=False)
    _base: np.ndarray = field(init=False, repr=False)
    _base2: np.ndarray = field(init=False, repr=False)
    _u_max: float = field(init=False, repr=False)

    #: levels solved beyond the one a lookup needs, each side (fewer, larger solver batches)
    MARGIN = 2

    def __post_init__(self) -> None:
        # One row per (station, cell): Hermite coefficients of the area in the cell's local
        # coordinate f in [0, 1], then the linear start values and increments, so that a
        # lookup is a single row gather (the time loop's hot path).
        n, n_lev = self.area.shape
        cells = _cell_rows(self.area, self.values, self.step, self.capped).reshape(n * (n_lev - 1), -1)
        object.__setattr__(self, "_cells", np.ascontiguousarray(cells))
        ready = np.ones((n, n_lev - 1), bool)
        if self.solved is not None:
            cell = np.arange(n_lev - 1)
            ready = (cell[None, :] >= self.solved[:, :1]) & (cell[None, :] < self.solved[:, 1:])
        object.__setattr__(self, "_ready", ready.ravel())
        object.__setattr__(self, "_base", np.arange(n) * (n_lev - 1))
        object.__setattr__(self, "_base2", np.tile(self._base, 2))
        # largest grid coordinate whose floor is the last cell (f = 1 there)
        object.__setattr__(self, "_u_max", float(n_lev - 1) - 1e-12 * n_lev)

    @property
    def step(self) -> float:
        return float(self.levels[1] - self.levels[0])

    def calm(self) -> dict[str, np.ndarray]:
        """Quantities at the calm waterline (exact node values)."""
        j = int(np.argmin(np.abs(self.levels)))
        out = {q: self.values[i, :, j] for i, q in enumerate(QUANTITIES)}
        out["area"] = self.area[:, j]
        return out

    # ------------------------------------------------------------------ levels solved on demand
    def ensure(self, lo: np.ndarray, hi: np.ndarray) -> int:
        """Solve the levels ``lo[i] .. hi[i]`` (indices, clipped to the grid) of every station i
        not solved yet, keeping each station's solved range contiguous; one solver call.

        Returns the number of (station, level) pairs solved."""
        if self.solved is None:
            return 0
        n_lev = len(self.levels)
        cur = self.solved
        empty = cur[:, 1] < cur[:, 0]
        lo = np.clip(np.broadcast_to(np.asarray(lo, dtype=np.intp), (len(cur),)), 0, n_lev - 1)
        hi = np.clip(np.broadcast_to(np.asarray(hi, dtype=np.intp), (len(cur),)), 0, n_lev - 1)
        new_lo = np.where(empty, lo, np.minimum(cur[:, 0], lo))
        new_hi = np.where(empty, hi, np.maximum(cur[:, 1], hi))
        grow = np.where(empty, hi >= lo, (new_lo < cur[:, 0]) | (new_hi > cur[:, 1]))
        st, lev = [], []
        for i in np.flatnonzero(grow):
            js = [j for j in range(new_lo[i], new_hi[i] + 1) if empty[i] or not cur[i, 0] <= j <= cur[i, 1]]
            st.extend([i] * len(js))
            lev.extend(js)
        if not st:
            return 0
        st, lev = np.array(st, dtype=np.intp), np.array(lev, dtype=np.intp)
        self.values[_HYDRO_ROWS[:, None], st[None, :], lev[None, :]] = self.solver(st, lev)
        cur[grow, 0], cur[grow, 1] = new_lo[grow], new_hi[grow]
        touched = np.unique(st)
        n_cell = n_lev - 1
        rows = _cell_rows(self.area[touched], self.values[:, touched], self.step,
                          None if self.capped is None else self.capped[touched])
        cells = self._cells.reshape(-1, n_cell, rows.shape[-1])
        cells[touched] = rows
        cell = np.arange(n_cell)
        ready = self._ready.reshape(-1, n_cell)
        ready[touched] = (cell[None, :] >= cur[touched, :1]) & (cell[None, :] < cur[touched, 1:])
        return len(st)

    def ensure_range(self, delta_lo: np.ndarray, delta_hi: np.ndarray) -> int:
        """:meth:`ensure` for waterline offsets ``delta_lo[i] .. delta_hi[i]`` (m) of every station."""
        h, l0 = self.step, float(self.levels[0])
        n_lev = len(self.levels)
        lo = np.floor((np.asarray(delta_lo, dtype=float) - l0) / h + 1e-9)
        hi = np.ceil((np.asarray(delta_hi, dtype=float) - l0) / h - 1e-9)
        # in range before the cast; a NaN offset (a reach the caller could not compute) asks
        # for nothing (lo above the grid, hi below it), never for a garbage index
        lo = np.nan_to_num(np.clip(lo, -1.0, n_lev), nan=n_lev).astype(np.intp)
        hi = np.nan_to_num(np.clip(hi, -1.0, n_lev), nan=-1.0).astype(np.intp)
        return self.ensure(lo, hi)

    def _need(self, j: np.ndarray) -> None:
        """Solve what the cells ``j`` (n_stations,) of a lookup need, with :attr:`MARGIN` levels more."""
        miss = ~self._ready[self._base + j]
        lo = np.where(miss, j - self.MARGIN, self.solved[:, 0])
        hi = np.where(miss, j + 1 + self.MARGIN, self.solved[:, 1])
        self.ensure(lo, hi)

    # ------------------------------------------------------------------ lookups
    def _cell(self, delta: np.ndarray, *, values: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        h = self.levels[1] - self.levels[0]
        u = (delta - self.levels[0]) / h
        j = np.fmin(np.fmax(np.floor(u), 0.0), len(self.levels) - 2).astype(np.intp)  # NaN -> cell 0
        f = u - j
        fc = np.minimum(np.maximum(f, 0.0), 1.0)
        if values and not self._ready[self._base + j].all():
            self._need(j)
        return self._cells[self._base + j], f, fc

    @staticmethod
    def _area(c: np.ndarray, f: np.ndarray, fc: np.ndarray) -> np.ndarray:
        # cubic Hermite inside the grid; beyond it, linear with the end breadth (wall-sided)
        # c[..., k]: any leading axes of the offsets (a whole history, the pressure resistance)
        slope = c[..., 1] + fc * (2.0 * c[..., 2] + 3.0 * fc * c[..., 3])
        area = c[..., 0] + fc * (c[..., 1] + fc * (c[..., 2] + fc * c[..., 3])) + (f - fc) * slope
        return np.maximum(area, 0.0)

    def lookup(self, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Interpolate at waterline offsets ``delta`` (n_stations,) (m).

        Returns
        -------
        area : ndarray (n_stations,)
            Immersed area (m^2), cubic Hermite with slope B (beyond the grid: extrapolated
            linearly with the end breadth, i.e. wall-sided).
        values : ndarray (len(QUANTITIES), n_stations)
            Linear interpolation, held constant beyond the grid.
        """
        c, f, fc = self._cell(delta)
        nq = len(QUANTITIES)
        vals = c[:, 4 : 4 + nq] + fc[:, None] * c[:, 4 + nq :]
        return self._area(c, f, fc), vals.T

    def lookup_many(self, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`lookup` of many rows of offsets ``delta`` (n_rows, n_stations) (m) at once (e.g. a
        whole history): areas (n_rows, n_stations), values (len(QUANTITIES), n_rows, n_stations)."""
        delta = np.atleast_2d(np.asarray(delta, dtype=float))
        if self.solved is not None:  # one solve for every level the rows reach
            self.ensure_range(np.nanmin(delta, axis=0), np.nanmax(delta, axis=0))
        c, f, fc = self._cell(delta, values=False)
        nq = len(QUANTITIES)
        vals = c[..., 4 : 4 + nq] + fc[..., None] * c[..., 4 + nq :]
        return self._area(c, f, fc), np.moveaxis(vals, -1, 0)

    def area_at(self, delta: np.ndarray) -> np.ndarray:
        """Immersed areas only (m^2) at offsets ``delta`` (n_stations,): the Hermite part of :meth:`lookup`."""
        c, f, fc = self._cell(delta, values=False)
        return self._area(c, f, fc)

    def lookup_pair(self, delta: np.ndarray, delta_area: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Quantities at ``delta`` and areas at ``delta_area`` in one gather (the time loop's call).

        Returns
        -------
        area : ndarray (n_stations,)
            Immersed areas at ``delta_area`` (m^2).
        values : ndarray (len(QUANTITIES), n_stations)
            Linear interpolation at ``delta``.
        """
        return self.lookup_grid((np.concatenate([delta, delta_area]) - self.levels[0]) / self.step)

    def lookup_grid(self, u: np.ndarray, *, slope: bool = False):
        """:meth:`lookup_pair` with both offsets given in grid units, u = (delta - levels[0]) / step,
        stacked as ``[u_values (n), u_area (n)]`` (the time loop forms them in one product).

        With ``slope``, also d a33 / d delta (kg/m^2) of the cell, 0 beyond the grid."""
        n = len(self._base)
        uc = np.fmin(np.fmax(u, 0.0), self._u_max)  # fmax drops NaN: a valid cell, the NaN stays in u
        j = uc.astype(np.intp)  # floor, uc >= 0
        fc = uc - j
        rows = self._base2 + j
        if not self._ready[rows[:n]].all():
            self._need(j[:n])
        c = self._cells[rows]
        nq = len(QUANTITIES)
        vals = c[:n, 4 : 4 + nq] + fc[:n, None] * c[:n, 4 + nq :]
        ca, fa, fca = c[n:], u[n:] - j[n:], fc[n:]
        if slope:
            inside = (u[:n] >= 0.0) & (u[:n] <= self._u_max)
            return self._area(ca, fa, fca), vals.T, np.where(inside, c[:n, 4 + nq] / self.step, 0.0)
        return self._area(ca, fa, fca), vals.T

    def out_of_range(self, delta: np.ndarray) -> bool:
        """True if an offset (..., n_stations) lies outside the tabulated levels, except below the
        lowest level at a station already dry there (it stays dry: nothing is lost)."""
        low = (delta < self.levels[0]) & (self.area[:, 0] > 0.0)
        return bool(np.any(low) or np.any(delta > self.levels[-1]))


def build_draft_table(
    hull: Hull,
    *,
    omega_e: float,
    k: float,
    delta_min: float,
    delta_max: float,
    step: float,
    section_solver: SectionSolver,
    solve_range: tuple[np.ndarray, np.ndarray] | None = None,
) -> DraftTable:
    """Tabulate :func:`section_quantities` on levels ``h * j`` covering [delta_min, delta_max].

    Parameters
    ----------
    hull : Hull
    omega_e, k : float
        Encounter frequency (rad/s) and wave number (rad/m).
    delta_min, delta_max : float
        Range of waterline offsets to cover (m), delta_min <= 0 <= delta_max.
    step : float
        Level spacing h (m).
    section_solver : callable
        See :func:`default_section_solver`.
    solve_range : (ndarray, ndarray) (n_stations,), optional
        Offsets (m) between which each station's levels are solved now (the calm waterline
        always); the others are solved when a lookup first needs them. Default: all levels.
    """
    if step <= 0:
        raise ValueError("draft-table step must be positive")
    j0 = int(np.floor(min(delta_min, 0.0) / step))
    j1 = int(np.ceil(max(delta_max, 0.0) / step))
    j1 = max(j1, j0 + 1)
    levels = step * np.arange(j0, j1 + 1, dtype=float)
    n, n_lev = hull.n_stations, len(levels)
    zw0 = np.asarray(hull.waterline_z(), dtype=float)
    # areas and breadths are exact integrals, cheap: at every level at once; levels above a
    # station's deck edge are capped there (module docstring)
    zw, capped = capped_levels(hull, zw0[:, None] + levels[None, :])
    props = [hull.section_integrals(zw[:, jj]) for jj in range(n_lev)]
    area = np.stack([p["area"] for p in props], axis=1)
    values = np.full((len(QUANTITIES), n, n_lev), np.nan)
    values[QUANTITIES.index("breadth")] = np.stack([p["breadth"] for p in props], axis=1)

    def solve(stations: np.ndarray, level_index: np.ndarray) -> np.ndarray:
        return _hydro_quantities(hull, stations, zw[stations, level_index],
                                 values[QUANTITIES.index("breadth"), stations, level_index],
                                 omega_e=omega_e, k=k, section_solver=section_solver)

    solved = np.tile(np.array([0, -1], dtype=np.intp), (n, 1))  # nothing yet
    table = DraftTable(levels=levels, area=area, values=values, omega_e=float(omega_e), k=float(k),
                       solved=solved, solver=solve, capped=capped if capped.any() else None)
    calm = -j0  # index of the level 0
    if solve_range is None:
        table.ensure(np.zeros(n, np.intp), np.full(n, n_lev - 1))
    else:
        lo, hi = (np.broadcast_to(np.asarray(v, dtype=float), (n,)) for v in solve_range)
        table.ensure_range(np.minimum(lo, 0.0), np.maximum(hi, 0.0))
        table.ensure(np.full(n, calm), np.full(n, calm))
    return table


@dataclass
class DirectSections:
    """Same interface as :class:`DraftTable`, recomputing the sections at every call (slow).

    The reference against which the tables converge; selectable in :func:`solver.timedomain.simulate`
    with ``coefficients="direct"``.
    """

    hull: Hull
    omega_e: float
    k: float
    section_solver: SectionSolver
    _calm: dict | None = None

    def calm(self) -> dict[str, np.ndarray]:
        if self._calm is None:
            self._calm = section_quantities(
                self.hull, np.zeros(self.hull.n_stations), omega_e=self.omega_e, k=self.k, section_solver=self.section_solver
            )
        return self._calm

    def lookup(self, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = section_quantities(self.hull, delta, omega_e=self.omega_e, k=self.k, section_solver=self.section_solver)
        return q["area"], np.stack([q[name] for name in QUANTITIES])

    def area_at(self, delta: np.ndarray) -> np.ndarray:
        zw = np.asarray(self.hull.waterline_z(), dtype=float) + np.asarray(delta, dtype=float)
        return self.hull.section_area(zw)

    def lookup_pair(self, delta: np.ndarray, delta_area: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.area_at(delta_area), self.lookup(delta)[1]

    def out_of_range(self, delta: np.ndarray) -> bool:
        return False
