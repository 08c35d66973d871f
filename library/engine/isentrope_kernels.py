"""Compiled (numba) kernels of the isentrope's area-Mach inversion and states (library/engine/area_mach.py).

A nozzle element inverts A/A* on one point per evaluation; the numpy version's guess, Newton loop and
residual cost ~200 us there, numpy's per-call overhead on one-element arrays, against ~3 us compiled.
The kernels read a frozen gas through its packed data (`gas.kernel_data`: the nasa-frozen model's, and
a perfect gas's as one range of constant cp: hitecc.library.gas.thermo.kernels.pack) and compute
every property as the gas model's own kernels do (the same rows, h_drop and entropy terms in the same
order), so a state here is the state area_mach's Python path would give. The relations and the
solver are area_mach's (its module docstring):

    u(x) = sign sqrt(ln((rho V)* / (rho V)(T))),  x = ln T,   solved for u = u_target = sign sqrt(ln A/A*)

by Newton from the perfect-gas guess inside the branch's bracket, a step beyond it going halfway to its
end; a point that does not converge in NEWTON_MAX_ITER steps is returned as not converged, for the
safeguarded roots.bracketed_newton on `residuals`.
"""

from __future__ import annotations

import math

from numba import njit

from hitecc.library.compiled import JIT
from hitecc.library.gas.thermo.kernels import D_P0, gas_R, h_drop, mixing_entropy, rows, static_T, weights

from .roots import TOL as ROOT_TOL

P_REF = 1.0e5  # Pa: the pressure of the pt-free entropy s(T, P_REF) (area_mach.P_REF)
T_MIN_OVER_SONIC = 0.02  # lower end of the supersonic bracket, T / T*
T_FLOOR = 10.0  # K, the thermo library's own floor
NEWTON_MAX_ITER = 8


@njit(**JIT)
def _entropy_terms(far, d):
    """(w0, w1, w2, R ln(P_REF/p0), s_mix) of far: what s(T, P_REF) adds to the kernel's s0 rows."""
    w0, w1, w2 = weights(far, d)
    R = gas_R(w0, w1, w2, d)
    return w0, w1, w2, R * math.log(P_REF / d[D_P0]), mixing_entropy(w0, w1, w2, d)


@njit(**JIT)
def _positive_part(x):
    """np.maximum(x, 0.0): NaN stays NaN."""
    return 0.0 if x < 0.0 else x


@njit(**JIT)
def _entropy(T, s0, a1, lnp_term, s_mix):
    """s(T, P_REF) from the kernel rows s0 - a1 ln T and a1, as the gas model's hcsg computes it."""
    return s0 + a1 * math.log(T) - lnp_term + s_mix


@njit(**JIT)
def _pt_free_state(s_ref, R, T, s, drop):
    """(ln p - ln pt, ln(rho V) - ln pt, V^2) of the static state T with s = s(T, P_REF) and drop =
    h(Tt) - h(T): ln p - ln pt = (s - s_ref)/R, V^2 = 2 drop, rho V = p V/(R T)."""
    V2 = _positive_part(2.0 * drop)
    dlnp = (s - s_ref) / R
    return dlnp, dlnp - math.log(R * T) + 0.5 * math.log(V2), V2


@njit(**JIT)
def _residual(x, sign, u_target, s_ref, R, ht, Tt, w_sonic, w0, w1, w2, lnp_term, s_mix, plain_drop, d):
    """(u(x) - u_target, du/dx) at x = ln T (area_mach's residual): with s = s(T, P_REF) and V^2 =
    2 (h(Tt) - h(T)), ln(rho V) - ln pt = (s - s_ref)/R - ln(R T) + ln V, u = sign sqrt(w* - w) and
    du/dx = -(cp/R - 1 - cp T/V^2)/(2 u). plain_drop: h(Tt) - h(T) as the plain difference (the
    supersonic branch, far from Tt), else h_drop's cancellation-free form."""
    T = math.exp(x)
    h, cp, _, _, s0, a1 = rows(T, w0, w1, w2, d)
    drop = ht - h if plain_drop else h_drop(T, Tt, w0, w1, w2, d)
    _, w, V2 = _pt_free_state(s_ref, R, T, _entropy(T, s0, a1, lnp_term, s_mix), drop)
    u = sign * math.sqrt(_positive_part(w_sonic - w))
    slope = -(cp / R - 1.0 - cp * T / V2) / (2.0 * u)
    return u - u_target, slope


