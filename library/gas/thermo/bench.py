"""Timing of the gas models on 1e3 points: `python -m hitecc.library.gas.thermo.bench`.

Prints microseconds per point (best of several repeats) for h(T, far), T_from_h, s, T_from_s and
the isentropic and Mach relations, and per call on one point (nasa-frozen). The figures quoted in
models.py and docs/gas-thermo.md come from this script.
"""

from __future__ import annotations

import timeit

import numpy as np

from .models import get_gas_model

N = 1000


def per_point(fn, repeat: int = 7) -> float:
    number = max(1, int(0.05 / max(timeit.timeit(fn, number=1), 1e-7)))
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number / N * 1e6


def main():
    rng = np.random.default_rng(0)
    T = rng.uniform(200.0, 3500.0, N)
    far = rng.uniform(0.0, 0.06, N)
    p = rng.uniform(1e4, 4e6, N)
    rows = []
    for label, model, f in (("nasa-frozen (jet-a)", get_gas_model("nasa-frozen"), far),
                            ("nasa-frozen, scalar far", get_gas_model("nasa-frozen"), 0.03),
                            ("perfect", get_gas_model("perfect"), far)):
        h = model.h(T, f)
        s = model.s(T, p, f)
        rows.append((label, "h(T, far)", per_point(lambda m=model, f=f: m.h(T, f))))
        rows.append((label, "T_from_h", per_point(lambda m=model, f=f, h=h: m.T_from_h(h, f))))
        rows.append((label, "s(T, p, far)", per_point(lambda m=model, f=f: m.s(T, p, f))))
        rows.append((label, "T_from_s", per_point(lambda m=model, f=f, s=s: m.T_from_s(s, p, f))))
        rows.append((label, "isentropic_T", per_point(lambda m=model, f=f: m.isentropic_T(T, p, 2 * p, f))))
        rows.append((label, "static_from_total", per_point(lambda m=model, f=f: m.static_from_total(T, p, 0.8, f))))
    eq = get_gas_model("equilibrium")
    T_hot = rng.uniform(2500.0, 3500.0, N)
    h_eq = eq.h(T_hot, far, p)
    rows.append(("equilibrium (jet-a)", "h(T, far, p)", per_point(lambda: eq.h(T_hot, far, p), repeat=2)))
    rows.append(("equilibrium (jet-a)", "T_from_h", per_point(lambda: eq.T_from_h(h_eq, far, p), repeat=2)))
    for label, what, us in rows:
        print(f"{label:26s} {what:18s} {us:8.3f} us/point")
    # one point per call, a far per point: what a network's element pays (numpy's per-call overhead)
    model = get_gas_model("nasa-frozen")
    T1, f1, p1 = np.array([822.0]), np.array([0.022]), np.array([8e5])
    h1, s1 = model.h(T1, f1), model.s(T1, p1, f1)
    calls = (("h(T, far)", lambda: model.h(T1, f1)), ("T_from_h", lambda: model.T_from_h(h1, f1)),
             ("s(T, p, far)", lambda: model.s(T1, p1, f1)), ("T_from_s", lambda: model.T_from_s(s1, p1, f1)),
             ("isentropic_T", lambda: model.isentropic_T(T1, p1, 5 * p1, f1)),
             ("static_from_total", lambda: model.static_from_total(T1, p1, 1.0, f1)))
    for what, fn in calls:
        print(f"{'nasa-frozen, one point':26s} {what:18s} {per_point(fn) * N:8.1f} us/call")


if __name__ == "__main__":
    main()
