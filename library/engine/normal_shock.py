"""Normal shock of a frozen gas with variable cp: the Rankine-Hugoniot conservation equations.

Across a stationary normal shock (Anderson, Modern Compressible Flow, 3rd ed., eqs. 3.38-3.40)

    rho1 V1 = rho2 V2 = G                 continuity
    p1 + G V1 = p2 + G V2                 momentum
    h(T1) + V1^2/2 = h(T2) + V2^2/2       energy,    rho = p / (R T).

With the velocity ratio X = V2/V1 = rho1/rho2 as unknown, continuity and momentum give
p2 = p1 + G V1 (1 - X) and T2 = p2 X / (rho1 R), i.e.

    T2 - T1 = (1 - X) (G V1 X - p1) / (rho1 R),

and the energy equation h(T2) - h(T1) = V1^2 (1 - X^2)/2, divided by (1 - X) (which removes the
trivial root X = 1 analytically, so weak shocks stay well conditioned), leaves

    F(X) = cp_mean(T1, T2) (G V1 X - p1) / (rho1 R) - V1^2 (1 + X) / 2 = 0,

cp_mean = (h(T2) - h(T1)) / (T2 - T1) (3-point Gauss-Legendre mean of cp when |T2 - T1| < 1e-3 T1,
exact for the NASA quartic cp). F is linear in X for a perfect gas (the closed form) and nearly
so otherwise; it is solved by bracketed Newton (3-4 steps) on 1/(gamma1 M1^2) < X < 1
(T2 > T1 to no change). The total-pressure ratio follows from the entropy rise at the common
total enthalpy: pt2/pt1 = exp(-(s(T2, p2) - s(T1, p1)) / R).

For a perfect gas this reproduces Anderson eqs. 3.51-3.59 (NACA 1135 eqs. 93-99). M1 <= 1 returns
state 1 unchanged (no shock); M1 -> 1+ gives M2 -> 1 smoothly. Frozen models only (perfect,
two-gas sections, nasa-frozen).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .area_mach import check_frozen
from .roots import bracketed_newton


class ShockJump(NamedTuple):
    """State behind the shock: T2 [K], p2 [Pa], M2, and the total-pressure ratio pt2/pt1."""

    T2: np.ndarray
    p2: np.ndarray
    M2: np.ndarray
    pt_ratio: np.ndarray


def _f(x):
    return np.asarray(x, dtype=float)


def _out(x):
    x = np.asarray(x, dtype=float)
    return x[()] if x.ndim == 0 else x


def normal_shock(gas, T1, p1, M1, far=0.0) -> ShockJump:
    """The state behind a normal shock in a flow at static (T1, p1) and Mach M1 (vectorised)."""
    check_frozen(gas)
    T1, p1, M1 = (np.array(a, dtype=float) for a in np.broadcast_arrays(_f(T1), _f(p1), _f(M1)))
    far = far if np.ndim(far) == 0 else np.broadcast_to(_f(far), T1.shape)
    g1 = gas.gamma(T1, far)
    V1 = M1 * np.sqrt(g1 * gas.R(T1, far) * T1)
    return _out_jump(shock_from_upstream(gas, far, T1, p1, V1, gamma1=g1))


GAUSS_SWITCH = 1e-3  # |T2 - T1| / T1 below which cp_mean is the Gauss-Legendre mean
_GAUSS_NODE = np.sqrt(0.6)


def _gauss_cp(gas, far, T1, T2):
    """3-point Gauss-Legendre mean of cp on [T1, T2] (exact for the NASA quartic cp)."""
    mid, half = 0.5 * (T1 + T2), 0.5 * (T2 - T1)
    return (5.0 * gas.cp(mid - _GAUSS_NODE * half, far) + 8.0 * gas.cp(mid, far)
            + 5.0 * gas.cp(mid + _GAUSS_NODE * half, far)) / 18.0


def _mean_cp(gas, far, T1, T2, h1, h2):
    """cp_mean = (h(T2) - h(T1)) / (T2 - T1) from h1 = h(T1), h2 = h(T2), the Gauss mean where
    |T2 - T1| < GAUSS_SWITCH T1 (the secant's cancellation). The Gauss branch costs three property
    calls, so it is evaluated only where some point needs it."""
    dT = T2 - T1
    small = np.abs(dT) < GAUSS_SWITCH * T1
    with np.errstate(divide="ignore", invalid="ignore"):
        secant = (h2 - h1) / np.where(small, 1.0, dT)
    if not small.any():
        return secant
    return np.where(small, _gauss_cp(gas, far, T1, T2), secant)


def shock_from_upstream(gas, far, T1, p1, V1, gamma1=None) -> ShockJump:
    """The jump from the upstream static state (T1, p1) at velocity V1 (arrays of one shape); gamma1:
    gas.gamma(T1, far) if the caller has it (normal_shock: one property call less)."""
    R = gas.R(T1, far)
    g1 = gas.gamma(T1, far) if gamma1 is None else gamma1
    M1 = V1 / np.sqrt(g1 * R * T1)
    rho1 = p1 / (R * T1)
    G = rho1 * V1
    shocked = M1 > 1.0
    h1 = gas.h(T1, far)

    # the products the iteration reuses, formed once in the order the expressions below evaluate them
    GV1, rho1R, half_V1sq = G * V1, rho1 * R, 0.5 * V1 * V1
    all_shocked = bool(shocked.all())  # np.where(shocked, F, 0) is F itself

    def state(X):
        return T1 + (1.0 - X) * (GV1 * X - p1) / rho1R

    def residual(X):
        excess = GV1 * X - p1
        T2 = T1 + (1.0 - X) * excess / rho1R  # state(X)
        h2, cp2, _ = gas.h_cp_R(T2, far)  # one property call per iteration
        cp_mean = _mean_cp(gas, far, T1, T2, h1, h2)
        work = excess / rho1R  # (T2 - T1) / (1 - X)
        F = cp_mean * work - half_V1sq * (1.0 + X)
        dT = T2 - T1
        with np.errstate(divide="ignore", invalid="ignore"):  # d cp_mean / d T2, 0 where T2 = T1
            dcp_dT2 = np.where(dT != 0.0, (cp2 - cp_mean) / np.where(dT != 0.0, dT, 1.0), 0.0)
        dT2_dX = (-excess + (1.0 - X) * G * V1) / rho1R
        slope = dcp_dT2 * dT2_dX * work + cp_mean * G * V1 / rho1R - half_V1sq
        if all_shocked:
            return F, slope
        return np.where(shocked, F, 0.0), np.where(shocked, slope, 1.0)

    with np.errstate(divide="ignore", invalid="ignore"):
        X_lo = np.where(shocked, 1.0 / (g1 * M1 * M1), 1.0)
        guess = (2.0 + (g1 - 1.0) * M1 * M1) / ((g1 + 1.0) * M1 * M1)  # perfect gas at gamma(T1)
    X = bracketed_newton(residual, np.where(shocked, guess, 1.0), X_lo, np.ones_like(X_lo), what="normal shock")
    X = np.where(shocked, X, 1.0)
    T2 = state(X)
    p2 = p1 + G * V1 * (1.0 - X)
    M2 = X * V1 / np.sqrt(gas.gamma(T2, far) * R * T2)
    pt_ratio = np.where(shocked, np.exp(-(gas.s(T2, p2, far) - gas.s(T1, p1, far)) / R), 1.0)
    return ShockJump(np.where(shocked, T2, T1), np.where(shocked, p2, p1), np.where(shocked, M2, M1), pt_ratio)


def _out_jump(jump):
    return ShockJump(*(_out(v) for v in jump))


__all__ = ["ShockJump", "normal_shock", "shock_from_upstream"]
