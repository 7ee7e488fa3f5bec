"""2D section hydrodynamics: added mass, damping and radiation potentials of hull sections.

Frank's close-fit source method (W. Frank, "Oscillation of cylinders in or below the free
surface of deep fluids", NSRDC report 2375, 1967): constant-strength pulsating sources on
straight panels of the wetted contour, exact panel integrals of the deep-water Green function
(:mod:`solver.green`), normal-velocity condition at the panel midpoints. Sway and roll are
antisymmetric and heave symmetric in y, so only the port half is solved, with the starboard
half as a mirror image of the same source strengths (+ for heave, - for sway/roll).

Irregular frequencies (where the source formulation has no unique solution, Frank's spikes)
are removed by an extended boundary condition in the spirit of Ohmatsu (1975, Papers of the
Ship Research Institute 48): sources are also put on the interior free surface (the "lid",
``z = 0, |y| < b``), and the potential is required to vanish there. The interior problem then
has Dirichlet conditions on all its boundary and no eigenvalues, while the exterior solution
is unchanged (unique exterior Neumann problem). The lid source strength is
``(phi_z - nu phi) / (2 pi)`` of the interior flow.

Panels are bent to parabolic arcs through the nodes (curvature from neighbouring nodes) for
the ``ln r`` part, which turns the O(h) error of flat panels on curved contours into O(h^2)
(semicircle heave within 0.2 % of Ursell at 24 panels). Corners (box bilge, hard chine,
V keel) get a node of their own, equal panels graded toward them from both sides and straight
panels beside them (:data:`CORNER_TURN`, :func:`resample_contour`): sway-roll reciprocity and
the energy identity then converge like ``h^2`` (B/T = 2 box: 6e-3 and 1.6e-3 at 24 panels,
4.5e-4 and 1.1e-4 at 96). The lid is blended in smoothly between ``nu B_max/2 = 0.8`` and
``1.2``, below every possible irregular frequency (:data:`LID_BLEND`). On very thin sections
(B/T of 100 and more) at very high frequency (``nu b > 1e3``) the lid's few panels no longer
resolve the interior problem and the coefficients scatter by several %; B/T <= 10 is smooth
up to ``nu b = 10`` (measured).

All sections and frequencies are solved in one batch: influence matrices
(section*omega, panel, panel) and one batched ``np.linalg.solve``. The 2D problem does not
depend on forward speed or heading, so a :class:`SectionCache` keyed by a hash of the
contours, frequencies, rho, g, method and panel count lets callers reuse the result.

Low frequencies: 2D heave added mass diverges like ``ln(omega)`` as ``omega -> 0`` (a
pulsating 2D source has no finite static limit), the damping tends to 0 like ``omega``.
Frequencies are clamped to ``nu b >= 1e-6`` (``b`` the waterline half-breadth) with a warning,
so ``omega = 0`` gives large but finite added mass and no NaN.
"""
from __future__ import annotations

import hashlib
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from solver.errors import NonFiniteError, first_non_finite
from solver.green import image_wave_terms, rankine_panel

#: default panels per half contour (body) for the Frank method; see tests/validation for the
#: measured convergence (changes < 0.5 % on halving the panel size at omega^2 B/2g <= 2).
DEFAULT_PANELS = 24
_NU_B_MIN = 1e-6            # low-frequency clamp of nu * b (see module docstring)
_CHUNK = 1 << 16            # complex elements per influence batch (keeps temporaries in cache)


@dataclass(frozen=True)
class SectionSet:
    """2D hydrodynamic coefficients of a set of sections at a set of frequencies.

    Coefficients are per unit length, SI, arrays ``(n_sections, n_omega)``. Roll moments are
    about the point ``(y = 0, z = local waterline)``; ``a24`` is the sway force per unit roll
    (``a42 = a24`` by reciprocity). Time dependence ``e^{+i omega t}``.

    Panels describe the FULL wetted contour: the port half (keel -> waterline) in the first
    ``n_panels`` columns, then its starboard mirror image (keel -> waterline). ``z`` is
    measured from the local waterline (``<= 0``), the unit normal ``(ny, nz)`` points out of
    the body into the fluid. ``phi[j]`` (``j`` = 0 sway, 1 heave, 2 roll) is the radiation
    potential at the panel midpoints for unit velocity amplitude, with ``d phi_j/dn = n_j``
    (``n_2 = ny, n_3 = nz, n_4 = y nz - z ny``), so that
    ``a_kj - i b_kj / omega = -rho * sum(phi_j * n_k * length)``.
    ``abar`` (3, n_s, n_w) is the far-field wave amplitude per unit motion amplitude on each
    side (``b_jj = rho g^2 abar_j^2 / omega^3``). For ``method="lewis"`` the panels and
    potentials are those of the Lewis contour (Frank's method on the Lewis form).
    """

    omega: np.ndarray
    a22: np.ndarray
    b22: np.ndarray
    a33: np.ndarray
    b33: np.ndarray
    a44: np.ndarray
    b44: np.ndarray
    a24: np.ndarray
    b24: np.ndarray
    beam: np.ndarray
    draft: np.ndarray
    area: np.ndarray
    ym: np.ndarray
    zm: np.ndarray
    ny: np.ndarray
    nz: np.ndarray
    length: np.ndarray
    phi: np.ndarray | None
    method: str
    n_panels: int
    warnings: tuple[str, ...] = ()
    abar: np.ndarray | None = None
    a42: np.ndarray | None = None
    b42: np.ndarray | None = None


