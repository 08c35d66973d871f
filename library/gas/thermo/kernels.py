"""Compiled (numba) kernels of the nasa-frozen model: every property and inversion of one point.

A network element asks the gas model for one point at a time (arrays of size 1, or 2-4), where
numpy's per-call overhead (~1-2 us per ufunc on a tiny array) was the whole cost of a property call.
Here one compiled call does everything for a point: the building-block weights of its far, the
kernel rows of its temperature range, and for the inversions the Halley iteration itself.

Two entry points, each compiled once (one signature) and cached on disk (`cache=True`):

    point(kind, x0, x1, x2, x3, x4, d) -> 6 floats      one point, float arguments
    points(kind, x, d, out)                               out[:, i] = point(kind, *x[:, i], d)[:k]

`kind` selects what is computed (K_* below; the x's it reads are listed there), `d` is the model's
packed data (pack()). NasaFrozen (models.py) calls `point` when every argument has one element and
`points` otherwise, so both paths run the same per-point code and give the same numbers.

The kernel rows of a building block (a1..a7 its mass-specific NASA coefficients on one range; the
power coefficients of T^0..T^5 are kernel_table()'s):

    h = a6 + a1 T + a2 T^2/2 + a3 T^3/3 + a4 T^4/4 + a5 T^5/5
    cp = a1 + a2 T + a3 T^2 + a4 T^3 + a5 T^4
    dcp/dT = a2 + 2 a3 T + 3 a4 T^2 + 4 a5 T^3,  d2cp/dT2 = 2 a3 + 6 a4 T + 12 a5 T^2
    s0 - a1 ln T = a7 + a2 T + a3 T^2/2 + a4 T^3/3 + a5 T^4/4,  and a1 itself

and a mixture's row is sum_{p, b} (T^p w_b) M[b, row, range, p] with the weights w(far) =
(1, b, u)/(1 + far) of air, burnt and unburnt fuel (b = min(far, far_st), u = max(far - far_st, 0);
mixture.py), the products (T^p w_b) summed power-major like the numpy kernel this replaces.

All functions use numpy's error model (a division by zero gives inf or nan, as numpy did, instead
of Python's ZeroDivisionError); no fastmath (IEEE arithmetic, no reassociation), so the numbers do
not depend on the compiler's choices. The inversions' constants live here (newton.py re-exports
them): numba's cache would not notice a change to a constant imported from another file.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hitecc.library.compiled import JIT

# safeguards and tolerances of the inversions (newton.py uses the same)
T_FLOOR = 10.0  # K
T_CEILING = 20000.0  # K
REL_TOL = 1e-13
MAX_LOG_STEP = 0.5
UP = float(np.exp(MAX_LOG_STEP) - 1.0)  # largest relative rise of T per step
DOWN = float(1.0 - np.exp(-MAX_LOG_STEP))  # largest relative fall of T per step
HALLEY_TOL = 2e-6  # relative step below which a Halley step is the last one (its error ~ step^3 < 1e-17)
HALLEY_MAX_ITER = 8  # then the safeguarded newton.solve_T takes over from the last iterate
T_GUESS = 1000.0  # K, where the default guesses of T(h) and T(s) linearise

KERNEL_ROWS = ("h", "cp", "dcp", "d2cp", "s", "a1")

# kinds: the residuals of the inversions (x0 = T, x1 = target, x2 = aux, x3 = far) -> (r, r', r'')
RES_H = 0  # h(T) - h_target, in T
RES_S0 = 1  # s0(T) - s0_target, in ln T
RES_STATIC = 2  # h(T) + aux gamma(T) T - ht (aux = M^2 R/2), in T
# properties
K_PROPS = 3  # (T, far) -> (h, cp, gamma, R)
K_PROPS_S = 4  # (T, far, p) -> (h, cp, gamma, R, s(T, p))
K_H_DROP = 5  # (T, Tt, far) -> (h(Tt) - h(T),)
K_P_STATIC = 6  # (T, Tt, pt, far) -> (pt exp((s0(T) - s0(Tt))/R),)
# inversions -> (T, converged 1.0/0.0, target, aux[, p]): target and aux are the residual's, for
# newton.solve_T on the points Halley did not converge
K_T_OF_H = 7  # (h, far)
K_T_OF_H_GUESS = 8  # (h, far, T_guess)
K_T_OF_S = 9  # (s, p, far)
K_T_OF_S_GUESS = 10  # (s, p, far, T_guess)
K_ISENTROPIC = 11  # (T1, p1, p2, far)
K_STATIC = 12  # (Tt, mach, far)
K_STATIC_TOTALS = 13  # (Tt, mach, far, h(Tt), cp(Tt))
K_STATIC_P = 14  # (Tt, pt, mach, far) -> (T, converged, ht, aux, p)

# layout of the packed data d (pack())
D_NR, D_NS, D_FAR_ST, D_R, D_P0, D_RU, D_BREAKS = 0, 1, 2, 3, 6, 7, 8


def kernel_table(a: np.ndarray) -> np.ndarray:
    """Power coefficients of the kernel rows from NASA coefficients a (..., n_ranges, 7):
    shape (..., 6 rows, n_ranges, 6 powers of T)."""
    z = np.zeros(a.shape[:-1])
    a1, a2, a3, a4, a5, a6, a7 = (a[..., k] for k in range(7))
    rows = [
        [a6, a1, a2 / 2, a3 / 3, a4 / 4, a5 / 5],  # h
        [a1, a2, a3, a4, a5, z],  # cp
        [a2, 2.0 * a3, 3.0 * a4, 4.0 * a5, z, z],  # dcp/dT
        [2.0 * a3, 6.0 * a4, 12.0 * a5, z, z, z],  # d2cp/dT2
        [a7, a2, a3 / 2, a4 / 3, a5 / 4, z],  # s0 - a1 ln T
        [a1, z, z, z, z, z],  # a1
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-3)


def pack(blocks, breaks, block_moles, far_stoich, block_R, p0, R_universal) -> np.ndarray:
    """The model data of the kernels as one float64 vector (one argument: a compiled call's cost
    grows with its number of array arguments).

    blocks: NASA coefficients of the three building blocks, (3, n_ranges, 7); breaks: the interior
    range breaks (n_ranges - 1); block_moles: moles per kg of the blocks, (3, n_species); block_R:
    their gas constants (3). Layout: [n_ranges, n_species, far_st, R_air, R_burn, R_fuel, p0, R_u,
    breaks, kernel_table(blocks) (3, 6, n_ranges, 6), block_moles].
    """
    blocks = np.asarray(blocks, dtype=float)
    breaks = np.asarray(breaks, dtype=float).reshape(-1)
    moles = np.asarray(block_moles, dtype=float)
    if blocks.shape[0] != 3 or breaks.size != blocks.shape[1] - 1 or moles.shape[0] != 3:
        raise ValueError("pack: three building blocks, n_ranges - 1 breaks")
    head = [blocks.shape[1], moles.shape[1], far_stoich, *np.asarray(block_R, dtype=float), p0, R_universal]
    return np.concatenate([np.array(head, dtype=float), breaks, kernel_table(blocks).reshape(-1),
                           moles.reshape(-1)])


@njit(**JIT)
def weights(far, d):
    """(w_air, w_burn, w_fuel) = (1, min(far, far_st), max(far - far_st, 0))/(1 + far); a NaN far
    gives NaN weights (numpy's minimum and maximum propagate it)."""
    fs = d[D_FAR_ST]
    b = fs if far > fs else far
    u = far - fs
    if u < 0.0:
        u = 0.0
    q = 1.0 + far
    return 1.0 / q, b / q, u / q


@njit(**JIT)
def gas_R(w0, w1, w2, d):
    """R = w . (gas constants of the blocks)."""
    return w0 * d[D_R] + w1 * d[D_R + 1] + w2 * d[D_R + 2]


@njit(**JIT)
def mixing_entropy(w0, w1, w2, d):
    """s_mix = -R sum x ln x = -R_u sum m_i ln(m_i / sum m), m = w . (moles per kg of the blocks)
    (m_i = 0 contributes 0, like scipy's xlogy; a round-off m_i < 0, O2 at stoichiometric, is 0)."""
    nr, ns = int(d[D_NR]), int(d[D_NS])
    o = D_BREAKS + nr - 1 + 108 * nr
    total = 0.0
    for i in range(ns):
        m = w0 * d[o + i] + w1 * d[o + ns + i] + w2 * d[o + 2 * ns + i]
        if m > 0.0 or m != m:  # a NaN far: NaN, like np.maximum
            total += m
    acc = 0.0
    for i in range(ns):
        m = w0 * d[o + i] + w1 * d[o + ns + i] + w2 * d[o + 2 * ns + i]
        if m > 0.0 or m != m:
            acc += m * math.log(m / total)
    return -d[D_RU] * acc


@njit(**JIT)
def fit_range(T, d):
    """Index of the fits' temperature range of T: the number of interior breaks <= T (numpy's
    searchsorted(breaks, T, side="right"); a NaN T is on the first range)."""
    j = 0
    for k in range(int(d[D_NR]) - 1):
        if T >= d[D_BREAKS + k]:
            j = k + 1
    return j


@njit(**JIT)
def _row(d, o, P0, P1, P2, P3, P4, P5, w0, w1, w2):
    """sum_{p, b} (P_p w_b) M[b, p] of one kernel row on one range, M[b, p] = d[o + b sb + p], with
    P_p = T^p (the differences Tt^p - T^p for h_drop)."""
    sb = 36 * int(d[D_NR])  # stride of the block index in the table
    acc = (P0 * w0) * d[o] + (P0 * w1) * d[o + sb] + (P0 * w2) * d[o + 2 * sb]
    acc += (P1 * w0) * d[o + 1] + (P1 * w1) * d[o + sb + 1] + (P1 * w2) * d[o + 2 * sb + 1]
    acc += (P2 * w0) * d[o + 2] + (P2 * w1) * d[o + sb + 2] + (P2 * w2) * d[o + 2 * sb + 2]
    acc += (P3 * w0) * d[o + 3] + (P3 * w1) * d[o + sb + 3] + (P3 * w2) * d[o + 2 * sb + 3]
    acc += (P4 * w0) * d[o + 4] + (P4 * w1) * d[o + sb + 4] + (P4 * w2) * d[o + 2 * sb + 4]
    acc += (P5 * w0) * d[o + 5] + (P5 * w1) * d[o + sb + 5] + (P5 * w2) * d[o + 2 * sb + 5]
    return acc


@njit(**JIT)
def rows(T, w0, w1, w2, d):
    """The six kernel rows (h, cp, dcp/dT, d2cp/dT2, s0 - a1 ln T, a1) at T on T's range."""
    nr = int(d[D_NR])
    o = D_BREAKS + nr - 1 + 6 * fit_range(T, d)  # M[0, row 0, range, 0]; a row is 6 nr further
    P2 = T * T
    P3 = P2 * T
    P4 = P3 * T
    P5 = P4 * T
    s = 6 * nr
    return (_row(d, o, 1.0, T, P2, P3, P4, P5, w0, w1, w2),
            _row(d, o + s, 1.0, T, P2, P3, P4, P5, w0, w1, w2),
            _row(d, o + 2 * s, 1.0, T, P2, P3, P4, P5, w0, w1, w2),
            _row(d, o + 3 * s, 1.0, T, P2, P3, P4, P5, w0, w1, w2),
            _row(d, o + 4 * s, 1.0, T, P2, P3, P4, P5, w0, w1, w2),
            _row(d, o + 5 * s, 1.0, T, P2, P3, P4, P5, w0, w1, w2))


@njit(**JIT)
def h_drop(T, Tt, w0, w1, w2, d):
    """h(Tt) - h(T) without the cancellation of the difference near Tt (a low Mach number):

        h(Tt) - h(T) = sum_k c_k (Tt^k - T^k),   Tt^k - T^k = T^k expm1(k ln(Tt/T))

    with ln(Tt/T) = log1p((Tt - T)/T): each term to a few ulps of itself. Where T and Tt fall in
    different ranges of the fits, the plain difference h(Tt) - h(T).
    """
    j = fit_range(T, d)
    if fit_range(Tt, d) != j:
        return rows(Tt, w0, w1, w2, d)[0] - rows(T, w0, w1, w2, d)[0]
    x = math.log1p((Tt - T) / T)
    P2 = T * T
    P3 = P2 * T
    P4 = P3 * T
    P5 = P4 * T
    o = D_BREAKS + int(d[D_NR]) - 1 + 6 * j
    # the differences D_p = T^p expm1(p x) in place of T^p; D_0 = 0: the constant drops out
    return _row(d, o, 0.0, T * math.expm1(x), P2 * math.expm1(2.0 * x), P3 * math.expm1(3.0 * x),
                P4 * math.expm1(4.0 * x), P5 * math.expm1(5.0 * x), w0, w1, w2)


@njit(**JIT)
def residual(kind, T, target, aux, w0, w1, w2, R, d):
    """(r, r', r'') of inversion `kind` at T (derivatives in ln T for RES_S0, else in T).

    RES_S0: d s0/d ln T = cp, d2 s0/d (ln T)^2 = T dcp/dT. RES_STATIC, r = h(T) + k gamma T - ht with
    k = aux = M^2 R/2: with D = cp - R, gamma = cp/D, gamma' = -R cp'/D^2 and gamma'' = -R (cp'' D -
    2 cp'^2)/D^3, r' = cp + k (gamma + T gamma') and r'' = cp' + k (2 gamma' + T gamma'').
    """
    h, cp, dcp, d2cp, s, a1 = rows(T, w0, w1, w2, d)
    if kind == RES_H:
        return h - target, cp, dcp
    if kind == RES_S0:
        return s + a1 * math.log(T) - target, cp, T * dcp
    D = cp - R
    g = cp / D
    dg = -R * dcp / (D * D)
    d2g = -R * (d2cp * D - 2.0 * dcp * dcp) / (D * D * D)
    return h + aux * g * T - target, cp + aux * (g + T * dg), dcp + aux * (2.0 * dg + T * d2g)


@njit(**JIT)
def _clip_T(T):
    """T held in [T_FLOOR, T_CEILING] (a NaN stays NaN, as with np.minimum and np.maximum)."""
    if T > T_CEILING:
        return T_CEILING
    if T < T_FLOOR:
        return T_FLOOR
    return T


@njit(**JIT)
def halley(kind, T0, target, aux, w0, w1, w2, R, d):
    """Solve residual(kind, T) = 0 for one point by Halley's method: (T, 1.0), or (the last
    iterate, 0.0) when not converged in HALLEY_MAX_ITER steps (newton.solve_T takes over).

    The step is Halley's, dx = (r / r') / (c - 1), c = r r'' / (2 r'^2) limited to [-1, 1/2] (an
    undefined c, where r' = 0, counts as 1/2: the capped Newton step), in ln T for RES_S0 and
    relative in T otherwise, capped at a factor e^0.5 in T; the iterate is clipped to [T_FLOOR,
    T_CEILING]. It converges cubically: a step below HALLEY_TOL (2e-6) relative leaves an error
    ~(2e-6)^3, below round-off, so the stepped iterate is returned without another evaluation. The
    fits are only piecewise smooth: a last step that changes the range (where the two polynomials
    disagree by ~1e-9) is not accepted unless it is below REL_TOL (a target in the fits' jump has
    no exact root).
    """
    t = _clip_T(T0)
    for _ in range(HALLEY_MAX_ITER):
        r, d1, d2 = residual(kind, t, target, aux, w0, w1, w2, R, d)
        newton = r / d1
        c = 0.5 * newton * d2 / d1
        if not c < 0.5:  # NaN too
            c = 0.5
        elif c < -1.0:
            c = -1.0
        step = newton / (c - 1.0)
        if kind == RES_S0:
            if step > MAX_LOG_STEP:
                step = MAX_LOG_STEP
            elif step < -MAX_LOG_STEP:
                step = -MAX_LOG_STEP
            t_new = t * math.exp(step)
        else:
            if step > UP * t:
                step = UP * t
            elif step < -DOWN * t:
                step = -DOWN * t
            step = step / t
            t_new = t * (1.0 + step)
        t_new = _clip_T(t_new)
        if abs(step) <= HALLEY_TOL and (fit_range(t_new, d) == fit_range(t, d) or not abs(step) > REL_TOL):
            return t_new, 1.0
        t = t_new
    return t, 0.0


@njit(**JIT)
def static_T(Tt, mach, w0, w1, w2, R, ht, cp_t, d):
    """(T, converged 1.0/0.0, k): static T at Mach number `mach` from total Tt, h(T) + M^2 gamma(T) R T/2
    = h(Tt) by Halley (RES_STATIC) from Tt/(1 + (gamma(Tt) - 1) M^2/2); ht, cp_t = h(Tt), cp(Tt)."""
    half_m2 = 0.5 * mach * mach
    k = half_m2 * R
    T, ok = halley(RES_STATIC, Tt / (1.0 + R / (cp_t - R) * half_m2), ht, k, w0, w1, w2, R, d)
    return T, ok, k


@njit(**JIT)
def p_static(T, Tt, pt, w0, w1, w2, R, d):
    """Static p of the static T on the isentrope of the totals (Tt, pt): pt exp((s0(T) - s0(Tt))/R)."""
    q = rows(T, w0, w1, w2, d)
    qt = rows(Tt, w0, w1, w2, d)
    return pt * math.exp((q[4] + q[5] * math.log(T) - (qt[4] + qt[5] * math.log(Tt))) / R)


@njit(**JIT)
def point(kind, x0, x1, x2, x3, x4, d):
    """What `kind` (K_*, RES_*) computes on one point from its arguments x0..x4 (unused ones are
    ignored): a tuple of 6 floats, the unused entries 0."""
    if kind <= RES_STATIC:  # (T, target, aux, far)
        w0, w1, w2 = weights(x3, d)
        r, d1, d2 = residual(kind, x0, x1, x2, w0, w1, w2, gas_R(w0, w1, w2, d), d)
        return r, d1, d2, 0.0, 0.0, 0.0
    if kind == K_PROPS or kind == K_PROPS_S:  # (T, far[, p])
        w0, w1, w2 = weights(x1, d)
        R = gas_R(w0, w1, w2, d)
        h, cp, _, _, s, a1 = rows(x0, w0, w1, w2, d)
        g = cp / (cp - R)
        if kind == K_PROPS:
            return h, cp, g, R, 0.0, 0.0
        return h, cp, g, R, s + a1 * math.log(x0) - R * math.log(x2 / d[D_P0]) + mixing_entropy(w0, w1, w2, d), 0.0
    if kind == K_H_DROP:  # (T, Tt, far)
        w0, w1, w2 = weights(x2, d)
        return h_drop(x0, x1, w0, w1, w2, d), 0.0, 0.0, 0.0, 0.0, 0.0
    if kind == K_P_STATIC:  # (T, Tt, pt, far)
        w0, w1, w2 = weights(x3, d)
        return p_static(x0, x1, x2, w0, w1, w2, gas_R(w0, w1, w2, d), d), 0.0, 0.0, 0.0, 0.0, 0.0
    if kind == K_T_OF_H or kind == K_T_OF_H_GUESS:  # (h, far[, T_guess])
        w0, w1, w2 = weights(x1, d)
        if kind == K_T_OF_H:  # linear in h about 1000 K: within ~15 % from 200 to 3500 K
            q = rows(T_GUESS, w0, w1, w2, d)
            T0 = T_GUESS + (x0 - q[0]) / q[1]
        else:
            T0 = x2
        T, ok = halley(RES_H, T0, x0, 0.0, w0, w1, w2, 0.0, d)
        return T, ok, x0, 0.0, 0.0, 0.0
    if kind == K_T_OF_S or kind == K_T_OF_S_GUESS:  # (s, p, far[, T_guess])
        w0, w1, w2 = weights(x2, d)
        R = gas_R(w0, w1, w2, d)
        # s0_mix(T) target: the pressure and mixing terms moved to the right-hand side
        s0 = x0 + R * math.log(x1 / d[D_P0]) - mixing_entropy(w0, w1, w2, d)
        if kind == K_T_OF_S:
            q = rows(T_GUESS, w0, w1, w2, d)
            T0 = T_GUESS * math.exp((s0 - (q[4] + q[5] * math.log(T_GUESS))) / q[1])
        else:
            T0 = x3
        T, ok = halley(RES_S0, T0, s0, 0.0, w0, w1, w2, R, d)
        return T, ok, s0, 0.0, 0.0, 0.0
    if kind == K_ISENTROPIC:  # (T1, p1, p2, far): s0(T2) = s0(T1) + R ln(p2/p1)
        w0, w1, w2 = weights(x3, d)
        R = gas_R(w0, w1, w2, d)
        q = rows(x0, w0, w1, w2, d)
        R_ln = R * math.log(x2 / x1)
        # guess: the perfect gas at the inlet cp, T1 (p2/p1)^(R/cp(T1))
        s0 = q[4] + q[5] * math.log(x0) + R_ln
        T, ok = halley(RES_S0, x0 * math.exp(R_ln / q[1]), s0, 0.0, w0, w1, w2, R, d)
        return T, ok, s0, 0.0, 0.0, 0.0
    # static T: (Tt, mach, far[, ht, cp_t]) or (Tt, pt, mach, far) for K_STATIC_P
    far = x3 if kind == K_STATIC_P else x2
    mach = x2 if kind == K_STATIC_P else x1
    w0, w1, w2 = weights(far, d)
    R = gas_R(w0, w1, w2, d)
    if kind == K_STATIC_TOTALS:
        ht, cp_t = x3, x4
    else:
        q = rows(x0, w0, w1, w2, d)
        ht, cp_t = q[0], q[1]
    T, ok, k = static_T(x0, mach, w0, w1, w2, R, ht, cp_t, d)
    p = p_static(T, x0, x1, w0, w1, w2, R, d) if kind == K_STATIC_P and ok == 1.0 else 0.0
    return T, ok, ht, k, p, 0.0


@njit(**JIT)
def points(kind, x, d, out):
    """out[:, i] = point(kind, x[0, i], .., x[4, i], d)[:out.shape[0]] for every column i of x (5, n);
    returns the number of points an inversion did not converge (0 for the other kinds)."""
    bad = 0
    for i in range(x.shape[1]):
        v = point(kind, x[0, i], x[1, i], x[2, i], x[3, i], x[4, i], d)
        for r in range(out.shape[0]):
            out[r, i] = v[r]
        if kind >= K_T_OF_H and v[1] != 1.0:
            bad += 1
    return bad
