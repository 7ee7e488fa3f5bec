"""Deep-water pulsating-source Green function in two dimensions and its panel integrals.

Time dependence ``e^{+i omega t}``, fluid ``z < 0``, free surface ``z = 0`` with the linear
condition ``phi_z = nu phi`` (``nu = omega^2 / g``). A source of unit strength at
``s = eta + i xi`` (``xi <= 0``) has, at the field point ``zeta = y + i z``, the potential
(Wehausen & Laitone 1960 eq. 13.17; Frank 1967 NSRDC report 2375 eq. 7)::

    G = ln r - ln r1 - 2 PV int_0^inf e^{k(z+xi)} cos k(y-eta) / (k - nu) dk
        + 2 pi i e^{nu (z+xi)} cos nu (y-eta)

with ``r = |zeta - s|`` and ``r1 = |zeta - conj(s)|``. The principal-value integral is the
real part of ``e^{nu w}(E1(nu w) + i pi)`` with ``w = (z+xi) + i|y-eta|`` (complex exponential
integral ``E1``). Far away ``G -> 2 pi i e^{nu(z+xi)} e^{-i nu |y-eta|}``: outgoing waves for the
``e^{+i omega t}`` convention.

Everything here is written with ``u = zeta - conj(s)`` (field point minus image point,
``Im u <= 0``) and ``z = -i nu u`` (``Re z <= 0``), in which the wave part is analytic::

    G = Re ln(zeta - s) + Re P(u) + i Re Q(u),
    P(u) = -ln u - 2 f(-i nu u),     Q(u) = 2 pi e^{-i nu u},
    f(z) = e^z (E1(z) + i pi sgn Im z)  =  e^z (-gamma - ln(-z) - sum_k (-z)^k / (k k!)).

``f`` is the analytic continuation of ``e^z E1(z)`` across the negative real axis (real on it),
with ``f'(z) = f(z) - 1/z``, so panel integrals over straight segments are differences of the
closed-form antiderivatives of :func:`image_wave_terms` (Frank's exact panel integration).
``scipy.special.exp1`` is exact but about 3 microseconds per complex value; :func:`wave_f`
evaluates ``f`` vectorised (series / continued fraction / asymptotic series) to ~1e-9 relative,
in cache-sized blocks, taking ``ln(-z)`` and ``e^z`` from the caller when it has them cheaper
(the complex log alone costs more than the series).
"""
from __future__ import annotations

import numpy as np

EULER_GAMMA = 0.5772156649015329

# Region limits of wave_f (chosen by comparison with scipy.special.exp1, see tests):
_R_SERIES = 2.5      # |z| <= this: power series, 20 terms (truncation < 1e-11)
_T_CF = 5.0          # |z| + Re z > this: continued fraction depth 10 (< 3e-9 relative)
_T_CF_DEEP = 2.5     # between the two: depth 18 (< 1e-8 relative)
_R_ASYM = 24.0       # near the cut and |z| > this: asymptotic series, 22 terms (< 1e-9)
_SERIES_COEF = np.array([(-1.0) ** (k + 1) / (k * np.prod(np.arange(1.0, k + 1.0)))
                         for k in range(1, 91)])


_BLOCK = 1 << 15     # elements per evaluation block: the Horner / fraction temporaries stay in L2


def _series_f(z: np.ndarray, n_terms: int, log_mz: np.ndarray, exp_z: np.ndarray) -> np.ndarray:
    """``f(z) = e^z (-gamma - ln(-z) + sum_{k=1}^{N} (-1)^{k+1} z^k / (k k!))`` (A&S 5.1.11).

    Valid for ``Re z <= 0`` where ``-ln(-z)`` supplies the ``+ i pi sgn Im z`` branch term.
    ``log_mz = ln(-z)`` and ``exp_z = e^z`` come from the caller (often cheaper there: the
    section solver has ``ln(-z) = ln nu + ln(i u)`` with a frequency-independent ``ln(i u)``
    and a separable ``e^z``). Horner form of the sum.
    """
    acc = np.full_like(z, _SERIES_COEF[n_terms - 1])
    for c in _SERIES_COEF[n_terms - 2::-1]:
        acc *= z
        acc += c
    acc *= z                     # acc = sum (-1)^{k+1} z^k/(k k!) = -sum (-z)^k/(k k!)
    acc -= EULER_GAMMA
    acc -= log_mz
    acc *= exp_z
    return acc


