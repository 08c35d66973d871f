"""A global mode switched by a condition on a state: located in time, then the
network runs in the new mode without being rebuilt (networks/heater_schedule.yaml).

Independent answer: the same plant C dT/dt = Q(t) - G (T - Ta), with Q the pchip
table of the schedule (scipy's PchipInterpolator), integrated by scipy's solve_ivp
with its own event for T = 301.5 K; after the switch the decay is the closed form
T = Ta + (T* - Ta) exp(-(t - t*) G / C).
"""

from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

from hitecc.simulate import Simulation

NETWORK = Path(__file__).parents[2] / "networks" / "heater_schedule.yaml"
C, G, TA, T_SWITCH = 1000.0, 10.0, 300.0, 301.5


def reference_switch_time() -> float:
    power = PchipInterpolator([0.0, 5.0, 10.0], [0.0, 400.0, 100.0])

    def rhs(t, T):
        return [(power(t) - G * (T[0] - TA)) / C]

    def crossing(t, T):
        return T[0] - T_SWITCH

    crossing.terminal = True
    crossing.direction = 1
    sol = solve_ivp(rhs, (0.0, 10.0), [TA], method="DOP853", rtol=1e-12, atol=1e-12, events=crossing)
    return float(sol.t_events[0][0])


def test_mode_switch_is_located_and_the_network_runs_on_in_the_new_mode():
    result = Simulation.from_file(NETWORK, overrides=["solver.rtol=1e-10", "solver.atol=1e-10"]).run()
    assert result.status == "ok"
    switches = [(t, text) for t, text in result.events if text.startswith("modes.power")]
    assert len(switches) == 1 and switches[0][1] == "modes.power -> off"
    t_star = switches[0][0]
    assert abs(t_star - reference_switch_time()) < 1e-5
    t = result.times
    after = t > t_star + 1e-9
    assert np.all(result["modes.power"][after] == 0) and np.all(result["modes.power"][t < t_star] == 1)
    assert np.max(np.abs(result["elements.heater.Q_dot"][after])) < 1e-9  # interpolated outputs: ~0
    expected = TA + (T_SWITCH - TA) * np.exp(-(t[after] - t_star) * G / C)
    assert np.max(np.abs(result["nodes.mass.T"][after] - expected)) < 1e-5


def test_a_second_run_starts_from_the_initial_modes():
    sim = Simulation.from_file(NETWORK)
    first = sim.run()
    second = sim.run()  # the first run left the mode `off`
    assert first.events == second.events
    assert np.array_equal(first.data, second.data)
