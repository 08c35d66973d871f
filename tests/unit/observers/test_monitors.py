"""Limit monitors on synthetic samples: intervals, first time, duration, worst value."""

from __future__ import annotations

import numpy as np
import pytest

from hitecc.model.network import MonitorSpec
from hitecc.observers.monitors import Monitor


def run(monitor: Monitor, times, values) -> Monitor:
    for t, v in zip(times, values, strict=True):
        monitor.sample(float(t), float(v))
    return monitor


def monitor(max=None, min=None) -> Monitor:
    return Monitor(MonitorSpec("m", "nodes.n.p", max=max, min=min))


def test_not_exceeded():
    m = run(monitor(max=10.0, min=0.0), np.arange(6), [1, 5, 9.99, 10.0, 0.0, 3])  # limits are inclusive
    assert not m.exceeded
    assert m.exceedances == []
    d = m.as_dict()
    assert d["exceeded"] is False and d["exceedances"] == []
    assert d["name"] == "m" and d["variable"] == "nodes.n.p" and d["max"] == 10.0 and d["min"] == 0.0
    assert m.last_value == 3.0


def test_one_interval_first_time_duration_worst():
    times = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    values = [5.0, 11.0, 14.0, 12.0, 9.0, 8.0, 7.0]
    m = run(monitor(max=10.0), times, values)
    assert m.exceeded
    assert len(m.exceedances) == 1
    e = m.exceedances[0].as_dict()
    assert e["first_time"] == 1.0
    # the interval closes at the first sample back within the limit
    assert e["duration"] == pytest.approx(3.0)
    assert e["worst"] == 14.0


def test_two_intervals_are_recorded_separately():
    times = np.arange(10.0)
    values = [0, 12, 11, 0, 0, 15, 20, 13, 0, 0]
    m = run(monitor(max=10.0), times, values)
    got = [e.as_dict() for e in m.exceedances]
    assert got == [{"first_time": 1.0, "duration": 2.0, "worst": 12.0},
                   {"first_time": 5.0, "duration": 3.0, "worst": 20.0}]


def test_interval_still_open_at_the_end():
    m = run(monitor(max=1.0), [0.0, 0.5, 1.5, 2.5], [0.0, 2.0, 3.0, 2.5])
    (e,) = m.exceedances
    assert e.first_time == 0.5 and e.last_time == 2.5 and e.worst == 3.0
    assert e.as_dict()["duration"] == pytest.approx(2.0)


def test_min_limit_worst_is_the_lowest_value():
    m = run(monitor(min=150.0), [0, 1, 2, 3, 4], [300.0, 149.0, 120.0, 140.0, 200.0])
    (e,) = m.exceedances
    assert e.first_time == 1.0 and e.worst == 120.0
    assert e.as_dict()["duration"] == pytest.approx(3.0)


def test_two_sided_limits():
    m = run(monitor(max=1.0, min=-1.0), np.arange(8.0), [0.0, 1.5, 0.0, -3.0, -2.0, 0.5, 2.0, 0.0])
    got = [(e.first_time, e.worst) for e in m.exceedances]
    assert got == [(1.0, 1.5), (3.0, -3.0), (6.0, 2.0)]


def test_two_sided_worst_is_the_largest_violation_either_side():
    # 4.0 violates max=3 by 1; -1.5 violates min=0 by 1.5: the latter is worse
    m = run(monitor(max=3.0, min=0.0), [0, 1, 2, 3], [1.0, 4.0, 1.0, 1.0])
    assert m.exceedances[0].worst == 4.0
    mon = monitor(max=3.0, min=0.0)
    assert mon.violation(4.0) == pytest.approx(1.0)
    assert mon.violation(-1.5) == pytest.approx(1.5)
    assert mon.violation(2.0) < 0


def test_single_sample_exceedance_has_zero_duration_until_the_next_sample():
    m = monitor(max=0.0)
    m.sample(3.0, 1.0)
    assert m.exceedances[0].as_dict() == {"first_time": 3.0, "duration": 0.0, "worst": 1.0}
    m.sample(3.25, -1.0)
    assert m.exceedances[0].as_dict()["duration"] == pytest.approx(0.25)
