"""The algebraic rates of a consistent initialisation from the linearised consistency condition
(System._linear_rates) agree with the difference of two tightly solved consistent states
(hitecc.solve.steady.algebraic_rates), which they replace in System.consistent_init."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hitecc.simulate import Simulation
from hitecc.solve.steady import algebraic_rates, solve_consistent

NETWORKS = Path(__file__).resolve().parents[3] / "networks"


@pytest.mark.parametrize("name", ["liquid_loop", "heater_schedule", "fuel_thermal"])
def test_linear_rates_match_the_nonlinear_difference(name):
    sim = Simulation.from_file(NETWORKS / f"{name}.yaml")
    system = sim.system
    y, _ = sim.trim(0.0)
    # off equilibrium: the differential values moved, so the algebraic unknowns move too
    rng = np.random.default_rng(11)
    diff = system.differential
    y = np.where(diff, y + 0.02 * system.scale * rng.uniform(-1.0, 1.0, system.n), y)
    y = np.clip(y, system.lower + 1e-6 * system.scale, system.upper - 1e-6 * system.scale)
    t = 0.3
    lu_cache: dict = {}
    y, yd = solve_consistent(system, t, y, None, lu_cache=lu_cache)
    linear = system._linear_rates(t, y, yd, lu_cache)
    assert linear is not None
    reference = algebraic_rates(system, t, y, yd)
    alg = ~diff
    np.testing.assert_array_equal(linear[diff], yd[diff])  # differential rates untouched
    # the tangent against a secant over 1e-5 s (of a fast transient here): within a few 1e-3 of the
    # largest scaled rate, plenty for the first predictor they serve
    size = np.max(np.abs(reference[alg]) / system.scale[alg], initial=0.0)
    err = np.max(np.abs(linear[alg] - reference[alg]) / system.scale[alg], initial=0.0)
    assert err <= 1e-2 * max(size, 1e-3)
