"""Wave exciting forces of strip theory: Froude-Krylov plus diffraction (STF 1970 section 5).

Incident wave (DESIGN.md): zeta = zeta_a cos(w_e t - k x cos b - k y sin b) in body axes, deep
water, potential phi_I = (i g / w) e^{k z} e^{-i k (x cos b + y sin b)} per unit amplitude
(time factor e^{i w_e t}; x from the centre of gravity so that phases refer to the crest at G).

* Froude-Krylov (STF eq. 36): the incident pressure p_I = rho g e^{kz} e^{-ik(x cos b + y sin b)}
  integrated over each wetted contour, f_j = -int_C p_I n_j dl (n out of the body).
* Diffraction (STF eq. 37-38, "h_j"): by Green's second identity in each strip,
  int_C phi_D n_j dl = int_C psi_j d(phi_D)/dn dl = -int_C psi_j d(phi_I)/dn dl, with psi_j the 2D
  radiation potential of unit normal velocity at the encounter frequency and
  d(phi_I)/dn = i w e^{kz} e^{-ik(x cos b + y sin b)} (n_z - i sin b n_y). Hence

      I_j(x) = -i w e^{-ik x cos b} int_C psi_j e^{kz} e^{-ik y sin b} (n_z - i sin b n_y) dl

  and, with p_D = -rho (i w_e - U d/dx) phi_D integrated by parts along x as for the radiation
  forces (see :mod:`solver.strip_coefficients`),

      F_j^D = rho int (i w_e N_j - U m_j) I_j dx + rho U N_j(x_A) I_j(x_A)   (end term optional).

Sums over the full wetted contour are written as port-half sums with even/odd weights
(:class:`Panels`), valid for any heading.
Surge (not part of STF): Froude-Krylov on the sectional areas, F_1 = -int_V dp_I/dx dV, times
1 + A11 / (rho V) for its diffraction part (G.I. Taylor's long-wave relation), with the customary
rough surge added mass A11 of 5 % of the mass (slender ship: A11 of a few per cent of m), no
damping and no coupling. The moment of the longitudinal Froude-Krylov force about G (the n_1 part
of n_5, which STF's slender-body n_5 = -x n_3 drops) is added to the pitch moment so that it
matches the rho g V (KB - KG) term of C55: pitch then tends to the wave slope for any KG.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .blocking import BLOCK_BYTES, blocks
from .filon import phase_weights
from .strip_coefficients import BASE_MODE, LEVER_ALPHA, LEVER_BETA, mode_factors

__all__ = [
    "Panels",
    "IncidentTerms",
    "incident_terms",
    "froude_krylov_sectional",
    "diffraction_weights",
    "potential_sums",
    "diffraction_sectional",
    "surge_froude_krylov",
    "surge_froude_krylov_moments",
    "assemble_exciting",
]


@dataclass(frozen=True)
class Panels:
    """Panel midpoints of the PORT HALF of each wetted contour (keel -> waterline).

    The starboard half is the mirror image (y, n_y, n_4 change sign). Heave-type integrands
    are even in y, sway/roll-type odd, and the radiation potentials psi_2, psi_4 are odd and
    psi_3 even (:class:`solver.sections.SectionSet`), so every full-contour sum is written as a
    sum over the port half with real "even" and "odd" weights (half the work, no complex exp).

    Attributes
    ----------
    ym, zm : ndarray (n_sec, n_p)
        Midpoints (m); y >= 0, z from the local waterline (<= 0).
    ny, nz : ndarray (n_sec, n_p)
        Unit normals out of the body into the fluid.
    length : ndarray (n_sec, n_p)
        Panel lengths (m); 0 for dry sections.
    """

    ym: np.ndarray
    zm: np.ndarray
    ny: np.ndarray
    nz: np.ndarray
    length: np.ndarray

    @property
    def n4(self) -> np.ndarray:
        """Roll normal about the waterline point, y n_z - z n_y."""
        return self.ym * self.nz - self.zm * self.ny


@dataclass(frozen=True)
class IncidentTerms:
    """e^{kz} dl, cos(k y sin b), sin(k y sin b) on the port-half panels, (n_sec, n_h, n_w, n_p)."""

    ezl: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    sin_beta: np.ndarray  # (n_h,)


def incident_terms(p: Panels, k: np.ndarray, beta: np.ndarray) -> IncidentTerms:
    """The incident-wave factors e^{kz} e^{-i k y sin b} dl = ezl (cos - i sin) on each panel."""
    sb = np.sin(beta)
    ezl = np.exp(k[None, None, :, None] * p.zm[:, None, None, :]) * p.length[:, None, None, :]
    arg = k[None, None, :, None] * sb[None, :, None, None] * p.ym[:, None, None, :]
    ezl = np.broadcast_to(ezl, arg.shape)
    return IncidentTerms(ezl=ezl, cos=np.cos(arg), sin=np.sin(arg), sin_beta=sb)


def froude_krylov_sectional(p: Panels, inc: IncidentTerms, rho: float, g: float) -> np.ndarray:
    """Sectional Froude-Krylov forces f_j = -rho g int_C e^{kz} e^{-iky sin b} n_j dl (full contour).

    Over both halves: heave 2 cos(k y sin b) n_z, sway/roll -2i sin(k y sin b) n_{2,4}.

    Returns
    -------
    ndarray complex (3, n_sec, n_h, n_w)
        Sway (N/m), heave (N/m), roll about the waterline point (N m/m) per unit wave
        amplitude, without the e^{-i k x cos b} factor.
    """
    ny, nz, n4 = (a[:, None, None, :] for a in (p.ny, p.nz, p.n4))
    es = inc.ezl * inc.sin
    f2 = 2j * rho * g * np.sum(es * ny, axis=-1)
    f3 = -2.0 * rho * g * np.sum(inc.ezl * inc.cos * nz, axis=-1)
    f4 = 2j * rho * g * np.sum(es * n4, axis=-1)
    return np.stack([f2, f3, f4])


def diffraction_weights(p: Panels, inc: IncidentTerms) -> tuple[np.ndarray, np.ndarray]:
    """Real weights of the port-half potentials in int_C psi_j e^{kz} e^{-iky sin b}(n_z - i sin b n_y) dl.

    Returns
    -------
    even, odd : ndarray (n_sec, n_h, n_w, n_p)
        ``even`` = 2 e^{kz} (cos n_z - sin b sin n_y) dl multiplies psi_3;
        the sway/roll potentials enter as ``-1j * odd``, odd = 2 e^{kz} (sin n_z + sin b cos n_y) dl.
    """
    s = inc.sin_beta[None, :, None, None]
    ny, nz = p.ny[:, None, None, :], p.nz[:, None, None, :]
    even = 2.0 * inc.ezl * (inc.cos * nz - s * inc.sin * ny)
    odd = 2.0 * inc.ezl * (inc.sin * nz + s * inc.cos * ny)
    return even, odd


def potential_sums(
    psi: np.ndarray,
    even: np.ndarray,
    odd: np.ndarray,
    j: np.ndarray,
    t: np.ndarray,
    h_map: np.ndarray | None = None,
    *,
    budget: float = BLOCK_BYTES,
) -> np.ndarray:
    """sum_p psi_j(|w_e|) w_j over the port half, w = (-i odd, even, -i odd) for (sway, heave, roll).

    psi is interpolated linearly between the 2D grid frequencies; the sums are linear in psi, so
    they are contracted at every grid frequency first (one BLAS product per section, independent
    of speed) and interpolated to the cases' |w_e| after. The contraction at the grid
    frequencies, (n_sec, 6, n_g, n_u n_w) reals, is many times the cases' output (600 MB for 25
    sections, 75 grid frequencies, 37 x 140 headings x frequencies): it is formed for a block of
    weight headings at a time, at most ``budget`` bytes, and interpolated to the cases of those
    headings before the next block (the same products per element whatever the blocks).

    Parameters
    ----------
    psi : ndarray complex (3, n_sec, n_g, n_p)
        Port-half radiation potentials (sway, heave, roll) at the grid frequencies.
    even, odd : ndarray (n_sec, n_u, n_w, n_p)
        From :func:`diffraction_weights`, on n_u headings.
    j, t : ndarray (n_s, n_h, n_w)
        Left grid index and linear weight of each case's |w_e|.
    h_map : ndarray int (n_h,), optional
        Which of the n_u weight headings each case heading uses (default: the same, n_u = n_h).
    budget : float
        Bytes of the grid-frequency contraction of one block of weight headings.

    Returns
    -------
    ndarray complex (3, n_sec, n_s, n_h, n_w)
        The sums at |w_e| (psi not conjugated: see :mod:`solver.strip` for w_e < 0).
    """
    n_sec, n_u, n_w, n_p = even.shape
    n_g = psi.shape[2]
    n_s, n_h, _ = j.shape
    h_map = np.arange(n_h) if h_map is None else np.asarray(h_map)
    # real x real products (the fastest BLAS path): heave re/im with the even weights,
    # sway re/im and roll re/im with the odd ones
    a_even = np.stack([psi[1].real, psi[1].imag], axis=1).reshape(n_sec, 2 * n_g, n_p)
    a_odd = np.stack([psi[0].real, psi[0].imag, psi[2].real, psi[2].imag], axis=1).reshape(n_sec, 4 * n_g, n_p)
    out = np.empty((3, n_sec, n_s, n_h, n_w), complex)
    for block in blocks(n_u, n_sec * 6 * n_g * n_w * 8.0, budget):
        n_q = (block.stop - block.start) * n_w
        p_even = np.einsum("sgp,sqp->sgq", a_even, even[:, block].reshape(n_sec, n_q, n_p), optimize=True)
        p_odd = np.einsum("sgp,sqp->sgq", a_odd, odd[:, block].reshape(n_sec, n_q, n_p), optimize=True)
        hs = np.flatnonzero((h_map >= block.start) & (h_map < block.stop))  # the case headings of this block
        jb, tb = j[:, hs], t[:, hs]
        lo = jb * n_q + ((h_map[hs] - block.start)[:, None] * n_w + np.arange(n_w)[None, :])[None]  # (grid, column)
        hi = lo + n_q

        def at_cases(p: np.ndarray, c: int) -> np.ndarray:  # (n_sec, c, n_s, n_hs, n_w), linear in the grid index
            flat = p.reshape(n_sec * c, n_g * n_q)
            return (flat[:, lo] * (1.0 - tb) + flat[:, hi] * tb).reshape((n_sec, c) + jb.shape)

        ve, vo = at_cases(p_even, 2), at_cases(p_odd, 4)
        del p_even, p_odd
        out[1][:, :, hs] = ve[:, 0] + 1j * ve[:, 1]  # heave
        out[0][:, :, hs] = vo[:, 1] - 1j * vo[:, 0]  # sway: -i (re + i im)
        out[2][:, :, hs] = vo[:, 3] - 1j * vo[:, 2]  # roll
    return out


def diffraction_sectional(sums: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Sectional diffraction integrals I_j = -i w sum_j (module docstring), per unit wave amplitude.

    Parameters
    ----------
    sums : ndarray complex (3, n_sec, n_h, n_w)
        From :func:`potential_sums` (psi at the encounter frequency, conjugated where w_e < 0).
    omega : ndarray (n_w,)
        Wave frequencies (rad/s).

    Returns
    -------
    ndarray complex (3, n_sec, n_h, n_w)
        m^2/s (rho I_j has units of N s/m), without the e^{-i k x cos b} factor.
    """
    return -1j * omega[None, None, None, :] * sums