def _cf_ee1(z: np.ndarray, depth: int) -> np.ndarray:
    """``e^z E1(z)`` by the J-fraction 1/(z+1- 1/(z+3- 4/(z+5- ...))) (A&S 5.1.22), backward."""
    t = np.zeros_like(z)
    d = np.empty_like(z)
    for k in range(depth, 0, -1):
        np.subtract(z, t, out=d)
        d += 2 * k + 1
        np.divide(float(k * k), d, out=t)
    return 1.0 / (z + 1.0 - t)


def _asym_ee1(z: np.ndarray, n_terms: int) -> np.ndarray:
    """``e^z E1(z) ~ sum_k (-1)^k k! / z^{k+1}`` (A&S 5.1.51), large ``|z|``."""
    inv = 1.0 / z
    term = inv.copy()
    acc = inv.copy()
    for k in range(1, n_terms + 1):
        term *= -k * inv
        acc += term
    return acc


def _cut_term(z: np.ndarray, exp_z: np.ndarray) -> np.ndarray:
    """``i pi sgn(Im z) e^z``: continues the principal ``e^z E1`` analytically across the cut."""
    return (1j * np.pi) * np.sign(z.imag) * exp_z


def _regions(mod: np.ndarray, re: np.ndarray):
    """(evaluator, n, index) triples covering every argument once (limits: module constants)."""
    cut_gap = mod + re                  # 0 on the negative real axis, 2|z| on the positive
    small = mod <= _R_SERIES
    cf = ~small & (cut_gap > _T_CF)
    cf_deep = ~small & ~cf & (cut_gap > _T_CF_DEEP)
    near_cut = ~small & ~cf & ~cf_deep
    asym = near_cut & (mod > _R_ASYM)
    mid = near_cut & ~asym
    out = []
    for lo, hi, n_terms in ((-1.0, 0.6, 10), (0.6, 1.3, 14), (1.3, np.inf, 20)):
        out.append(("series", n_terms, small & (mod > lo) & (mod <= hi)))
    out += [("cf", 10, cf), ("cf", 18, cf_deep), ("asym", 22, asym)]
    # Near the cut the series has no cancellation (terms share one sign); its length
    # grows with |z|: bin so that short arguments do not pay for the long ones.
    for lo, hi, n_terms in ((0.0, 4.5, 28), (4.5, 7.0, 34), (7.0, 12.0, 50), (12.0, 18.0, 66),
                            (18.0, np.inf, 86)):
        out.append(("series", n_terms, mid & (mod > lo) & (mod <= hi)))
    return out


def wave_f(z: np.ndarray, log_mz: np.ndarray | None = None,
           exp_z: np.ndarray | None = None) -> np.ndarray:
    """``f(z) = e^z (E1(z) + i pi sgn(Im z))`` for ``Re z <= 0`` (any shape, complex).

    Analytic in the closed left half plane except the log singularity at 0; real on the
    negative real axis (``f(-x) = -e^{-x} Ei(x)``). Relative error below 1e-8 against
    ``scipy.special.exp1``.

    ``log_mz`` (``ln(-z)``, principal branch) and ``exp_z`` (``e^z``), arrays of ``z``'s shape,
    may be passed when the caller has them cheaper than a complex log and exp per element
    (about 190 and 45 ns each; the whole evaluation is about 60 ns per argument without them).
    """
    z = np.asarray(z, dtype=complex)
    flat = z.ravel()
    lm = np.log(-flat) if log_mz is None else np.asarray(log_mz, complex).reshape(-1)
    ez = np.exp(flat) if exp_z is None else np.asarray(exp_z, complex).reshape(-1)
    out = np.empty_like(flat)
    for kind, n, mask in _regions(np.abs(flat), flat.real):
        idx = np.flatnonzero(mask)
        if not idx.size:
            continue
        zc, ec = flat[idx], ez[idx]
        lc = lm[idx] if kind == "series" else None
        res = np.empty_like(zc)
        for s in range(0, idx.size, _BLOCK):      # blocks: temporaries stay in cache
            b = slice(s, s + _BLOCK)
            if kind == "series":
                res[b] = _series_f(zc[b], n, lc[b], ec[b])
            elif kind == "cf":
                res[b] = _cf_ee1(zc[b], n) + _cut_term(zc[b], ec[b])
            else:
                res[b] = _asym_ee1(zc[b], n) + _cut_term(zc[b], ec[b])
        out[idx] = res
    return out.reshape(z.shape)


