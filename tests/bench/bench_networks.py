"""Benchmark: every network in networks/, real-time factor from the run's JSON summary.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_networks.py [--repeat 3]
Prints one JSON document: per network, sim_time_s, timing (best of the repeats by
total_s), the real-time factor sim_time_s / timing.total_s, solver statistics and the wall time
per residual evaluation. For the networks in BREAKDOWN (those with a real-time target of 10) it
also gives `evaluation_us`: the cost of one residual evaluation near the trimmed state (a new state
each time, as in Newton), split by component group (properties and evaluate kernels), most
expensive first.
Imports are excluded from timing (they happen once, before the first run).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# networks whose per-group evaluation cost is reported (the ones being tuned for real time)
BREAKDOWN = ("fuel_thermal", "fuel_thermal_h2", "nozzle_flap_actuator", "inlet_actuators", "turbojet")


def run_one(path: Path, workdir: Path) -> dict:
    from hitecc.cli.main import main

    out = workdir / f"{path.stem}.json"
    code = main(["solve", str(path), "--quiet", "--json", str(out), "--rrd", str(workdir / f"{path.stem}.rrd")])
    summary = json.loads(out.read_text())
    summary["exit_code"] = code
    return summary


def evaluation_breakdown(path: Path, repeat: int = 200) -> dict:
    """Mean wall time [us] of one residual evaluation near the trimmed state, by component group.

    Every evaluation is at a new state (the trimmed one moved by ~1e-9 of the nominal scales), as in
    a Newton iteration: memoised properties and map values would hide their cost (the memos hold more
    than one entry, so even two alternating states hit them). `residual_us` is System.evaluate's
    time; the groups are timed in a second pass over other new states, kernel by kernel."""
    import numpy as np

    from hitecc.assembly.view import EvalContext, View
    from hitecc.simulate import Simulation

    sim = Simulation.from_file(path)
    system = sim.system
    y0, yd = sim.trim(0.0)
    rng = np.random.default_rng(0)
    states = [y0 + 1e-9 * system.scale * rng.standard_normal(system.n) for _ in range(2 * repeat)]
    t = 0.0
    costs: dict[str, float] = {}

    def add(key, t0):
        costs[key] = costs.get(key, 0.0) + time.perf_counter() - t0

    t_all = time.perf_counter()
    for y in states[:repeat]:
        system.evaluate(t, y, yd, want_outputs=False)
    total = time.perf_counter() - t_all
    for y in states[repeat:]:
        t0 = time.perf_counter()
        ctx = EvalContext(system.layout, t, y, yd, False, False)
        add("context", t0)
        for phase, groups in (("properties", system.node_groups), ("evaluate", system.other_groups),
                              ("evaluate", system.node_groups)):
            for g in groups:
                t0 = time.perf_counter()
                kernel = g.component.properties if phase == "properties" else g.component.evaluate
                kernel(View(ctx, g))
                add(f"{phase} {g.cls.__name__} (x{g.n})", t0)
    groups = {k: round(v / repeat * 1e6, 1) for k, v in sorted(costs.items(), key=lambda kv: -kv[1])}
    return {"residual_us": round(total / repeat * 1e6, 1), "groups_us": groups}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("networks", nargs="*")
    args = parser.parse_args()
    import hitecc.simulate  # noqa: F401  (imports outside the timed region)
    import hitecc.units

    hitecc.units.registry()
    files = [Path(p) for p in args.networks] or sorted((ROOT / "networks").glob("*.yaml"))
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for path in files:
            best = None
            for _ in range(args.repeat):
                s = run_one(path, Path(tmp))
                if best is None or s["timing"]["total_s"] < best["timing"]["total_s"]:
                    best = s
            t = best["timing"]
            results[path.stem] = {
                "sim_time_s": best["sim_time_s"],
                "timing": t,
                "real_time_factor": best["sim_time_s"] / t["total_s"] if t["total_s"] > 0 else None,
                "solver": best["solver"],
                "status": best.get("status"),
            }
            evals = best["solver"].get("residual_evaluations")
            if evals:
                results[path.stem]["ms_per_residual_evaluation"] = 1e3 * (t["trim_s"] + t["transient_s"]) / evals
            if path.stem in BREAKDOWN:
                results[path.stem]["evaluation_us"] = evaluation_breakdown(path)
    print(json.dumps({
        "benchmark": "networks",
        "date": time.strftime("%Y-%m-%d"),
        "machine": {"python": sys.version.split()[0], "platform": platform.platform(),
                    "cpus": os.cpu_count(), "threads": os.environ.get("OMP_NUM_THREADS"),
                    "cpu": _cpu()},
        "results": results,
    }, indent=2))


def _cpu() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        return next((line.split(":", 1)[1].strip() for line in out.splitlines() if "Model name" in line), "")
    except OSError:
        return ""


if __name__ == "__main__":
    main()
