"""Shared, hitecc-independent reference model of networks/liquid_loop.yaml.

The loop equations are written out here from the element docstrings and solved
with scipy.optimize.root; friction factors come from the `fluids` package.
Only the fluid's constants (rho0, beta, alpha, cp, mu, T_ref of FLUIDS["water"],
validated against CoolProp in tests/validation/test_fluids.py) are taken from
hitecc; every formula and every solve is the test's own.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fluids.friction import Churchill_1977
from scipy.optimize import root

from hitecc.library.liquid.fluids import FLUIDS

NETWORKS = Path(__file__).parents[2] / "networks"
G0 = 9.80665
WATER = FLUIDS["water"]


class LiquidLoop:
    """tank -> pump -> n1 -> pipe1 -> n2 -> valve -> n3 -> pipe2 -> tank (values from the YAML)."""

    # pump: shutoff 40 m, rated 30 m at 0.01 m3/s, speed = reference speed, eta 0.7
    H0, HR, QR, SPEED_RATIO, ETA = 40.0, 30.0, 0.01, 1.0, 0.7
    # pipes: (length, diameter, roughness, k_minor, dz)
    PIPE1 = (20.0, 0.05, 0.05e-3, 1.5, 0.0)
    PIPE2 = (15.0, 0.05, 0.05e-3, 2.0, -1.0)
    # valve: kv_max 60, equal-percentage, rangeability 50, leakage 1e-6, dp_laminar 100 Pa
    KV, RANGE, LEAK, DP_LAM = 60.0, 50.0, 1e-6, 100.0

    @staticmethod
    def temperature(h):
        return WATER.T_ref + h / WATER.cp

    @staticmethod
    def h_from_T(T):
        return WATER.cp * (T - WATER.T_ref)

    @classmethod
    def rho(cls, p, h):
        T = cls.temperature(h)
        return WATER.rho0 * (1.0 + (p - WATER.p0) / WATER.beta - WATER.alpha * (T - WATER.T0))

    @staticmethod
    def pipe_dp(m, rho, mu, pipe):
        """Darcy-Weisbach + minor losses + hydrostatic: p_a - p_b."""
        length, d, rough, k, dz = pipe
        area = 0.25 * np.pi * d * d
        re = abs(m) * d / (area * mu)
        f = Churchill_1977(re, rough / d)
        return f * length / d * m * abs(m) / (2.0 * rho * area**2) + k * m * abs(m) / (
            2.0 * rho * area**2) + rho * G0 * dz

    @classmethod
    def pump_dh(cls, dp, rho_in):
        return dp / (rho_in * cls.ETA)

    @classmethod
    def residuals(cls, z, p_t, h_t, x):
        m, p1, p2, p3 = z[0] * 10.0, z[1] * 1e5, z[2] * 1e5, z[3] * 1e5
        mu = WATER.mu
        rho_t = cls.rho(p_t, h_t)
        # pump head: p1 - p_t = rho_in g H(Q), Q = m / rho_in
        q = m / rho_t
        head = cls.H0 * cls.SPEED_RATIO**2 - (cls.H0 - cls.HR) * q * abs(q) / cls.QR**2
        r_pump = (p1 - p_t) - rho_t * G0 * head
        # energy: pump adds dh; pipes and valve are isenthalpic, so h1 = h2 = h3
        h_hot = h_t + cls.pump_dh(p1 - p_t, rho_t)
        rho1, rho2, rho3 = cls.rho(p1, h_hot), cls.rho(p2, h_hot), cls.rho(p3, h_hot)
        r_pipe1 = (p1 - p2) - cls.pipe_dp(m, 0.5 * (rho1 + rho2), mu, cls.PIPE1)
        # equal-percentage valve with leakage; sqrt law blended to laminar below dp_laminar
        phi = cls.LEAK + (1.0 - cls.LEAK) * cls.RANGE ** (x - 1.0)
        rho_v = 0.5 * (rho2 + rho3)
        dpv = p2 - p3
        m_valve = cls.KV * phi / 3600.0 * np.sqrt(rho_v * 1000.0 / 1e5) * dpv / (dpv**2 + cls.DP_LAM**2) ** 0.25
        r_valve = m - m_valve
        r_pipe2 = (p3 - p_t) - cls.pipe_dp(m, 0.5 * (rho3 + rho_t), mu, cls.PIPE2)
        return np.array([r_pump / 1e5, r_pipe1 / 1e5, r_valve / 10.0, r_pipe2 / 1e5])

    @classmethod
    def solve(cls, p_t, h_t, x, guess=(5.0, 5.5e5, 5.0e5, 2.3e5)):
        """Steady loop for tank state (p_t, h_t) and valve position x: dict of m, p1..p3, h_hot, rho."""
        z0 = np.array([guess[0] / 10.0, guess[1] / 1e5, guess[2] / 1e5, guess[3] / 1e5])
        sol = root(cls.residuals, z0, args=(p_t, h_t, x), method="hybr", options={"xtol": 1e-14})
        # hybr may stop at the round-off floor with success=False; judge by the residual itself
        assert np.max(np.abs(cls.residuals(sol.x, p_t, h_t, x))) < 1e-12, sol.message
        m, p1, p2, p3 = sol.x[0] * 10.0, sol.x[1] * 1e5, sol.x[2] * 1e5, sol.x[3] * 1e5
        rho_t = cls.rho(p_t, h_t)
        h_hot = h_t + cls.pump_dh(p1 - p_t, rho_t)
        return {"m": m, "p1": p1, "p2": p2, "p3": p3, "h_hot": h_hot, "rho_t": rho_t,
                "dp_pump": p1 - p_t, "shaft_power": m * cls.pump_dh(p1 - p_t, rho_t)}


@pytest.fixture(scope="session")
def liquid_loop():
    return LiquidLoop


@pytest.fixture(scope="session")
def networks_dir():
    return NETWORKS