def _log_lower(u: np.ndarray) -> np.ndarray:
    """``ln u`` continuous on the closed lower half plane (limit from below on the real axis)."""
    return np.log(1j * u) - 0.5j * np.pi


def image_wave_terms(u: np.ndarray, nu: np.ndarray):
    """Image + wave parts of G at ``u = zeta - conj(s)`` and their antiderivatives in ``u``.

    Parameters
    ----------
    u : complex array, field point minus image of the source point (m), ``Im u <= 0``.
    nu : array broadcastable to ``u``, wave number ``omega^2/g`` (1/m), ``> 0``.

    Returns
    -------
    P, P_int, Q, Q_int : complex arrays. ``Re P`` is the real part of G without ``ln r`` and
    ``Re Q`` its imaginary part; ``P_int``/``Q_int`` are antiderivatives with respect to ``u``
    (``f' = f - 1/z`` gives ``int f(-i nu u) du = (i/nu)(f + ln(i u))``).
    """
    z = -1j * nu * u
    f = wave_f(z)
    log_u = _log_lower(u)
    ez = np.exp(z)
    P = -log_u - 2.0 * f
    P_int = -(u * log_u - u) - (2j / nu) * (f + np.log(1j * u))
    Q = 2.0 * np.pi * ez
    Q_int = (2j * np.pi / nu) * ez
    return P, P_int, Q, Q_int


def _v_log_v(v: np.ndarray, log_v: np.ndarray) -> np.ndarray:
    """``v ln v`` with its limit 0 at ``v = 0``."""
    with np.errstate(invalid="ignore"):
        out = v * log_v
    return np.where(v == 0, 0.0, out)


def rankine_panel(zeta: np.ndarray, s_a: np.ndarray, s_b: np.ndarray):
    """Integral of ``ln|zeta - s|`` over the straight panel ``s_a -> s_b`` and its gradient.

    Parameters
    ----------
    zeta : complex field points ``y + i z`` (m), broadcast against the panel arrays.
    s_a, s_b : complex panel end points (m).

    Returns
    -------
    R : real, ``int ln|zeta - s| |ds|`` (m ln m); finite at the panel's end points too (the
    limit ``v ln v -> 0``: a field point on another panel's node, as where a contour touches
    itself, gave ``0 * log(0) = NaN``).
    dR : complex ``dH/dzeta`` of the analytic function with ``Re H = R``; the derivative along
    a unit normal ``n`` is ``Re((n_y + i n_z) dR)``. On the panel itself the branch is
    ambiguous: callers set the normal derivative there (``pi`` from the fluid side). At an end
    point it is infinite (the gradient of a line source's potential is log-singular there).
    """
    length = np.abs(s_b - s_a)
    tau_c = np.conj(s_b - s_a) / length
    v_a = (zeta - s_a) * tau_c           # rotated: the panel lies along the real axis
    v_b = v_a - length
    with np.errstate(divide="ignore", invalid="ignore"):
        log_a = np.log(v_a)
        log_b = np.log(v_b)
    R = -(_v_log_v(v_b, log_b) - v_b - _v_log_v(v_a, log_a) + v_a).real
    with np.errstate(invalid="ignore"):
        dR = -(log_b - log_a) * tau_c
    return R, dR


def green(y, z, eta, xi, nu):
    """Point-source Green function ``G`` (complex, see module docstring); for checks.

    Parameters in m (``z, xi < 0``) and 1/m; arrays broadcast.
    """
    zeta = np.asarray(y) + 1j * np.asarray(z)
    s = np.asarray(eta) + 1j * np.asarray(xi)
    u = zeta - np.conj(s)
    P, _, Q, _ = image_wave_terms(u, nu)
    return np.log(np.abs(zeta - s)) + P.real + 1j * Q.real
