"""U.S. Standard Atmosphere 1976 below 86 km, constant-dynamic-pressure trajectories, free stream.

Reference: NOAA/NASA/USAF, U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), sec. 1.2-1.3. Below
86 km the model is a hydrostatic, perfect-gas atmosphere of constant molar mass M0 whose
temperature is linear in geopotential height H in seven layers:

    H = r0 Z / (r0 + Z)                                  geometric Z -> geopotential H (eq. 18)
    T = T_b + L_b (H - H_b)                              (eq. 23)
    p = p_b [T_b / T]^(g0 / (R L_b))       L_b != 0      (eq. 33a)
    p = p_b exp(-g0 (H - H_b) / (R T_b))   L_b  = 0      (eq. 33b)
    rho = p / (R T),   a = sqrt(1.4 R T)                 (eqs. 42, 50)

with r0 = 6 356 766 m, g0 = 9.80665 m/s^2, R = R*/M0 = 8314.32/28.9644 = 287.0531 J/(kg K).
Layer bases H_b = 0, 11, 20, 32, 47, 51, 71 km (top 84.852 km = Z 86 km), lapse rates L_b =
-6.5, 0, +1.0, +2.8, 0, -2.8, -2.0 K/km, T_b and p_b chained from 288.15 K and 101325 Pa (the
table's 216.65 K, 22632.06 Pa at 11 km, 5474.89 Pa at 20 km, 868.02 Pa at 32 km come out).
(Between 80 and 86 km the 1976 standard also corrects T for the molar-mass change, M/M0 up to
0.9997; like most engineering implementations this one does not.)

A constant-dynamic-pressure trajectory flies at q = (gamma/2) p M^2 = 0.7 p M^2, so its altitude is
the inverse of p(Z) at p = q / (0.7 M^2) (`constant_q_altitude`); the inverse of each layer's law is
exact (no iteration). `freestream` adds the flight Mach number: V0 = M a0 with the sound speed of
the network's gas model (gamma(T0) R T0 at far = 0, a hair different from the table's 1.4 R T:
nasa-frozen dry air has R = 287.05 J/(kg K), the perfect gas cp (gamma - 1)/gamma), and the totals
(Tt0, Pt0) from the gas model's own total/static relation, so the engine sees totals consistent
with its own thermodynamics.

Altitudes outside 0-86 km, non-positive pressures, negative Mach numbers (and Mach 0 on a
constant-q trajectory) are an InputError (the flight condition is user input; nothing here is
iterated by Newton).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hitecc.errors import InputError

R_EARTH = 6356766.0  # m, effective earth radius r0 of the geopotential conversion
G0 = 9.80665  # m/s^2
R_AIR = 8314.32 / 28.9644  # J/(kg K): R* / M0 of the 1976 standard = 287.05307
GAMMA_AIR = 1.4
Z_MAX = 86000.0  # m geometric: top of the lower-atmosphere model
H_BASE = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0])  # m geopotential
LAPSE = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3])  # K/m
T_SEA_LEVEL, P_SEA_LEVEL = 288.15, 101325.0


def _chain_layer_bases():
    """Base temperature and pressure of each layer, chained upward from sea level (eqs. 23, 33)."""
    T, p = [T_SEA_LEVEL], [P_SEA_LEVEL]
    for i in range(len(H_BASE) - 1):
        dH = H_BASE[i + 1] - H_BASE[i]
        T_top = T[i] + LAPSE[i] * dH
        if LAPSE[i] == 0.0:
            p_top = p[i] * np.exp(-G0 * dH / (R_AIR * T[i]))
        else:
            p_top = p[i] * (T[i] / T_top) ** (G0 / (R_AIR * LAPSE[i]))
        T.append(T_top)
        p.append(p_top)
    return np.array(T), np.array(p)


T_BASE, P_BASE = _chain_layer_bases()


class Atmosphere(NamedTuple):
    """Ambient static state: T [K], p [Pa], rho [kg/m^3], speed of sound a [m/s]."""

    T: np.ndarray
    p: np.ndarray
    rho: np.ndarray
    a: np.ndarray


class Freestream(NamedTuple):
    """Flight condition: ambient static p0 [Pa], T0 [K], rho0, sound speed a0 and flight speed V0
    [m/s] (gas-model sound speed), flight Mach number, free-stream totals Tt0 [K], Pt0 [Pa]."""

    p0: np.ndarray
    T0: np.ndarray
    rho0: np.ndarray
    a0: np.ndarray
    V0: np.ndarray
    mach: np.ndarray
    Tt0: np.ndarray
    Pt0: np.ndarray


def _out(x):
    x = np.asarray(x, dtype=float)
    return x[()] if x.ndim == 0 else x


def geopotential_height(altitude):
    """Geopotential height H [m] of geometric altitude Z [m]: H = r0 Z / (r0 + Z)."""
    Z = np.asarray(altitude, dtype=float)
    return R_EARTH * Z / (R_EARTH + Z)


def geometric_altitude(H):
    """Inverse of geopotential_height: Z = r0 H / (r0 - H)."""
    H = np.asarray(H, dtype=float)
    return R_EARTH * H / (R_EARTH - H)


P_TOP = float(P_BASE[-1] * (T_BASE[-1] / (T_BASE[-1] + LAPSE[-1] * (geopotential_height(Z_MAX) - H_BASE[-1])))
              ** (G0 / (R_AIR * LAPSE[-1])))  # Pa at 86 km, 0.37338


def _check_altitude(Z):
    bad = ~((Z >= 0.0) & (Z <= Z_MAX))  # also catches NaN
    if np.any(bad):
        raise InputError(f"altitude {np.ravel(Z)[np.ravel(bad)][0]:g} m is outside the U.S. Standard "
                         "Atmosphere 1976 model", allowed="0 to 86000 m geometric altitude")


def us76(altitude) -> Atmosphere:
    """Ambient T, p, rho, a at geometric altitude Z [m] (0-86 km), vectorised."""
    Z = np.asarray(altitude, dtype=float)
    _check_altitude(Z)
    H = geopotential_height(Z)
    layer = np.clip(np.searchsorted(H_BASE, H, side="right") - 1, 0, len(H_BASE) - 1)
    Tb, pb, L, dH = T_BASE[layer], P_BASE[layer], LAPSE[layer], H - H_BASE[layer]
    T = Tb + L * dH
    isothermal = L == 0.0
    L_safe = np.where(isothermal, 1.0, L)
    p = np.where(isothermal, pb * np.exp(-G0 * dH / (R_AIR * Tb)),
                 pb * (Tb / T) ** (G0 / (R_AIR * L_safe)))
    rho = p / (R_AIR * T)
    a = np.sqrt(GAMMA_AIR * R_AIR * T)
    return Atmosphere(_out(T), _out(p), _out(rho), _out(a))


def altitude_from_pressure(p):
    """Geometric altitude Z [m] where the 1976 atmosphere has static pressure p [Pa] (exact inverse).

    Per layer, H = H_b + (T_b / L_b) ((p / p_b)^(-R L_b / g0) - 1), or H_b - (R T_b / g0) ln(p / p_b)
    in the isothermal layers; then Z = r0 H / (r0 - H). p must lie in [p(86 km), 101325 Pa].
    """
    p = np.asarray(p, dtype=float)
    bad = ~((p >= P_TOP * (1.0 - 1e-12)) & (p <= P_SEA_LEVEL * (1.0 + 1e-12)))
    if np.any(bad):
        raise InputError(f"static pressure {np.ravel(p)[np.ravel(bad)][0]:g} Pa is outside the U.S. Standard "
                         "Atmosphere 1976 model (0-86 km)", allowed=f"{P_TOP:.5g} to {P_SEA_LEVEL:g} Pa")
    # pressure decreases with height: layer i holds P_BASE[i] >= p > P_BASE[i+1]
    layer = np.clip(np.searchsorted(-P_BASE, -p, side="right") - 1, 0, len(H_BASE) - 1)
    Tb, pb, L = T_BASE[layer], P_BASE[layer], LAPSE[layer]
    isothermal = L == 0.0
    L_safe = np.where(isothermal, 1.0, L)
    dH = np.where(isothermal, -R_AIR * Tb / G0 * np.log(p / pb),
                  Tb / L_safe * ((p / pb) ** (-R_AIR * L_safe / G0) - 1.0))
    Z = geometric_altitude(H_BASE[layer] + dH)
    return _out(np.clip(Z, 0.0, Z_MAX))  # the clip only removes round-off at the two ends


def _check_mach(mach, allow_zero=False):
    mach = np.asarray(mach, dtype=float)
    bad = ~(mach >= 0.0) if allow_zero else ~(mach > 0.0)
    if np.any(bad):
        raise InputError(f"flight Mach number {np.ravel(mach)[np.ravel(bad)][0]:g} must be "
                         + ("non-negative" if allow_zero else "positive"),
                         allowed="mach >= 0" if allow_zero else "mach > 0")
    return mach


def constant_q_altitude(q, mach, gamma=GAMMA_AIR):
    """Geometric altitude [m] of the constant-dynamic-pressure trajectory q = (gamma/2) p M^2 at `mach`.

    p = 2 q / (gamma M^2) (= q / (0.7 M^2) for gamma 1.4), then altitude_from_pressure(p). A Mach
    number so low that p would exceed sea-level pressure is an InputError that names the lowest
    Mach number of the trajectory, sqrt(2 q / (gamma p_SL)).
    """
    mach = _check_mach(mach)
    q = np.asarray(q, dtype=float)
    if np.any(~(q > 0.0)):
        raise InputError(f"dynamic pressure {np.ravel(q)[0]:g} Pa must be positive", allowed="q > 0")
    p = 2.0 * q / (gamma * mach * mach)
    if np.any(p > P_SEA_LEVEL * (1.0 + 1e-12)) or np.any(p < P_TOP * (1.0 - 1e-12)):
        lo = np.sqrt(2.0 * np.min(q) / (gamma * P_SEA_LEVEL))
        hi = np.sqrt(2.0 * np.max(q) / (gamma * P_TOP))
        raise InputError(f"the constant-q trajectory q = {np.ravel(q)[0]:g} Pa leaves the 0-86 km atmosphere "
                         f"at Mach {np.ravel(mach)[0]:g}", allowed=f"Mach {lo:.4g} to {hi:.4g} for this q")
    return altitude_from_pressure(p)


def freestream(gas, altitude, mach) -> Freestream:
    """Ambient state at `altitude` [m] and the free stream at flight Mach `mach` (>= 0; 0 is a static test).

    V0 = M sqrt(gamma(T0) R T0) with the gas model at far = 0 (for the two-gas model pass the
    cold section); (Tt0, Pt0) = gas.total_from_static(T0, p0, M, 0).
    """
    mach = _check_mach(mach, allow_zero=True)
    atm = us76(altitude)
    T0, p0, mach = np.broadcast_arrays(np.asarray(atm.T), np.asarray(atm.p), mach)
    rho0 = np.broadcast_to(np.asarray(atm.rho), T0.shape)
    a0 = np.sqrt(gas.gamma(T0, 0.0) * gas.R(T0, 0.0) * T0)
    Tt0, Pt0 = gas.total_from_static(T0, p0, mach, 0.0)
    return Freestream(_out(p0), _out(T0), _out(rho0), _out(a0), _out(mach * a0), _out(mach), _out(Tt0),
                      _out(Pt0))


__all__ = ["Atmosphere", "Freestream", "altitude_from_pressure", "constant_q_altitude", "freestream",
           "geometric_altitude", "geopotential_height", "us76"]