# ----------------------------------------------------------------------------- geometry
def _clean_contour(y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Drop repeated points and close the contour onto the centreline at the keel."""
    y = np.abs(np.asarray(y, dtype=float))
    z = np.asarray(z, dtype=float)
    keep = np.r_[True, np.hypot(np.diff(y), np.diff(z)) > 1e-12 * (1.0 + np.ptp(z))]
    y, z = y[keep], z[keep]
    if y[0] > 0.0:                       # keel point off the centreline: close horizontally
        y, z = np.r_[0.0, y], np.r_[z[0], z]
    return y, z


#: A contour vertex whose tangent turns by more than this (rad) is a corner (hard chine, box
#: bilge, V keel across the centreline): it gets a node of its own, panels are clustered
#: toward it from both sides, and its curvature is not smeared onto the flat panels beside it.
#: Offsets of rounded bilges turn by < 35 degrees per point (S175: 33 at most).
CORNER_TURN = np.pi / 4


def _turning(prev: np.ndarray, nxt: np.ndarray) -> np.ndarray:
    """Absolute turning angle (rad) between consecutive chord vectors (complex)."""
    return np.abs(np.angle(nxt * np.conj(prev)))


def resample_contour(y: np.ndarray, z: np.ndarray, n: int) -> np.ndarray:
    """``n + 1`` nodes (complex ``y + i z``) along a half contour, cosine-spaced in arc length.

    Cosine spacing concentrates panels at the keel and at the waterline, where the source
    strength varies fastest (waterline: near-field of the free surface). Corners of the input
    (interior vertices turning by more than :data:`CORNER_TURN`) split the contour into
    segments, each cosine-spaced: a node sits on every corner and panels shrink toward it,
    where the source strength is singular (like ``r^{-1/3}`` at a right-angled bilge).
    Without this, a box's bilge fell in the middle of the coarsest panels and sway-roll
    reciprocity missed by 3.4 % at 24 panels (0.6 % with it). A segment of length ``l`` gets
    panels in proportion to ``sqrt(l)``: its first cosine panel is ``l pi^2 / (4 k^2)`` long,
    so the two panels meeting at a corner are equally long. Unequal corner panels (panels in
    proportion to ``l``) left a first-order error: on B/T = 4 and 8 boxes the coefficients
    converged like ``h`` and reciprocity missed by 1-2 % of ``sqrt(a22 a44)`` at 24 panels
    (0.16 % and 0.4 % with equal corner panels, converging like ``h^2``).
    """
    y, z = _clean_contour(y, z)
    d = np.diff(y + 1j * z)
    s = np.r_[0.0, np.cumsum(np.abs(d))]
    corner = np.flatnonzero(_turning(d[:-1], d[1:]) > CORNER_TURN) + 1
    cuts = np.r_[0.0, s[corner], s[-1]]
    if cuts.size - 1 > max(n // 2, 1):          # too many corners for the panels: plain spacing
        cuts = cuts[[0, -1]]
    weight = np.sqrt(np.diff(cuts))       # equal first panels either side of a corner (docstring)
    share = n * weight / weight.sum()
    per = np.maximum(np.floor(share).astype(int), 1)
    while per.sum() > n:                           # largest remainder, at least one per segment
        per[np.argmax(np.where(per > 1, per - share, -np.inf))] -= 1
    while per.sum() < n:
        per[np.argmax(share - per)] += 1
    t = np.concatenate([[0.0]] + [a + (b - a) * 0.5 * (1.0 - np.cos(np.pi * np.arange(1, k + 1) / k))
                                  for a, b, k in zip(cuts[:-1], cuts[1:], per)])
    t[-1] = s[-1]
    return np.interp(t, s, y) + 1j * np.interp(t, s, z)


def section_properties(y: np.ndarray, z: np.ndarray) -> tuple[float, float, float]:
    """Beam at the waterline, draft and wetted area of a half contour (z <= 0 to 0)."""
    y, z = _clean_contour(y, z)
    area = 2.0 * np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(z))    # trapezoidal, both sides
    return 2.0 * y[-1], -float(np.min(z)), float(abs(area))


def _degenerate(y: np.ndarray, z: np.ndarray) -> bool:
    if y.size < 2 or not np.all(np.isfinite(y)) or not np.all(np.isfinite(z)):
        return True
    beam, draft, area = section_properties(y, z)
    scale = max(beam, draft, 1e-300)
    return beam <= 1e-6 * scale or draft <= 1e-6 * scale or area <= 1e-8 * scale**2 \
        or np.max(np.abs(y)) <= 1e-9


# ----------------------------------------------------------------------------- influence
_GX, _GW = np.polynomial.legendre.leggauss(8)
#: Gauss points on the two halves of a panel (t in (0, 1), never the midpoint t = 1/2)
_T_Q = np.r_[0.25 * (_GX + 1.0), 0.5 + 0.25 * (_GX + 1.0)]
_W_Q = np.r_[0.25 * _GW, 0.25 * _GW]


def _panel_curvature(nodes: np.ndarray) -> np.ndarray:
    """Signed curvature (1/m) of each panel from circles through consecutive nodes.

    Positive where the contour turns toward the body (convex). The keel node uses the mirror
    image of its neighbour, the waterline node its one-sided neighbour. A panel takes the mean
    of its end nodes' curvatures, except that a corner node (turning by more than
    :data:`CORNER_TURN`) contributes nothing: the panels beside a box bilge or a V keel are
    straight, and bending them by the corner's circle (as before) bowed them out by up to
    L/8 and spoilt reciprocity and the roll energy identity (1e-2 of the peak at 24 panels on
    a B/T = 2 box; 1e-3 with straight panels there). ``|kappa L|`` is limited to 1.
    """
    ext = np.concatenate([-np.conj(nodes[:, 1:2]), nodes], axis=1)
    a, b, c = ext[:, :-2], ext[:, 1:-1], ext[:, 2:]
    cross = ((b - a).conj() * (c - b)).imag
    denom = np.abs(b - a) * np.abs(c - b) * np.abs(c - a)
    k_node = np.where(denom > 0, 2.0 * cross / np.where(denom > 0, denom, 1.0), 0.0)
    smooth = _turning(b - a, c - b) <= CORNER_TURN
    k_node = np.concatenate([k_node, k_node[:, -1:]], axis=1)      # (n_s, n+1)
    smooth = np.concatenate([smooth, smooth[:, -1:]], axis=1)
    w_a, w_b = smooth[:, :-1].astype(float), smooth[:, 1:].astype(float)
    kappa = (w_a * k_node[:, :-1] + w_b * k_node[:, 1:]) / np.maximum(w_a + w_b, 1.0)
    L = np.abs(np.diff(nodes, axis=1))
    return np.clip(kappa * L, -1.0, 1.0) / np.where(L > 0, L, 1.0)


def _curved_rankine(geo: "_Geometry"):
    """``ln r`` influence of the curved body panels (port and starboard mirror) at the
    body collocation points: potential (n_s, n, 2n) and normal derivative (n_s, n, 2n).

    Gauss quadrature on the parabolic arcs; the potential is the analytic chord integral
    plus a quadrature of the (bounded) arc-minus-chord difference.
    """
    n = geo.n
    sa, sb = geo.nodes[:, :-1], geo.nodes[:, 1:]
    t = _T_Q[None, None, :]
    off = geo.bulge[:, :, None]
    chord = sa[:, :, None] + t * (sb - sa)[:, :, None]
    arc = chord + off * (t * (1.0 - t))
    ds = np.abs((sb - sa)[:, :, None] + off * (1.0 - 2.0 * t))
    # starboard mirror y -> -y
    arc = np.concatenate([arc, -np.conj(arc)], axis=1)               # (n_s, 2n, q)
    chord = np.concatenate([chord, -np.conj(chord)], axis=1)
    ds = np.concatenate([ds, ds], axis=1)
    L = np.concatenate([geo.length, geo.length], axis=1)
    x = geo.zeta_b[:, :, None, None]
    d = x - arc[:, None]                                              # (n_s, n, 2n, q)
    nrm = geo.normal[:, :, None, None]
    r2 = (d * d.conj()).real
    dn = np.sum((d * nrm.conj()).real / r2 * ds[:, None] * _W_Q, axis=-1)
    idx = np.arange(n)
    dn[:, idx, idx] += np.pi             # own panel, limit from the fluid side (jump pi sigma)
    # potential: analytic chord part + quadrature of the arc correction; on the own panel
    # the chord reference is taken at the chord midpoint so that the difference is bounded
    ends_a = np.concatenate([sa, -np.conj(sa)], axis=1)
    ends_b = np.concatenate([sb, -np.conj(sb)], axis=1)
    R, _ = rankine_panel(x[..., 0], ends_a[:, None, :], ends_b[:, None, :])
    xc = np.broadcast_to(x, d.shape).copy()
    xc[:, idx, idx, :] = geo.chord_mid[:, :, None]
    Lh = geo.length
    R[:, idx, idx] = Lh * (np.log(Lh / 2.0) - 1.0)
    corr = 0.5 * np.log(r2) * ds[:, None] - np.log(np.abs(xc - chord[:, None])) * L[:, None, :, None]
    return R + np.sum(corr * _W_Q, axis=-1), dn


@dataclass
class _Geometry:
    """Port-half panels (body + lid) of a batch of sections, and all source panels."""

    nodes: np.ndarray        # (n_s, n+1) body nodes keel -> waterline
    lid: np.ndarray          # (n_s, m+1) lid nodes waterline -> centre
    zeta_b: np.ndarray = field(init=False)
    zeta_l: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.zeta_l = 0.5 * (self.lid[:, 1:] + self.lid[:, :-1]).real + 0j
        d = np.diff(self.nodes, axis=1)
        self.length = np.abs(d)
        self.tau_b = d / self.length
        self.normal = -1j * self.tau_b                  # fluid on the right of keel -> wl
        # Curved (parabolic) body panels through the nodes: flat panels on a curved contour
        # leave an O(h) error in the normal-velocity operator (each polygon corner is a weak
        # singularity); bending the panels by the local curvature restores O(h^2).
        self.chord_mid = 0.5 * (self.nodes[:, 1:] + self.nodes[:, :-1])
        self.bulge = self.normal * _panel_curvature(self.nodes) * self.length**2 / 2.0
        self.zeta_b = self.chord_mid + self.bulge / 4.0      # arc midpoints: collocation
        # Source end points: port body, starboard body, port lid, starboard lid (mirror
        # y -> -y is s -> -conj(s)). Panels join consecutive end points of each group.
        groups = [self.nodes, -np.conj(self.nodes), self.lid, -np.conj(self.lid)]
        self.ends = np.concatenate(groups, axis=1)
        sizes = [g.shape[1] for g in groups]
        starts = np.cumsum([0] + sizes[:-1])
        self.ia = np.concatenate([st + np.arange(sz - 1) for st, sz in zip(starts, sizes)])
        self.ib = self.ia + 1
        sa, sb = self.ends[:, self.ia], self.ends[:, self.ib]
        self.tau = (sb - sa) / np.abs(sb - sa)
        self.field = np.concatenate([self.zeta_b, self.zeta_l], axis=1)

    @property
    def n(self) -> int:
        return self.nodes.shape[1] - 1

    @property
    def m(self) -> int:
        return max(self.lid.shape[1] - 1, 0)


def _take(x: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``x[..., idx]``; ``np.take`` is about 10x faster than fancy indexing on the last axis."""
    return np.take(x, idx, axis=-1)


