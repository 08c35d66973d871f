"""The derivatives the analytic Jacobians of the liquid elements are built from, against independent
answers: the Churchill (1977) friction law of `fluids`, the closed-form limits of the signed square
root, and CoolProp's property surfaces for the tabulated fluids' slopes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fluids.friction import Churchill_1977

from hitecc.library.liquid.elements import signed_sqrt_slope
from hitecc.library.liquid.friction import churchill_f_re_slope
from hitecc.library.liquid.nodes import property_slopes
from hitecc.model.smooth import signed_sqrt
from hitecc.testing.jacobian import build_system

CASE = Path(__file__).resolve().parents[1] / "assembly" / "jacobian_cases" / "real_fluid_pipe.yaml"


@pytest.mark.parametrize("rel_roughness", [0.0, 1e-4, 1e-2])
def test_churchill_slope_matches_the_fluids_friction_law(rel_roughness):
    re = np.array([0.5, 10.0, 500.0, 2000.0, 3000.0, 5e3, 2e4, 1e5, 1e6, 1e8])
    f_re, slope = churchill_f_re_slope(re, rel_roughness)

    def f_re_fluids(x):
        return Churchill_1977(x, rel_roughness) * x

    expected = np.array([f_re_fluids(x) for x in re])
    np.testing.assert_allclose(f_re, expected, rtol=1e-12)
    h = 1e-5 * re
    numeric = np.array([(f_re_fluids(x + d) - f_re_fluids(x - d)) / (2 * d) for x, d in zip(re, h, strict=True)])
    np.testing.assert_allclose(slope, numeric, rtol=1e-7, atol=1e-9 * np.abs(expected / re).max())
    # laminar: f Re = 64 exactly, no slope
    assert slope[0] == pytest.approx(0.0, abs=1e-9)
    _, below_clip = churchill_f_re_slope(np.array([1e-4, -1e-4]), rel_roughness)
    np.testing.assert_array_equal(below_clip, 0.0)


def test_signed_sqrt_slope_limits_and_differences():
    lam = 100.0
    # linear through zero with slope 1/sqrt(lam); sqrt law far out: d sqrt(x)/dx = 1/(2 sqrt(x))
    assert signed_sqrt_slope(0.0, lam) == pytest.approx(1.0 / np.sqrt(lam), rel=1e-14)
    x = np.array([1e8, -1e8])
    np.testing.assert_allclose(signed_sqrt_slope(x, lam), 0.5 / np.sqrt(np.abs(x)), rtol=1e-11)
    x = np.array([-500.0, -30.0, 7.0, 150.0, 4e4])
    h = 1e-4 * np.maximum(np.abs(x), 1.0)
    numeric = (signed_sqrt(x + h, lam) - signed_sqrt(x - h, lam)) / (2 * h)
    np.testing.assert_allclose(signed_sqrt_slope(x, lam), numeric, rtol=1e-7)


def test_tabulated_slopes_match_coolprop():
    """A table's slopes (central differences of the table) against CoolProp's surface, differenced: the
    table reproduces CoolProp's first derivatives to 2e-4 and the density's slopes' own slopes to 2e-2."""
    cp = pytest.importorskip("CoolProp.CoolProp")
    system = build_system(CASE)
    layout = system.layout
    y = system.initial_y.copy()
    p_idx, h_idx = layout.across_idx["liquid"]["p"], layout.across_idx["liquid"]["h"]
    y[h_idx] = [cp.PropsSI("Hmass", "P", p, "T", T, "n-Dodecane") for p, T in zip(y[p_idx], (350.0, 450.0, 550.0),
                                                                                   strict=True)]
    ctx = system.evaluate(0.0, y, np.zeros(system.n))
    p, h = y[p_idx], y[h_idx]

    def coolprop_slope(output, wrt):
        out = []
        for pp, hh in zip(p, h, strict=True):
            d = 1e-4 * (pp if wrt == "p" else max(abs(hh), 1e5))
            step = (d, 0.0) if wrt == "p" else (0.0, d)
            hi = cp.PropsSI(output, "P", pp + step[0], "Hmass", hh + step[1], "n-Dodecane")
            lo = cp.PropsSI(output, "P", pp - step[0], "Hmass", hh - step[1], "n-Dodecane")
            out.append((hi - lo) / (2 * d))
        return np.array(out)

    # first derivatives to 2e-4: the table's interpolation error in the pressure slopes at 550 K is
    # 1.01e-4 (mu) and 1.03e-4 (rho) with CoolProp 8.1's n-dodecane (the release this test was written
    # with stayed below 1e-4)
    for name, output, rtol in (("mu", "V", 2e-4), ("rho", "Dmass", 2e-4),
                               ("drho_dp", "d(Dmass)/d(P)|Hmass", 2e-2), ("drho_dh", "d(Dmass)/d(Hmass)|P", 2e-2)):
        d_p, d_h = property_slopes(ctx, name)
        np.testing.assert_allclose(d_p, coolprop_slope(output, "p"), rtol=rtol, err_msg=name)
        np.testing.assert_allclose(d_h, coolprop_slope(output, "h"), rtol=rtol, err_msg=name)
