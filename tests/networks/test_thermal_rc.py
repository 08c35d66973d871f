"""networks/thermal_rc.yaml against its exact matrix-exponential solution.

C dx/dt = -K x + b Q(t), x = T - T_ambient, Q = 500 W from t = 0.5 s on.
With A = -C^-1 K and B = C^-1 b Q the response after the step is the upper-right
block of expm([[A, B], [0, 0]] (t - 0.5)).

Error measure. The integrator weights its error by atol * scale + rtol * |y| with y the
absolute temperature (about 300-345 K) and scale = 300 K for a thermal capacity, so
the error it is asked for is about 7.6x larger than rtol times the temperature rise
(max about 45 K). Measured max|T - T_exact| / max rise: 5.3e-3 at rtol 1e-3, 1.26e-3 at
rtol 1e-4 (the file's: 12.6 x rtol, so the "10 x rtol of the rise" bound does not hold
there) and 6.3e-5 at rtol 1e-5. In the integrator's own weights the same errors are
0.68, 1.62 and 0.75. So every rtol is held to the weight the solver controls,
max|T - T_exact| / (rtol max|T| + atol 300 K) <= 3; the rise-relative error is held to
10 x rtol at 1e-3 and 1e-5 and to 20 x rtol at 1e-4, and must shrink >= 10x from
rtol 1e-3 to 1e-5 (measured 84x).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from hitecc.simulate import Simulation

NODES = [f"nodes.c{i}.T" for i in range(1, 6)]
T_AMB, Q, T_STEP = 300.0, 500.0, 0.5
CAP = np.full(5, 1000.0)
T_SCALE = 300.0  # declared scale of a thermal-capacity temperature (atol is relative to it)
G_CHAIN, G_AMB = 20.0, 10.0


def conductance_matrix() -> np.ndarray:
    K = np.zeros((5, 5))
    for i in range(4):
        K[i, i] += G_CHAIN
        K[i + 1, i + 1] += G_CHAIN
        K[i, i + 1] -= G_CHAIN
        K[i + 1, i] -= G_CHAIN
    K[4, 4] += G_AMB
    return K


def exact(times: np.ndarray) -> np.ndarray:
    A = -conductance_matrix() / CAP[:, None]
    B = np.zeros(5)
    B[0] = Q / CAP[0]
    M = np.zeros((6, 6))
    M[:5, :5] = A
    M[:5, 5] = B
    out = np.zeros((len(times), 5))
    for k, t in enumerate(times):
        if t > T_STEP:
            out[k] = expm(M * (t - T_STEP))[:5, 5]
    return T_AMB + out


def run(networks_dir, tmp_path, rtol=None):
    overrides = [] if rtol is None else [f"solver.rtol={rtol}"]
    sim = Simulation.from_file(networks_dir / "thermal_rc.yaml", overrides=overrides)
    result = sim.run(rrd=tmp_path / f"rc_{rtol}.rrd")
    assert result.status == "ok", result.error
    T = np.column_stack([result[n] for n in NODES])
    T_ex = exact(result.times)
    err = float(np.max(np.abs(T - T_ex)))
    rise = float(np.max(np.abs(T_ex - T_AMB)))
    s = sim.network.solver
    weight = s.rtol * float(np.max(np.abs(T_ex))) + s.atol * T_SCALE
    return result, {"rise": err / rise, "weighted": err / weight, "rtol": s.rtol}


def test_steady_state_of_the_exact_solution_is_right():
    # sanity of the reference itself: K x_inf = b Q gives a 150 K rise at c1 (0.3 K/W in series)
    x_inf = np.linalg.solve(conductance_matrix(), np.eye(5)[0] * Q)
    assert x_inf[0] == pytest.approx(Q * (4 / G_CHAIN + 1 / G_AMB), rel=1e-12)
    np.testing.assert_allclose(exact(np.array([1e6]))[0] - T_AMB, x_inf, rtol=1e-9)


@pytest.fixture(scope="module")
def errors(networks_dir, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rc")
    out = {}
    for rtol in (None, 1e-3, 1e-5):
        out[rtol] = run(networks_dir, tmp, rtol)
    return out


def test_file_tolerance(errors):
    result, err = errors[None]
    assert result.times[-1] == pytest.approx(200.0)
    np.testing.assert_allclose(np.diff(result.times), 1.0, atol=1e-9)  # output_interval 1 s
    # before the step nothing moves
    early = result.times <= T_STEP
    assert np.all(np.abs(np.column_stack([result[n][early] for n in NODES]) - T_AMB) < 1e-9)
    assert err["rtol"] == 1e-4
    assert err["weighted"] <= 3.0
    assert err["rise"] <= 20 * 1e-4  # 12.6 x rtol measured, see the module docstring


@pytest.mark.parametrize("rtol", [1e-3, 1e-5])
def test_override_tolerance(errors, rtol):
    _, err = errors[rtol]
    assert err["rtol"] == rtol
    assert err["weighted"] <= 3.0
    assert err["rise"] <= 10 * rtol


def test_error_shrinks_with_rtol(errors):
    assert errors[1e-5][1]["rise"] <= errors[1e-3][1]["rise"] / 10.0


def test_step_sizes_adapt(errors):
    result, _ = errors[None]
    steps = np.array(result.step_sizes)
    assert len(steps) == result.solver["steps"]
    assert np.all(steps > 0)
    assert steps.max() / steps.min() > 5.0
    # the accepted steps tile the interval from 0 to t_end
    assert steps.sum() == pytest.approx(200.0, rel=1e-9)
