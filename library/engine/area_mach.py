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
sqrt((g+1)/2)/(g-1) for a perfect gas): Newton from a perfect-gas guess (compiled: isentrope_kernels.py), the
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
from hitecc.library.compiled import kernel_vector
from hitecc.library.gas.thermo.memo import Memo, key_of

from . import isentrope_kernels as kernels
from .roots import bracketed_newton

SUBSONIC, SUPERSONIC = "subsonic", "supersonic"
BRANCHES = (SUBSONIC, SUPERSONIC)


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


P_REF = kernels.P_REF  # Pa: the pressure of the pt-free entropy s(T, P_REF) the states are measured from
_sonic_memo = Memo(64)
_area_memo = Memo(64)  # static T at an area ratio, per (Tt, far, A/A*, branch)


def _pt_free(gas, Tt, far):
    """(ht, s_ref, R, T_sonic, dlnp_sonic, w_sonic, gamma_sonic) of the totals (Tt, far): everything of
    the isentrope that does not depend on pt (a frozen gas), memoised on the exact bytes of Tt and far.

    s_ref = s(Tt, P_REF); the sonic state has ln p* - ln pt = dlnp_sonic and ln (rho V)* - ln pt =
    w_sonic (Isentrope.at's pt-free parts), so a finite-difference column that moves only pt (or
    nothing the isentrope reads) reuses the static-temperature inversion. One compiled call
    (isentrope_kernels.sonic_states); a point whose sonic T it does not converge takes gas.static_T's
    (the safeguarded inversion) and is computed again from it. Identical inputs give the identical
    numbers, whether memoised or not.
    """
    key = (gas, key_of(Tt), key_of(far))
    found = _sonic_memo.get(key)
    if found is None:
        n = Tt.size
        Tt_flat, far_flat = kernel_vector(Tt, n), kernel_vector(far, n)
        out = np.empty((8, n))
        T_sonic = np.zeros(n)
        kernels.sonic_states(Tt_flat, far_flat, T_sonic, gas.kernel_data, out)
        failed = out[7] != 1.0
        if failed.any():
            T_sonic[failed] = gas.static_T(Tt_flat[failed], 1.0, far_flat[failed])
            kernels.sonic_states(Tt_flat, far_flat, T_sonic, gas.kernel_data, out)
        found = tuple(row.reshape(Tt.shape) for row in out[:7])
        for x in found:
            x.flags.writeable = False  # shared by every Isentrope of these totals
        if n <= 256:
            _sonic_memo.put(key, found)
    return found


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
        """The state at static temperature T (< Tt; T = Tt is the stagnation state): one compiled call
        (isentrope_kernels.states: the gas's hcsg and h_drop relations)."""
        T = _f(T)
        shape = self.Tt.shape if T.shape == self.Tt.shape else np.broadcast_shapes(T.shape, self.Tt.shape)
        n = self.Tt.size if shape == self.Tt.shape else int(np.prod(shape))
        out = np.empty((5, n))
        kernels.states(kernel_vector(T, n), *self._flat(n), self.gas.kernel_data, out)
        p, V, mach, ln_flux, dln_flux = (row.reshape(shape) for row in out)
        return IsentropicState(np.broadcast_to(T, shape) if T.shape != shape else T, p, V, mach, ln_flux, dln_flux)

    def _flat(self, n: int):
        """(Tt, far, ln pt, s_ref, R) as contiguous vectors of n entries, for isentrope_kernels.states."""
        return (kernel_vector(self.Tt, n), kernel_vector(self.far, n), kernel_vector(self.ln_pt, n),
                kernel_vector(self.s_ref, n), kernel_vector(self.R, n))

    def at_pressure(self, p) -> IsentropicState:
        """The state at static pressure p (<= pt): s(T, P_REF) = s(Tt, P_REF) + R ln(p/pt); guess the
        perfect gas at gamma(T*), T = Tt (p/pt)^((gamma-1)/gamma)."""
        ratio = np.minimum(_f(p) / self.pt, 1.0)
        g = self.gamma_sonic
        T = self.gas.T_from_s(self.s_ref + self.R * np.log(ratio), P_REF, self.far,
                              T_guess=self.Tt * ratio ** ((g - 1.0) / g))
        return self.at(T)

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
        """Static T at A/A* = area_ratio on the branch: the compiled Newton (isentrope_kernels.area_ratio_T)
        from the perfect-gas guess; points it does not converge by the safeguarded bracketed Newton."""
        shape = self.Tt.shape
        n = self.Tt.size
        out = np.empty((5, n))
        subsonic = branch == SUBSONIC
        args = (kernel_vector(area_ratio, n), kernel_vector(self.Tt, n), kernel_vector(self.far, n),
                kernel_vector(self.ht, n), kernel_vector(self.s_ref, n), kernel_vector(self.R, n))
        kernels.area_ratio_T(*args, kernel_vector(self.T_sonic, n), kernel_vector(self._w_sonic, n),
                             kernel_vector(self.gamma_sonic, n), subsonic, self.gas.kernel_data, out)
        T = out[0]
        failed = out[1] != 1.0
        if failed.any():
            T = T.copy()
            T[failed] = self._safeguarded(args, failed, out[2:, failed], subsonic, branch)
        return T.reshape(shape)

    def _safeguarded(self, args, points, start, subsonic: bool, branch: str) -> np.ndarray:
        """T at the `points` (a mask) by roots.bracketed_newton on isentrope_kernels.residuals, from the
        guesses and brackets `start` (3, k) in ln T."""
        area_ratio, Tt, far, ht, s_ref, R = (np.ascontiguousarray(a[points]) for a in args)
        w_sonic = np.ascontiguousarray(kernel_vector(self._w_sonic, self.Tt.size)[points])
        data = self.gas.kernel_data
        r = np.empty((2, area_ratio.size))

        def residual(x):  # u has the branch's sign: the solver keeps x on the branch's side of x_sonic
            kernels.residuals(np.ascontiguousarray(x, dtype=float), area_ratio, Tt, far, ht, s_ref, R, w_sonic,
                              subsonic, data, r)
            return r[0].copy(), r[1].copy()

        with np.errstate(divide="ignore", invalid="ignore"):
            x = bracketed_newton(residual, start[0], start[1], start[2], what=f"{branch} Mach number at A/A*")
        return np.exp(x)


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
