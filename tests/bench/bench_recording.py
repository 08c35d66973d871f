"""Benchmark: what recording costs. A thermal chain with ~1e4 variables recorded at 1000
output times, run with and without a .rrd; prints JSON with the transient wall time of
each, the recording time, and the fraction recording adds.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_recording.py [--n 5000]
(n capacities give 2n recorded variables: the temperatures and the conductor heat flows.)
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=5000)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    from hitecc.simulate import Simulation

    text = synthetic.thermal_chain(args.n)  # t_end 100 s, output every 0.1 s: 1000 output times
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chain.yaml"
        path.write_text(text)
        runs = {"with_rrd": [], "without_rrd": []}
        for _ in range(args.repeat):
            for mode in runs:
                sim = Simulation.from_file(path)
                t0 = time.perf_counter()
                result = sim.run(rrd=Path(tmp) / "run.rrd" if mode == "with_rrd" else None)
                wall = time.perf_counter() - t0
                runs[mode].append({"wall_s": wall, "transient_s": result.timing.transient_s,
                                   "record_s": result.timing.record_s, "outputs": len(result.times),
                                   "variables": len(result.names)})
    best = {mode: min(rows, key=lambda r: r["wall_s"]) for mode, rows in runs.items()}
    added = best["with_rrd"]["wall_s"] - best["without_rrd"]["wall_s"]
    print(json.dumps({"benchmark": "recording", "date": time.strftime("%Y-%m-%d"), "capacities": args.n,
                      "best": best, "recording_adds_fraction": added / best["without_rrd"]["wall_s"]}, indent=2))


if __name__ == "__main__":
    main()
