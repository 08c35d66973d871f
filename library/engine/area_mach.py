"""Isentropic quasi-1-D flow of a frozen gas (variable cp) and the area-Mach relation.

The states of an isentropic expansion from totals (Tt, pt) at fuel-air ratio far are parametrised
by their static temperature T, which makes every quantity explicit (no inner iteration):

    V^2 = 2 (h(Tt) - h(T))                          energy
    ln p = ln pt + (s(T, P_REF) - s(Tt, P_REF)) / R  s(T, p) = s(Tt, pt), frozen R (P_REF = 1 bar)
    rho V = p V / (R T),   M = V / sqrt(gamma(T) R T)

(the same relations as hitecc.library.gas.thermo.flow, so states agree with gas.static_from_total
to round-off). Every state is pt times a function of (T; Tt, far), so the sonic state, which costs
an inversion, is memoised per (Tt, far) (library/gas/thermo/memo.py): a Jacobian column that moves
only pt reuses it. h(Tt) - h(T) comes from gas.h_drop, free of the cancellation near Tt (low Mach).
The mass flux rho V has its maximum at M = 1 (d ln(rho V) = (1 - M^2) d ln V; for a
thermally perfect gas the isentropic sound speed is sqrt(gamma(T) R T)), where

    d ln(rho V) / d ln T = cp/R - 1 - cp T / V^2     (zero at V^2 = gamma R T since R/cp = (gamma-1)/gamma).

The area ratio A/A* = (rho V)* / (rho V), from continuity, is Anderson's eq. 5.20 for a perfect gas,
A/A* = (1/M) [2/(g+1) (1 + (g-1)/2 M^2)]^((g+1)/(2(g-1))) (Modern Compressible Flow, 3rd ed.), and
holds for variable cp as written. Its inverse has a double root at the sonic point (A/A* - 1 ~ (M-1)^2),
so it is solved in the regular variable

    u(T) = sign(T - T*) sqrt(ln((rho V)* / (rho V)(T))),    u = +/- sqrt(ln(A/A*)),

which is smooth and increasing in ln T through the sonic point (u ~ alpha (ln T - ln T*), alpha =
sqrt((g+1)/2)/(g-1) for a perfect gas): Newton from a perfect-gas guess (`_newton_in_bracket`), the
bracketed Newton (roots.py) as its safeguard; subsonic branch T* < T < Tt, supersonic
branch 0.02 T* < T < T* (A/A* up to ~1e4). Near A/A* = 1 the branch Mach numbers are ill-conditioned
by nature: a relative change eps of the area moves M by ~sqrt(eps).

Only frozen models (perfect, two-gas sections, nasa-frozen): with `equilibrium` R depends on T and p
and the explicit entropy relation does not hold (InputError).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hitecc.errors import InputError
from hitecc.library.gas.thermo.memo import Memo, key_of

from .roots import TOL as ROOT_TOL
from .roots import bracketed_newton

SUBSONIC, SUPERSONIC = "subsonic", "supersonic"
BRANCHES = (SUBSONIC, SUPERSONIC)
T_MIN_OVER_SONIC = 0.02  # lower end of the supersonic bracket, T / T*
T_FLOOR = 10.0  # K, the thermo library's own floor


def _f(x):
    return np.asarray(x, dtype=float)


def _out(x):
    x = np.asarray(x, dtype=float)
    return x[()] if x.ndim == 0 else x


def check_frozen(gas):
    if getattr(gas, "needs_pressure", False):
        raise InputError(f"quasi-1-D nozzle flow needs a frozen gas model, not {gas.name!r}",
                         allowed="perfect, two-gas (a section), nasa-frozen")


def check_branch(branch: str) -> str:
    if branch not in BRANCHES:
        raise InputError(f"unknown flow branch {branch!r}", allowed=", ".join(BRANCHES))
    return branch


class IsentropicState(NamedTuple):
    """Static state on the isentrope: T [K], p [Pa], V [m/s], Mach, ln(rho V) and d ln(rho V)/d ln T."""

    T: np.ndarray
    p: np.ndarray
    V: np.ndarray
    mach: np.ndarray
    ln_flux: np.ndarray
    dln_flux: np.ndarray


P_REF = 1.0e5  # Pa: the pressure of the pt-free entropy s(T, P_REF) the states are measured from
_sonic_memo = Memo(64)
_area_memo = Memo(64)  # static T at an area ratio, per (Tt, far, A/A*, branch)


def _pt_free(gas, Tt, far):
    """(ht, s_ref, R, T_sonic, dlnp_sonic, w_sonic, gamma_sonic) of the totals (Tt, far): everything of
    the isentrope that does not depend on pt (a frozen gas), memoised on the exact bytes of Tt and far.

    s_ref = s(Tt, P_REF); the sonic state has ln p* - ln pt = dlnp_sonic and ln (rho V)* - ln pt =
    w_sonic (Isentrope.at's pt-free parts), so a finite-difference column that moves only pt (or
    nothing the isentrope reads) reuses the static-temperature inversion. Identical inputs give the
    identical numbers, whether memoised or not.
    """
    key = (gas, key_of(Tt), key_of(far))
    found = _sonic_memo.get(key)
    if found is None:
        ht, cp_t, s_ref, _ = gas.hcsg(Tt, far)
        R = gas.R(Tt, far)
        T_sonic = _f(gas.static_T(Tt, 1.0, far, totals=(ht, cp_t)))
        if T_sonic.shape != Tt.shape:
            T_sonic = np.broadcast_to(T_sonic, Tt.shape)
        h, _, s, g = gas.hcsg(T_sonic, far)
        dlnp, w, _ = _pt_free_state(s_ref, R, T_sonic, s, ht - h)  # V*^2 = gamma R T* > 0: no cancellation
        found = tuple(np.asarray(x, dtype=float) for x in (ht, s_ref, R, T_sonic, dlnp, w, g))
        for x in found:
            if x.flags.writeable:
                x.flags.writeable = False  # shared by every Isentrope of these totals
        if Tt.size <= 256:
            _sonic_memo.put(key, found)
    return found


def _pt_free_state(s_ref, R, T, s, h_drop):
    """(ln p - ln pt, ln(rho V) - ln pt, V^2) at static T from s(T, P_REF) and h(Tt) - h(T).
    At T = Tt (V = 0) w is -inf: a caller that can get there ignores numpy's divide warning."""
    V2 = np.maximum(2.0 * h_drop, 0.0)
    dlnp = (s - s_ref) / R
    w = dlnp - np.log(R * T) + 0.5 * np.log(V2)
    return dlnp, w, V2