def _panel_diff(x: np.ndarray, geo: "_Geometry") -> np.ndarray:
    """End-point values (..., n_ends) -> panel differences ``x[b] - x[a]`` (..., n_src)."""
    return _take(x, geo.ib) - _take(x, geo.ia)


def _static_influence(geo: _Geometry):
    """Frequency-independent parts: ``ln r`` panel integrals and the image term ``-ln r1``.

    Returns ``pot`` (n_s, n+m, n_src) real potentials at all field points and ``dn``
    (n_s, n, n_src) real normal derivatives at the body midpoints.
    """
    sa, sb = geo.ends[:, geo.ia], geo.ends[:, geo.ib]
    fld = geo.field[:, :, None]
    R, dR = rankine_panel(fld, sa[:, None, :], sb[:, None, :])
    n = geo.n
    nrm = (geo.normal[:, :, None])
    dn_r = (nrm * dR[:, :n]).real
    # body rows x body panels (port + starboard): curved panels
    R_c, dn_c = _curved_rankine(geo)
    R[:, :n, :2 * n] = R_c
    dn_r[:, :, :2 * n] = dn_c
    # image -ln r1: antiderivative -(u ln u - u) in u = zeta - conj(s), |ds| = -tau du
    u = fld - np.conj(geo.ends)[:, None, :]
    log_u = np.log(1j * u) - 0.5j * np.pi
    anti = -(u * log_u - u)
    tau = geo.tau[:, None, :]
    pot_i = (-tau * _panel_diff(anti, geo)).real
    dn_i = (nrm * tau * _panel_diff(log_u[:, :n], geo)).real
    log_iu = np.log(1j * u)
    return R + pot_i, dn_r + dn_i, log_iu, _panel_diff(log_iu, geo)


