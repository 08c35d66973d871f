"""Benchmark: the turbojet's design-point trim and an off-design sweep, each trim from the previous one.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_trim_sweep.py [--repeat 3]
Prints one JSON document. The sweep is PLA 100 -> 50 in steps of 5 at Mach 2.5: the PLA input is a
staircase in time and trim k runs at t = k, starting from trim k-1's state and sharing its factorisations
(`steady.trim(lu_cache=)`), which is how an engineer runs an operating line. `design_trim_ms` is
`Simulation.trim` from the file's initial guess (off-design at the design conditions, the design point,
then off-design at the run's own inputs at t = 0). Best of the repeats, after loading; imports and
loading are excluded. The targets of issue 6: design trim <= 200 ms, each off-design trim <= 20 ms.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PLA = [100 - 5 * k for k in range(11)]


def sweep_once() -> dict:
    from hitecc.simulate import Simulation
    from hitecc.solve.newton import NewtonStats
    from hitecc.solve.steady import trim

    # a staircase: PLA constant on [k, k + 0.5], so each trim sits on a flat input (an operating point,
    # not a ramp: the trim's algebraic rates are then zero without their tight solves)
    times = [x for k in range(len(PLA)) for x in (k, k + 0.5)]
    values = [p for p in PLA for _ in (0, 1)]
    time_list, value_list = ", ".join(str(x) for x in times), ", ".join(str(v) for v in values)
    table = f"{{table: {{time: [{time_list}], value: [{value_list}]}}}}"
    sim = Simulation.from_file(ROOT / "networks" / "turbojet.yaml",
                               ["inputs.mach={constant: 2.5}", f"inputs.pla={table}"])
    system = sim.system
    evaluations = system.residual_evaluations
    cache: dict = {}  # the off-design trim at t = 0 leaves its factorisation here for the first of the sweep
    t0 = time.perf_counter()
    y, _ = sim.trim(0.0, lu_cache=cache)
    design_ms = 1e3 * (time.perf_counter() - t0)
    design_evaluations = system.residual_evaluations - evaluations
    trims = []
    for k in range(1, len(PLA)):
        stats = NewtonStats()
        before = system.residual_evaluations
        t0 = time.perf_counter()
        y, _ = trim(system, float(k), y, sim.newton_options(), stats, lu_cache=cache)
        trims.append({"pla": PLA[k], "ms": 1e3 * (time.perf_counter() - t0),
                      "evaluations": system.residual_evaluations - before, "jacobians": stats.jacobians,
                      "newton_iterations": stats.iterations,
                      "net_thrust_N": float(y[sim.layout.variables["controls.performance.net_thrust"].index])})
    return {"design_trim_ms": design_ms, "design_trim_evaluations": design_evaluations, "trims": trims}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    runs = [sweep_once() for _ in range(args.repeat)]
    best = min(runs, key=lambda r: r["design_trim_ms"] + sum(t["ms"] for t in r["trims"]))
    ms = [t["ms"] for t in best["trims"]]
    best["off_design_ms"] = {"mean": sum(ms) / len(ms), "max": max(ms), "min": min(ms)}
    best["targets"] = {"design_trim_ms": 200, "off_design_ms": 20}
    print(json.dumps(best, indent=2))


if __name__ == "__main__":
    main()
