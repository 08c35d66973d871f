"""Splitter and constant-area mixer against perfect-gas closed forms (Anderson, Modern Compressible Flow,
ch. 3 and 5: the mass-flux and impulse functions), solved independently here with scipy's brentq."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from scipy.optimize import brentq

from hitecc.simulate import Simulation

CASE = Path(__file__).resolve().parents[3] / "unit" / "assembly" / "jacobian_cases" / "engine_mixer.yaml"
CP, GAMMA = 1004.5, 1.4
R = CP * (GAMMA - 1.0) / GAMMA


def flux(Pt, Tt, M):
    """m/A = Pt sqrt(gamma/(R Tt)) M (1 + (g-1)/2 M^2)^(-(g+1)/(2(g-1)))."""
    return Pt * math.sqrt(GAMMA / (R * Tt)) * M * (1.0 + 0.5 * (GAMMA - 1.0) * M * M) ** (
        -(GAMMA + 1.0) / (2.0 * (GAMMA - 1.0)))


def p_over_pt(M):
    return (1.0 + 0.5 * (GAMMA - 1.0) * M * M) ** (-GAMMA / (GAMMA - 1.0))


def subsonic_mach(m, A, Pt, Tt):
    return brentq(lambda M: flux(Pt, Tt, M) - m / A, 1e-9, 1.0, xtol=1e-15, rtol=1e-15)


@pytest.fixture(scope="module")
def trimmed():
    result = Simulation.from_file(CASE, ["gas_model={model: perfect, cp: 1004.5, gamma: 1.4}",
                                         "solver.newton_tol=1e-11"]).run(steady=True)
    assert result.status == "ok", result.error
    return result.final


def test_splitter_branch_losses_and_bypass_ratio(trimmed):
    f = trimmed
    assert f["nodes.core_in.Pt"] == pytest.approx(0.99 * f["nodes.supply.Pt"], rel=1e-10)
    assert f["nodes.bypass_in.Pt"] == pytest.approx(0.98 * f["nodes.supply.Pt"], rel=1e-10)
    assert f["elements.split.bpr"] == pytest.approx(f["elements.split.m_bypass"] / f["elements.split.m_core"],
                                                    rel=1e-12)
    assert f["elements.split.m_core"] + f["elements.split.m_bypass"] == pytest.approx(
        f["elements.nozzle.m_dot"], rel=1e-9)


def test_mixer_static_pressure_balance_and_impulse(trimmed):
    f = trimmed
    Tt = f["nodes.supply.Tt"]  # adiabatic throughout: one total temperature
    A_c, A_b = 0.04, 0.015
    m_c, m_b = f["elements.mix.m_core"], f["elements.mix.m_bypass"]
    M_c = subsonic_mach(m_c, A_c, f["nodes.core_out.Pt"], Tt)
    M_b = subsonic_mach(m_b, A_b, f["nodes.bypass_out.Pt"], Tt)
    p_c = f["nodes.core_out.Pt"] * p_over_pt(M_c)
    p_b = f["nodes.bypass_out.Pt"] * p_over_pt(M_b)
    assert p_c == pytest.approx(p_b, rel=1e-8)  # the static-pressure balance
    assert f["elements.mix.mach_core"] == pytest.approx(M_c, rel=1e-8)
    # impulse p A (1 + gamma M^2) conserved into the mixed-out area A_c + A_b, subsonic branch
    impulse = p_c * A_c * (1.0 + GAMMA * M_c ** 2) + p_b * A_b * (1.0 + GAMMA * M_b ** 2)
    m, A = m_c + m_b, A_c + A_b

    def impulse_at(M):  # with Pt from the flow at that Mach number
        Pt = m / (A * flux(1.0, Tt, M))
        return Pt * p_over_pt(M) * A * (1.0 + GAMMA * M * M)

    M_out = brentq(lambda M: impulse_at(M) - impulse, 1e-6, 1.0, xtol=1e-15, rtol=1e-15)
    assert f["nodes.mixed.Pt"] == pytest.approx(m / (A * flux(1.0, Tt, M_out)), rel=1e-8)
    assert f["elements.mix.mach_out"] == pytest.approx(M_out, rel=1e-7)


def test_mixing_loses_total_pressure(trimmed):
    """Mixing streams of unequal total pressure loses some: the mixed Pt lies between the two."""
    f = trimmed
    assert f["nodes.core_out.Pt"] < f["nodes.mixed.Pt"] < f["nodes.bypass_out.Pt"]
