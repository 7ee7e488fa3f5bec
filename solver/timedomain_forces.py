"""Strip forces of the nonlinear heave-pitch time domain (Fang, Lee & Huang 2013).

The model is the Salvesen, Tuck & Faltinsen (1970, "Ship motions and sea loads", SNAME Trans.
78; "STF") heave-pitch strip theory written in the time domain, with every strip's
coefficients taken at its instantaneous wetted section (Fang, Lee & Huang 2013, Ocean Eng.
57:34-48, section 2). Axes: x_c = x - LCG forward, heave z up at G, pitch theta bow down
(DESIGN.md), so a strip's vertical displacement is s_b = z - x_c theta.

Per strip, with D/Dt = d/dt - U d/dx (ship frame, water moving aft):
- relative vertical velocity (Gerritsma & Beukelman 1972; STF eq. 12):
  V_rel = dz/dt - x_c dtheta/dt + U theta - S w, with w the incident orbital vertical velocity
  at the surface and S the Froude-Krylov attenuation of the section (:func:`solver.draft_tables.smith_factor`);
- relative wave elevation (the instantaneous waterline, Fang et al. 2013 eq. 11-14):
  delta = zeta_I + zeta_RD - s_b, where the radiated + diffracted elevation at the hull side is
  the linear 2D wave of the section moving with V_rel: zeta_RD = -(i omega_e / g) phi_wl V_rel
  (eta = -(1/g) d phi/dt), realised for the encounter frequency through V_rel and the relative
  displacement X_rel (d V_rel/dt = -omega_e^2 X_rel for a harmonic signal);
- hydrostatic + Froude-Krylov force: rho g [A(S_0 zeta_I - s_b) - A(0)] (S_0 at the calm draft) (the incident-wave
  pressure integrated over the wetted section, exact in the hydrostatic part; linearised it is
  STF eq. 33 plus the restoring rho g B s_b);
- pitch moment of the longitudinal Froude-Krylov force about G (the n_1 part of
  n_5 = (z - z_G) n_1 - x_c n_3, which the vertical strip forces drop; as
  :func:`solver.exciting.surge_froude_krylov_moments` in the frequency domain):
  per strip i k cos b rho g int_A (z - z_G) e^{kz} cos(k y sin b) dA on the CALM section
  (:func:`longitudinal_fk_pitch_moment`), a linear wave force; it is the wave-slope counterpart
  of the rho g V (KB - KG) term of C55, so long-wave pitch tends to the wave slope for any KG;
- radiation: STF eq. (20)-(27) coefficients (A33, B33, A35, B35, A53, B53, A55, B55 with the
  U / omega_e^2 and U terms; no transom terms) from the instantaneous a33(x), b33(x); in the
  time domain the U / omega_e^2 parts of A35, A53, A55 act as the stiffness they are at omega_e
  (U B33 theta, -U B33 z, -U^2 A33 theta), which keeps the inertia matrix symmetric;
- diffraction: the STF "h3" force of a strip, D w with D = -i omega_e rho int psi_3 e^{kz} n_3 dl
  (STF eq. 37-38 by Green's theorem; ~ S (i omega_e a33 + b33), the relative-motion form of
  Journee & Adegeest's SEAWAY manual) from the instantaneous section, and the moment term
  -(U / (i omega_e)) h3 of STF eq. (36);
- time-varying mean added resistance F_A(t) (Fang et al. 2013 eq. 15, the Gerritsma & Beukelman
  1972 radiated-energy formula on the instantaneous wetted hull):
  F_A(t) = -(k cos beta / (2 omega_e)) int (b33 - U d a33/dx) |V_z|^2 dx with the instantaneous
  squared amplitude |V_z|^2 = V_rel^2 + omega_e^2 X_rel^2; in the linear steady state it is the
  constant R_aw of the frequency domain. Alternatives (``added_resistance`` of
  :func:`solver.timedomain.simulate`): ``"pressure"``, the instantaneous longitudinal pressure
  force on the wetted hull (:meth:`StripModel.pressure_resistance`); ``"salvesen"``, the paper's
  own eq. 15, Salvesen's (1978) near-field form with the potentials of the instantaneous wetted
  sections (:meth:`StripModel.salvesen_resistance`).

In the small-amplitude limit these are exactly the linear STF equations at omega_e, which
:func:`linear_response` solves in the frequency domain (the check of the time integration).

:meth:`StripModel.evaluate` computes these forces strip by strip (any coefficient source, the
reference); :class:`StripBatch` computes the same for tabulated coefficients and several runs
at once, with the strip integrals folded into the table rows (the time loop's fast path).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .draft_tables import QUANTITIES, DraftTable, DirectSections
from .hull import Hull
from .hydrostatics import hydrostatics, integrate_along_x
from .mass import MassProperties

__all__ = [
    "WaveCase",
    "StripModel",
    "StripBatch",
    "LinearResponse",
    "linear_response",
    "linear_relative_elevation",
    "LINEAR_TERMS",
    "longitudinal_fk_pitch_moment",
    "running_first_harmonic",
]

_I_A33, _I_B33, _I_S, _I_DR, _I_DI = (QUANTITIES.index(q) for q in ("a33", "b33", "smith", "diff_re", "diff_im"))
assert (_I_A33, _I_B33) == (0, 1)  # evaluate() integrates vals[:2] in one product


@dataclass(frozen=True)
class WaveCase:
    """Regular long-crested wave and ship speed.

    Attributes
    ----------
    amplitude : float
        Wave amplitude a (m).
    omega : float
        Wave frequency (rad/s).
    heading_deg : float
        beta (deg): 180 head seas, 0 following seas (DESIGN.md).
    speed : float
        Ship speed U (m/s).
    g : float
        Gravity (m/s^2).
    """

    amplitude: float
    omega: float
    heading_deg: float
    speed: float
    g: float

    @property
    def k(self) -> float:
        """Deep-water wave number omega^2 / g (rad/m)."""
        return self.omega**2 / self.g

    @property
    def cos_beta(self) -> float:
        return float(np.cos(np.radians(self.heading_deg)))

    @property
    def omega_e(self) -> float:
        """Encounter frequency omega - k U cos beta (rad/s)."""
        return self.omega - self.k * self.speed * self.cos_beta


def running_first_harmonic(t: np.ndarray, y: np.ndarray, omega_e: float, per_period: int) -> np.ndarray:
    """Complex first-harmonic amplitude of a history at every instant (e^{i omega_e t} convention).

    Y(t_i) = (2 / N) sum_j y_j e^{-i omega_e t_j} over the N = ``per_period`` samples of the
    encounter period centred on t_i (t_i - T/2 .. t_i + T/2; at the ends of the record the first
    or last whole period), so that y ~ Re[Y e^{i omega_e t}] over that period: the motion
    amplitude "at an instant" of the time-domain Salvesen F_A(t) (:meth:`StripModel.salvesen_resistance`).
    The rectangle rule over one whole period is exact for harmonics below N (the same projection
    as :func:`solver.timedomain.harmonics`), so a steady harmonic gives its amplitude exactly.

    Parameters
    ----------
    t : ndarray (n_t,)
        Uniform times (s), step T_e / ``per_period``.
    y : ndarray (n_t,)
    omega_e : float
        Encounter frequency (rad/s).
    per_period : int
        Samples per encounter period.

    Returns
    -------
    ndarray complex (n_t,)
        In the units of ``y``; all of the first whole period's value if the record is shorter.
    """
    n, m = len(t), int(per_period)
    p = np.asarray(y, dtype=float) * np.exp(-1j * omega_e * np.asarray(t, dtype=float))
    if n <= m:
        return np.full(n, 2.0 * np.mean(p))
    cs = np.concatenate([[0.0], np.cumsum(p)])
    start = np.clip(np.arange(n) - m // 2, 0, n - m)
    return 2.0 * (cs[start + m] - cs[start]) / m


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(6)  # per contour segment, on [-1, 1]


def longitudinal_fk_pitch_moment(hull: Hull, vcg: float, wave: "WaveCase", rho: float) -> np.ndarray:
    """Sectional pitch moment about G of the longitudinal Froude-Krylov force, calm sections.

    m_1(x) = i k cos b rho g int_A (z - z_G) e^{kz} cos(k y sin b) dA per unit wave amplitude,
    bow down positive (n_5 = (z - z_G) n_1 - x_c n_3; Gauss: -int_S p (z - z_G) n_1 dS =
    int_V (z - z_G)(-dp/dx) dV), the same term as
    :func:`solver.exciting.surge_froude_krylov_moments` with the cos b factor included. The
    area integral is Green's int_C (sin(k y sin b)/(k sin b)) (z - z_G) e^{kz} dz along the port
    half contour (y at sin b = 0), times 2 for both halves, with 6-point Gauss-Legendre on each
    straight segment (the integrand is smooth there).

    Parameters
    ----------
    hull : Hull
    vcg : float
        KG (m above base).
    wave : WaveCase
    rho : float
        Water density (kg/m^3).

    Returns
    -------
    ndarray complex (n_strips,)
        N m / m per unit wave amplitude, without the e^{-i k x_c cos b} phase (e^{i omega_e t}).
    """
    k, b = wave.k, math.radians(wave.heading_deg)
    ks = k * math.sin(b)
    og = vcg - np.asarray(hull.waterline_z(), dtype=float)  # G above each local waterline (m)
    out = np.zeros(len(og))
    for i, (y, z) in enumerate(hull.wetted_contours(relative=True)):  # once per run, not per step
        if len(y) < 2:
            continue
        y, z = np.asarray(y, float), np.asarray(z, float)
        t = 0.5 * (_GL_NODES[None, :] + 1.0)
        yq = y[:-1, None] + t * np.diff(y)[:, None]
        zq = z[:-1, None] + t * np.diff(z)[:, None]
        width = np.sin(ks * yq) / ks if abs(ks) > 1e-12 else yq
        dz = 0.5 * np.diff(z)[:, None] * _GL_WEIGHTS[None, :]
        out[i] = 2.0 * np.sum(width * (zq - og[i]) * np.exp(k * zq) * dz)
    return 1j * k * wave.cos_beta * rho * wave.g * out


class StripModel:
    """Geometry, inertia and coefficient source of one time-domain run.

    Parameters
    ----------
    hull : Hull
    mass : MassProperties
    wave : WaveCase
    sections : DraftTable or DirectSections
        Coefficients over the waterline offset (see :mod:`solver.draft_tables`).
    rho : float
        Water density (kg/m^3).
    relative_elevation : {"full", "incident"}
        Instantaneous waterline from incident + radiated + diffracted waves, or incident only.
    momentum_slamming : bool
        Add the momentum (water-entry) force -V D a33/Dt = (d a33/d delta) V_rel^2 of each strip
        while it enters the water (the rate of change of added mass, e.g. Fonseca & Guedes Soares
        1998, J. Ship Res. 42(2)); needs tabulated coefficients. Off by default (Fang et al. 2013
        use the coefficient form).
    """

    def __init__(
        self,
        hull: Hull,
        mass: MassProperties,
        wave: WaveCase,
        sections: DraftTable | DirectSections,
        *,
        rho: float,
        relative_elevation: str = "full",
        momentum_slamming: bool = False,
    ) -> None:
        self.momentum_slamming = bool(momentum_slamming)
        if relative_elevation not in ("full", "incident"):
            raise ValueError("relative_elevation must be 'full' or 'incident'")
        self.hull, self.mass, self.wave = hull, mass, wave
        self.rho, self.g = float(rho), float(wave.g)
        self.x = np.asarray(hull.x, dtype=float)
        self.xc = self.x - mass.lcg
        # Simpson weights on the station spacing: the same rule as solver.hydrostatics, so the
        # linearised restoring equals its C33, C35, C55 to round-off.
        self.w = integrate_along_x(np.eye(len(self.x)), self.x)
        hs = hydrostatics(hull, vcg=mass.vcg, rho=rho, g=wave.g, lcg=mass.lcg)
        self.hydro = hs
        calm = sections.calm()
        self.calm = calm
        self.area0 = calm["area"]
        self.smith0 = calm["smith"]
        self.swell0 = (calm["swell_re"] + 1j * calm["swell_im"]) if relative_elevation == "full" else np.zeros(len(self.x), complex)
        # rho g V (KB - KG): the part of C55 that vertical strip forces do not carry
        # (GM_L = KB + BM_L - KG; Faltinsen 1990 eq. 2.106)
        self.c55_extra = rho * wave.g * hs.volume * (hs.kb - mass.vcg)
        # its wave counterpart: the pitch moment of the longitudinal Froude-Krylov force, as a
        # complex amplitude about G per unit wave amplitude (calm sections; linear in the wave)
        self.fk_moment_strip = longitudinal_fk_pitch_moment(hull, mass.vcg, wave, rho)
        self.fk_moment = complex(self.w @ (self.fk_moment_strip * np.exp(-1j * wave.k * wave.cos_beta * self.xc)))
        self.m = float(mass.mass)
        self.i55 = float(mass.mass * mass.kyy**2)
        # constants of the hot path
        self._U, self._we, self._om = float(wave.speed), float(wave.omega_e), float(wave.omega)
        self._k_cos = float(wave.k * wave.cos_beta)
        self._rho_g = self.rho * self.g
        self._wm = np.stack([self.w, self.w * self.xc, self.w * self.xc**2], axis=1)  # (n, 3)
        self._n = n = len(self.x)
        self._kx = self._k_cos * self.xc
        xc, S0, U, we, om = self.xc, self.smith0, self._U, self._we, self._om
        sw_r = self.swell0.real / self.g
        sw_i = self.swell0.imag * we / self.g
        # delta = zeta - s_b + sw_r V0 - sw_i X0 with s_b = z - x_c th, V0 = dz - x_c dth + U th - S0 w,
        # X0 = s_b - (U / we^2) dth - (om / we) S0 zeta; zeta = rc, w = -om rs
        one, zero = np.ones(n), np.zeros(n)
        geo_delta = np.stack([
            -one - sw_i, xc + sw_r * U + sw_i * xc, sw_r, -sw_r * xc + sw_i * U / we**2,
            one + sw_i * (om / we) * S0, sw_r * S0 * om,
        ], axis=1)
        geo_fk = np.stack([-one, xc, zero, zero, S0, zero], axis=1)
        # rc = r a cos(we t - kx), rs = r a sin(we t - kx) from (r a cos we t, r a sin we t)
        ck, sk = np.cos(self._kx), np.sin(self._kx)
        geo_rc = np.stack([zero, zero, zero, zero, ck, sk], axis=1)
        geo_rs = np.stack([zero, zero, zero, zero, -sk, ck], axis=1)

        def wave_cols(g: np.ndarray) -> np.ndarray:
            out = g.copy()
            out[:, 4] = g[:, 4] * ck - g[:, 5] * sk
            out[:, 5] = g[:, 4] * sk + g[:, 5] * ck
            return out

        self._geo = np.ascontiguousarray(np.concatenate([wave_cols(geo_delta), wave_cols(geo_fk), geo_rc, geo_rs]))
        self.set_sections(sections)

    def set_sections(self, sections) -> None:
        """Use another coefficient source (same stations): tables, direct or frozen ones."""
        self.sections = sections
        # with a uniform table the grid coordinates u = (delta - lev0) / h come out of the same
        # matrix product (one more column for the constant), saving the rescaling per call
        self._grid = hasattr(sections, "lookup_grid")
        geo = np.concatenate([self._geo, np.zeros((len(self._geo), 1))], axis=1)
        if self._grid:
            lev0, h = float(sections.levels[0]), float(sections.step)
            n2 = 2 * self._n
            geo[:n2] /= h
            geo[:n2, 6] = -lev0 / h
            self._lev0, self._h = lev0, h
        self._geo7 = np.ascontiguousarray(geo)

    # ------------------------------------------------------------------ one evaluation
    def evaluate(self, t: float, state: np.ndarray, ramp: float, *, full: bool = False):
        """Accelerations (and, with ``full``, the strip diagnostics) at time ``t``.

        Parameters
        ----------
        t : float
            Time (s).
        state : sequence of 4 float
            (z (m), theta (rad), dz/dt (m/s), dtheta/dt (rad/s)).
        ramp : float
            Wave ramp factor in [0, 1].

        Returns
        -------
        acc : tuple of 2 float
            (d2z/dt2, d2theta/dt2).
        diag : dict, only with ``full``
            ``delta`` waterline offsets (m), ``v_rel`` (m/s), ``x_rel`` (m, the relative displacement
            whose derivative is v_rel at omega_e), ``a33``, ``b33``, ``smith`` per strip.
        """
        U, we, om = self._U, self._we, self._om
        z, th, zd, thd = state
        # incident wave (crest at G at t = 0): zeta_I = r a cos chi, w = D zeta_I/Dt = -r a omega sin chi,
        # dw/dt (ship frame) = -r a omega omega_e cos chi, chi = omega_e t - k x_c cos beta
        ra = ramp * self.wave.amplitude
        wc, ws = ra * math.cos(we * t), ra * math.sin(we * t)
        # [delta; S_0 zeta_I - s_b; rc; rs] are linear in (state, r a cos we t, r a sin we t): one
        # product (the first two in table-grid units when the coefficients are tabulated)
        d4 = self._geo7 @ np.array([z, th, zd, thd, wc, ws, 1.0])
        n = self._n
        rc, rs = d4[2 * n : 3 * n], d4[3 * n :]
        # the incident-wave pressure acts up to the incident surface, attenuated as at the calm draft
        if self.momentum_slamming:
            area_fk, vals, da_dd = self.sections.lookup_grid(d4[: 2 * n], slope=True)
        elif self._grid:
            area_fk, vals = self.sections.lookup_grid(d4[: 2 * n])
        else:
            area_fk, vals = self.sections.lookup_pair(d4[:n], d4[n : 2 * n])
        a, b, S, dr, di = vals[_I_A33], vals[_I_B33], vals[_I_S], vals[_I_DR], vals[_I_DI]
        # hydrostatic + FK + diffraction Re[D w e^{i we t}] = dr w + (di / we) dw/dt, and its
        # 1/(i omega_e) for STF's -(U / i omega_e) h3 pitch term
        f_e = self._rho_g * (area_fk - self.area0) - om * (dr * rs + di * rc)
        if self.momentum_slamming:
            # -V D a33/Dt = (d a33/d delta) V^2 while the section enters the water (V_rel < 0)
            v = zd - self.xc * thd + U * th + S * (om * rs)
            f_e = f_e + da_dd * np.minimum(v, 0.0) ** 2
        f_x = (om / we) * (dr * rc - di * rs)
        # strip integrals [int f, int x_c f, int x_c^2 f] of a33, b33 and the force in one product
        (ia0, ia1, ia2), (ib0, ib1, ib2) = (vals[:2] @ self._wm).tolist()
        f3e, m5e, _ = (f_e @ self._wm).tolist()
        fx = float(self.w @ f_x)
        # STF coefficients with the U / omega_e^2 added-mass terms moved to the stiffness they are
        # at omega_e (-(U/we^2) B33 d2theta ~ U B33 theta, ...): a symmetric inertia matrix keeps
        # the integration stable where U / omega_e^2 is large (following seas)
        r = U / we**2
        b33, b35, b53, b55 = ib0, -ib1 + U * ia0, -ib1 - U * ia0, ib2 + U * r * ib0
        f3 = f3e - b33 * zd - b35 * thd - U * ib0 * th
        f5 = -m5e - self.c55_extra * th - U * fx - b53 * zd - b55 * thd + U * ib0 * z + U * U * ia0 * th
        # Re[M e^{i we t}] r a of the longitudinal Froude-Krylov pitch moment
        f5 += self.fk_moment.real * wc - self.fk_moment.imag * ws
        m11, m12, m21, m22 = self.m + ia0, -ia1, -ia1, self.i55 + ia2
        det = m11 * m22 - m12 * m21
        acc = ((m22 * f3 - m12 * f5) / det, (m11 * f5 - m21 * f3) / det)
        if not full:
            return acc
        delta = d4[:n] * self._h + self._lev0 if self._grid else d4[:n]
        xc = self.xc
        v_rel = zd - xc * thd + U * th + S * (om * rs)  # minus S w, w = -r a omega sin chi
        # its time integral for a harmonic signal at omega_e (int theta dt = -dtheta/dt / we^2)
        x_rel = z - xc * th - (U / we**2) * thd - (om / we) * S * rc
        return acc, {"delta": delta, "v_rel": v_rel, "x_rel": x_rel, "a33": a, "b33": b, "smith": S}

    def added_resistance(self, a33: np.ndarray, b33: np.ndarray, v_rel: np.ndarray, x_rel: np.ndarray) -> np.ndarray:
        """Time-varying mean added resistance F_A (N) of strip histories (..., n_strips).

        F_A = -(k cos beta / (2 omega_e)) int (b33 - U d a33/dx) |V_z|^2 dx (Fang et al. 2013
        eq. 15: the Gerritsma & Beukelman 1972 mean resistance with the instantaneous section
        coefficients), with the instantaneous squared amplitude of the relative velocity
        |V_z|^2 = V_rel^2 + omega_e^2 X_rel^2 (X_rel its encounter-frequency time integral), so
        that F_A is constant in the linear steady state and varies with the wetted sections.
        Positive = resistance.
        """
        wv = self.wave
        b_star = b33 - wv.speed * np.gradient(a33, self.x, axis=-1)
        v2 = v_rel**2 + (wv.omega_e * x_rel) ** 2
        return -(wv.k * wv.cos_beta / (2.0 * wv.omega_e)) * ((b_star * v2) @ self.w)


    def section_history(self, delta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Immersed areas (n_t, n) (m^2) and :data:`QUANTITIES` (nq, n_t, n) of the coefficient
        source at waterline offsets ``delta`` (n_t, n_strips) (m): the instantaneous wetted
        sections along a history (tables: one vectorised lookup; other sources row by row)."""
        delta = np.atleast_2d(np.asarray(delta, dtype=float))
        many = getattr(self.sections, "lookup_many", None)
        if many is not None:
            return many(delta)
        rows = [self.sections.lookup(row) for row in delta]
        return np.stack([r[0] for r in rows]), np.stack([r[1] for r in rows], axis=1)

    def salvesen_resistance(self, delta: np.ndarray, states: np.ndarray, t: np.ndarray, per_period: int,
                            *, parts: bool = False):
        """Time-varying mean added resistance F_A(t) (N) in Salvesen's (1978) near-field form, on
        the instantaneous wetted sections (Fang, Lee & Huang 2013 eq. 15; Fang 1991).

        The frequency-domain formula of :func:`solver.resistance.salvesen.salvesen`,
        R = -(k cos b / 2) a^2 sum_{j=3,5} Im(conj(eta_j) F'_j) + R_7,
        F'_j = F_j - 2 i omega int b33 e^{-kd} zeta_hat N_j dx (the interaction force: the damping
        part of the diffraction force with the conjugate radiation potential),
        R_7 = -(k cos b / (2 omega_e)) omega^2 a^2 int b33 e^{-2 k d} dx,
        with every section quantity taken at the strip's instantaneous waterline (``delta``):
        - F_3(t), F_5(t): the exciting force and moment per unit wave amplitude of the
          instantaneous sections, Froude-Krylov rho g B S zeta_hat (the incident potential over the
          wetted contour) plus diffraction D w_hat (STF eq. 37-38 by Green's theorem: the heave
          radiation potential against the incident one), F_5 with -x_c, STF's speed term
          -(U / i omega_e) D w_hat and the longitudinal Froude-Krylov pitch moment, exactly as in
          :func:`linear_response`;
        - R_7(t): the diffraction part, with the instantaneous damping b33 and mean draft d = A / B;
        - eta_3(t), eta_5(t): the complex heave and pitch amplitudes per unit wave amplitude at the
          instant, the first harmonic of the motion over the encounter period centred on it
          (:func:`running_first_harmonic`; the paper does not say how it forms them).
        In the linear steady state every factor is constant and F_A is the frequency-domain
        Salvesen R_aw of the same strip model. Positive = resistance.

        Parameters
        ----------
        delta, states : ndarray (n_t, n_strips), (n_t, 4)
            Relative wave elevation at the strips (m) and the (z, theta, dz/dt, dtheta/dt)
            histories, as for :meth:`pressure_resistance`.
        t : ndarray (n_t,)
            Uniform times (s).
        per_period : int
            Steps per encounter period.
        parts : bool
            Also return the parts ``motion`` and ``diffraction`` (N).
        """
        wv = self.wave
        a, we, U = wv.amplitude, wv.omega_e, wv.speed
        area, vals = self.section_history(delta)
        q = {name: vals[i] for i, name in enumerate(QUANTITIES)}
        zhat = np.exp(-1j * self._kx)  # unit incident wave, crest at G
        what = 1j * wv.omega * zhat
        dw = (q["diff_re"] + 1j * q["diff_im"]) * what
        f = self._rho_g * q["breadth"] * q["smith"] * zhat + dw
        f3 = f @ self.w
        f5 = -((f * self.xc) @ self.w) - U * (dw @ self.w) / (1j * we) + self.fk_moment
        eta3 = running_first_harmonic(t, states[:, 0], we, per_period) / a
        eta5 = running_first_harmonic(t, states[:, 1], we, per_period) / a
        scale = -0.5 * wv.k * wv.cos_beta * a * a
        breadth = q["breadth"]
        with np.errstate(divide="ignore", invalid="ignore"):
            mean_draft = np.where(breadth > 0.0, area / np.where(breadth > 0.0, breadth, 1.0), 0.0)
        decay = np.exp(-wv.k * mean_draft)
        # the interaction force: diffraction damping part with the conjugate radiation potential
        # (solver.resistance.salvesen, the same e^{-kd} as R_7)
        df = -2j * wv.omega * q["b33"] * decay * zhat
        f3 = f3 + df @ self.w
        f5 = f5 - (df * self.xc) @ self.w - U * (df @ self.w) / (1j * we)
        motion = scale * np.imag(np.conj(eta3) * f3 + np.conj(eta5) * f5)
        r7 = scale / we * wv.omega**2 * ((q["b33"] * decay**2) @ self.w)
        out = motion + r7
        if parts:
            return out, {"motion": motion, "diffraction": r7}
        return out

    def pressure_resistance(self, delta: np.ndarray, states: np.ndarray, t: np.ndarray, ramp: np.ndarray,
                            *, parts: bool = False):
        """Instantaneous longitudinal pressure force on the wetted hull as a resistance (N).

        Direct pressure integration in strip form, the time-domain counterpart of Boese (1970,
        :mod:`solver.resistance.boese`; Faltinsen 1990, "Sea loads on ships and offshore
        structures", ch. 5: mean wave forces by pressure integration). Three parts, each minus its
        calm-water value (the hydrostatic balance), so F_A = 0 in calm water:

        1. waterline: each section carries the hydrostatic pressure of its instantaneous waterline,
           p = rho g (eta - z), eta = z_wl(x) + delta(x, t) in body axes (delta: incident +
           diffracted + radiated elevation at the hull side, the linearised total pressure at the
           waterline, p = -rho phi_t = rho g eta). On the hull closed at its end stations (end
           faces, e.g. a bluff bow or a transom, wetted up to their waterline) Gauss gives per
           unit length -int_A dp/dx dA = -rho g A(x, eta) d eta/dx, so
           F_wl = -rho g int A(x, eta) d eta/dx dx (A the instantaneous immersed area; d eta/dx
           holds the pitch and the calm trim). Pressure on the sides only (dry end faces) would
           add rho g [M(x, eta)]_AP^FP, M = int^eta A ds, a spurious horizontal force of a mean
           trim wherever the end sections have area;
        2. depth decay of the incident-wave pressure (the hydrostatic continuation of part 1
           carries rho g zeta_I at every depth): q = rho g zeta_I (e^{k z} - 1), zero at the
           surface, gives by Gauss F_FK = -rho g int d zeta_I/dx (E_0 - A_0 + k s_b E_0) dx with
           E_0 = int_A0 e^{kz} dA = B (1 - S_0) / k (S_0 the section's Froude-Krylov factor,
           :func:`solver.draft_tables.smith_factor`) and s_b = z - x_c theta the strip's rise:
           the body's motion in the incident pressure gradient (Boese's Froude-Krylov term);
        3. rotation: the earth-horizontal force adds the body's vertical force turned by the
           pitch, theta (rho g V + m d2z/dt2) (bow down tips the body z-axis forward; heave
           equation m z'' = F_z - m g); it cancels the -rho g V theta of part 1's pitched
           waterline and leaves theta m z'' (Boese neglects it).

        R(t) = -(F_wl + F_FK + F_rot) + calm value. At small amplitude the mean is
        -(rho g / 4) int |delta|^2 dB/dx dx + (rho g / 4) [B |delta|^2]_AP^FP (the end faces)
        + rho g k int E_0 <s_b d zeta_I/dx> dx - <theta m z''>.
        Neglected: the depth distribution of the diffraction and radiation pressures (continued
        hydrostatically from their waterline value), the velocity-squared pressure, a dry
        (ventilated) transom at speed, and surge.

        Parameters
        ----------
        delta : ndarray (n_t, n_strips)
            Relative wave elevation at the strips (m).
        states : ndarray (n_t, 4)
            (z, theta, dz/dt, dtheta/dt) histories.
        t, ramp : ndarray (n_t,)
            Uniform times (s) and the wave ramp factor.
        parts : bool
            Also return the parts ``waterline``, ``froude_krylov``, ``rotation`` (N, resistance
            positive).

        Returns
        -------
        ndarray (n_t,), or (ndarray, dict) with ``parts``
            F_A(t) (N), positive opposing the forward speed.
        """
        delta = np.asarray(delta, dtype=float)
        wv, rho_g = self.wave, self._rho_g
        zw = np.asarray(self.hull.waterline_z(), dtype=float)
        area = self._areas(delta)
        slope_wl = np.gradient(zw, self.x)
        slope = slope_wl[None, :] + np.gradient(delta, self.x, axis=-1)
        f_wl = -rho_g * ((area * slope - self.area0 * slope_wl) @ self.w)
        z, th, zd = states[:, 0], states[:, 1], states[:, 2]
        # incident wave zeta_I = r a cos(omega_e t - k x_c cos b): its slope along the hull
        k, kc = wv.k, self._k_cos
        chi = self._we * np.asarray(t, dtype=float)[:, None] - self._kx[None, :]
        dzeta = (np.asarray(ramp, dtype=float) * wv.amplitude)[:, None] * kc * np.sin(chi)
        e0 = self.calm["breadth"] * (1.0 - self.smith0) / k
        s_b = z[:, None] - self.xc[None, :] * th[:, None]
        f_fk = -rho_g * ((dzeta * (e0 - self.area0 + k * s_b * e0)) @ self.w)
        zdd = np.gradient(zd, t, edge_order=2) if len(t) > 2 else np.zeros_like(zd)
        f_rot = th * (rho_g * self.hydro.volume + self.m * zdd)
        out = -(f_wl + f_fk + f_rot)
        if parts:
            return out, {"waterline": -(f_wl + th * rho_g * self.hydro.volume), "froude_krylov": -f_fk,
                         "rotation": -self.m * th * zdd}
        return out

    def _areas(self, delta: np.ndarray) -> np.ndarray:
        """Immersed areas (m^2) at offsets (n_t, n_strips), the coefficient source's area law."""
        try:
            out = np.asarray(self.sections.area_at(delta), dtype=float)
            if out.shape == delta.shape:
                return out
        except (ValueError, IndexError):
            pass
        return np.stack([self.sections.area_at(row) for row in delta])


