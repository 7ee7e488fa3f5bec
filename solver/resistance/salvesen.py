"""Added resistance from the STF potentials: Salvesen (1978).

N. Salvesen (1978), "Added resistance of ships in waves", J. Hydronautics 12(1): 24-34. The
mean longitudinal force follows from the momentum of the incident, diffracted and radiated
potentials of Salvesen, Tuck & Faltinsen (1970); in head seas it reduces to a closed formula in
the heave and pitch RAOs eta_j, exciting forces and the sectional damping:

    R_aw / zeta_a^2 = -(k cos b / 2) sum_{j=3,5} Im( conj(eta_j) F'_j )  +  R_7,
    F'_j = F_j - 2 i w int b33(x; w_e) e^{-k d(x)} e^{-i k x cos b} N_j dx,
    R_7  = -(k cos b / (2 w_e)) w^2 int_L b33(x; w_e) e^{-2 k d(x)} dx

(b = 180 deg in head seas so -cos b = 1; e^{i w_e t}; d the mean section draft A/B; N_3 = 1 and
N_5 = -x - U / (i w_e), STF's pitch lever with its speed term, as in :mod:`solver.exciting`).

The interaction force F'_j (issue 15). The motion term pairs each radiation potential with the
complex-conjugate incident potential (and the diffraction potential): Fang, Lee & Huang (2013)
eq. 15 and shared/validation/fang2013/README.md. Written through the exciting force F_j
(Froude-Krylov + diffraction, STF eq. 37-38, which pairs psi_j with phi_I itself), the damping
part of the diffraction force changes sign: conj(psi_j) instead of psi_j. That part is
i w b33 e^{-kd} zeta_hat per unit length in strip form (the section's damping times the orbital
velocity, with the same Smith factor as R_7), hence F'_j. With F_j itself the equations of motion
give Im(conj(eta) F) = w_e eta^H B eta exactly: the term was the motions' radiated energy alone
and the interaction between the motions and the wave dropped out, so R stayed at R_7 + that
energy, both O(k^2) and of the same sign, where a hull that contours the wave radiates and
diffracts nothing (S175, 0 kn: sigma_aw 2.71 at lambda/L 2, 0.19 at 10). With F'_j the three
parts are those of the radiated-energy form: motion-motion, motion-wave and R_7 (wave-wave), and
they cancel as heave -> 1 and pitch -> the wave slope (R -> 0 faster than k^2, like G&B). At
zero speed the result equals Gerritsma-Beukelman without its -U da33/dx term up to the strip
integration; with speed the STF speed terms of F_5 and N_5 differ from G&B's U eta5.

R_7 is the diffraction-only part, the radiated energy of a section moving with the
Smith-reduced orbital velocity w e^{-k d}, i.e. with the normalisation of the radiated-energy
method. For oblique headings the formula is used with the k cos b factor of the incident-wave
gradient, which is an approximation (Salvesen's derivation is for head seas) and is marked not
valid by the caller outside its range (:mod:`solver.resistance.validity`). ``omega_e`` is the
floored encounter frequency the RAOs were solved at; the caller also marks the result not valid
where the radiated-energy argument fails in following seas
(:func:`solver.resistance.gerritsma_beukelman.radiated_energy_valid`), as R_7 ~ 1/w_e.
The time-domain form (:meth:`solver.timedomain_forces.StripModel.salvesen_resistance`) uses the
same F'_j on the instantaneous sections.
"""
from __future__ import annotations

import numpy as np

from .gerritsma_beukelman import OMEGA_E_MIN

__all__ = ["salvesen"]


def salvesen(
    heave: np.ndarray,
    pitch: np.ndarray,
    f3: np.ndarray,
    f5: np.ndarray,
    x_rel: np.ndarray,
    b33: np.ndarray,
    headings_deg: np.ndarray,
    omega: np.ndarray,
    omega_e: np.ndarray,
    *,
    g: float,
    section_draft: np.ndarray,
    speeds: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Salvesen (1978) added resistance per zeta_a^2.

    Parameters
    ----------
    heave, pitch : complex (n_s, n_h, n_w)
        RAOs (m/m, rad/m; pitch bow-down positive) about the CG.
    f3, f5 : complex (n_s, n_h, n_w)
        Exciting heave force (N/m) and pitch moment (N m/m, bow-down positive) per unit wave
        amplitude, Froude-Krylov + diffraction, phases relative to the crest at the CG.
    x_rel : (n_sec,) m from the CG;  b33 : (n_sec, n_s, n_h, n_w) sectional damping (N s/m^2).
    headings_deg : (n_h,);  omega : (n_w,) rad/s;  omega_e : (n_s, n_h, n_w) rad/s.
    section_draft : (n_sec,) mean section drafts A/B (m).
    speeds : (n_s,) m/s, for the speed term of the pitch lever (default 0).

    Returns
    -------
    r_total, r_7 : ndarray (n_s, n_h, n_w)
        N/m^2, positive = resistance; r_7 is the diffraction part included in r_total.
    """
    w = np.asarray(omega, dtype=float)
    k = (w**2 / g)[None, None, :]
    cb = np.cos(np.deg2rad(np.asarray(headings_deg, dtype=float)))[None, :, None]
    we = np.asarray(omega_e, dtype=float)
    ok = np.abs(we) >= OMEGA_E_MIN
    we_safe = np.where(ok, we, 1.0)
    u = np.zeros(1) if speeds is None else np.asarray(speeds, dtype=float)
    x = np.asarray(x_rel, dtype=float)
    smith = np.exp(-(w**2 / g)[None, None, None, :] * np.asarray(section_draft, dtype=float)[:, None, None, None])
    # the interaction force F'_j: the damping part of the sectional diffraction force with the
    # conjugate radiation potential (module docstring), the same e^{-kd} as R_7
    wave = np.exp(-1j * (w**2 / g)[None, None, None, :] * x[:, None, None, None]
                  * np.cos(np.deg2rad(np.asarray(headings_deg, dtype=float)))[None, None, :, None])
    df = -2j * w[None, None, None, :] * b33 * smith * wave
    d0, d1 = np.trapezoid(df, x, axis=0), np.trapezoid(df * x[:, None, None, None], x, axis=0)
    f3i = f3 + d0
    f5i = f5 - d1 - u[:, None, None] * d0 / (1j * we_safe)
    motion = -0.5 * k * cb * np.imag(np.conj(heave) * f3i + np.conj(pitch) * f5i)
    integral = np.trapezoid(b33 * smith**2, x, axis=0)
    r7 = np.where(ok, -(k * cb) / (2.0 * we_safe) * w[None, None, :] ** 2 * integral, 0.0)
    return np.where(ok, motion, 0.0) + r7, r7
