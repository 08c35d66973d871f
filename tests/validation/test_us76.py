"""U.S. Standard Atmosphere 1976 (library/engine/atmosphere.py) against an independent
implementation (fluids.atmosphere.ATMOSPHERE_1976) and the published table; its exact inverse and
the constant-dynamic-pressure trajectory of the vehicle (q = 47.9 kPa).

fluids uses the same constants (r0, g0, R* = 8314.32, M0 = 28.9644, 1.4 R T for the sound speed)
but tabulates the layer-base pressures to 16 digits and takes the base temperature of its
top layer (84.852 km geopotential, i.e. above 85.99996 km geometric) as the rounded table value
186.946 K instead of the exact 214.65 - 2.0 * 13.852 = 186.94590 K: in that last 40 m the two
differ by 4.9e-7 in T (and rho, a/2); everywhere else they agree to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
from fluids.atmosphere import ATMOSPHERE_1976

from hitecc.library.engine.atmosphere import (
    R_AIR,
    altitude_from_pressure,
    constant_q_altitude,
    geometric_altitude,
    us76,
)

ALTITUDES = np.concatenate([np.linspace(0.0, 86000.0, 173), [11000.0, 20000.0, 32000.0, 47000.0, 51000.0,
                                                               71000.0, 10999.0, 11001.0, 85999.0]])


def _fluids(z):
    atm = ATMOSPHERE_1976(float(z))
    return atm.T, atm.P, atm.rho, atm.v_sonic


@pytest.mark.parametrize("z", ALTITUDES)
def test_against_fluids(z):
    ours = us76(z)
    T, p, rho, a = _fluids(z)
    rtol = 1e-6 if z > 85990.0 else 1e-12  # fluids' rounded 186.946 K above 84.852 km geopotential
    assert ours.T == pytest.approx(T, rel=rtol)
    assert ours.p == pytest.approx(p, rel=1e-12)
    assert ours.rho == pytest.approx(rho, rel=rtol)
    assert ours.a == pytest.approx(a, rel=rtol)


def test_vectorised_equals_scalar():
    vec = us76(ALTITUDES)
    for i, z in enumerate(ALTITUDES):
        one = us76(z)
        assert np.allclose([vec.T[i], vec.p[i], vec.rho[i], vec.a[i]], [one.T, one.p, one.rho, one.a],
                           rtol=1e-15, atol=0)  # SIMD and scalar pow may differ in the last bit


# the 1976 table by geopotential height (layer bases: Table 4 of the standard) and by geometric
# altitude (Table I, 5 significant digits)
LAYER_BASES = [  # H [m], T [K], p [Pa]
    (0.0, 288.15, 101325.0),
    (11000.0, 216.65, 22632.0),
    (20000.0, 216.65, 5474.9),
    (32000.0, 228.65, 868.02),
    (47000.0, 270.65, 110.91),
    (51000.0, 270.65, 66.939),
    (71000.0, 214.65, 3.9564),
]
GEOMETRIC_TABLE = [  # Z [m], T [K], p [Pa], rho [kg/m^3]
    (0.0, 288.150, 1.01325e5, 1.2250),
    (11000.0, 216.774, 2.2700e4, 3.6480e-1),
    (20000.0, 216.650, 5.5293e3, 8.8910e-2),
    (32000.0, 228.490, 8.8906e2, 1.3555e-2),
]


@pytest.mark.parametrize(("H", "T", "p"), LAYER_BASES)
def test_layer_bases_of_the_table(H, T, p):
    atm = us76(geometric_altitude(H))
    assert atm.T == pytest.approx(T, abs=1e-9)
    assert atm.p == pytest.approx(p, rel=5e-5)  # the table's 5 digits


@pytest.mark.parametrize(("Z", "T", "p", "rho"), GEOMETRIC_TABLE)
def test_geometric_table(Z, T, p, rho):
    atm = us76(Z)
    assert atm.T == pytest.approx(T, abs=5e-4)
    assert atm.p == pytest.approx(p, rel=5e-5)
    assert atm.rho == pytest.approx(rho, rel=5e-5)


def test_sea_level():
    atm = us76(0.0)
    assert (atm.T, atm.p) == (288.15, 101325.0)
    assert atm.rho == pytest.approx(1.225, rel=1e-5)
    assert atm.a == pytest.approx(340.294, rel=1e-6)
    assert R_AIR == pytest.approx(287.05307, rel=1e-8)


def test_altitude_from_pressure_round_trip():
    z = np.linspace(0.0, 86000.0, 861)
    back = altitude_from_pressure(us76(z).p)
    assert np.max(np.abs(back - z)) < 1e-6  # m (exact inverse; round-off only)
    for zb in [11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0]:
        Zb = float(geometric_altitude(zb))
        assert altitude_from_pressure(us76(Zb).p) == pytest.approx(Zb, abs=1e-6)


@pytest.mark.parametrize("mach", [2.5, 4.0])
def test_constant_q_trajectory(mach):
    q = 47.9e3
    z = constant_q_altitude(q, mach)
    p_expected = q / (0.7 * mach * mach)
    assert us76(z).p == pytest.approx(p_expected, rel=1e-12)
    # an independent inverse: bisection on fluids' atmosphere
    lo, hi = 0.0, 86000.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ATMOSPHERE_1976(mid).P > p_expected else (lo, mid)
    assert z == pytest.approx(0.5 * (lo + hi), abs=1e-6)


def test_constant_q_values():
    z = constant_q_altitude(47.9e3, np.array([2.5, 4.0]))
    # p = 10948.57 Pa and 4276.79 Pa: 15.64 km and 21.65 km geometric
    assert z[0] == pytest.approx(15643.4, abs=0.1)
    assert z[1] == pytest.approx(21645.3, abs=0.1)
    assert us76(z[1]).T == pytest.approx(216.65 + 1e-3 * (float(21645.3 * 6356766.0 / (6356766.0 + 21645.3)) - 20000.0),
                                         abs=1e-3)
