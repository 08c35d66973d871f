"""Convergent-divergent nozzle: 1-D isentropic flow with a normal shock in the divergent part.

Throat area A8, exit area A9 >= A8, inlet totals (Pt, Tt, far), ambient static pressure p0, a
frozen gas model (perfect, a two-gas section, nasa-frozen; variable cp throughout). With A* the
sonic area of the inlet totals and AR = A9/A8, three exit states of the choked nozzle bound the
regimes (Anderson, Modern Compressible Flow, 3rd ed., sec. 5.4-5.5):

    p_sub    exit of the subsonic isentropic flow with a sonic throat (A9/A* = AR, subsonic branch)
    p_shock  behind a normal shock standing in the exit plane (normal_shock of the supersonic exit)
    p_sup    exit of the fully supersonic isentropic flow (A9/A* = AR, supersonic branch)

and in nozzle pressure ratio NPR = Pt/p0, with npr_choke = Pt/p_sub <= npr_shock_at_exit =
Pt/p_shock <= npr_design = Pt/p_sup:

    regime 0  unchoked        NPR <= npr_choke: subsonic throughout, p9 = p0; the throat Mach number
                              follows from continuity, A8/A* = (A8/A9) (rho V)*/(rho V)9 (< 1 at choke)
    regime 1  shock inside    npr_choke < NPR <= npr_shock_at_exit: throat sonic, m = A8 (rho V)*(Pt);
                              the subsonic exit has p9 = p0, so V9/(R T9) = m/(A9 p0) fixes T9 (Anderson
                              eq. 5.28 for variable cp), the total pressure behind the shock
                              pt9 = total of (T9, p0), and the shock stands where its total-pressure
                              ratio pt2/pt1(M1) equals pt9/Pt, at As/A8 = A/A* of that M1
    regime 2  over-expanded   npr_shock_at_exit < NPR < npr_design: supersonic exit, p9 = p_sup < p0
                              (the shocks stand outside)
    regime 3  under-expanded  NPR >= npr_design: p9 = p_sup >= p0

Gross thrust Fg = m V9 + (p9 - p0) A9. For a frozen gas all the p ratios depend on Tt, far and AR
only (p scales with pt), so the boundary ratios move only with Tt, far and A9/A8.

Smoothness, for an element that solves for the flow (docs/element-rules.md):

- m is C1 in the throat Mach number M8 through choking: m = A8 (rho V)(M8) and d(rho V)/dM = 0 at
  M = 1 (d ln(rho V) = (1 - M^2) d ln V). It is NOT C1 in the back pressure for A9 > A8: on the
  unchoked side d ln m / d ln p0 = -(1 - M9^2)/(gamma M9^2) at the exit Mach number of the choke
  point (about -3 for A9/A8 = 1.5), zero on the choked side; only for A9 = A8 does it vanish at
  choking. An element keeping M8 in [0, 1] as its unknown (subsonic branch up to the sonic throat)
  with the exit-pressure condition p9(M8) = p0 while unchoked and M8 = 1 once choked is smooth in
  its unknown, and switches by the `choke` event.
- m and Fg are continuous at every boundary, but only C0 at choking and at the shock-at-exit
  boundary (for A9/A8 = 1.5, gamma 1.4, dFg/dp0 goes from -1.8 A9 to -0.24 A9 at choking and from
  -0.45 A9 to -A9 at the shock-at-exit boundary). There the exit state jumps (p9 from p_shock to
  p_sup, M9 from subsonic to supersonic), but m V + p A is conserved across a normal shock in
  constant area, so Fg does not. The over/under-expanded boundary changes nothing inside the
  nozzle: every output is smooth across it (only the regime code changes).
  A C1 alternative without an unknown: m = A8 (rho V)* g(r) with r = A9 (rho V)(p0)/(A8 (rho V)*)
  the unchoked-isentropic flow ratio (r = 1 exactly at choking) and g a C1 blend of min(r, 1).
- Event functions (smooth scalars of the inputs, rising through zero as NPR increases past the
  boundary), `NozzleOperation.events()`, or from `regime_boundaries(gas, Tt, far, A9/A8)` alone:
      choke          ln(NPR / npr_choke)
      shock_at_exit  ln(NPR / npr_shock_at_exit)
      design         ln(NPR / npr_design)
  (equivalently ln(p_boundary / p0)); with A9 = A8 the three coincide.

Not modelled: reverse flow (p0 >= Pt gives m = 0, p9 = p0, Fg = 0); separation of an
over-expanded jet from the flap (the 1-D model puts a normal shock inside for every NPR below
npr_shock_at_exit; real nozzles separate first, at a wall pressure of roughly 0.25-0.4 p0,
Summerfield's criterion); boundary layers; thrust and discharge coefficients; the equilibrium gas
model (InputError).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from hitecc.errors import InputError
from hitecc.library.gas.thermo.memo import Memo, key_of

from .area_mach import SUBSONIC, SUPERSONIC, Isentrope, area_ratio_mach
from .normal_shock import ShockJump, normal_shock, shock_from_upstream
from .roots import bracketed_newton, illinois

UNCHOKED, SHOCK_INSIDE, OVER_EXPANDED, UNDER_EXPANDED = 0, 1, 2, 3
REGIME_NAMES = ("unchoked", "shock inside", "over-expanded", "under-expanded")
AREA_TOL = 1e-12  # relative: A9 may fall short of A8 by round-off only


def _f(x):
    return np.asarray(x, dtype=float)


def _out(x):
    x = np.asarray(x)
    return x[()] if x.ndim == 0 else x


@dataclass(frozen=True)
class NozzleOperation:
    """The operating state of the nozzle (arrays of the inputs' broadcast shape, SI units).

    regime: 0 unchoked, 1 normal shock inside, 2 over-expanded, 3 under-expanded (REGIME_NAMES).
    shock_area_ratio is As/A8 where the shock stands, shock_p_upstream/downstream the static pressures
    either side of it (all NaN outside regime 1). pt_exit is the exit
    total pressure (Pt less the shock loss). npr = Pt/p0 and the three boundary ratios.
    """

    regime: np.ndarray
    m_dot: np.ndarray
    mach_throat: np.ndarray
    mach_exit: np.ndarray
    p_exit: np.ndarray
    T_exit: np.ndarray
    V_exit: np.ndarray
    pt_exit: np.ndarray
    thrust_gross: np.ndarray
    shock_area_ratio: np.ndarray
    shock_p_upstream: np.ndarray
    shock_p_downstream: np.ndarray
    npr: np.ndarray
    npr_choke: np.ndarray
    npr_shock_at_exit: np.ndarray
    npr_design: np.ndarray

    def events(self) -> dict:
        """Zero-crossing functions of the regime boundaries, rising with NPR (see the module docstring)."""
        return {"choke": np.log(self.npr / self.npr_choke),
                "shock_at_exit": np.log(self.npr / self.npr_shock_at_exit),
                "design": np.log(self.npr / self.npr_design)}


class RegimeBoundaries(NamedTuple):
    """Pt/p0 at which the throat chokes, the shock reaches the exit plane, and p9 = p0 (design)."""

    npr_choke: np.ndarray
    npr_shock_at_exit: np.ndarray
    npr_design: np.ndarray


def regime_boundaries(gas, Tt, far, area_ratio, Pt=1.0e5) -> RegimeBoundaries:
    """The three boundary pressure ratios for exit/throat area ratio A9/A8 (>= 1) at totals (Tt, far).

    For a frozen gas they do not depend on Pt (the argument only sets the pressure level of the
    intermediate states); this is what an element's event functions need without a full solve.
    """
    flow = Isentrope(gas, Tt, np.broadcast_to(_f(Pt), np.broadcast_shapes(np.shape(Tt), np.shape(area_ratio))), far)
    ratio = np.maximum(np.broadcast_to(_f(area_ratio), flow.Tt.shape), 1.0)
    sub, sup = flow.at_area_ratio(ratio, SUBSONIC), flow.at_area_ratio(ratio, SUPERSONIC)
    behind = shock_from_upstream(gas, flow.far, sup.T, sup.p, sup.V)
    return RegimeBoundaries(_out(flow.pt / sub.p), _out(flow.pt / behind.p2), _out(flow.pt / sup.p))


def _check_inputs(Pt, Tt, A8, A9, p0):
    if ((Pt > 0.0) & (Tt > 0.0) & (A8 > 0.0) & (p0 > 0.0) & (A9 >= A8 * (1.0 - AREA_TOL))).all():
        return  # the usual case, in one pass (NaN fails it: the loop below names the culprit)
    for name, value in (("Pt", Pt), ("Tt", Tt), ("A8", A8), ("p0", p0)):
        if np.any(~(value > 0.0)):
            raise InputError(f"nozzle: {name} must be positive (got {np.min(value):g})", allowed=f"{name} > 0")
    if np.any(~(A9 >= A8 * (1.0 - AREA_TOL))):
        raise InputError("nozzle: the exit area A9 is smaller than the throat area A8",
                         allowed="A9 >= A8 (convergent-divergent nozzle)")


def _take(far, mask):
    return far if np.ndim(far) == 0 else far[mask]


def nozzle_operation(gas, Pt, Tt, far, A8, A9, p0) -> NozzleOperation:
    """Regime, flow, exit state and gross thrust of the nozzle (vectorised over all arguments)."""
    Pt, Tt, A8, A9, p0 = np.broadcast_arrays(_f(Pt), _f(Tt), _f(A8), _f(A9), _f(p0))
    shape = Pt.shape
    if np.ndim(far) != 0:
        far = np.broadcast_to(_f(far), shape).ravel()
    Pt, Tt, A8, A9, p0 = (a.ravel() for a in (Pt, Tt, A8, A9, p0))
    _check_inputs(Pt, Tt, A8, A9, p0)
    area_ratio = np.maximum(A9 / A8, 1.0)

    flow = Isentrope(gas, Tt, Pt, far)
    exit_sub = flow.at_area_ratio(area_ratio, SUBSONIC)
    exit_sup = flow.at_area_ratio(area_ratio, SUPERSONIC)
    exit_shock = _exit_shock(gas, exit_sup, far)
    npr, npr_choke = Pt / p0, Pt / exit_sub.p
    npr_shock, npr_design = Pt / np.asarray(exit_shock.p2), Pt / exit_sup.p
    regime = np.where(npr <= npr_choke, UNCHOKED, np.where(npr <= npr_shock, SHOCK_INSIDE,
                      np.where(npr < npr_design, OVER_EXPANDED, UNDER_EXPANDED)))
    m_choked = A8 * flow.flux_sonic

    # regimes 2 and 3 (fill everything, then overwrite the other regimes)
    m_dot, mach_throat = m_choked.copy(), np.ones_like(Pt)
    mach_exit, p_exit, T_exit, V_exit = exit_sup.mach.copy(), exit_sup.p.copy(), exit_sup.T.copy(), exit_sup.V.copy()
    pt_exit, shock_area_ratio = Pt.copy(), np.full_like(Pt, np.nan)
    shock_p_upstream, shock_p_downstream = np.full_like(Pt, np.nan), np.full_like(Pt, np.nan)

    k = regime == UNCHOKED
    if k.any():
        sub = Isentrope(gas, Tt[k], Pt[k], _take(far, k))
        e9 = sub.at_pressure(p0[k])
        flowing = p0[k] < Pt[k]  # no reverse flow: m = 0 for p0 >= Pt
        flux9 = np.where(flowing, np.exp(e9.ln_flux), 0.0)
        m_dot[k] = A9[k] * flux9
        with np.errstate(divide="ignore"):
            throat_ratio = np.where(flowing, A8[k] / A9[k] * np.exp(sub.ln_flux_sonic - e9.ln_flux), 1.0)
        mach8 = sub.at_area_ratio(np.maximum(throat_ratio, 1.0), SUBSONIC).mach
        mach_throat[k] = np.where(flowing, mach8, 0.0)
        mach_exit[k], p_exit[k] = np.where(flowing, e9.mach, 0.0), p0[k]  # no flow: the exit is at p0
        T_exit[k], V_exit[k] = np.where(flowing, e9.T, Tt[k]), np.where(flowing, e9.V, 0.0)

    k = regime == SHOCK_INSIDE
    if k.any():
        exit_state, pt9, shock = _exit_behind_internal_shock(gas, Tt[k], Pt[k], _take(far, k), m_choked[k],
                                                             A8[k], A9[k], p0[k], exit_sup, exit_shock, k)
        mach_exit[k], p_exit[k], T_exit[k], V_exit[k] = exit_state
        pt_exit[k] = pt9
        shock_area_ratio[k], shock_p_upstream[k], shock_p_downstream[k] = shock

    thrust = m_dot * V_exit + (p_exit - p0) * A9
    fields = dict(regime=regime, m_dot=m_dot, mach_throat=mach_throat, mach_exit=mach_exit, p_exit=p_exit,
                  T_exit=T_exit, V_exit=V_exit, pt_exit=pt_exit, thrust_gross=thrust,
                  shock_area_ratio=shock_area_ratio, shock_p_upstream=shock_p_upstream,
                  shock_p_downstream=shock_p_downstream, npr=npr, npr_choke=npr_choke, npr_shock_at_exit=npr_shock,
                  npr_design=npr_design)
    if len(shape) == 1:  # the fields have the input shape already (a network element's arrays)
        return NozzleOperation(**fields)
    return NozzleOperation(**{key: _out(np.reshape(value, shape)) for key, value in fields.items()})


_shock_memo = Memo(64)


def _exit_shock(gas, exit_sup, far):
    """The normal shock standing in the exit plane of the supersonic exit state. Behind-shock T, M
    and pt2/pt1 depend on the upstream (T, M, far) only and p2 is proportional to p1: the jump is
    computed at p1 = 1 Pa, memoised on the exact bytes of (T, M, far), and scaled by p1."""
    key = (gas, key_of(exit_sup.T), key_of(exit_sup.mach), key_of(far))
    unit = _shock_memo.get(key)
    if unit is None:
        unit = normal_shock(gas, exit_sup.T, 1.0, exit_sup.mach, far)
        if np.size(unit.p2) <= 256:
            _shock_memo.put(key, unit)
    return ShockJump(unit.T2, unit.p2 * exit_sup.p, unit.M2, unit.pt_ratio)


def _exit_behind_internal_shock(gas, Tt, Pt, far, m_dot, A8, A9, p0, exit_sup, exit_shock, k):
    """Regime 1: exit state (M9, p9 = p0, T9, V9), exit total pressure and the shock's As/A8."""
    flow = Isentrope(gas, Tt, Pt, far)
    R = flow.R
    # subsonic exit at p0 carrying m: V9 / (R T9) = m / (A9 p0), decreasing in T9 (Anderson eq. 5.28)
    ln_target = np.log(m_dot / (A9 * p0))

    def exit_residual(x):
        T = np.exp(x)
        V2 = np.maximum(2.0 * (flow.ht - gas.h(T, far)), 0.0)
        with np.errstate(divide="ignore"):
            return 0.5 * np.log(V2) - np.log(R * T) - ln_target, -gas.cp(T, far) * T / V2 - 1.0

    x_sonic = np.log(flow.T_sonic)
    x9 = bracketed_newton(exit_residual, x_sonic + 0.5 * (np.log(Tt) - x_sonic), x_sonic - 1e-6, np.log(Tt),
                          increasing=False, what="nozzle exit behind an internal shock")
    T9 = np.exp(x9)
    V9 = np.sqrt(np.maximum(2.0 * (flow.ht - gas.h(T9, far)), 0.0))
    mach9 = V9 / np.sqrt(gas.gamma(T9, far) * R * T9)
    pt9 = p0 * np.exp((gas.s(Tt, p0, far) - gas.s(T9, p0, far)) / R)  # total of the exit state
    # the shock whose total-pressure loss is Pt/pt9: on the supersonic branch between throat and exit.
    # cbrt(ln(pt1/pt2)) is regular in the upstream Mach number (the loss is ~ (M1 - 1)^3)
    loss_target = np.cbrt(np.maximum(np.log(Pt / pt9), 0.0))

    def loss_residual(y):
        upstream = flow.at(np.exp(y))
        jump = shock_from_upstream(gas, far, upstream.T, upstream.p, upstream.V)
        return np.cbrt(np.maximum(-np.log(jump.pt_ratio), 0.0)) - loss_target

    y_exit, y_throat = np.log(exit_sup.T[k]), x_sonic
    loss_exit = np.cbrt(np.maximum(-np.log(np.asarray(exit_shock.pt_ratio)[k]), 0.0))
    y_shock = illinois(loss_residual, y_exit, y_throat, loss_exit - loss_target, -loss_target,
                       what="normal shock position in the nozzle")
    upstream = flow.at(np.exp(y_shock))
    shock_area_ratio = np.exp(flow.ln_flux_sonic - upstream.ln_flux)
    p_after = shock_from_upstream(gas, far, upstream.T, upstream.p, upstream.V).p2
    return (mach9, p0, T9, V9), pt9, (shock_area_ratio, upstream.p, p_after)


@dataclass(frozen=True)
class FlapPressure:
    """Static pressure along the divergent flap: p and mach of shape (operating shape + stations);
    regime, x_shock (x/L of the internal shock, NaN if none) and the static pressures just before and
    after it, of the operating shape."""

    p: np.ndarray
    mach: np.ndarray
    regime: np.ndarray
    x_shock: np.ndarray
    p_before_shock: np.ndarray
    p_after_shock: np.ndarray


def flap_pressure(gas, Pt, Tt, far, A8, A9, p0, x_over_L, area_of_x) -> FlapPressure:
    """Static pressure at the stations x_over_L (1-d, increasing, 0 = throat, 1 = exit) of the divergent flap.

    area_of_x: the flow area A(x/L) [m^2], a callable (vectorised; called on x_over_L and, to place
    the shock between two stations, inside that interval) or an array of A at the stations
    (broadcastable to operating shape + (n,); the shock is then placed by linear interpolation).
    A must be non-decreasing and within [A8, A9]. The operating inputs broadcast to one shape S;
    results are S + (n,). Upstream of an internal shock (A < As) and in regimes 2-3 the flow is
    supersonic at A/A8; in regime 0 subsonic at A/A*, A* = m/(rho V)*; downstream of the shock
    subsonic at A/A2*, A2* = A8 Pt/pt9 (the sonic area of the shocked flow: (rho V)* scales with pt).
    """
    x = _f(x_over_L)
    if x.ndim != 1 or np.any(np.diff(x) < 0.0):
        raise InputError("flap_pressure: x_over_L must be a 1-d increasing array of stations")
    op = nozzle_operation(gas, Pt, Tt, far, A8, A9, p0)
    shape = np.shape(op.regime)
    area = _f(area_of_x(x) if callable(area_of_x) else area_of_x)
    Pt, Tt, A8, A9 = (np.broadcast_to(_f(a), shape)[..., None] for a in (Pt, Tt, A8, A9))
    area = np.broadcast_to(area, shape + x.shape)
    if np.any(np.diff(area, axis=-1) < 0.0) or np.any(area < A8 * (1.0 - 1e-9)) or np.any(area > A9 * (1.0 + 1e-9)):
        raise InputError("flap_pressure: the flap area law must be non-decreasing and within [A8, A9]")
    full = shape + x.shape
    far_full = far if np.ndim(far) == 0 else np.broadcast_to(np.reshape(_f(far), np.shape(far) + (1,)), full)
    regime = np.broadcast_to(np.asarray(op.regime)[..., None], full)
    shock_ratio = np.broadcast_to(np.asarray(op.shock_area_ratio)[..., None], full)
    pt_exit = np.broadcast_to(np.asarray(op.pt_exit)[..., None], full)
    m_dot = np.broadcast_to(np.asarray(op.m_dot)[..., None], full)
    ratio_to_throat = np.maximum(area / A8, 1.0)

    supersonic = (regime >= OVER_EXPANDED) | (regime == SHOCK_INSIDE) & (ratio_to_throat < shock_ratio)
    behind = (regime == SHOCK_INSIDE) & ~supersonic
    flow = Isentrope(gas, np.broadcast_to(Tt, full), np.broadcast_to(Pt, full), far_full)
    with np.errstate(divide="ignore", invalid="ignore"):
        sonic_area = np.where(regime == UNCHOKED, m_dot / flow.flux_sonic, A8)  # A* of the inlet totals
    pt_local = np.where(behind, pt_exit, np.broadcast_to(Pt, full))
    sonic_area = np.where(behind, A8 * np.broadcast_to(Pt, full) / pt_exit, sonic_area)
    p = np.empty(full)
    mach = np.empty(full)
    for mask, branch in ((supersonic, SUPERSONIC), (~supersonic, SUBSONIC)):
        if not mask.any():
            continue
        Tt_m, pt_m = np.broadcast_to(Tt, full)[mask], pt_local[mask]
        no_flow = m_dot[mask] <= 0.0
        ratio = np.where(no_flow, 1.0, np.maximum(area[mask] / np.where(no_flow, 1.0, sonic_area[mask]), 1.0))
        state = Isentrope(gas, Tt_m, pt_m, _take(far_full, mask)).at_area_ratio(ratio, branch)
        p[mask] = np.where(no_flow, pt_m, state.p)
        mach[mask] = np.where(no_flow, 0.0, state.mach)
    x_shock = _shock_station(op, x, area, area_of_x, A8[..., 0], shape)
    return FlapPressure(_out(p), _out(mach), op.regime, _out(x_shock), op.shock_p_upstream, op.shock_p_downstream)


def _shock_station(op, x, area, area_of_x, A8, shape):
    """x/L where A(x) = As (NaN if there is no internal shock)."""
    x_shock = np.full(shape, np.nan)
    inside = np.asarray(op.regime) == SHOCK_INSIDE
    if not inside.any():
        return x_shock
    As = np.asarray(op.shock_area_ratio)[inside] * A8[inside]
    area_in = area[inside]
    j = np.clip(np.argmax(area_in >= As[:, None], axis=-1), 1, len(x) - 1) if len(x) > 1 else np.zeros(len(As), int)
    rows = np.arange(len(As))
    a_lo, a_hi = area_in[rows, j - 1], area_in[rows, j]
    x_lo, x_hi = x[j - 1], x[j]
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = np.where(a_hi > a_lo, x_lo + (As - a_lo) / (a_hi - a_lo) * (x_hi - x_lo), x_lo)
    if callable(area_of_x):  # refine on the area law itself: bisection on [x_lo, x_hi]
        lo, hi = x_lo.astype(float), x_hi.astype(float)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            below = _f(area_of_x(mid)) < As
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        xs = 0.5 * (lo + hi)
    x_shock[inside] = xs
    return x_shock


__all__ = ["REGIME_NAMES", "FlapPressure", "NozzleOperation", "RegimeBoundaries", "area_ratio_mach",
           "flap_pressure", "normal_shock", "nozzle_operation", "regime_boundaries"]