@dataclass(frozen=True)
class LinearResponse:
    """Frequency-domain solution of the linearised time-domain equations (complex amplitudes).

    Attributes
    ----------
    heave : complex
        Heave at G per unit wave amplitude (m/m), phase relative to the crest at G.
    pitch : complex
        Pitch per unit wave amplitude (rad/m), bow down positive.
    v_rel : ndarray (n_strips,) complex
        Relative vertical velocity per unit wave amplitude (1/s).
    added_resistance : float
        R_aw per unit wave amplitude squared (N/m^2), Gerritsma & Beukelman with the same b33*.
    """

    heave: complex
    pitch: complex
    v_rel: np.ndarray
    added_resistance: float


#: terms that :func:`linear_response` can leave out, to measure what each contributes
#: (docs/VALIDATION.md, the paper's ship): the pitch moment of the longitudinal Froude-Krylov
#: force, STF's -(U / i omega_e) h3 speed term of the diffraction pitch moment, the
#: forward-speed terms of the radiation coefficients (STF eq. 20-27)
LINEAR_TERMS = ("fk_pitch_moment", "diffraction_speed_term", "radiation_speed_terms")


def linear_response(model: StripModel, *, without: tuple[str, ...] = ()) -> LinearResponse:
    """Solve [-omega_e^2 (M + A) + i omega_e B + C] q = F for the model's calm-water coefficients.

    The same forces as :meth:`StripModel.evaluate` linearised about calm water (STF 1970
    eq. 20-36 without transom terms), solved for a unit wave amplitude. ``without`` names
    :data:`LINEAR_TERMS` to leave out (a sensitivity study; the time domain keeps them all).
    """
    unknown = set(without) - set(LINEAR_TERMS)
    if unknown:
        raise ValueError(f"unknown terms {sorted(unknown)}; choose from {LINEAR_TERMS}")
    wv = model.wave
    U, we, w_, xc = wv.speed, wv.omega_e, model.w, model.xc
    c = model.calm
    a, b, B, S = c["a33"], c["b33"], c["breadth"], c["smith"]
    D = c["diff_re"] + 1j * c["diff_im"]
    rho_g = model.rho * model.g
    zhat = np.exp(-1j * wv.k * xc * wv.cos_beta)  # unit amplitude, crest at G
    what = 1j * wv.omega * zhat
    Ur = 0.0 if "radiation_speed_terms" in without else U
    r = Ur / we**2
    ia0, ia1, ia2 = w_ @ a, w_ @ (xc * a), w_ @ (xc * xc * a)
    ib0, ib1, ib2 = w_ @ b, w_ @ (xc * b), w_ @ (xc * xc * b)
    A = np.array([[ia0, -ia1 - r * ib0], [-ia1 + r * ib0, ia2 + Ur * r * ia0]])
    Bm = np.array([[ib0, -ib1 + Ur * ia0], [-ib1 - Ur * ia0, ib2 + Ur * r * ib0]])
    C = rho_g * np.array([[w_ @ B, -(w_ @ (xc * B))], [-(w_ @ (xc * B)), w_ @ (xc * xc * B)]])
    C[1, 1] += model.c55_extra
    M = np.diag([model.m, model.i55])
    f_strip = rho_g * B * S * zhat + D * what
    Ud = 0.0 if "diffraction_speed_term" in without else U
    F = np.array([
        w_ @ f_strip,
        -(w_ @ (xc * f_strip)) - Ud * (w_ @ (D * what / (1j * we)))
        + (0.0 if "fk_pitch_moment" in without else model.fk_moment),
    ])
    q = np.linalg.solve(-we**2 * (M + A) + 1j * we * Bm + C, F)
    v_rel = 1j * we * (q[0] - xc * q[1]) + U * q[1] - S * what
    b_star = b - U * np.gradient(a, model.x)
    raw = -(wv.k * wv.cos_beta / (2.0 * we)) * float(w_ @ (b_star * np.abs(v_rel) ** 2))
    return LinearResponse(heave=complex(q[0]), pitch=complex(q[1]), v_rel=v_rel, added_resistance=raw)