class Isentrope:
    """The isentropic expansion from totals (Tt, pt, far), states parametrised by static T.

    Tt and pt broadcast together; far is a scalar or an array of that shape. T_sonic, p_sonic,
    flux_sonic (= gas.mass_flux(Tt, pt, 1, far)) are computed once. Every state is pt times a
    function of (T; Tt, far): ln p = ln pt + (s(T, P_REF) - s(Tt, P_REF))/R, so the sonic state is
    memoised per (Tt, far) (_pt_free).
    """

    def __init__(self, gas, Tt, pt, far=0.0):
        check_frozen(gas)
        self.gas = gas
        Tt, pt = _f(Tt), _f(pt)
        if Tt.shape != pt.shape:
            Tt, pt = np.broadcast_arrays(Tt, pt)
        self.Tt, self.pt = Tt, pt
        if np.ndim(far) != 0:
            far = _f(far)
            if far.shape != Tt.shape:
                far = np.broadcast_to(far, Tt.shape)
        self.far = far
        self.ht, self.s_ref, self.R, self.T_sonic, dlnp, self._w_sonic, self.gamma_sonic = _pt_free(gas, Tt, self.far)
        w = self._w_sonic
        self.ln_pt = np.log(pt)
        self.p_sonic = np.exp(self.ln_pt + dlnp)
        self.ln_flux_sonic = self.ln_pt + w

    @property
    def st(self):
        """s(Tt, pt)."""
        return self.gas.s(self.Tt, self.pt, self.far)

    @property
    def flux_sonic(self):
        return np.exp(self.ln_flux_sonic)

    def at(self, T) -> IsentropicState:
        """The state at static temperature T (< Tt; T = Tt is the stagnation state); one property call
        gas.hcsg (h, cp, s(T, P_REF), gamma) and gas.h_drop."""
        T = _f(T)
        _, cp, s, gamma = self.gas.hcsg(T, self.far)
        R = self.R
        with np.errstate(divide="ignore"):  # the stagnation state, V = 0
            dlnp, w, V2 = _pt_free_state(self.s_ref, R, T, s, self.gas.h_drop(T, self.Tt, self.far))
            dln_flux = cp / R - 1.0 - cp * T / V2
        V = np.sqrt(V2)
        mach = V / np.sqrt(gamma * R * T)
        return IsentropicState(T, np.exp(self.ln_pt + dlnp), V, mach, self.ln_pt + w, dln_flux)

    def at_pressure(self, p) -> IsentropicState:
        """The state at static pressure p (<= pt): s(T, P_REF) = s(Tt, P_REF) + R ln(p/pt); guess the
        perfect gas at gamma(T*), T = Tt (p/pt)^((gamma-1)/gamma)."""
        ratio = np.minimum(_f(p) / self.pt, 1.0)
        g = self.gamma_sonic
        T = self.gas.T_from_s(self.s_ref + self.R * np.log(ratio), P_REF, self.far,
                              T_guess=self.Tt * ratio ** ((g - 1.0) / g))
        return self.at(T)

    def _guess(self, area_ratio, u_target, branch):
        """ln T of the perfect gas at gamma(T*): near sonic from the slope of u, else by fixed-point
        iteration of eq. 5.20 (contracting on each branch away from M = 1). The gamma factors are
        formed once, outside the iteration (the same numbers), and a branch of the guess that no point
        takes is not computed (numpy's per-call overhead is the cost on one or two points)."""
        g = self.gamma_sonic
        ar = np.maximum(area_ratio, 1.0)
        near = ar < 1.1
        some_near = near.any()
        if some_near and near.all():
            return np.log(self.T_sonic * np.exp(u_target * (g - 1.0) / np.sqrt(0.5 * (g + 1.0))))
        e = (g + 1.0) / (2.0 * (g - 1.0))
        M = np.full(ar.shape, 0.3 if branch == SUBSONIC else 2.5)
        if branch == SUBSONIC:
            a, b = 2.0 / (g + 1.0), 0.5 * (g - 1.0)
            for _ in range(6):
                M = (a * (1.0 + b * M * M)) ** e / ar
        else:
            a, b, inv_e = 2.0 / (g - 1.0), 0.5 * (g + 1.0), 1.0 / e
            for _ in range(6):
                M = np.sqrt(np.maximum(a * (b * (ar * M) ** inv_e - 1.0), 1.0))
        far_from_sonic = self.T_sonic * 0.5 * (g + 1.0) / (1.0 + 0.5 * (g - 1.0) * M * M)
        if not some_near:
            return np.log(far_from_sonic)
        near_sonic = self.T_sonic * np.exp(u_target * (g - 1.0) / np.sqrt(0.5 * (g + 1.0)))
        return np.log(np.where(near, near_sonic, far_from_sonic))

    def at_area_ratio(self, area_ratio, branch: str) -> IsentropicState:
        """The state where A/A* = area_ratio (>= 1) on the `branch` ("subsonic" or "supersonic").

        The root T depends on (Tt, far, area_ratio, branch) only (the residual uses the pt-free
        ln(rho V) - ln pt), so it is memoised on their exact bytes like the sonic state.
        """
        check_branch(branch)
        area_ratio = _f(area_ratio)
        if area_ratio.shape != self.Tt.shape:
            area_ratio = np.broadcast_to(area_ratio, self.Tt.shape)
        if not (area_ratio >= 1.0 - 1e-12).all():
            raise InputError(f"area ratio A/A* = {np.min(area_ratio):.6g} is below 1 (no isentropic state)",
                             allowed="A/A* >= 1")
        key = (self.gas, key_of(self.Tt), key_of(self.far), key_of(area_ratio), branch)
        T = _area_memo.get(key)
        if T is None:
            T = np.asarray(self._solve_area_ratio(area_ratio, branch))
            T.flags.writeable = False
            if T.size <= 256:
                _area_memo.put(key, T)
        return self.at(T)

    def _solve_area_ratio(self, area_ratio, branch: str) -> np.ndarray:
        if not (area_ratio > 1.0).any():  # A = A*, as a convergent nozzle's throat: the sonic state itself
            return np.exp(np.log(self.T_sonic))  # (what the solve's exp(x_sonic) gives, to the bit)
        sign = 1.0 if branch == SUBSONIC else -1.0
        u_target = sign * np.sqrt(np.log(np.maximum(area_ratio, 1.0)))
        x_sonic = np.log(self.T_sonic)
        x0 = self._guess(area_ratio, u_target, branch)
        if branch == SUBSONIC:
            lo, hi = x_sonic, np.log(self.Tt)
        else:
            lo, hi = np.log(np.maximum(T_MIN_OVER_SONIC * self.T_sonic, T_FLOOR)), x_sonic

        gas, far, R = self.gas, self.far, self.R
        # on the supersonic branch T < T* < Tt: the plain difference h(Tt) - h(T) has no cancellation
        # to speak of (a relative error of a few 1e-16, far below the root's ~1e-14), and costs no
        # second kernel call; near Tt (the subsonic branch at large A/A*) gas.h_drop keeps its digits
        plain_drop = branch == SUPERSONIC

        def residual(x):  # u has the branch's sign: both solvers keep x on the branch's side of x_sonic
            T = np.exp(x)
            h, cp, s, _ = gas.hcsg(T, far)
            _, w, V2 = _pt_free_state(self.s_ref, R, T, s, self.ht - h if plain_drop else gas.h_drop(T, self.Tt, far))
            u = sign * np.sqrt(np.maximum(self._w_sonic - w, 0.0))
            slope = -(cp / R - 1.0 - cp * T / V2) / (2.0 * u)  # infinite at the sonic point (u = 0)
            return u - u_target, slope

        with np.errstate(divide="ignore", invalid="ignore"):  # once for the whole solve, not per iteration
            x = _newton_in_bracket(residual, x0, lo, hi)
            if x is None:
                x = bracketed_newton(residual, x0, lo, hi, what=f"{branch} Mach number at A/A*")
        return np.exp(np.where(u_target == 0.0, x_sonic, x))


