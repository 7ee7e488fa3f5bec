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
    budget : bytes of the temporaries of one block of (speed, heading) rows (same numbers for any).

    Returns
    -------
    r_total, r_waterline : ndarray (n_s, n_h, n_w)
        N/m^2, positive = resistance; r_waterline is the relative-motion part of r_total.
    """
    heave, pitch = np.asarray(heave), np.asarray(pitch)
    n_s, n_h, n_w = heave.shape
    x = np.asarray(x_rel, dtype=float)
    y = np.asarray(half_breadth, dtype=float)
    d = np.asarray(section_draft, dtype=float)
    b = np.broadcast_to(np.deg2rad(np.asarray(headings_deg, dtype=float))[None, :], (n_s, n_h)).reshape(-1)
    w = np.asarray(omega, dtype=float)
    flat = [None if a is None else np.asarray(a).reshape(n_s * n_h, n_w) for a in (heave, pitch, roll)]
    r_total, r_wl = np.empty(n_s * n_h * n_w), np.empty(n_s * n_h * n_w)
    # the integrands along x are (n_x, cases): (speed, heading) rows in blocks of a byte budget
    # (a dozen complex temporaries; 480 MB each for 241 x 122 640 cases in one piece)
    for rows in blocks(n_s * n_h, 12 * 16.0 * x.size * n_w, budget):
        cases = slice(rows.start * n_w, rows.stop * n_w)
        total, wl = _boese_rows(x, y, d, *(None if a is None else a[rows] for a in flat), b[rows], w, rho=rho, g=g)
        r_total[cases], r_wl[cases] = total.reshape(-1), wl.reshape(-1)
    return r_total.reshape(n_s, n_h, n_w), r_wl.reshape(n_s, n_h, n_w)


def _boese_rows(x_rel: np.ndarray, half_breadth: np.ndarray, section_draft: np.ndarray, heave: np.ndarray,
                pitch: np.ndarray, roll: np.ndarray | None, beta: np.ndarray, omega: np.ndarray, *,
                rho: float, g: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`boese` on rows of cases: motions (n_r, n_w), their headings ``beta`` (n_r,) in rad."""
    x = x_rel[:, None, None]
    y = half_breadth[:, None, None]
    d = section_draft[:, None, None]
    b = beta[None, :, None]
    w = omega[None, None, :]
    k = w**2 / g
    cb, sb = np.cos(b), np.sin(b)
    z_mid = heave[None] - x * pitch[None]
    z_roll = 0.0 if roll is None else y * roll[None]
    along = np.exp(-1j * k * x * cb)
    s_p = along * np.exp(-1j * k * y * sb) - (z_mid + z_roll)
    s_s = along * np.exp(+1j * k * y * sb) - (z_mid - z_roll)
    dydx = np.gradient(half_breadth, x_rel)[:, None, None]
    r_wl = -0.25 * rho * g * np.trapezoid((np.abs(s_p) ** 2 + np.abs(s_s) ** 2) * dydx, x_rel, axis=0)
    f = rho * g * 2.0 * y * (1.0 - np.exp(-k * d)) * np.sinc(k * y * sb / np.pi) * along
    f3 = np.trapezoid(f, x_rel, axis=0)
    f5 = -np.trapezoid(x * f, x_rel, axis=0)
    kk, cc = k[0], cb[0]
    r_fk = 0.5 * kk * cc * np.imag(np.conj(heave) * f3 + np.conj(pitch) * f5)
    return r_wl + r_fk, r_wl
