"""networks/valve_stop.yaml: a slider pushed by F = k t (k = 6 N/s) onto its stop.

m v' = k t from rest gives v = k t^2 / (2 m), x = k t^3 / (6 m); x reaches x_max at
t* = (6 m x_max / k)^(1/3) = 1 s, where the stop event sets v := 0 and holds x.
"""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.library.liquid.fluids import FLUIDS
from hitecc.record.readback import read_events, read_rrd
from hitecc.simulate import Simulation

MASS, K_FORCE, X_MAX = 1.0, 12.0 / 2.0, 1.0
T_STAR = (6.0 * MASS * X_MAX / K_FORCE) ** (1.0 / 3.0)


@pytest.fixture(scope="module")
def run(networks_dir, tmp_path_factory):
    rrd = tmp_path_factory.mktemp("stop") / "valve_stop.rrd"
    r = Simulation.from_file(networks_dir / "valve_stop.yaml").run(rrd=rrd)
    assert r.status == "ok", r.error
    return r, rrd


def test_stop_event_located(run):
    r, rrd = run
    assert T_STAR == pytest.approx(1.0, rel=1e-15)
    hits = [(t, text) for t, text in r.events if "hit_max" in text]
    assert len(hits) == 1 and len(r.events) == 1, r.events
    assert hits[0][1].startswith("elements.actuator")
    assert abs(hits[0][0] - T_STAR) < 1e-6
    # the recording carries the same event, at the same time (ns timeline)
    recorded = [e for e in read_events(rrd) if "hit_max" in e[2]]
    assert len(recorded) == 1 and abs(recorded[0][0] - T_STAR) < 1e-6


def test_recorded_motion(run):
    r, rrd = run
    data = read_rrd(rrd)
    t_event = r.events[0][0]
    tv, v = data["elements.actuator.v"]
    tx, x = data["elements.actuator.x"]
    np.testing.assert_array_equal(tv, tx)
    assert tv[0] == 0.0 and tv[-1] == pytest.approx(2.0)
    before, after = tv < t_event, tv > t_event
    assert before.sum() > 40 and after.sum() > 40
    # free flight: v = k t^2 / (2 m), x = k t^3 / (6 m)
    assert np.max(np.abs(v[before] - K_FORCE * tv[before] ** 2 / (2 * MASS))) < 1e-5
    assert np.max(np.abs(x[before] - K_FORCE * tv[before] ** 3 / (6 * MASS))) < 1e-5
    # on the stop: held exactly
    assert np.all(v[after] == 0.0)
    assert np.max(np.abs(x[after] - X_MAX)) <= 1e-12
    # the in-memory result says the same
    late = r.times > t_event
    assert np.all(r["elements.actuator.v"][late] == 0.0)
    assert np.max(np.abs(r["elements.actuator.x"][late] - X_MAX)) <= 1e-12
    # the force keeps pushing into the stop, so nothing releases it
    assert np.all(r["elements.actuator.applied_force"][late] > 0)


def test_valve_follows_the_slider(run):
    """Linear control valve, position = x: m = Kv phi / 3600 sqrt(1000 rho / 1e5) dp / (dp^2 + dp_l^2)^(1/4)."""
    r, _ = run
    w = FLUIDS["water"]

    def rho(p):  # both boundaries at 300 K = T0 of the linearised model
        return w.rho0 * (1.0 + (p - w.p0) / w.beta)

    dp = 3e5 - 1e5
    rho_mean = 0.5 * (rho(3e5) + rho(1e5))
    x = np.clip(K_FORCE * r.times**3 / (6 * MASS), 0.0, X_MAX)
    phi = 1e-6 + (1 - 1e-6) * x
    m = 10.0 * phi / 3600.0 * np.sqrt(rho_mean * 1000.0 / 1e5) * dp / (dp**2 + 100.0**2) ** 0.25
    np.testing.assert_allclose(r["elements.valve.m_dot"], m, rtol=1e-5, atol=1e-9)