NEWTON_MAX_ITER = 8


def _newton_in_bracket(residual, x0, lo, hi):
    """Plain Newton on u(ln T), smooth and increasing on the branch, from the perfect-gas guess. With
    quadratic convergence the error left after a step s is about C s^2, C estimated from the last two
    steps (s / s_prev^2); once that is below roots.TOL (1 + |x|), bracketed_newton's own tolerance, the
    stepped iterate is returned without another residual call (three calls on the supersonic branch
    instead of four). A step beyond the bracket goes halfway to its end. None if the guess is outside
    the bracket, a step is not finite or NEWTON_MAX_ITER steps did not converge (then the safeguarded
    roots.bracketed_newton solves from the guess). On one or two points the cost is numpy's per-call
    overhead, which the bracketing's bookkeeping about doubles; the root agrees with bracketed_newton's
    to its tolerance (a few 1e-14 in ln T, the residual's round-off floor near the sonic point).
    The caller ignores numpy's divide and invalid warnings (a non-finite step is handled here)."""
    x = np.array(np.broadcast_to(x0, np.shape(lo)), dtype=float)
    if not ((x > lo) & (x < hi)).all():  # the perfect-gas guess is off (a large subsonic A/A*, T near Tt)
        return None
    last = None  # the size of the previous Newton step
    for _ in range(NEWTON_MAX_ITER):
        r, slope = residual(x)
        step = -r / slope  # inside the bracket (not at the sonic point) the slope is finite and positive
        x_new = x + step
        if not ((x_new > lo) & (x_new < hi)).all():  # one test in the usual case, where every step lands inside
            if not np.isfinite(step).all():
                return None
            outside = (x_new <= lo) | (x_new >= hi)  # an overshoot (far from the root): halfway to the end
            x = np.where(outside, 0.5 * (x + np.where(x_new >= hi, hi, lo)), x_new)
            last = None
            continue
        size = float(np.abs(step).max())
        tol = ROOT_TOL * (1.0 + float(np.abs(x).max()))
        if size <= tol or last is not None and last > 0.0 and size * size * size / (last * last) <= tol:
            return x_new
        x, last = x_new, size
    return None


def area_ratio_mach(gas, Tt, pt, area_ratio, far=0.0, branch: str = SUBSONIC):
    """Mach number where A/A* = area_ratio (>= 1) on the subsonic or supersonic branch.

    A/A* = gas.mass_flux(Tt, pt, 1, far) / gas.mass_flux(Tt, pt, M, far) (variable cp); vectorised
    over Tt, pt, area_ratio (far a scalar or of their broadcast shape).
    """
    Tt, pt, area_ratio = np.broadcast_arrays(_f(Tt), _f(pt), _f(area_ratio))
    return _out(Isentrope(gas, Tt, pt, far).at_area_ratio(area_ratio, branch).mach)


def area_ratio_of_mach(gas, Tt, pt, mach, far=0.0):
    """A/A* at Mach number `mach` (> 0): the mass-flux ratio (rho V)* / (rho V)."""
    return _out(gas.mass_flux(Tt, pt, 1.0, far) / gas.mass_flux(Tt, pt, mach, far))


__all__ = ["BRANCHES", "SUBSONIC", "SUPERSONIC", "IsentropicState", "Isentrope", "area_ratio_mach",
           "area_ratio_of_mach"]