def _wave_influence(geo: _Geometry, nu: np.ndarray, sec: np.ndarray, log_iu: np.ndarray,
                    dlog_iu: np.ndarray):
    """Frequency-dependent parts for a batch of (section index ``sec``, wave number ``nu``).

    Returns complex ``pot`` (B, n+m, n_src) and ``dn`` (B, n, n_src).

    With ``z = -i nu u = z_f - z_s`` (``z_f = -i nu zeta``, ``z_s = -i nu conj(s)``) the factor
    ``e^z = e^{z_f} e^{-z_s}`` separates into field and source-end factors and
    ``ln(-z) = ln nu + ln(i u)`` reuses the frequency-independent ``ln(i u)``: the only work
    per (field point, end point, frequency) is the series / fraction of :func:`wave_f`.
    """
    from solver.green import wave_f   # local: keeps the import list of this module short

    n = geo.n
    ia, ib = geo.ia, geo.ib
    nu_b = nu[:, None, None]
    z_f = -1j * nu[:, None] * geo.field[sec]                       # (B, F)
    z_s = -1j * nu[:, None] * np.conj(geo.ends[sec])               # (B, E)
    e_f, e_s = np.exp(z_f), np.exp(-z_s)
    f = wave_f(z_f[:, :, None] - z_s[:, None, :],
               np.log(nu)[:, None, None] + log_iu[sec], e_f[:, :, None] * e_s[:, None, :])
    df = _panel_diff(f, geo)                                         # (B, F, P)
    de = e_f[:, :, None] * (e_s[:, ib] - e_s[:, ia])[:, None, :]    # e^z differences, separable
    tau = geo.tau[sec][:, None, :]
    # potentials: Re[-tau dP_int] with P_int wave part -(2i/nu)(f + ln(iu)),  Q_int = (2 pi i/nu) e^z
    pot = ((2j / nu_b) * tau * (df + dlog_iu[sec])).real \
        + 1j * ((-2j * np.pi / nu_b) * tau * de).real
    nt = geo.normal[sec][:, :, None] * tau
    dn = (2.0 * nt * df[:, :n]).real + 1j * (-2.0 * np.pi * nt * de[:, :n]).real
    return pot, dn


