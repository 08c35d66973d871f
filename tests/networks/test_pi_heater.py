"""networks/pi_heater.yaml: PI loop on a first-order thermal plant.

With x = T - Ta, r = setpoint - Ta, e = r - x: plant C x' = u - G x, controller
u = kp e + I, I' = ki e (free mode). For a set-point step r0 at t1 the Laplace
transform is X(s) = r0 (kp s + ki) / (s (C s^2 + (kp + G) s + ki)), so
    x(t) = r0 [1 + sum_k (kp s_k + ki) / (s_k C (s_k - s_j)) exp(s_k (t - t1))]
over the two roots s_k of C s^2 + (kp + G) s + ki (the zero kp s + ki is the
proportional kick). The default 20 K step asks for kp * 20 = 2000 W > out_max =
1500 W, so the linear comparison raises out_max (or halves the step).

Saturation: limited output u = clip(kp e + I, out_min, out_max) with
back-calculation I' = ki e + (u - (kp e + I)) / tt, tt = kp/ki, integrated here
with scipy's DOP853; the wound-up reference is the same loop with I' = ki e.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from hitecc.simulate import Simulation

C, G, KP, KI = 1000.0, 10.0, 100.0, 4.0
T_AMB, OUT_MIN, OUT_MAX = 300.0, 0.0, 1500.0
TT = KP / KI


def closed_loop(t, r0, t1=1.0):
    s = np.roots([C, KP + G, KI]).astype(complex)
    tau = np.asarray(t, dtype=float) - t1
    x = np.ones_like(tau, dtype=complex)
    for k in range(2):
        sk, sj = s[k], s[1 - k]
        x = x + (KP * sk + KI) / (sk * C * (sk - sj)) * np.exp(sk * np.maximum(tau, 0.0))
    return np.where(tau > 0, r0 * x.real, 0.0)


def test_closed_form_is_right():
    # x(t1+) = 0 (the plant integrates), x'(t1+) = kp r0 / C (the kick), x(inf) = r0
    r0, h = 20.0, 1e-6
    assert closed_loop([1.0 + 1e-12], r0)[0] == pytest.approx(0.0, abs=1e-9)
    slope = (closed_loop([1.0 + 2 * h], r0)[0] - closed_loop([1.0 + h], r0)[0]) / h
    assert slope == pytest.approx(KP * r0 / C, rel=1e-4)
    assert closed_loop([1e5], r0)[0] == pytest.approx(r0, rel=1e-12)


@pytest.mark.parametrize("overrides, r0", [
    (["elements.heater.control.out_max=1e4"], 20.0),   # the file's 20 K step, limit out of the way
    (["inputs.T_set.step.to=310 K"], 10.0),            # the file's limits, a step they can follow
], ids=["step20K_out_max_1e4", "step10K_file_limits"])
def test_linear_step_response(networks_dir, tmp_path, overrides, r0):
    sim = Simulation.from_file(networks_dir / "pi_heater.yaml", overrides=overrides)
    r = sim.run(rrd=tmp_path / "pi.rrd")
    assert r.status == "ok", r.error
    u = r["controls.heater.u"]
    out_max = 1e4 if "out_max" in overrides[0] else OUT_MAX
    # the output really stays within its limits, and no limiter event fired
    after = r.times > 1.0
    assert np.all(u[after] > OUT_MIN) and np.all(u <= out_max)
    assert not r.events
    assert r["inputs.T_set"][-1] == pytest.approx(T_AMB + r0)
    x = r["nodes.mass.T"] - T_AMB
    err = np.max(np.abs(x - closed_loop(r.times, r0)))
    assert err < 1e-3


def test_recorded_samples_obey_the_pi_law(networks_dir, tmp_path):
    """Every recorded sample in free mode has u = kp e + I, including the one at the set-point
    step t = 1 s (a schedule breakpoint): either both sides of the step or neither."""
    sim = Simulation.from_file(networks_dir / "pi_heater.yaml", overrides=["inputs.T_set.step.to=310 K"])
    r = sim.run(rrd=tmp_path / "pi.rrd")
    assert r.status == "ok", r.error
    law = KP * r["controls.heater.error"] + r["controls.heater.I"]
    bad = np.flatnonzero(np.abs(r["controls.heater.u"] - law) > 1e-6)
    assert len(bad) == 0, [(r.times[k], r["controls.heater.u"][k], law[k], r["inputs.T_set"][k]) for k in bad]


# -- saturation -----------------------------------------------------------------
# set point 300 K, then 500 K (beyond reach: at full power T -> 300 + 1500/10 = 450 K) from
# 1 s to 60 s, then back to 320 K.
SEGMENTS = [(0.0, 1.0, 300.0), (1.0, 60.0, 500.0), (60.0, None, 320.0)]
SAT_OVERRIDES = ["inputs.T_set={table: {time: [0 s, 1 s, 60 s], value: [300 K, 500 K, 320 K]}, "
                 "interpolation: previous}", "solver.t_end=250 s"]


def reference(anti_windup: bool, t_end: float):
    """Piecewise DOP853 of the clipped loop; returns a list of (t0, t1, set point, dense sol)."""
    z = np.array([T_AMB, 0.0])
    pieces = []
    for a, b, sp in SEGMENTS:
        b = t_end if b is None else b

        def rhs(t, z, sp=sp):
            T, I = z
            e = sp - T
            u_raw = KP * e + I
            u = min(max(u_raw, OUT_MIN), OUT_MAX)
            return [(u - G * (T - T_AMB)) / C, KI * e + ((u - u_raw) / TT if anti_windup else 0.0)]

        sol = solve_ivp(rhs, (a, b), z, method="DOP853", rtol=1e-12, atol=1e-10, dense_output=True)
        assert sol.success
        pieces.append((a, b, sp, sol.sol))
        z = sol.y[:, -1]
    return pieces


def evaluate(pieces, times):
    out = np.empty((2, len(times)))
    for a, b, _, sol in pieces:
        sel = (times >= a) & (times <= b)
        if sel.any():
            out[:, sel] = sol(times[sel])
    return out


def recovery_time(pieces, band=1.0):
    """Last time after 60 s at which |T - 320 K| >= band (the loop is within the band after it)."""
    a, b, sp, sol = pieces[-1]
    grid = np.linspace(a, b, 20001)
    outside = np.abs(sol(grid)[0] - sp) >= band
    assert not outside[-1], "reference still outside the band at its end"
    k = np.flatnonzero(outside)[-1]
    return brentq(lambda t: abs(sol(t)[0] - sp) - band, grid[k], grid[k + 1], xtol=1e-12)


@pytest.fixture(scope="module")
def saturated(networks_dir, tmp_path_factory):
    sim = Simulation.from_file(networks_dir / "pi_heater.yaml", overrides=SAT_OVERRIDES)
    r = sim.run(rrd=tmp_path_factory.mktemp("pi") / "pi_sat.rrd")
    assert r.status == "ok", r.error
    return r


def test_saturated_output_respects_limits(saturated):
    u = saturated["controls.heater.u"]
    assert np.max(u) <= OUT_MAX + 1e-9 * OUT_MAX
    assert np.min(u) >= OUT_MIN - 1e-9 * OUT_MAX
    # the heater delivers the limited output
    np.testing.assert_array_equal(saturated["elements.heater.Q_dot"], u)


def test_limiter_mode_sequence(saturated):
    """free -> high at 1 s; at 60 s the set point drop takes kp e + I from above out_max to
    below out_min at once: release AND to_low; later release when kp e + I rises through 0."""
    pieces = reference(True, 250.0)
    a, b, sp, sol = pieces[-1]

    def u_raw(t):
        T, I = sol(t)
        return KP * (sp - T) + I

    grid = np.linspace(60.0 + 1e-9, b, 5001)
    k = np.flatnonzero(np.array([u_raw(t) for t in grid]) > 0)[0]
    t_release = brentq(u_raw, grid[k - 1], grid[k], xtol=1e-12)
    texts = [text for _, text in saturated.events]
    assert any("to_high" in x for x in texts) and any("release" in x for x in texts)
    expected = [(1.0, "to_high"), (60.0, "release"), (60.0, "to_low"), (t_release, "release")]
    got = [(t, text.split(": ")[-1]) for t, text in saturated.events]
    assert [g[1] for g in got] == [e[1] for e in expected], got
    for (tg, _), (te, _) in zip(got, expected, strict=True):
        assert tg == pytest.approx(te, abs=1e-3)


def test_saturated_trajectory_matches_reference(saturated):
    r = saturated
    ref = evaluate(reference(True, 250.0), r.times)
    assert np.max(np.abs(r["nodes.mass.T"] - ref[0])) < 1e-3


def test_anti_windup_recovers_much_faster_than_windup(saturated):
    r = saturated
    aw, wound = reference(True, 250.0), reference(False, 1000.0)
    t_aw, t_wound = recovery_time(aw), recovery_time(wound)
    # independent check of the reference itself: the wound-up loop overshoots far past 320 K
    assert evaluate(wound, np.linspace(60, 1000, 2001))[0].max() > 400.0
    assert t_wound - 60.0 > 2.0 * (t_aw - 60.0)
    # hitecc: within 1 K of the set point for good by the anti-windup time (+ one output interval)
    T = r["nodes.mass.T"]
    late = r.times > 60.0
    outside = late & (np.abs(T - 320.0) >= 1.0)
    t_hitecc = r.times[np.flatnonzero(outside)[-1] + 1]
    assert t_hitecc == pytest.approx(t_aw, abs=0.11)
    assert t_hitecc - 60.0 < 0.5 * (t_wound - 60.0)
    # and the temperature never overshot after the drop (the heater was off, not wound up)
    assert np.max(T[late]) <= T[r.times <= 60.0][-1] + 1e-6