def surge_froude_krylov(p: Panels, k: np.ndarray, inc: IncidentTerms, rho: float, g: float) -> np.ndarray:
    """Sectional surge Froude-Krylov force per unit wave amplitude and unit cos b, without e^{-ikx cos b}.

    F_1 = i k cos b rho g int_A e^{kz} cos(k y sin b) dA per strip (pressure gradient over the
    immersed area, Gauss); over the port half dA integrates to 2 sin(k y sin b)/(k sin b) e^{kz} dz
    (= 2 y e^{kz} dz at sin b = 0), with dz = n_y dl along the contour. The factor cos b is left
    to :func:`assemble_exciting` so that headings with the same sin b share this array.

    Returns
    -------
    ndarray complex (n_sec, n_h, n_w)  (N/m), F_1 / cos b
    """
    return surge_froude_krylov_moments(p, k, inc, rho, g, None)[0]


def surge_froude_krylov_moments(
    p: Panels, k: np.ndarray, inc: IncidentTerms, rho: float, g: float, z_ref: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray | None]:
    """Sectional surge Froude-Krylov force and its moment about the height ``z_ref``, per unit cos b.

    The force is that of :func:`surge_froude_krylov`; the moment is the longitudinal part of the
    Froude-Krylov pitch moment, -int_S p (z - z_G) n_1 dS = int_V (z - z_G) (-dp/dx) dV (Gauss; the
    waterplane has n_1 = 0; n_5 = (z - z_G) n_1 - (x - x_G) n_3 for pitch bow down, the right-hand
    rotation about y with z up), i.e. per strip
    i k cos b rho g int_A (z - z_G) e^{kz} cos(k y sin b) dA. In long waves it tends to
    i k cos b rho g A (z_B - z_G): the wave-slope counterpart of the rho g V (KB - KG) term of C55,
    without which the long-wave pitch is rho g I_L / C55 times the slope instead of the slope.

    Parameters
    ----------
    z_ref : ndarray (n_sec,) or None
        Height of G above each local waterline (m); None skips the moment.

    Returns
    -------
    f1 : ndarray complex (n_sec, n_h, n_w)
        F_1 / cos b (N/m).
    m1 : ndarray complex (n_sec, n_h, n_w) or None
        Its moment about z_ref, bow down positive, / cos b (N m/m).
    """
    ks = k[None, None, :, None] * inc.sin_beta[None, :, None, None]
    ym = p.ym[:, None, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        strip_width = np.where(np.abs(ks) > 1e-12, inc.sin / np.where(np.abs(ks) > 1e-12, ks, 1.0), ym)
    area = 2.0 * strip_width * inc.ezl * p.ny[:, None, None, :]  # e^{kz} dA of each panel's horizontal strip
    factor = 1j * k[None, None, :] * rho * g
    f1 = factor * np.sum(area, axis=-1)
    if z_ref is None:
        return f1, None
    lever = p.zm - np.asarray(z_ref, dtype=float)[:, None]  # z - z_G at each panel (n_sec, n_p)
    return f1, factor * np.einsum("shwp,sp->shw", area, lever)


def assemble_exciting(
    fk: np.ndarray,
    diff: np.ndarray,
    f1: np.ndarray,
    x_rel: np.ndarray,
    k: np.ndarray,
    beta: np.ndarray,
    omega_e: np.ndarray,
    speed: np.ndarray,
    rho: float,
    og: np.ndarray,
    *,
    transom_terms: bool = False,
    f1_moment: np.ndarray | None = None,
    surge_factor: float = 1.0,
) -> np.ndarray:
    """Global exciting forces (6, n_s, n_h, n_w) about G, per unit wave amplitude.

    F_j = int N_j fk_j e^{-ikx cos b} dx + rho int (i w_e N_j - U m_j) I_j e^{-ikx cos b} dx
    (module docstring); N_j = alpha_j + beta_j x is linear in x, so the diffraction part needs
    only the moments int x^n I_j e^{-ikx cos b} dx, n = 0, 1, of the three 2D problems.

    Parameters
    ----------
    fk : ndarray complex (3, n_sec, n_h, n_w)
        Sectional Froude-Krylov forces (roll about O).
    diff : ndarray complex (3, n_sec, n_s, n_h, n_w)
        Sectional diffraction integrals (roll about O).
    f1 : ndarray complex (n_sec, n_h, n_w)
        Sectional surge force per unit cos b (:func:`surge_froude_krylov`).
    x_rel : ndarray (n_sec,)
        Station positions from G, increasing (m); the strip integrals are Filon-Simpson
        (:func:`solver.filon.phase_weights`).
    k, beta : wave numbers (n_w,) and headings (n_h,) (rad).
    omega_e : ndarray (n_s, n_h, n_w)
        Signed encounter frequencies (rad/s).
    speed : ndarray (n_s,)
        U (m/s).
    og : ndarray (n_sec,)
        Height of G above the local waterline (m).
    f1_moment : ndarray complex (n_sec, n_h, n_w), optional
        Moment of the sectional surge force about G per unit cos b
        (:func:`surge_froude_krylov_moments`), added to the pitch moment.
    surge_factor : float
        F_1 multiplier 1 + A11 / (rho V): the diffraction surge force of a body small against the
        wave length, A11 times the water acceleration (G.I. Taylor 1928, Proc. R. Soc. A 120),
        on top of the Froude-Krylov force rho V times it.
    """
    ogs = og[:, None, None]
    # roll about G: M4_G = M4_O + OG F2
    fk = np.stack([fk[0], fk[1], fk[2] + ogs * fk[0]])
    diff = np.stack([diff[0], diff[1], diff[2] + ogs[:, None] * diff[0]])
    # int f e^{-ikx cos b} dx with the phase integrated exactly (solver.filon): Simpson's weights
    # times the station phase alias once the wave is short against the station spacing
    wp = phase_weights(x_rel, np.cos(beta)[:, None] * k[None, :])  # (n_sec, n_h, n_w)
    nfac, mfac = mode_factors(x_rel)
    f_fk = np.einsum("jx,jxhw->jhw", nfac, fk[BASE_MODE] * wp)  # (5, n_h, n_w)
    d0 = np.einsum("bxshw,xhw->bshw", diff, wp)
    d1 = np.einsum("bxshw,xhw->bshw", diff * x_rel[None, :, None, None, None], wp)
    ex = (slice(None), None, None, None)
    u = np.asarray(speed, dtype=float)[None, :, None, None]
    dn = LEVER_ALPHA[ex] * d0[BASE_MODE] + LEVER_BETA[ex] * d1[BASE_MODE]  # int N_j I_j e^{-ikx cos b} dx
    f = f_fk[:, None] + rho * (1j * omega_e[None] * dn - u * mfac[ex] * d0[BASE_MODE])
    if transom_terms:
        phase_a = np.exp(-1j * x_rel[0] * np.cos(beta)[:, None] * k[None, :])  # at the aftmost station
        f = f + rho * u * nfac[:, 0][ex] * diff[BASE_MODE][:, 0] * phase_a
    cb = np.cos(beta)[:, None]
    if f1_moment is not None:
        f[3] += np.einsum("xhw,xhw->hw", f1_moment, wp) * cb  # pitch: the n_1 part of n_5
    f_surge = surge_factor * np.einsum("xhw,xhw->hw", f1, wp) * cb
    return np.concatenate([np.broadcast_to(f_surge, omega_e.shape)[None], f], axis=0)