def _far_field(geo: _Geometry, nu: np.ndarray, sec: np.ndarray) -> np.ndarray:
    """``int e^{i nu conj(s)} |ds|`` per source panel (B, n_src): far-field wave factor.

    At ``y -> +inf`` a unit source panel gives ``2 pi i e^{nu z} e^{-i nu y}`` times this.
    """
    e = np.exp(1j * nu[:, None] * np.conj(geo.ends[sec]))
    tau = geo.tau[sec]
    return (e[:, geo.ib] - e[:, geo.ia]) / (1j * nu[:, None] * np.conj(tau))


# ----------------------------------------------------------------------------- solver
def _lid_nodes(nodes: np.ndarray, m: int) -> np.ndarray:
    """Uniform lid nodes from the waterline (y = b) to the centreline, ``z = 0``."""
    b = nodes[:, -1].real
    lid_t = 1.0 - np.arange(m + 1) / max(m, 1)
    return (b[:, None] * lid_t[None, :] + 0j) if m > 0 else np.zeros((nodes.shape[0], 0), complex)


def _body_block(static: tuple, n: int) -> tuple:
    """The body rows and body columns of :func:`_static_influence` of a lid geometry: the
    static influence of the same sections without the lid (same panels, same end points)."""
    pot, dn, log_iu, dlog_iu = static
    return pot[:, :n, :2 * n], dn[:, :, :2 * n], log_iu[:, :n, :2 * (n + 1)], dlog_iu[:, :n, :2 * n]