def linear_relative_elevation(model: StripModel, response: LinearResponse | None = None) -> np.ndarray:
    """Complex amplitude of the relative wave elevation delta at the strips per unit wave
    amplitude (m/m) in the linear steady state: the same linear combination of the state and the
    incident wave as in :meth:`StripModel.evaluate`, at the solution of :func:`linear_response`.

    ``ra cos(omega_e t)`` and ``ra sin(omega_e t)`` are the real parts of ``1`` and ``-i`` times
    ``e^{i omega_e t}``; dz/dt = i omega_e z."""
    lin = linear_response(model) if response is None else response
    we = model.wave.omega_e
    q = np.array([lin.heave, lin.pitch, 1j * we * lin.heave, 1j * we * lin.pitch, 1.0, -1j])
    return model._geo[: model._n, :6] @ q


# columns of a strip's weighted quantities in StripBatch's value table: a33 and b33 times
# (w, w x_c, w x_c^2), then the diffraction terms as the coefficients of r a cos(omega_e t) and
# r a sin(omega_e t) in int w (dr rs + di rc) and int w x_c (dr rs + di rc)
_N_INT = 10
_N_COLS = _N_INT + 2  # and the two area integrals int w dA, int w x_c dA


class StripBatch:
    """:meth:`StripModel.evaluate` of several table-based runs at once (the fast path).

    Every run keeps its own wave, draft table and step; what they share is the number of strips.
    The strip integrals of the interpolated coefficients are folded into the tables: each cell
    row holds its quantities already multiplied by the strip weights of the integrals
    (Simpson weight w, lever x_c, wave phase cos/sin(k x_c cos beta)), so that the integrals of
    a lookup are one gather and one product, int q = sum_i P0[j_i] + f_i P1[j_i] (linear
    interpolation in the cell j_i at fraction f_i). Same equations as :meth:`StripModel.evaluate`.

    Parameters
    ----------
    models : sequence of StripModel
        Each with a :class:`solver.draft_tables.DraftTable` as coefficient source, or a frozen
        view of one (``sections.table`` and ``sections.kind`` "calm" for calm-water radiation and
        diffraction, "linear" for the linear STF equations).
    """

    def __init__(self, models) -> None:
        self.models = list(models)
        self.size = R = len(self.models)
        n = self.models[0]._n
        if any(m._n != n for m in self.models):
            raise ValueError("a StripBatch needs runs with the same number of strips")
        self._n = n
        self.tables = [self.source(m) for m in self.models]
        self.kinds = [getattr(m.sections, "kind", "table") for m in self.models]
        geo = np.zeros((R, 4 * n, 7))
        per = {k: np.empty(R) for k in ("U", "we", "om", "amp", "rho_g", "c55", "m5r", "m5i", "m", "i55", "h", "lev0", "umax")}
        self._area0 = np.empty((R, n))
        self._floor = np.zeros((R, 1))
        self._wa = np.empty((R, n, 2))
        self._xc = np.empty((R, n))
        self._om_col = np.empty((R, 1))
        for r, (m, tab) in enumerate(zip(self.models, self.tables)):
            h, lev0 = tab.step, float(tab.levels[0])
            g7 = np.concatenate([m._geo, np.zeros((4 * n, 1))], axis=1)
            g7[: 2 * n] /= h  # delta and the Froude-Krylov offset in table-grid units
            g7[: 2 * n, 6] = -lev0 / h
            g7[n : 2 * n, 6] += 1.0  # area cells start with one cell below the grid (see _fill_rows)
            geo[r] = g7
            for k, v in (("U", m._U), ("we", m._we), ("om", m._om), ("amp", m.wave.amplitude), ("rho_g", m._rho_g),
                         ("c55", m.c55_extra), ("m5r", m.fk_moment.real), ("m5i", m.fk_moment.imag), ("m", m.m), ("i55", m.i55), ("h", h), ("lev0", lev0),
                         ("umax", tab._u_max)):
                per[k][r] = v
            self._area0[r] = m.area0
            self._wa[r] = np.stack([m.w, m.w * m.xc], axis=1)
            self._xc[r] = m.xc
            if self.kinds[r] == "linear":
                self._floor[r] = -np.inf  # the linear restoring A0 + B delta may go negative
        self._geo = geo
        self._umax = per["umax"][:, None]
        # the cell coordinate is clamped to the grid for the values and to the grid with its two
        # extrapolation cells for the areas (their f runs beyond [0, 1])
        n_cells = np.array([len(tab.levels) - 1 for tab in self.tables], float)[:, None]
        cap = np.concatenate([np.repeat(self._umax, n, axis=1), np.repeat(n_cells + 1.0, n, axis=1)], axis=1)
        self._cap = cap[0] if R == 1 else cap
        self._h_col, self._lev0_col = per["h"][:, None], per["lev0"][:, None]
        self._om_col = per["om"][:, None]
        # per-run constants: Python floats for one run (cheaper than 0-d arrays), else (R,) arrays
        per["r"] = per["U"] / per["we"] ** 2
        per["Ur"], per["UU"], per["om_we"] = per["U"] * per["r"], per["U"] ** 2, per["om"] / per["we"]
        self._c = {k: (float(v[0]) if R == 1 else v) for k, v in per.items()}
        self._col_c = {k: v[:, None] for k, v in per.items()}
        # stacked tables of all runs, each run's rows from its offset
        n_rows = [tab._cells.shape[0] for tab in self.tables]
        n_rows_a = [k + 2 * n for k in n_rows]  # two extrapolation cells per station
        self._offset = np.concatenate([[0], np.cumsum(n_rows)])[:-1]
        self._offset_a = np.concatenate([[0], np.cumsum(n_rows_a)])[:-1]
        self._base = (np.stack([tab._base for tab in self.tables]) + self._offset[:, None])  # (R, n)
        base_a = np.stack([np.arange(n) * (len(tab.levels) + 1) for tab in self.tables]) + self._offset_a[:, None]
        tot, tot_a = int(sum(n_rows)), int(sum(n_rows_a))
        self._tot = tot
        # one table for both lookups: the value rows, then the area rows (indices offset by tot)
        self._base2 = np.concatenate([self._base, base_a + tot], axis=1)
        # per row 4 coefficient rows (of 1, f, f^2, f^3) x _N_COLS integrals: value rows hold
        # [P0; P1] in the first _N_INT columns, area rows their two area integrals in the last two
        self._tc = np.zeros((tot + tot_a, 4, _N_COLS))
        self._tq = np.empty((tot, 6))  # [a33, b33, S] and their increments per row (diagnostics)
        self._ready = np.empty(tot, bool)
        self._ta = np.empty((tot + tot_a, 4))  # area polynomial of each cell in its f (area rows)
        for r in range(R):
            self._fill_rows(r)
        self._basis = np.zeros((R, 2 * n, 4))  # (1, f, f^2, f^3) of the area lookups, (1, f) of the values
        self._basis[..., 0] = 1.0
        self._ones = np.ones(R)
        self.slamming = any(m.momentum_slamming for m in self.models)
        self._slam = np.array([m.momentum_slamming for m in self.models], float)[:, None]
        self.misses = 0

    @staticmethod
    def source(model: StripModel):
        """The draft table behind a model's coefficient source, or None (e.g. direct sections)."""
        sec = model.sections
        tab = getattr(sec, "table", sec)
        return tab if hasattr(tab, "lookup_grid") else None

    def _fill_rows(self, r: int) -> None:
        """(Re)build run r's rows of the stacked tables from its draft table."""
        m, tab, kind = self.models[r], self.tables[r], self.kinds[r]
        n = self._n
        cells = tab._cells
        n_cell = cells.shape[0] // n
        st = np.repeat(np.arange(n), n_cell)
        nq = len(QUANTITIES)
        idx = [_I_A33, _I_B33, _I_DR, _I_DI, _I_S]
        if kind == "table":
            v0, dv = cells[:, 4 + np.array(idx)], cells[:, 4 + nq + np.array(idx)]
        else:  # radiation and diffraction frozen at the calm waterline
            calm = tab.calm()
            v0 = np.stack([calm[q] for q in ("a33", "b33", "diff_re", "diff_im", "smith")], axis=1)[st]
            dv = np.zeros_like(v0)
        w, xc = m.w[st], m.xc[st]
        ck, sk = np.cos(m._kx)[st], np.sin(m._kx)[st]
        wts_ab = np.stack([w, w * xc, w * xc**2], axis=1)

        def weighted(v: np.ndarray) -> np.ndarray:
            # rc = ck wc + sk ws, rs = -sk wc + ck ws: dr rs + di rc = (di ck - dr sk) wc + (dr ck + di sk) ws
            dr, di = v[:, 2], v[:, 3]
            pc, ps = di * ck - dr * sk, dr * ck + di * sk
            return np.concatenate([v[:, :1] * wts_ab, v[:, 1:2] * wts_ab,
                                   np.stack([w * pc, w * ps, w * xc * pc, w * xc * ps], axis=1)], axis=1)

        sl = slice(self._offset[r], self._offset[r] + cells.shape[0])
        self._tc[sl, 0, :_N_INT] = weighted(v0)
        self._tc[sl, 1, :_N_INT] = weighted(dv)
        self._tq[sl] = np.concatenate([v0[:, [0, 1, 4]], dv[:, [0, 1, 4]]], axis=1)
        if kind == "linear":  # A0 + B delta: linear in the cell coordinate
            calm = tab.calm()
            lev = np.tile(tab.levels[:-1], n)
            herm = np.zeros((cells.shape[0], 4))
            herm[:, 0] = calm["area"][st] + calm["breadth"][st] * lev
            herm[:, 1] = calm["breadth"][st] * tab.step
            neg = np.zeros(len(herm), bool)  # no clamp: the linear restoring
        else:
            herm = cells[:, :4]
            neg = _dips_below_zero(herm)
        # one cell below and one above the grid per station, linear in f with the end slope:
        # the wall-sided extrapolation of DraftTable._area for any distance beyond the grid
        herm = herm.reshape(n, n_cell, 4)
        first, last = herm[:, 0], herm[:, -1]
        low = np.zeros((n, 4))
        low[:, 0], low[:, 1] = first[:, 0] - first[:, 1], first[:, 1]
        high = np.zeros((n, 4))
        high[:, 0] = last[:, 0] + (last[:, 1] + (last[:, 2] + last[:, 3]))
        high[:, 1] = last[:, 1] + (2.0 * last[:, 2] + 3.0 * last[:, 3])
        ext = np.concatenate([low[:, None], herm, high[:, None]], axis=1).reshape(-1, 4)
        neg = neg.reshape(n, n_cell)
        if kind != "linear":
            neg_low, neg_high = low[:, 1] > 0.0, (high[:, 0] < 0.0) | (high[:, 1] < 0.0)
        else:
            neg_low = neg_high = np.zeros(n, bool)
        neg = np.concatenate([neg_low[:, None], neg, neg_high[:, None]], axis=1).ravel()
        sa = slice(self._offset_a[r], self._offset_a[r] + ext.shape[0])
        self._ta[self._tot + sa.start : self._tot + sa.stop] = ext
        st_a = np.repeat(np.arange(n), n_cell + 2)
        rel = ext.copy()
        rel[:, 0] -= m.area0[st_a]
        wa = np.stack([m.w, m.w * m.xc], axis=1)[st_a]
        taw = (rel[:, :, None] * wa[:, None, :]).reshape(-1, 8)
        taw[neg] = np.nan
        self._tc[self._tot + sa.start : self._tot + sa.stop, :, _N_INT:] = taw.reshape(-1, 4, 2)
        self._ready[sl] = tab._ready if kind == "table" else True

    def _solve_missing(self, j: np.ndarray) -> None:
        """Let the tables solve the levels that the value cells ``j`` (R, n) need, then refresh."""
        for r in np.flatnonzero(~self._ready[self._base + j].all(axis=1)):
            self.tables[r]._need(j[r])
            self._fill_rows(r)
            self.misses += 1

    def evaluate(self, t, state, ramp, *, full: bool = False):
        """Accelerations (d2z/dt2, d2theta/dt2) of every run, as :meth:`StripModel.evaluate`.

        ``t``, ``ramp`` and the 4 state components are floats for one run, (R,) arrays for
        several; so are the accelerations. With ``full`` also the strip diagnostics (R, n):
        ``delta``, ``v_rel``, ``x_rel``, ``a33``, ``b33``, ``smith``; with ``full="raw"`` the
        lookups they come from (:meth:`diagnostics`)."""
        # every numpy call here costs ~1-3 us whatever the size: few calls, 2-D products for one run
        c, n, R = self._c, self._n, self.size
        z, th, zd, thd = state
        U, we, om = c["U"], c["we"], c["om"]
        ra = ramp * c["amp"]
        if R == 1:
            wc, ws = ra * math.cos(we * t), ra * math.sin(we * t)
            d4 = (self._geo[0] @ np.array([z, th, zd, thd, wc, ws, 1.0]))[None, :]
            col = _same
        else:
            wc, ws = ra * np.cos(we * t), ra * np.sin(we * t)
            vec = np.array([z, th, zd, thd, wc, ws, self._ones])  # (7, R)
            d4 = (self._geo @ vec.T[..., None])[..., 0]
            col = _col
        u = d4[:, : 2 * n]
        # (np.clip costs twice as much); fmax maps NaN to 0, so a diverged state reads a valid
        # cell (its NaN stays in u and in the forces, and the integrator reports it), never an
        # IndexError from a NaN cast to an index
        uc = np.fmin(np.fmax(u, 0.0), self._cap)
        j = uc.astype(np.intp)  # floor, uc >= 0
        fc = uc - j
        rows = self._base2 + j
        rv = rows[:, :n]
        # all strip integrals in one gather and one product: the value lookups are linear in
        # (1, f), the areas' in (1, f, f^2, f^3) (NaN where a cell's area may need the clamp,
        # or where a level is not solved yet)
        fa = u[:, n:] - j[:, n:]  # beyond [0, 1] in the extrapolation cells only
        basis = self._basis
        basis[:, :n, 1] = fc[:, :n]
        basis[:, n:, 1] = fa
        np.multiply(fa, fa, out=basis[:, n:, 2])
        np.multiply(basis[:, n:, 2], fa, out=basis[:, n:, 3])
        if R == 1:
            iv = (basis.reshape(8 * n) @ self._tc.take(rows[0], axis=0).reshape(8 * n, _N_COLS))[None, :]
            iA0, iA1 = iv[0, _N_INT:].tolist()
            slow = self.slamming or iA0 != iA0
        else:
            iv = (basis.reshape(R, 1, 8 * n) @ self._tc.take(rows, axis=0).reshape(R, 8 * n, _N_COLS))[:, 0]
            iA0, iA1 = iv[:, _N_INT:].T
            slow = self.slamming or bool(np.isnan(iA0).any())
        if slow:  # immersed areas strip by strip: cubic Hermite, linear beyond the grid, >= 0
            ca = self._ta.take(rows[:, n:], axis=0)
            area = ca[..., 0] + fa * (ca[..., 1] + fa * (ca[..., 2] + fa * ca[..., 3]))
            dA = np.maximum(area, self._floor) - self._area0
            if self.slamming:
                # -V D a33/Dt = (d a33/d delta) V^2 while the section enters the water (V_rel < 0)
                q = self._tq.take(rv, axis=0)
                S = q[..., 2] + fc[:, :n] * q[..., 5]
                inside = (u[:, :n] >= 0.0) & (u[:, :n] <= self._umax)
                da_dd = np.where(inside, q[..., 3] / self._h_col, 0.0) * self._slam
                rs = d4[:, 3 * n :]
                v = col(zd) - self._xc * col(thd) + col(U * th) + S * (self._om_col * rs)
                dA = dA + (da_dd * np.minimum(v, 0.0) ** 2) / col(c["rho_g"])
            if R == 1:
                iA0, iA1 = (dA[0] @ self._wa[0]).tolist()  # int dA, int x_c dA
            else:
                iA0, iA1 = (dA[:, None, :] @ self._wa)[:, 0].T
        if R == 1:
            ia0, ia1, ia2, ib0, ib1, ib2, pc, ps, pxc, pxs = iv[0, :_N_INT].tolist()
            unsolved = ia0 != ia0
        else:
            ia0, ia1, ia2, ib0, ib1, ib2, pc, ps, pxc, pxs = iv[:, :_N_INT].T
            unsolved = bool(np.isnan(ia0).any())
        # levels not solved yet are NaN in the tables, so every integral is NaN: solve, look up again
        if unsolved and not self._ready.take(rv).all():
            self._solve_missing(j[:, :n])
            return self.evaluate(t, state, ramp, full=full)
        # hydrostatic + FK + diffraction: int w x^p (dr rs + di rc) = pc wc + ps ws; and
        # int w (dr rc - di rs) = ps wc - pc ws for STF's -(U / i omega_e) h3 pitch term
        f3e = c["rho_g"] * iA0 - om * (pc * wc + ps * ws)
        m5e = c["rho_g"] * iA1 - om * (pxc * wc + pxs * ws)
        fx = c["om_we"] * (ps * wc - pc * ws)
        r = c["r"]
        b33, b35, b53, b55 = ib0, -ib1 + U * ia0, -ib1 - U * ia0, ib2 + c["Ur"] * ib0
        f3 = f3e - b33 * zd - b35 * thd - U * ib0 * th
        f5 = -m5e - c["c55"] * th - U * fx - b53 * zd - b55 * thd + U * ib0 * z + c["UU"] * ia0 * th
        f5 = f5 + (c["m5r"] * wc - c["m5i"] * ws)  # longitudinal Froude-Krylov pitch moment (StripModel)
        m11, m12, m22 = c["m"] + ia0, -ia1, c["i55"] + ia2
        det = m11 * m22 - m12 * m12
        acc = ((m22 * f3 - m12 * f5) / det, (m11 * f5 - m12 * f3) / det)
        if not full:
            return acc
        if full == "raw":  # what diagnostics() needs, for the whole history at once
            return acc, {"d4": d4, "fv": fc[:, :n], "rv": rv}
        return acc, self.diagnostics(state, d4, fc[:, :n], rv)

    def diagnostics(self, state, d4: np.ndarray, fv: np.ndarray, rv: np.ndarray) -> dict:
        """Strip diagnostics of :meth:`evaluate` from its raw lookups, for any leading axes
        (e.g. a whole history): ``state`` 4 arrays (..., R), ``d4`` (..., R, 4n), the cell
        fraction ``fv`` and table rows ``rv`` (..., R, n) of the values. Returns (..., R, n)
        arrays ``delta`` (m), ``v_rel`` (m/s), ``x_rel`` (m), ``a33``, ``b33``, ``smith``."""
        n = self._n
        z, th, zd, thd = (np.asarray(v, dtype=float)[..., None] for v in state)
        U, we, om, r = (self._col_c[k] for k in ("U", "we", "om", "r"))
        q = self._tq.take(rv, axis=0)
        qi = q[..., :3] + fv[..., None] * q[..., 3:]
        a, b, S = qi[..., 0], qi[..., 1], qi[..., 2]
        rc, rs = d4[..., 2 * n : 3 * n], d4[..., 3 * n :]
        xc = self._xc
        v_rel = zd + U * th - xc * thd + S * (om * rs)
        x_rel = z - r * thd - xc * th - (om / we) * S * rc
        delta = d4[..., :n] * self._h_col + self._lev0_col
        return {"delta": delta, "v_rel": v_rel, "x_rel": x_rel, "a33": a, "b33": b, "smith": S}