@njit(**JIT)
def _guess(area_ratio, u_target, g, T_sonic, subsonic):
    """ln T of the perfect gas at gamma(T*): near sonic (A/A* < 1.1) from the slope of u, else by six
    fixed-point steps of Anderson's eq. 5.20 (contracting on each branch away from M = 1)."""
    ar = max(area_ratio, 1.0)
    if ar < 1.1:
        return math.log(T_sonic * math.exp(u_target * (g - 1.0) / math.sqrt(0.5 * (g + 1.0))))
    e = (g + 1.0) / (2.0 * (g - 1.0))
    if subsonic:
        M = 0.3
        a, b = 2.0 / (g + 1.0), 0.5 * (g - 1.0)
        for _ in range(6):
            M = (a * (1.0 + b * M * M)) ** e / ar
    else:
        M = 2.5
        a, b, inv_e = 2.0 / (g - 1.0), 0.5 * (g + 1.0), 1.0 / e
        for _ in range(6):
            M = math.sqrt(max(a * (b * (ar * M) ** inv_e - 1.0), 1.0))
    return math.log(T_sonic * 0.5 * (g + 1.0) / (1.0 + 0.5 * (g - 1.0) * M * M))


@njit(**JIT)
def _bracket(Tt, T_sonic, subsonic):
    """The branch's bracket in ln T: (ln T*, ln Tt) subsonic, (ln max(0.02 T*, 10 K), ln T*) supersonic."""
    if subsonic:
        return math.log(T_sonic), math.log(Tt)
    return math.log(max(T_MIN_OVER_SONIC * T_sonic, T_FLOOR)), math.log(T_sonic)


@njit(**JIT)
def area_ratio_T(area_ratio, Tt, far, ht, s_ref, R, T_sonic, w_sonic, g_sonic, subsonic, d, out):
    """Static T where A/A* = area_ratio on the branch, for every point: out (5, n) = (T, converged
    1.0/0.0, the guess and the bracket lo, hi in ln T); the safeguarded solve restarts a point not
    converged from its guess (area_mach._solve_area_ratio)."""
    sign = 1.0 if subsonic else -1.0
    plain_drop = not subsonic
    for i in range(area_ratio.size):
        x_sonic = math.log(T_sonic[i])
        u_target = sign * math.sqrt(math.log(max(area_ratio[i], 1.0)))
        x0 = _guess(area_ratio[i], u_target, g_sonic[i], T_sonic[i], subsonic)
        lo, hi = _bracket(Tt[i], T_sonic[i], subsonic)
        out[2, i], out[3, i], out[4, i] = x0, lo, hi
        if u_target == 0.0:  # A = A*: the sonic state itself (what exp(x_sonic) gives, to the bit)
            out[0, i], out[1, i] = math.exp(x_sonic), 1.0
            continue
        w0, w1, w2, lnp_term, s_mix = _entropy_terms(far[i], d)
        x = x0
        converged = False
        if lo < x < hi:  # else the perfect-gas guess is off (a large subsonic A/A*, T near Tt)
            last = -1.0  # the size of the previous Newton step (none yet)
            for _ in range(NEWTON_MAX_ITER):
                r, slope = _residual(x, sign, u_target, s_ref[i], R[i], ht[i], Tt[i], w_sonic[i],
                                     w0, w1, w2, lnp_term, s_mix, plain_drop, d)
                step = -r / slope
                x_new = x + step
                if not (lo < x_new < hi):
                    if not math.isfinite(step):
                        break
                    x = 0.5 * (x + (hi if x_new >= hi else lo))  # an overshoot: halfway to the end
                    last = -1.0
                    continue
                size = abs(step)
                tol = ROOT_TOL * (1.0 + abs(x))
                # quadratic convergence: the error left is ~ size^3 / last^2
                if size <= tol or last > 0.0 and size * size * size / (last * last) <= tol:
                    x = x_new
                    converged = True
                    break
                x, last = x_new, size
        out[0, i] = math.exp(x)
        out[1, i] = 1.0 if converged else 0.0


