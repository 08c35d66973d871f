"""Benchmark: what recording costs. A thermal chain with ~1e4 variables recorded at 1000
output times, run with and without a .rrd; prints JSON with the transient wall time of
each, the recording time, and the fraction recording adds.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_recording.py [--n 5000]
(n capacities give 2n recorded variables: the temperatures and the conductor heat flows.)
The first run of the process pays the imports and first-call costs (and the start of the recorder
process, hitecc.record.remote); each figure is the best of `--repeat` runs (the default 5: on a
shared machine the difference of two best-ofs needs several), so neither is counted.
HITECC_RECORDER=thread measures the in-process recorder instead.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=5000)
    parser.add_argument("--repeat", type=int, default=5)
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
                rrd = Path(tmp) / "run.rrd" if mode == "with_rrd" else None
                t0, c0, r0 = time.perf_counter(), time.process_time(), recorder_cpu_s()
                result = sim.run(rrd=rrd)
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0 + recorder_cpu_s() - r0
                row = {"wall_s": wall, "cpu_s": cpu, "transient_s": result.timing.transient_s,
                       "record_s": result.timing.record_s, "outputs": len(result.times),
                       "variables": len(result.names)}
                if rrd is not None:
                    row["rrd_mb"] = rrd.stat().st_size / 1e6
                    row["entities"] = entity_count(rrd)
                runs[mode].append(row)
    best = {mode: min(rows, key=lambda r: r["wall_s"]) for mode, rows in runs.items()}
    added = best["with_rrd"]["wall_s"] - best["without_rrd"]["wall_s"]
    cpu = {mode: min(r["cpu_s"] for r in rows) for mode, rows in runs.items()}
    print(json.dumps({"benchmark": "recording", "date": time.strftime("%Y-%m-%d"), "capacities": args.n,
                      "best": best, "recording_adds_fraction": added / best["without_rrd"]["wall_s"],
                      # all threads' CPU (the recorder's sender and Rerun's writer included): on a busy
                      # machine the wall-time fraction mostly measures the other jobs
                      "recording_adds_cpu_fraction": cpu["with_rrd"] / cpu["without_rrd"] - 1.0}, indent=2))


def recorder_cpu_s() -> float:
    """CPU seconds the recorder process (hitecc.record.remote) has used so far (0 without one; Linux)."""
    from hitecc.record import remote

    server = remote._server
    if server is None or not server.alive():
        return 0.0
    try:
        fields = Path(f"/proc/{server.process.pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def entity_count(path: Path) -> int:
    """Entities with recorded scalar series in the file."""
    from rerun.chunk import RrdReader

    return len({c.entity_path for c in RrdReader(str(path)).stream()
                if not c.is_static and "Scalars:scalars" in c.to_record_batch().schema.names})


if __name__ == "__main__":
    main()
