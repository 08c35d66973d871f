"""Benchmark: every network in networks/, real-time factor from the run's JSON summary.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_networks.py [--repeat 3]
Prints one JSON document: per network, sim_time_s, timing (best of the repeats by
total_s), the real-time factor sim_time_s / timing.total_s, and solver statistics.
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


def run_one(path: Path, workdir: Path) -> dict:
    from hitecc.cli.main import main

    out = workdir / f"{path.stem}.json"
    code = main(["solve", str(path), "--quiet", "--json", str(out), "--rrd", str(workdir / f"{path.stem}.rrd")])
    summary = json.loads(out.read_text())
    summary["exit_code"] = code
    return summary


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
