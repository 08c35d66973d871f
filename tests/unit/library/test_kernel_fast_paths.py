"""The kernels' fewer-call paths give the very numbers of the general ones (maps, area-Mach guess)."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.errors import InputError
from hitecc.library.engine import isentrope_kernels as kernels
from hitecc.library.engine.area_mach import SUBSONIC, SUPERSONIC, Isentrope
from hitecc.library.engine.nozzle_flow import _check_inputs
from hitecc.library.gas.thermo import get_gas_model
from hitecc.library.maps import ScaledMap, design_scalars, library_map, load_map


@pytest.mark.parametrize("name", ["axi5", "hpt1269"])
def test_scaled_map_values_match_evaluate(name):
    pmap = load_map(library_map(name))
    pr = 5.0 if pmap.kind == "compressor" else None
    smap = ScaledMap(pmap, design_scalars(pmap, Nc=1.0, Wc=4.7, eff=0.85, PR=pr))
    rng = np.random.default_rng(3)
    # inside the table and beyond it in either coordinate (the linear continuation)
    speed = rng.uniform(0.2, 1.4, 64)
    line = rng.uniform(pmap.line[0] - 0.5, pmap.line[-1] + 0.5, 64)
    at = smap.evaluate(speed, line)
    fast = smap.values(speed, line)
    expected = (at[pmap.flow_name], at["PR"], at["eff"], at.outside_speed, at.outside_line)
    for got, want in zip(fast, expected, strict=True):
        np.testing.assert_array_equal(got, want)


def _guess_reference(flow, area_ratio, u_target, branch):
    """Isentrope._guess as first written (both branches, the gamma factors inside the iteration)."""
    g = flow.gamma_sonic
    near_sonic = flow.T_sonic * np.exp(u_target * (g - 1.0) / np.sqrt(0.5 * (g + 1.0)))
    e = (g + 1.0) / (2.0 * (g - 1.0))
    ar = np.maximum(area_ratio, 1.0)
    M = np.full(ar.shape, 0.3 if branch == SUBSONIC else 2.5)
    for _ in range(6):
        if branch == SUBSONIC:
            M = (2.0 / (g + 1.0) * (1.0 + 0.5 * (g - 1.0) * M * M)) ** e / ar
        else:
            M = np.sqrt(np.maximum(2.0 / (g - 1.0) * (0.5 * (g + 1.0) * (ar * M) ** (1.0 / e) - 1.0), 1.0))
    far_from_sonic = flow.T_sonic * 0.5 * (g + 1.0) / (1.0 + 0.5 * (g - 1.0) * M * M)
    return np.log(np.where(ar < 1.1, near_sonic, far_from_sonic))


@pytest.mark.parametrize("branch", [SUBSONIC, SUPERSONIC])
@pytest.mark.parametrize("ratios", [[1.01, 1.05], [1.5, 3.0], [1.02, 2.5]])
def test_area_ratio_guess_unchanged(branch, ratios):
    gas = get_gas_model("nasa-frozen", fuel="jet-a")
    flow = Isentrope(gas, np.array([1330.0, 900.0]), np.array([3e5, 2e5]), np.array([0.022, 0.0]))
    ar = np.array(ratios)
    u = (1.0 if branch == SUBSONIC else -1.0) * np.sqrt(np.log(ar))
    out = np.empty((5, 2))  # the compiled solve's guesses (row 2), same operations per point
    kernels.area_ratio_T(ar, flow.Tt, flow.far, flow.ht, flow.s_ref, flow.R, flow.T_sonic, flow._w_sonic,
                         flow.gamma_sonic, branch == SUBSONIC, gas.kernel_data, out)
    np.testing.assert_allclose(out[2], _guess_reference(flow, ar, u, branch), rtol=1e-15, atol=0)


def test_nozzle_input_check_still_names_the_culprit():
    one = np.ones(2)
    _check_inputs(one, one, one, one, one)
    with pytest.raises(InputError, match="Tt must be positive"):
        _check_inputs(one, np.array([1.0, np.nan]), one, one, one)
    with pytest.raises(InputError, match="exit area"):
        _check_inputs(one, one, one, 0.5 * one, one)
