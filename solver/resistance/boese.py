"""Integrated waterline pressure: Boese (1970).

P. Boese (1970), "Eine einfache Methode zur Berechnung der Widerstandserhoehung eines Schiffes
im Seegang", Schiffstechnik 17(86): 29-32; as presented by Journee & Adegeest (2003, SEAWAY
theoretical manual, "integrated pressure method"). Two parts:

* waterline part: on each side the hull between the calm waterline and the relative wave
  elevation s(x) carries the hydrostatic pressure of that strip, mean force 1/2 rho g <s^2> per
  unit waterline length along the outward normal, whose x-component is -dy/dx per unit x:

      R_wl / zeta_a^2 = -(rho g / 4) int_L (|s_p|^2 + |s_s|^2) dy_w/dx dx,
      s_{p,s}(x) = e^{-i k (x cos b +- y_w sin b)} - (eta3 - x eta5 +- y_w eta4)

  (port/starboard; x from the CG; y_w the waterline half-breadth; eta4 roll, port side up);
* Froude-Krylov part: the body's heave and pitch in the vertical gradient of the incident-wave
  pressure. With Gauss' theorem over the mean wetted volume V (closed by the waterplane),
  -eta3 int_S dp_I/dz n_x dS = -eta3 int_V d2p_I/dxdz dV and k int_V p_I dV = F^WP - F^FK
  (waterplane pressure integral minus Froude-Krylov force), which gives

      R_FK / zeta_a^2 = (k cos b / 2) sum_{j=3,5} Im( conj(eta_j) (F_j^WP - F_j^FK) ),
      F_3^WP - F_3^FK = rho g int B(x) (1 - e^{-k d(x)}) sinc(k B sin b / 2) e^{-i k x cos b} dx,
      F_5^... = -int x (...) dx

  (exact for rectangular sections, d = A/B otherwise; the pitch term is the heave analogue with
  the lever -x; the rotation of the normals by pitch is neglected, as in Boese's method).

The method neglects the velocity-squared pressure and the diffracted and radiated waves in
s(x), which is why it is usually the lowest of the strip-theory methods.
"""
from __future__ import annotations

import numpy as np

from ..blocking import BLOCK_BYTES, blocks

__all__ = ["boese"]


def boese(
    x_rel: np.ndarray,
    half_breadth: np.ndarray,
    section_draft: np.ndarray,
    heave: np.ndarray,
    pitch: np.ndarray,
    roll: np.ndarray | None,
    headings_deg: np.ndarray,
    omega: np.ndarray,
    *,
    rho: float,
    g: float,
    budget: float = BLOCK_BYTES,
) -> tuple[np.ndarray, np.ndarray]:
    """Boese (1970) added resistance per zeta_a^2.

    Parameters
    ----------
    x_rel : (n_x,) m from the CG, increasing; any grid along the waterline (fine is better).
    half_breadth : (n_x,) waterline half-breadths y_w (m).
    section_draft : (n_x,) mean section drafts A/B (m) (0 where dry).
    heave, pitch : complex (n_s, n_h, n_w);  roll : complex (n_s, n_h, n_w) or None.
    headings_deg : (n_h,);  omega : (n_w,) rad/s;  rho, g.
    budget : bytes of the temporaries of one block of headings x speeds (the same numbers for any).

    Returns
    -------
    r_total, r_waterline : ndarray (n_s, n_h, n_w)
        N/m^2, positive = resistance; r_waterline is the relative-motion part of r_total.
    """
    motions = [None if a is None else np.asarray(a) for a in (heave, pitch, roll)]
    n_s, n_h, n_w = np.broadcast_shapes(*(a.shape for a in motions if a is not None),
                                        (1, np.size(headings_deg), np.size(omega)))
    motions = [None if a is None else np.broadcast_to(a, (n_s, n_h, n_w)) for a in motions]
    x = np.asarray(x_rel, dtype=float)[:, None, None, None]
    y = np.asarray(half_breadth, dtype=float)[:, None, None, None]
    d = np.asarray(section_draft, dtype=float)[:, None, None, None]
    beta = np.deg2rad(np.asarray(headings_deg, dtype=float))
    w = np.asarray(omega, dtype=float)[None, None, None, :]
    dydx = np.gradient(np.asarray(half_breadth, dtype=float), x[:, 0, 0, 0])[:, None, None, None]
    r_total, r_wl = np.empty((n_s, n_h, n_w)), np.empty((n_s, n_h, n_w))
    # the integrands along x are (n_x, n_s, n_h, n_w), 480 MB per complex array for 241 x 122 640
    # cases: blocks of headings (their wave factors, once for all speeds) and within them blocks of
    # speeds (the relative motions), each block's temporaries within ``budget``
    per_heading, per_case = 8 * 16.0 * x.size * n_w, 8 * 16.0 * x.size * n_w
    for hb in blocks(n_h, per_heading + per_case, budget):
        b = beta[hb][None, None, :, None]
        k = w**2 / g
        cb, sb = np.cos(b), np.sin(b)
        along = np.exp(-1j * k * x * cb)
        wave_p, wave_s = along * np.exp(-1j * k * y * sb), along * np.exp(+1j * k * y * sb)
        f = rho * g * 2.0 * y * (1.0 - np.exp(-k * d)) * np.sinc(k * y * sb / np.pi) * along
        f3 = np.trapezoid(f, x[:, 0, 0, 0], axis=0)
        f5 = -np.trapezoid(x * f, x[:, 0, 0, 0], axis=0)
        del along, f
        n_hb = hb.stop - hb.start
        for sp in blocks(n_s, per_case * n_hb, budget - per_heading * n_hb):
            heave_b, pitch_b = motions[0][sp, hb], motions[1][sp, hb]
            z_mid = heave_b[None] - x * pitch_b[None]
            z_roll = 0.0 if roll is None else y * motions[2][sp, hb][None]
            s_p = wave_p - (z_mid + z_roll)
            s_s = wave_s - (z_mid - z_roll)
            wl = -0.25 * rho * g * np.trapezoid((np.abs(s_p) ** 2 + np.abs(s_s) ** 2) * dydx, x[:, 0, 0, 0], axis=0)
            r_fk = 0.5 * k[0] * cb[0] * np.imag(np.conj(heave_b) * f3 + np.conj(pitch_b) * f5)
            r_total[sp, hb], r_wl[sp, hb] = wl + r_fk, wl
    return r_total, r_wl