@njit(**JIT)
def sonic_states(Tt, far, T_sonic, d, out):
    """Everything of the isentrope of totals (Tt, far) that does not depend on pt (area_mach._pt_free):
    out (8, n) = (h(Tt), s_ref = s(Tt, P_REF), R, T*, ln p* - ln pt, ln (rho V)* - ln pt, gamma(T*),
    converged 1.0/0.0). T* is the static T at Mach 1 by the gas kernels' Halley iteration (static_T)
    where T_sonic holds no positive value, else T_sonic's (the caller's solve of the points Halley did
    not converge); V*^2 = 2 (h(Tt) - h(T*)) = gamma R T* > 0 has no cancellation."""
    for i in range(Tt.size):
        w0, w1, w2, lnp_term, s_mix = _entropy_terms(far[i], d)
        R = gas_R(w0, w1, w2, d)
        ht, cp_t, _, _, s0, a1 = rows(Tt[i], w0, w1, w2, d)
        s_ref = _entropy(Tt[i], s0, a1, lnp_term, s_mix)
        T, ok = T_sonic[i], 1.0
        if not T > 0.0:
            T, ok, _ = static_T(Tt[i], 1.0, w0, w1, w2, R, ht, cp_t, d)
        h, cp, _, _, s0, a1 = rows(T, w0, w1, w2, d)
        dlnp, w, _ = _pt_free_state(s_ref, R, T, _entropy(T, s0, a1, lnp_term, s_mix), ht - h)
        out[0, i], out[1, i], out[2, i], out[3, i] = ht, s_ref, R, T
        out[4, i] = dlnp
        out[5, i] = w
        out[6, i] = cp / (cp - R)
        out[7, i] = ok


@njit(**JIT)
def residuals(x, area_ratio, Tt, far, ht, s_ref, R, w_sonic, subsonic, d, out):
    """out (2, n) = (u - u_target, du/dx) at x = ln T for every point (the safeguarded solve's residual)."""
    sign = 1.0 if subsonic else -1.0
    for i in range(x.size):
        u_target = sign * math.sqrt(math.log(max(area_ratio[i], 1.0)))
        w0, w1, w2, lnp_term, s_mix = _entropy_terms(far[i], d)
        out[0, i], out[1, i] = _residual(x[i], sign, u_target, s_ref[i], R[i], ht[i], Tt[i], w_sonic[i],
                                         w0, w1, w2, lnp_term, s_mix, not subsonic, d)


@njit(**JIT)
def states(T, Tt, far, ln_pt, s_ref, R, d, out):
    """The isentrope's states at static T: out (5, n) = (p, V, Mach, ln(rho V), d ln(rho V)/d ln T),
    with h(Tt) - h(T) from h_drop (no cancellation near Tt; V = 0 at T = Tt, where ln(rho V) is -inf)."""
    for i in range(T.size):
        w0, w1, w2, lnp_term, s_mix = _entropy_terms(far[i], d)
        _, cp, _, _, s0, a1 = rows(T[i], w0, w1, w2, d)
        gamma = cp / (cp - gas_R(w0, w1, w2, d))
        dlnp, w, V2 = _pt_free_state(s_ref[i], R[i], T[i], _entropy(T[i], s0, a1, lnp_term, s_mix),
                                     h_drop(T[i], Tt[i], w0, w1, w2, d))
        V = math.sqrt(V2)
        out[0, i] = math.exp(ln_pt[i] + dlnp)
        out[1, i] = V
        out[2, i] = V / math.sqrt(gamma * R[i] * T[i])
        out[3, i] = ln_pt[i] + w
        out[4, i] = cp / R[i] - 1.0 - cp * T[i] / V2