def _same(v):
    return v



def _dips_below_zero(herm: np.ndarray) -> np.ndarray:
    """True for the cubics c0 + c1 f + c2 f^2 + c3 f^3 (rows of ``herm``) that fall below zero
    somewhere on f in [0, 1] (beyond round-off): endpoints and stationary points."""
    c0, c1, c2, c3 = herm.T
    lo = np.minimum(c0, c0 + c1 + c2 + c3)
    qa, qb, qc = 3.0 * c3, 2.0 * c2, c1  # p'(f) = qa f^2 + qb f + qc
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(np.maximum(qb * qb - 4.0 * qa * qc, 0.0))
        small = np.abs(qa) < 1e-14 * (np.abs(qb) + np.abs(qc) + 1e-300)
        roots = [np.where(small, -qc / qb, (-qb + disc) / (2.0 * qa)), np.where(small, np.nan, (-qb - disc) / (2.0 * qa))]
    for f in roots:
        ok = np.isfinite(f) & (f > 0.0) & (f < 1.0)
        fz = np.where(ok, f, 0.0)
        lo = np.where(ok, np.minimum(lo, c0 + fz * (c1 + fz * (c2 + fz * c3))), lo)
    scale = np.abs(herm).sum(axis=1)
    return lo < -1e-12 * scale  # a dip within round-off of 0 changes nothing


def _col(v):
    """A float or (R,) array as an (R, 1) column (broadcasts against (R, n_strips))."""
    return np.reshape(v, (-1, 1))