def _solve_batches(geo: _Geometry, nu_all: np.ndarray, sec_all: np.ndarray, rho: float,
                   static: tuple | None = None):
    """Solve the sym (heave) and antisym (sway, roll) systems for (section, nu) pairs.

    ``static`` is :func:`_static_influence` of ``geo`` when the caller has it already.

    Returns ``c`` (3, 3, B), ``phi`` (3, B, n), ``abar`` (3, B) for the B pairs given.
    """
    n, m = geo.n, geo.m
    pot_s, dn_s, log_iu, dlog_iu = _static_influence(geo) if static is None else static
    n_b = nu_all.size
    per = max(1, _CHUNK // ((n + m) * geo.ends.shape[1]))
    c = np.zeros((3, 3, n_b), complex)
    phi = np.zeros((3, n_b, n), complex)
    abar = np.zeros((3, n_b))
    cols_port = np.r_[np.arange(n), 2 * n + np.arange(m)]        # source column blocks
    cols_stbd = np.r_[n + np.arange(n), 2 * n + m + np.arange(m)]
    ym, zm = geo.zeta_b.real, geo.zeta_b.imag
    nrm_y, nrm_z = geo.normal.real, geo.normal.imag
    n_modes = np.stack([nrm_y, nrm_z, ym * nrm_z - zm * nrm_y])          # (3, n_s, n)
    for start in range(0, n_b, per):      # chunks bound the memory of the influence arrays
        sl = slice(start, min(start + per, n_b))
        sec, nu = sec_all[sl], nu_all[sl]
        pot_w, dn_w = _wave_influence(geo, nu, sec, log_iu, dlog_iu)
        pot = pot_s[sec] + pot_w                                        # (B, n+m, n_src)
        dn = dn_s[sec] + dn_w                                           # (B, n, n_src)
        # lid rows: d(phi)/dz = 0 below the lid, i.e. nu*phi - 2 pi sigma_lid = 0 (the lid
        # sources' own jump), divided by 2 pi
        lid_rows = (nu[:, None, None] / (2.0 * np.pi)) * pot[:, n:, :]
        lid_rows[:, np.arange(m), 2 * n + np.arange(m)] -= 1.0
        rows = np.concatenate([dn, lid_rows], axis=1)
        ff = _far_field(geo, nu, sec)                                   # (B, n_src)
        wl = geo.length[sec]
        for parity, modes in ((+1.0, (1,)), (-1.0, (0, 2))):
            A = _take(rows, cols_port) + parity * _take(rows, cols_stbd)
            rhs = np.zeros((A.shape[0], n + m, len(modes)), complex)
            for i, j in enumerate(modes):
                rhs[:, :n, i] = n_modes[j][sec]
            sigma = np.linalg.solve(A, rhs)
            P = _take(pot[:, :n], cols_port) + parity * _take(pot[:, :n], cols_stbd)
            ph = P @ sigma                                              # (B, n, modes)
            far = ff[:, cols_port, None] + parity * ff[:, cols_stbd, None]
            amp = 2.0 * np.pi * np.abs(np.sum(sigma * far, axis=1))    # |phi| far, unit velocity
            for i, j in enumerate(modes):
                phi[j, sl] = ph[..., i]
                abar[j, sl] = nu * amp[:, i]
                for k in modes:     # full contour = 2 x port half for same-parity modes
                    c[k, j, sl] = -rho * 2.0 * np.sum(ph[..., i] * n_modes[k][sec] * wl, axis=1)
    return c, phi, abar


#: The lid is blended in between these values of nu * B_max / 2: every irregular frequency
#: lies above pi/2 (the interior Dirichlet-sloshing eigenvalue is at least pi/B_max by domain
#: monotonicity; B/T = 2 box: 1.71), and below it the plain method is the more accurate one.
LID_BLEND = (0.8, 1.2)


def frank_coefficients(nodes: np.ndarray, omega: np.ndarray, *, rho: float = 1025.0,
                       g: float = 9.80665, n_lid: int | None = None):
    """Frank close-fit solution for port half contours already resampled to panels.

    Parameters
    ----------
    nodes : complex (n_s, n+1), panel nodes ``y + i z`` keel -> waterline (m), ``z <= 0``.
    omega : (n_s, n_w) rad/s, > 0 (clamp before).
    rho, g : water density (kg/m^3) and gravity (m/s^2).
    n_lid : panels on the interior free surface of each half (irregular-frequency removal);
        default ``max(4, n // 3)``; 0 switches the removal off (pure Frank 1967). The lid
        solution is used above ``nu B_max/2 = 1.2``, the plain one below 0.8, and a smooth
        blend of the two (both approximate the same exterior solution) in between.

    Returns
    -------
    dict with ``c`` (3, 3, n_s, n_w) complex ``a_kj - i b_kj/omega`` (k, j: sway, heave, roll),
    ``phi`` (3, n_s, n_w, n) port-half potentials, ``abar`` (3, n_s, n_w), ``geometry``.
    """
    nodes = np.asarray(nodes, dtype=complex)
    n_s, n1 = nodes.shape
    n = n1 - 1
    m = max(4, n // 3) if n_lid is None else int(n_lid)
    n_w = omega.shape[1]
    nu_all = (omega**2 / g).ravel()
    sec_all = np.repeat(np.arange(n_s), n_w)
    half_max = np.max(np.abs(nodes.real), axis=1)
    x = (nu_all * half_max[sec_all] - LID_BLEND[0]) / (LID_BLEND[1] - LID_BLEND[0])
    weight = np.clip(x, 0.0, 1.0) ** 2 * (3.0 - 2.0 * np.clip(x, 0.0, 1.0))   # smoothstep
    if m == 0:
        weight[:] = 0.0
    c = np.zeros((3, 3, n_s * n_w), complex)
    phi = np.zeros((3, n_s * n_w, n), complex)
    abar = np.zeros((3, n_s * n_w))
    geo0 = _Geometry(nodes, _lid_nodes(nodes, 0))
    plain, lidded = weight < 1.0, weight > 0.0
    geo_l = _Geometry(nodes, _lid_nodes(nodes, m)) if m and lidded.any() else None
    static_l = _static_influence(geo_l) if geo_l is not None else None
    static_0 = None
    if plain.any():      # the plain geometry's panels are the lid geometry's body panels
        static_0 = _body_block(static_l, n) if static_l is not None else _static_influence(geo0)
    for geo, static, sel, wsel in ((geo0, static_0, plain, 1.0 - weight),
                                   (geo_l, static_l, lidded, weight)):
        if geo is None or not sel.any():
            continue
        ci, phii, ai = _solve_batches(geo, nu_all[sel], sec_all[sel], rho, static)
        wv = wsel[sel]
        c[..., sel] += wv * ci
        phi[:, sel] += wv[:, None] * phii
        abar[:, sel] += wv * ai
    return {"c": c.reshape(3, 3, n_s, n_w), "phi": phi.reshape(3, n_s, n_w, n),
            "abar": abar.reshape(3, n_s, n_w), "geometry": geo0}


def _coefficient_set(nodes: np.ndarray, omega: np.ndarray, omega_eff: np.ndarray,
                     valid: np.ndarray, props: np.ndarray, rho: float, g: float,
                     method: str, warnings: list[str], n_lid: int | None) -> SectionSet:
    res = frank_coefficients(nodes, omega_eff, rho=rho, g=g, n_lid=n_lid)
    c, phi_h, abar = res["c"], res["phi"], res["abar"]
    geo: _Geometry = res["geometry"]
    mask = valid[:, None]
    a = np.where(mask, c.real, 0.0)
    bb = np.where(mask, -omega_eff * c.imag, 0.0)
    # full contour: port half then its starboard mirror (sway/roll potentials change sign)
    sign = np.array([-1.0, 1.0, -1.0])[:, None, None, None]
    phi = np.concatenate([phi_h, sign * phi_h], axis=-1) * mask[None, :, :, None]
    zb = geo.zeta_b
    L = geo.length
    vm = valid[:, None]
    return SectionSet(
        omega=np.asarray(omega[0] if omega.ndim == 2 else omega, float),
        a22=a[0, 0], b22=bb[0, 0], a33=a[1, 1], b33=bb[1, 1], a44=a[2, 2], b44=bb[2, 2],
        a24=a[0, 2], b24=bb[0, 2], a42=a[2, 0], b42=bb[2, 0],
        beam=props[:, 0], draft=props[:, 1], area=props[:, 2],
        ym=np.where(vm, np.concatenate([zb.real, -zb.real], 1), 0.0),
        zm=np.where(vm, np.concatenate([zb.imag, zb.imag], 1), 0.0),
        ny=np.where(vm, np.concatenate([geo.normal.real, -geo.normal.real], 1), 0.0),
        nz=np.where(vm, np.concatenate([geo.normal.imag, geo.normal.imag], 1), 0.0),
        length=np.where(vm, np.concatenate([L, L], 1), 0.0),
        phi=phi, method=method, n_panels=geo.n, warnings=tuple(warnings),
        abar=np.where(valid[None, :, None], abar, 0.0))


def _clamped_omega(omega: np.ndarray, half_beam: np.ndarray, g: float,
                   warnings: list[str]) -> np.ndarray:
    nu_min = _NU_B_MIN / np.maximum(half_beam, 1e-12)
    w_min = np.sqrt(nu_min * g)[:, None]
    if np.any(omega <= 0.0) or np.any(omega[None, :] < w_min):
        warnings.append(f"omega below the 2D low-frequency limit (nu*b < {_NU_B_MIN:g}) "
                        "clamped: 2D added mass diverges logarithmically as omega -> 0")
    return np.maximum(omega[None, :], w_min)


def compute_sections(contours: Sequence[tuple[np.ndarray, np.ndarray]], omega,
                     *, rho: float = 1025.0, g: float = 9.80665, method: str = "frank",
                     n_panels: int | None = None, cache: "SectionCache | None" = None,
                     n_lid: int | None = None, check_finite: bool = True) -> SectionSet:
    """Added mass, damping and radiation potentials of 2D sections at all frequencies.

    Parameters
    ----------
    contours : sequence of ``(y, z)`` half contours keel -> waterline (m), ``z`` from the
        local waterline (``z <= 0``, last point ``z = 0``), ``y >= 0``.
    omega : (n_w,) rad/s. Values at or near 0 are clamped (module docstring, warning).
    rho, g : kg/m^3, m/s^2.
    method : ``"frank"`` (close-fit on the given contour) or ``"lewis"`` (Frank's method on
        the Lewis form with the same beam, draft and area, :mod:`solver.lewis`).
    n_panels : body panels per half contour (default :data:`DEFAULT_PANELS`).
    cache : optional :class:`SectionCache`; a hit returns the stored result.
    n_lid : interior free-surface panels per half (irregular-frequency removal); 0 = off.
    check_finite : raise :class:`solver.errors.NonFiniteError` naming the section (as
        ``/hull/stations/<i>/offsets``: contour i is station i, as in the strip theory) if a
        coefficient or potential is NaN or infinite; callers whose contours are not the
        stations in order (the draft tables) pass False and check with their own names.

    Returns
    -------
    SectionSet. Dry or degenerate sections (zero breadth, draft or area) give zero
    coefficients and potentials and a warning, never NaN.
    """
    n = DEFAULT_PANELS if n_panels is None else int(n_panels)
    if method not in ("frank", "lewis"):
        raise ValueError(f"method must be 'frank' or 'lewis', not {method!r}")
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    contours = [(np.asarray(y, float), np.asarray(z, float)) for y, z in contours]
    key = None
    if cache is not None:
        key = cache.key(contours, omega, rho, g, method, n, n_lid)
        hit = cache.get(key)
        if hit is not None:
            return hit
    warnings: list[str] = []
    nodes = np.empty((len(contours), n + 1), complex)
    props = np.zeros((len(contours), 3))
    valid = np.ones(len(contours), bool)
    for i, (y, z) in enumerate(contours):       # per-section geometry prep: cheap, O(points)
        if check_finite and not (np.isfinite(y).all() and np.isfinite(z).all()):
            raise NonFiniteError(f"/hull/stations/{i}/offsets", f"2D section hydrodynamics ({method}): the "
                                 f"wetted contour of station {i} has non-finite points (from the stage before)")
        if _degenerate(y, z):
            valid[i] = False
            warnings.append(f"section {i}: dry or degenerate (zero breadth, draft or area): "
                            "zero coefficients")
            th = np.linspace(0.0, 0.5 * np.pi, 9)        # stand-in, results masked to 0
            y, z = np.sin(th), -np.cos(th)
        else:
            props[i] = section_properties(y, z)
        if method == "lewis":
            from solver.lewis import lewis_contour

            if valid[i]:
                y, z, note = lewis_contour(*props[i])
                if note:
                    warnings.append(f"section {i}: {note}")
        nodes[i] = resample_contour(y, z, n)
    omega_eff = _clamped_omega(omega, nodes[:, -1].real, g, warnings)
    result = _coefficient_set(nodes, omega[None, :].repeat(len(contours), 0), omega_eff,
                              valid, props, rho, g, method, warnings, n_lid)
    result = _replace_omega(result, omega)
    if check_finite:
        bad = first_non_finite(finite_fields(result))
        if bad is not None:
            name, (i, *rest) = bad
            raise NonFiniteError(f"/hull/stations/{i}/offsets", non_finite_message(
                f"station {i}", name, omega[rest[0]] if name in SECTION_COEFFICIENTS else None, method))
    if cache is not None:
        cache.put(key, result)
    return result


#: The SectionSet fields (n_sections, n_omega) that the strip theory and the draft tables read.
SECTION_COEFFICIENTS = ("a22", "b22", "a33", "b33", "a44", "b44", "a24", "b24", "a42", "b42")


def finite_fields(result: SectionSet) -> dict[str, np.ndarray]:
    """The arrays of a result whose first axis is the section, for :func:`first_non_finite`:
    coefficients, panel geometry, far-field amplitudes (moved to section-first) and potentials."""
    out = {name: getattr(result, name) for name in SECTION_COEFFICIENTS}
    out.update({name: getattr(result, name) for name in ("ym", "zm", "ny", "nz", "length")})
    if result.abar is not None:
        out["abar"] = np.moveaxis(result.abar, 0, 1)
    if result.phi is not None:
        out["phi"] = np.moveaxis(result.phi, 0, 1)
    return out


def non_finite_message(where: str, name: str, omega: float | None, method: str) -> str:
    """What a client is told when the section solver gives NaN or infinity for a section."""
    at = f" at omega = {omega:.4g} rad/s" if omega is not None else ""
    return (f"2D section hydrodynamics ({method}): {where} gave a non-finite {name}{at}: its wetted "
            "contour touches or folds onto itself (a collocation point on another panel's node); "
            "check the station's offsets from keel to deck")


def _replace_omega(result: SectionSet, omega: np.ndarray) -> SectionSet:
    from dataclasses import replace

    return replace(result, omega=omega.copy())


class SectionCache:
    """In-memory LRU cache of :class:`SectionSet` results.

    The key is a SHA-256 of the contours (bytes of the float arrays), the frequencies, rho,
    g, method and panel counts: the 2D problem does not depend on speed or heading, so one
    entry serves every speed and heading of a hull.
    """

    def __init__(self, max_entries: int = 32) -> None:
        self._store: OrderedDict[str, SectionSet] = OrderedDict()
        self.max_entries = max_entries
        self.hits = 0
        self.misses = 0

    @staticmethod
    def key(contours, omega, rho, g, method, n_panels, n_lid=None) -> str:
        h = hashlib.sha256()
        h.update(repr((float(rho), float(g), str(method), int(n_panels), n_lid,
                       len(contours))).encode())
        h.update(np.ascontiguousarray(omega, dtype=float).tobytes())
        for y, z in contours:
            h.update(np.ascontiguousarray(y, dtype=float).tobytes())
            h.update(b"|")
            h.update(np.ascontiguousarray(z, dtype=float).tobytes())
            h.update(b"#")
        return h.hexdigest()

    def get(self, key: str) -> SectionSet | None:
        if key in self._store:
            self._store.move_to_end(key)
            self.hits += 1
            return self._store[key]
        self.misses += 1
        return None

    def put(self, key: str, value: SectionSet) -> None:
        self._store[key] = value
        self._store.move_to_end(key)
        while len(self._store) > self.max_entries:
            self._store.popitem(last=False)

    def __len__(self) -> int:
        return len(self._store)
