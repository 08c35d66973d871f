"""engine-performance: net thrust, fuel flow, TSFC and specific thrust from the network's own outputs."""

from __future__ import annotations

from pathlib import Path

import pytest

from hitecc.simulate import Simulation

NETWORK = Path(__file__).resolve().parents[4] / "networks" / "turbojet.yaml"


def test_performance_outputs_are_the_definitions():
    f = Simulation.from_file(NETWORK).run(steady=True).final
    net = f["elements.nozzle.thrust_gross"] - f["elements.inlet.ram_drag"]
    fuel = f["elements.burner.w_fuel"] + f["elements.ab1.w_fuel"] + f["elements.ab2.w_fuel"]
    assert f["controls.performance.net_thrust"] == pytest.approx(net, rel=1e-10)
    assert f["controls.performance.fuel_flow"] == pytest.approx(fuel, rel=1e-10)
    assert f["controls.performance.tsfc"] == pytest.approx(fuel / net, rel=1e-9)
    assert f["controls.performance.specific_thrust"] == pytest.approx(net / f["elements.inlet.m_dot"], rel=1e-9)
