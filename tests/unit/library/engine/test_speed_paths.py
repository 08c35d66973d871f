"""The fast paths of the gas-path kernels give the numbers of the paths they shortcut: the plain Newton of
the area-Mach inversion (against the safeguarded bracketed Newton), the memoised map values and fuel
datum (against fresh evaluations)."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.library.engine import area_mach
from hitecc.library.engine.area_mach import SUBSONIC, SUPERSONIC, Isentrope
from hitecc.library.gas.thermo import get_gas_model


@pytest.mark.parametrize("branch", [SUBSONIC, SUPERSONIC])
def test_plain_newton_area_mach_root_matches_the_bracketed_newton(branch, monkeypatch):
    """The compiled Newton's roots are the safeguarded bracketed Newton's (roots.py) to round-off."""
    gas = get_gas_model("nasa-frozen", fuel="jet-a")
    rng = np.random.default_rng(7)
    Tt = rng.uniform(300.0, 2200.0, 60)
    far = rng.uniform(0.0, 0.06, 60)
    ratio = 1.0 + np.exp(rng.uniform(-9.0, 2.5, 60))
    flow = Isentrope(gas, Tt, np.full(60, 2e5), far)
    # point by point, as an element calls it (the plain Newton runs while every point converges)
    fast = np.concatenate([Isentrope(gas, Tt[k:k + 1], np.array([2e5]), far[k:k + 1])
                           ._solve_area_ratio(ratio[k:k + 1], branch) for k in range(60)])
    # the safeguarded solve only: every point handed to the bracketed Newton from the compiled guess
    kernel = area_mach.kernels.area_ratio_T

    def unconverged(*args):
        kernel(*args)
        args[-1][1] = 0.0

    monkeypatch.setattr(area_mach.kernels, "area_ratio_T", unconverged)
    slow = flow._solve_area_ratio(ratio, branch)
    # both converge to the residual's round-off floor (a few 1e-14 in ln T)
    np.testing.assert_allclose(fast, slow, rtol=2e-13)
    # and the state there has the asked area ratio
    state = Isentrope(gas, Tt, np.full(60, 2e5), far).at(fast)
    np.testing.assert_allclose(np.exp(flow.ln_flux_sonic - state.ln_flux), ratio, rtol=1e-11)


def test_memoised_map_values_are_a_fresh_evaluation():
    from hitecc.library.engine import mapped
    from hitecc.library.maps import ScaledMap, design_scalars, library_map, load_map

    pmap = load_map(library_map("axi5"))
    smap = ScaledMap(pmap, design_scalars(pmap, Nc=1.0, Wc=8.1, eff=0.85, PR=5.0))
    speed, line = np.array([0.93]), np.array([2.2])
    first = mapped._map_values(smap, speed, line)
    again = mapped._map_values(smap, speed.copy(), line.copy())  # equal bytes: the memo
    fresh = smap.evaluate(speed, line)
    for a, b, c in zip(first, again, (fresh["Wc"], fresh["PR"], fresh["eff"], fresh.outside_speed, fresh.outside_line),
                       strict=True):
        assert np.array_equal(a, b) and np.array_equal(a, np.broadcast_to(c, a.shape))
