"""hitecc's Churchill (1977) friction factor against the `fluids` package."""

from __future__ import annotations

import numpy as np
import pytest
from fluids.friction import Churchill_1977, friction_factor, friction_laminar

from hitecc.library.liquid.friction import churchill_f, churchill_f_re

RE = np.logspace(0, 8, 401)
ROUGHNESS = [0.0, 1e-5, 1e-3, 0.05]


@pytest.mark.parametrize("eD", ROUGHNESS)
def test_matches_fluids_churchill(eD):
    ours = churchill_f(RE, eD)
    ref = np.array([Churchill_1977(float(re), eD) for re in RE])
    np.testing.assert_allclose(ours, ref, rtol=1e-8)
    # scalar input and f Re agree with the same reference
    assert float(churchill_f(2.5e4, eD)) == pytest.approx(Churchill_1977(2.5e4, eD), rel=1e-8)
    np.testing.assert_allclose(churchill_f_re(RE, eD), ref * RE, rtol=1e-8)


@pytest.mark.parametrize("eD", ROUGHNESS)
def test_laminar_within_3_percent(eD):
    re = np.logspace(0, np.log10(1999.0), 200)
    ours = churchill_f(re, eD)
    np.testing.assert_allclose(ours, [friction_laminar(float(x)) for x in re], rtol=0.03)  # 64/Re
    np.testing.assert_allclose(ours, [friction_factor(float(x), eD) for x in re], rtol=0.03)
    np.testing.assert_allclose(ours[re < 100], 64.0 / re[re < 100], rtol=1e-9)  # exact deep in laminar


@pytest.mark.parametrize("eD", ROUGHNESS)
def test_turbulent_within_3_percent_of_colebrook(eD):
    re = np.logspace(np.log10(4001.0), 8, 300)
    ref = np.array([friction_factor(float(x), eD, Method="Colebrook") for x in re])
    np.testing.assert_allclose(churchill_f(re, eD), ref, rtol=0.03)


@pytest.mark.parametrize("eD", ROUGHNESS)
def test_f_re_at_zero_flow(eD):
    # finite and exactly laminar at and near Re = 0, for either flow direction
    for re in (0.0, 1e-300, 1e-12, 1e-6, -1e-3, -10.0):
        value = float(churchill_f_re(np.array([re]), eD)[0])
        assert np.isfinite(value)
        assert value == pytest.approx(64.0, rel=1e-12), re
    assert float(churchill_f_re(np.array([-123.0]), eD)[0]) == float(churchill_f_re(np.array([123.0]), eD)[0])
    # smooth and non-decreasing from 0 through the laminar range into transition
    re = np.linspace(0.0, 5000.0, 5001)
    fre = churchill_f_re(re, eD)
    assert np.all(np.isfinite(fre))
    assert np.all(np.diff(fre) >= -1e-12 * 64.0)
    assert fre[0] == pytest.approx(64.0, rel=1e-12)
    # no kink at zero: the slope there is 0 (f Re = 64 + O(Re^36))
    assert (fre[1] - fre[0]) / (re[1] - re[0]) == pytest.approx(0.0, abs=1e-12)


def test_no_warnings_at_extremes():
    # underflow to 0 of the turbulent term at tiny Re is intended; nothing else may happen
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        churchill_f_re(np.array([0.0, 1e-12, 1.0, 1e8, 1e12]), 0.05)
        churchill_f_re(np.array([0.0, 1e-12, 1.0, 1e8, 1e12]), 0.0)
