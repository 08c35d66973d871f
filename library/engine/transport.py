"""What a gas-path element's flow carries between its ports, and the C1 direction blend.

A flow m from port a to port b carries the upstream node's total enthalpy and fuel fraction:
H_dot = m h_up, m_fuel = m x_up, smoothed through zero flow (hitecc.model.smooth.upwind) so that
the node balances stay nonsingular when a branch stops.
"""

from __future__ import annotations

import numpy as np

from hitecc.model.smooth import upwind, upwind_weights

# zero-flow smoothing width as a fraction of the element's nominal flow
FLOW_EPS = 1e-6


def direction(m: np.ndarray, m_eps) -> np.ndarray:
    """m / sqrt(m^2 + m_eps^2): +1 for forward flow, -1 for reverse, C1 (linear) through zero."""
    return m / np.sqrt(m * m + m_eps * m_eps)


def pressure_loss(v, m: np.ndarray, m_eps, dPqP, a: str = "a", b: str = "b") -> np.ndarray:
    """Residual of a fractional total-pressure loss that follows the flow direction:
    Pt_a - Pt_b - dPqP s Pt_up, s = direction(m), Pt_up = (1 + s)/2 Pt_a + (1 - s)/2 Pt_b,
    i.e. Pt_b = (1 - dPqP) Pt_a in forward flow, the mirror image in reverse flow, C1 through zero."""
    pa, pb = v.port(a).Pt, v.port(b).Pt
    s = direction(m, m_eps)
    return pa - pb - dPqP * s * (0.5 * (1.0 + s) * pa + 0.5 * (1.0 - s) * pb)


def carry(v, m: np.ndarray, m_eps, a: str = "a", b: str = "b") -> tuple[np.ndarray, np.ndarray]:
    """(H_dot, m_fuel) carried from port a to port b by the flow m."""
    weights = upwind_weights(m, m_eps)
    return upwind(m, v.port(a).h, v.port(b).h, m_eps, weights), carried_fuel(v, m, m_eps, a, b, weights)


def carried_fuel(v, m: np.ndarray, m_eps, a: str = "a", b: str = "b", weights=None) -> np.ndarray:
    """m_fuel carried from port a to port b by the flow m (an element that changes the enthalpy on the
    way carries only this part of `carry`); weights: upwind_weights(m, m_eps) if the caller has them."""
    return upwind(m, v.port(a).x, v.port(b).x, m_eps, weights)


def pass_through(v, m: np.ndarray, m_eps, a: str = "a", b: str = "b") -> None:
    """An adiabatic element that stores nothing: the same m, H_dot and m_fuel leave as enter."""
    H, mf = carry(v, m, m_eps, a, b)
    v.flow(a, m_dot=m, H_dot=H, m_fuel=mf)
    v.flow(b, m_dot=-m, H_dot=-H, m_fuel=-mf)


def work_transfer(v, m: np.ndarray, dh: np.ndarray, m_eps, a: str = "a", b: str = "b",
                  weights=None) -> tuple[np.ndarray, np.ndarray]:
    """(H_dot at a, H_dot at b) of a flow m that gains dh per kilogram between a and b.

    Each side is the smoothed upwind of its own pair, H_a = upwind(m, h_a, h_b - dh) and
    H_b = upwind(m, h_a + dh, h_b), so H_b - H_a = m dh exactly, and both node enthalpies keep a
    conductance at zero flow (no singular energy balance when the flow stops). weights:
    upwind_weights(m, m_eps) if the caller has them."""
    ha, hb = v.port(a).h, v.port(b).h
    weights = upwind_weights(m, m_eps) if weights is None else weights
    return upwind(m, ha, hb - dh, m_eps, weights), upwind(m, ha + dh, hb, m_eps, weights)
