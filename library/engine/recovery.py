"""Inlet total-pressure recovery of the MIL-E-5008B specification (a stand-in supersonic inlet).

MIL-E-5008B (1959), the military engine specification's standard ram recovery eta = Pt2/Pt0 (as
quoted in Mattingly, Elements of Gas Turbine Propulsion, 1996, for the inlet of the parametric cycle):

    eta = 1                              M0 <= 1
    eta = 1 - 0.075 (M0 - 1)^1.35        1 < M0 <= 5
    eta = 800 / (M0^4 + 935)             M0 > 5

At M0 = 1 the law is C1 ((M0 - 1)^1.35 has zero slope there; its second derivative is infinite).
At M0 = 5 the two published branches do not meet: 0.512649 (below) against 0.512821 (above), a jump
of 1.72e-4, with slopes -0.16448 and -0.16437. `ram_recovery` removes the jump with a C1 blend on
|M0 - 5| < BLEND_HALF_WIDTH = 0.05: eta = (1 - w) eta_mid + w eta_high with the cubic smoothstep
w = 3 t^2 - 2 t^3, t = (M0 - 4.95) / 0.1. Outside that window the values are the published ones
exactly; inside they differ from the piecewise law by at most the jump (1.72e-4 < 1e-3) and the
slope by at most 1.5 * 1.72e-4 / 0.1 = 2.6e-3. `blend=False` gives the raw piecewise law.
"""

from __future__ import annotations

import numpy as np

from hitecc.errors import InputError

M_SPLIT = 5.0
BLEND_HALF_WIDTH = 0.05


def _supersonic(M):
    return 1.0 - 0.075 * np.maximum(M - 1.0, 0.0) ** 1.35


def _hypersonic(M):
    return 800.0 / (M ** 4 + 935.0)


def ram_recovery(mach, blend: bool = True):
    """MIL-E-5008B total-pressure recovery Pt2/Pt0 at flight Mach number `mach` (vectorised)."""
    M = np.asarray(mach, dtype=float)
    if np.any(~(M >= 0.0)):
        raise InputError(f"ram recovery needs a Mach number >= 0 (got {np.ravel(M)[np.ravel(~(M >= 0.0))][0]:g})",
                         allowed="mach >= 0")
    eta = np.where(M <= 1.0, 1.0, np.where(M <= M_SPLIT, _supersonic(M), _hypersonic(M)))
    if blend:
        t = np.clip((M - (M_SPLIT - BLEND_HALF_WIDTH)) / (2.0 * BLEND_HALF_WIDTH), 0.0, 1.0)
        w = t * t * (3.0 - 2.0 * t)
        window = (t > 0.0) & (t < 1.0)
        eta = np.where(window, (1.0 - w) * _supersonic(M) + w * _hypersonic(M), eta)
    return eta[()] if eta.ndim == 0 else eta


__all__ = ["BLEND_HALF_WIDTH", "ram_recovery"]
