"""The tabulated fluids skip work no point of a call needs (the other side of the seam, the two-phase
band, the extension beyond the grid): a call mixing such points gives each of them the numbers it gets
alone, and the degenerate inputs (no point, scalars, 2-d arrays) keep working."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.library.liquid import real_fluids as rf

pytest.importorskip("CoolProp")


@pytest.mark.parametrize("name", ["n-dodecane", "hydrogen"])
def test_mixed_calls_match_single_kind_calls(name):
    model = rf.tabulated(name)
    p = np.array([0.5, 0.5, 0.5, 2.0, 0.5]) * model.p_critical
    T_sat = float(model.saturation_temperature(p[0]))
    h_l, h_v = model.h_from_T(p[0], T_sat - 1e-9), model.h_from_T(p[0], T_sat + 1e-9)
    h = np.array([model.h_from_T(p[0], model.T_min + 5.0),  # liquid
                  model.h_from_T(p[1], T_sat + 5.0),  # vapour
                  0.5 * (h_l + h_v),  # two-phase band
                  model.h_from_T(p[3], model.T_max + 50.0),  # beyond the grid
                  model.h_from_T(p[4], model.T_min - 5.0)])  # below it
    batch = model.properties(p, h)
    for i in range(len(p)):
        one = model.properties(p[i:i + 1], h[i:i + 1])
        for key, values in batch.items():
            np.testing.assert_array_equal(one[key], values[i:i + 1], err_msg=f"{key} at point {i}")
    assert model.boiling(p, h).tolist() == [False, False, True, False, False]
    assert model.out_of_range(p, h).tolist() == [False, False, False, True, True]


def test_degenerate_inputs():
    model = rf.tabulated("n-dodecane")
    empty = np.array([])
    assert all(v.shape == (0,) for v in model.properties(empty, empty).values())
    assert model.saturation_pressure(empty).shape == (0,)
    h = model.h_from_T(1e6, 300.0)
    scalar, grid = model.properties(1e6, h), model.properties(np.full((2, 3), 1e6), np.full((2, 3), h))
    for key, value in scalar.items():
        assert np.shape(value) == () and grid[key].shape == (2, 3)
        np.testing.assert_array_equal(grid[key], np.full((2, 3), value))
    # vapour pressure: the spline inside its range, NaN above the critical temperature, the same numbers
    # for scalars, 1-d and 2-d arrays
    T = np.array([290.0, 400.0, model.T_critical, model.T_critical + 1.0])
    p_vap = model.saturation_pressure(T)
    assert np.isnan(p_vap[3]) and np.all(p_vap[:3] > 0)
    np.testing.assert_array_equal(model.saturation_pressure(T[:3]), p_vap[:3])
    np.testing.assert_array_equal(model.saturation_pressure(T.reshape(2, 2)), p_vap.reshape(2, 2))
    assert model.saturation_pressure(np.float64(290.0)) == p_vap[0]
