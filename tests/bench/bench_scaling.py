"""Benchmark: cost of the solver kernels vs network size (synthetic networks).

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_scaling.py [--max 100000]
Per network family and size: unknowns, nonzeros, colours, and the wall time of one
residual, one Jacobian, one sparse LU factorisation, one solve, one Newton iteration
(Jacobian + factorisation + solve + residual), transient steps per second and
recording time per output step. Prints JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402


def _best(fn, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def measure(yaml_text: str, workdir: Path, transient: bool) -> dict:
    from hitecc.simulate import Simulation
    from hitecc.solve.linear import factorize

    path = workdir / "net.yaml"
    path.write_text(yaml_text)
    t0 = time.perf_counter()
    sim = Simulation.from_file(path)
    load_s = time.perf_counter() - t0
    s = sim.system
    y, yd = sim.trim()
    jy, jyd = s.jacobians(0.0, y, yd)
    c = 1e-3
    matrix = (jy + jyd / c).tocsc()
    lu = factorize(matrix)
    r = s.residual(0.0, y, yd)
    out = {
        "unknowns": s.n, "nonzeros": int(s.pattern.nnz),
        "colours": s.fd_full.n_colours + s.fd_diff.n_colours, "load_s": load_s,
        "residual_s": _best(lambda: s.residual(0.0, y, yd), 5),
        "jacobian_s": _best(lambda: s.jacobians(0.0, y, yd)),
        "factorisation_s": _best(lambda: factorize(matrix)),
        "solve_s": _best(lambda: lu.solve(r), 5),
    }
    out["newton_iteration_s"] = out["jacobian_s"] + out["factorisation_s"] + out["solve_s"] + out["residual_s"]
    out["eval_over_lu"] = (out["residual_s"] + out["jacobian_s"]) / out["factorisation_s"]
    if transient:
        result = sim.run(rrd=workdir / "run.rrd")
        steps = result.solver["steps"]
        out["transient_s"] = result.timing.transient_s
        out["steps_per_s"] = steps / result.timing.transient_s if result.timing.transient_s else None
        out["record_s_per_output"] = result.timing.record_s / max(len(result.times), 1)
        out["record_fraction"] = result.timing.record_s / max(result.timing.transient_s, 1e-12)
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--max", type=int, default=100_000, help="largest unknown count to try")
    parser.add_argument("--transient-max", type=int, default=20_000)
    args = parser.parse_args()
    import hitecc.units

    hitecc.units.registry()
    families = {
        "pipe_chain": [(synthetic.pipe_chain, n, 3 * n) for n in (33, 333, 3333, 33333)],
        "pipe_tree": [(synthetic.pipe_tree, d, 3 * 2 ** (d + 1)) for d in (5, 8, 11, 14)],
        "pipe_grid": [(lambda k: synthetic.pipe_grid(k, k), k, 6 * k * k) for k in (6, 18, 58, 129)],
        "thermal_chain": [(synthetic.thermal_chain, n, n) for n in (100, 1000, 10000, 100000)],
    }
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for family, cases in families.items():
            results[family] = []
            for gen, size, approx_unknowns in cases:
                if approx_unknowns > args.max:
                    continue
                row = measure(gen(size), Path(tmp), transient=approx_unknowns <= args.transient_max)
                row["size"] = size
                results[family].append(row)
                print(json.dumps({"family": family, **row}), file=sys.stderr, flush=True)  # survives a crash
    exponents = {}
    for family, rows in results.items():
        n = np.array([r["unknowns"] for r in rows], dtype=float)
        t = np.array([r["newton_iteration_s"] for r in rows])
        sel = n >= 1e3
        if sel.sum() >= 2:  # growth of one Newton iteration's cost from 1e3 unknowns up
            exponents[family] = float(np.polyfit(np.log(n[sel]), np.log(t[sel]), 1)[0])
    print(json.dumps({"benchmark": "scaling", "date": time.strftime("%Y-%m-%d"), "results": results,
                      "newton_iteration_exponent": exponents}, indent=2))


if __name__ == "__main__":
    main()
