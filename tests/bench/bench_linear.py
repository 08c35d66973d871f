"""Benchmark: sparse LU backends on hitecc's own BDF iteration matrices M = Jy + Jyd / c.

Run:  OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python tests/bench/bench_linear.py \
          [--max 100000] [--families pipe_chain,pipe_grid] [--cache /tmp/hitecc-linear-cache] [--out linear.json]
      python tests/bench/bench_linear.py --merge run1.json run2.json --tables   # best of runs, Markdown

For each synthetic family (tests/bench/synthetic.py) and size, the network is built from
YAML, trimmed, and (Jy, Jyd) taken at the trimmed point; M = Jy + Jyd / c with c = 1e-3 on
the fixed union pattern that hitecc.solve.linear.IterationMatrix builds (explicit zeros
kept, as a solver that reuses its analysis needs). The refactorisation matrix has the same
pattern and new values: c = 2e-3 and every entry scaled by a seeded factor 1 +- 1 %.

Per method: factor_s (everything from a scipy CSC matrix to a usable factorisation,
including format conversion and ordering), refactor_s (same pattern, new values, reusing
whatever the method can keep), solve_s (one right-hand side), and for the solutions of
M x = b and M2 x2 = b (b seeded normal) the relative residual |M x - b| / |b| and the
componentwise backward error max_i |r_i| / (|M| |x| + |b|)_i, and the forward error
|x - x_true| / |x_true| of M x = M x_true (x_true seeded normal). Times are the best of
repeated runs. A method whose single run took longer than --slow-limit seconds is timed
once and skipped at the larger sizes of that family, and so is one that failed (e.g. ran
out of the --memory-gb address space: SuperLU's MMD orderings can fill in catastrophically).
Prints JSON (and writes --out).

Building the largest networks takes minutes (the loader and the trim, not the LU):
--cache DIR stores each (Jy, Jyd) as .npz and reuses it (delete it after model changes).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).resolve().parent))
import synthetic  # noqa: E402

try:
    import kvxopt
    import kvxopt.klu
    import kvxopt.umfpack
except ImportError:
    kvxopt = None

C1, C2 = 1e-3, 2e-3
DENSE_MAX = 2000

# family -> [(size argument, size class)]; the class is the intended order of magnitude of unknowns.
FAMILIES = {
    "pipe_chain": [(20, "3e1"), (33, "1e2"), (333, "1e3"), (3333, "1e4"), (33333, "1e5")],
    # depth 14 (~1e5 unknowns) is left out: building it takes hours (loader and trim, not the LU).
    "pipe_tree": [(3, "3e1"), (5, "1e2"), (8, "1e3"), (11, "1e4")],
    "pipe_grid": [(3, "3e1"), (6, "1e2"), (18, "1e3"), (58, "1e4"), (158, "1e5")],
    "thermal_chain": [(30, "3e1"), (100, "1e2"), (1000, "1e3"), (10000, "1e4"), (100000, "1e5")],
}
GENERATORS = {
    "pipe_chain": synthetic.pipe_chain,
    "pipe_tree": synthetic.pipe_tree,
    "pipe_grid": lambda k: synthetic.pipe_grid(k, k),
    "thermal_chain": synthetic.thermal_chain,
}


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def _best(fn, first: float, budget: float = 0.5, min_repeat: int = 3, max_repeat: int = 30) -> float:
    """Best wall time of fn(), counting `first` (a run already made) as one repeat."""
    best, total, runs = first, first, 1
    while runs < max_repeat and (runs < min_repeat or total < budget):
        t, _ = _timed(fn)
        best, total, runs = min(best, t), total + t, runs + 1
    return best


# -- methods: factor(A) -> handle, refactor(handle, A2) -> handle, solve(handle, b) -> x ---------------


class Method:
    name = ""
    max_n = None

    def available(self) -> bool:
        return True

    def applies(self, n: int) -> bool:
        return self.max_n is None or n <= self.max_n

    def factor(self, A):
        raise NotImplementedError

    def refactor(self, handle, A):
        return self.factor(A)

    def solve(self, handle, b):
        return handle.solve(b)


class SuperLU(Method):
    def __init__(self, name, permc_spec, **options):
        self.name, self.permc_spec, self.options = name, permc_spec, options

    def factor(self, A):
        return spla.splu(A, permc_spec=self.permc_spec, **self.options)


class Dense(Method):
    name = "dense_lapack"
    max_n = DENSE_MAX

    def factor(self, A):
        return scipy.linalg.lu_factor(A.toarray(), check_finite=False)

    def solve(self, handle, b):
        return scipy.linalg.lu_solve(handle, b, check_finite=False)


def _to_kvxopt(A):
    cols = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
    return kvxopt.spmatrix(A.data, A.indices, cols, A.shape)


class KLU(Method):
    """kvxopt.klu: symbolic once per pattern, numeric per matrix (kvxopt has no klu_refactor)."""

    name = "klu_kvxopt"

    def available(self):
        return kvxopt is not None

    def factor(self, A):
        K = _to_kvxopt(A)
        Fs = kvxopt.klu.symbolic(K)
        return K, Fs, kvxopt.klu.numeric(K, Fs)

    def refactor(self, handle, A):
        K, Fs, _ = handle
        K.V = kvxopt.matrix(A.data)  # same pattern: new values in place
        return K, Fs, kvxopt.klu.numeric(K, Fs)

    def solve(self, handle, b):
        K, Fs, Fn = handle
        B = kvxopt.matrix(b)
        kvxopt.klu.solve(K, Fs, Fn, B)
        return np.array(B).ravel()


class UMFPACK(Method):
    """kvxopt.umfpack (the same wheel; scikit-umfpack has none): symbolic once, numeric per matrix."""

    name = "umfpack_kvxopt"

    def available(self):
        return kvxopt is not None

    def factor(self, A):
        K = _to_kvxopt(A)
        Fs = kvxopt.umfpack.symbolic(K)
        return K, Fs, kvxopt.umfpack.numeric(K, Fs)

    def refactor(self, handle, A):
        K, Fs, _ = handle
        K.V = kvxopt.matrix(A.data)
        return K, Fs, kvxopt.umfpack.numeric(K, Fs)

    def solve(self, handle, b):
        K, _, Fn = handle
        B = kvxopt.matrix(b)
        kvxopt.umfpack.solve(K, Fn, B)
        return np.array(B).ravel()


class Hitecc(Method):
    """hitecc.solve.linear.LinearSolver: what the engine runs (backend None = its choice by size)."""

    def __init__(self, backend):
        self.backend = backend
        self.name = f"hitecc_{backend or 'auto'}"
        self.max_n = DENSE_MAX if backend == "dense" else None

    def available(self):
        from hitecc.solve.linear import available_backends

        return self.backend is None or self.backend in available_backends()

    def factor(self, A):
        from hitecc.solve.linear import LinearSolver

        solver = LinearSolver(backend=self.backend)
        solver.refactor(A)
        return solver

    def refactor(self, handle, A):
        handle.refactor(A)
        return handle


def methods() -> list[Method]:
    ms = [
        SuperLU("superlu_colamd", "COLAMD"),
        SuperLU("superlu_mmd_at_plus_a", "MMD_AT_PLUS_A"),
        # MMD_AT_PLUS_A as SuperLU means it: symmetric mode, diagonal pivots preferred.
        SuperLU("superlu_mmd_at_plus_a_symmetric", "MMD_AT_PLUS_A", diag_pivot_thresh=0.01,
                options={"SymmetricMode": True}),
        Dense(), KLU(), UMFPACK(), Hitecc("superlu"), Hitecc(None),
    ]
    return [m for m in ms if m.available()]


# -- measurement ------------------------------------------------------------------------------------


def _quality(A, x, b) -> tuple[float, float]:
    r = A @ x - b
    rel = float(np.linalg.norm(r) / np.linalg.norm(b))
    denom = abs(A) @ np.abs(x) + np.abs(b)
    with np.errstate(divide="ignore", invalid="ignore"):
        cw = float(np.max(np.where(denom > 0, np.abs(r) / denom, 0.0)))
    return rel, cw


def measure_method(m: Method, A, A2, b, x_true, slow_limit: float) -> dict:
    t_factor, h = _timed(lambda: m.factor(A))
    out = {"factor_s": t_factor}
    x = m.solve(h, b)
    out["residual"], out["backward_error"] = _quality(A, x, b)
    out["forward_error"] = float(np.linalg.norm(m.solve(h, A @ x_true) - x_true) / np.linalg.norm(x_true))
    if t_factor > slow_limit:  # too slow to repeat (or to try larger)
        out["slow"] = True
        return out
    out["factor_s"] = _best(lambda: m.factor(A), t_factor)
    t_re, h2 = _timed(lambda: m.refactor(h, A2))
    state = {"h": h2}

    def re():
        state["h"] = m.refactor(state["h"], A2)

    out["refactor_s"] = _best(re, t_re)
    h2 = state["h"]
    t_solve, x2 = _timed(lambda: m.solve(h2, b))
    out["solve_s"] = _best(lambda: m.solve(h2, b), t_solve, budget=0.2, min_repeat=5)
    out["refactor_residual"], out["refactor_backward_error"] = _quality(A2, x2, b)
    return out


def jacobians(family: str, size: int, workdir: Path, cache: Path | None):
    if cache is not None:
        fy, fyd = cache / f"{family}_{size}_jy.npz", cache / f"{family}_{size}_jyd.npz"
        if fy.exists() and fyd.exists():
            return sp.load_npz(fy), sp.load_npz(fyd), None
    from hitecc.simulate import Simulation

    path = workdir / "net.yaml"
    path.write_text(GENERATORS[family](size))
    t0 = time.perf_counter()
    sim = Simulation.from_file(path)
    y, yd = sim.trim()
    jy, jyd = sim.system.jacobians(0.0, y, yd)
    build_s = time.perf_counter() - t0
    if cache is not None:
        cache.mkdir(parents=True, exist_ok=True)
        sp.save_npz(fy, sp.csc_matrix(jy))
        sp.save_npz(fyd, sp.csc_matrix(jyd))
    return jy, jyd, build_s


def measure_case(jy, jyd, ms, skip: dict, slow_limit: float) -> dict:
    from hitecc.solve.linear import IterationMatrix

    it = IterationMatrix(jy, jyd)
    A = it.at(C1)
    A2 = it.at(C2)
    rng = np.random.default_rng(12345)
    A2.data *= 1.0 + 0.01 * rng.uniform(-1.0, 1.0, A2.nnz)
    b = rng.standard_normal(A.shape[0])
    x_true = rng.standard_normal(A.shape[0])
    n = A.shape[0]
    row = {"unknowns": n, "nonzeros": int(A.nnz), "explicit_zeros": int(np.sum(A.data == 0)),
           "nonzeros_jy_plus_jyd": int((jy + jyd * (1.0 / C1)).nnz), "methods": {}}
    for m in ms:
        if not m.applies(n):
            continue
        if m.name in skip:
            row["methods"][m.name] = {"skipped": skip[m.name]}
            continue
        try:
            res = measure_method(m, A, A2, b, x_true, slow_limit)
        except Exception as exc:  # report, do not abort the benchmark
            res = {"error": f"{type(exc).__name__}: {exc}"}
        if res.get("slow"):
            skip[m.name] = f"one factorisation took {res['factor_s']:.1f} s at {n} unknowns"
        elif "error" in res:
            skip[m.name] = f"failed at {n} unknowns: {res['error']}"
        row["methods"][m.name] = res
        print(f"  {m.name}: " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                                          for k, v in res.items()), file=sys.stderr)
    return row


def fastest(results: dict, key: str) -> dict:
    """Per family and size class: the fastest method (smallest `key`) among those with a forward error below 1e-6.

    (The forward error, not the residual: on the badly scaled pipe matrices a correct solution can leave a
    relative residual near 1e-6.)
    """
    out = {}
    for family, rows in results.items():
        for row in rows:
            cands = {name: r[key] for name, r in row["methods"].items()
                     if key in r and r.get("forward_error", r.get("residual", 1.0)) < 1e-6
                     and not name.startswith("hitecc_")}
            if cands:
                best = min(cands, key=cands.get)
                out.setdefault(row["size_class"], {})[family] = {"method": best, key: cands[best]}
    return out


def machine() -> dict:
    model = ""
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    return {"cpu": model or platform.processor(), "cores": os.cpu_count(),
            "threads": {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")},
            "python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
            "kvxopt": getattr(kvxopt, "__version__", None) if kvxopt else None}


def merge(reports: list[dict]) -> dict:
    """Best (smallest) time per method and size over several runs of this benchmark."""
    out = json.loads(json.dumps(reports[0]))
    for other in reports[1:]:
        for family, rows in other["results"].items():
            mine = {r["size"]: r for r in out["results"].get(family, [])}
            for row in rows:
                if row["size"] not in mine:
                    out["results"].setdefault(family, []).append(row)
                    continue
                for name, res in row["methods"].items():
                    base = mine[row["size"]]["methods"].setdefault(name, res)
                    for key, value in res.items():
                        if key.endswith("_s") and isinstance(value, float):
                            base[key] = min(base.get(key, value), value)
    out["runs"] = len(reports)
    out["dates"] = sorted({r["date"] for r in reports})
    out["fastest_refactor"] = fastest(out["results"], "refactor_s")
    out["fastest_factor"] = fastest(out["results"], "factor_s")
    return out


def _fmt_time(value) -> str:
    if value is None:
        return "-"
    return f"{value * 1e3:.3g}"


def tables(report: dict) -> str:
    """Markdown: one table per quantity, a row per family and size, a column per method."""
    names = []
    for rows in report["results"].values():
        for row in rows:
            names += [n for n in row["methods"] if n not in names]
    lines = []
    for key, title in (("refactor_s", "refactorisation, same pattern (ms)"), ("factor_s", "first factorisation (ms)"),
                       ("solve_s", "solve (ms)"), ("refactor_residual", "relative residual after refactorisation"),
                       ("forward_error", "forward error")):
        lines += [f"#### {title}", "", "| family | n | " + " | ".join(names) + " |",
                  "|---|---:|" + "---:|" * len(names)]
        for family, rows in report["results"].items():
            for row in rows:
                cells = []
                for name in names:
                    res = row["methods"].get(name)
                    if res is None:
                        cells.append("")
                    elif "skipped" in res or "error" in res:
                        cells.append("skip")
                    elif key.endswith("_s"):
                        v = res.get(key)
                        slow = v is None and res.get("slow")
                        cells.append(f"({_fmt_time(res['factor_s'])})" if slow else _fmt_time(v))
                    else:
                        v = res.get(key, res.get("residual") if key == "refactor_residual" else None)
                        cells.append("-" if v is None else f"{v:.0e}")
                lines.append(f"| {family} | {row['unknowns']} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--max", type=int, default=100_000, help="skip size classes above this many unknowns")
    parser.add_argument("--families", default=",".join(FAMILIES), help="comma-separated subset")
    parser.add_argument("--methods", default="", help="comma-separated subset of method names")
    parser.add_argument("--cache", type=Path, default=None, help="directory for (Jy, Jyd) .npz files")
    parser.add_argument("--slow-limit", type=float, default=10.0, help="seconds; see the module docstring")
    parser.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    parser.add_argument("--memory-gb", type=float, default=8.0,
                        help="address-space limit: a method needing more fails here (instead of the OOM killer)")
    parser.add_argument("--merge", nargs="+", type=Path, help="merge earlier JSON outputs (best time of each)")
    parser.add_argument("--tables", action="store_true", help="print Markdown tables instead of JSON")
    args = parser.parse_args()
    if args.merge:
        report = merge([json.loads(f.read_text()) for f in args.merge])
        text = tables(report) if args.tables else json.dumps(report, indent=1)
        if args.out:
            args.out.write_text(json.dumps(report, indent=1))
        print(text)
        return
    limit = int(args.memory_gb * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    import hitecc.units

    hitecc.units.registry()
    ms = methods()
    if args.methods:
        wanted = set(args.methods.split(","))
        ms = [m for m in ms if m.name in wanted]
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for family in args.families.split(","):
            skip: dict = {}
            results[family] = []
            for size, cls in FAMILIES[family]:
                if float(cls) > args.max:
                    continue
                jy, jyd, build_s = jacobians(family, size, Path(tmp), args.cache)
                print(f"{family} {size}: {jy.shape[0]} unknowns", file=sys.stderr)
                row = measure_case(jy, jyd, ms, skip, args.slow_limit)
                row.update(size=size, size_class=cls, build_s=build_s)
                results[family].append(row)
    report = {"benchmark": "linear", "date": time.strftime("%Y-%m-%d"), "machine": machine(),
              "c": [C1, C2], "results": results,
              "fastest_refactor": fastest(results, "refactor_s"), "fastest_factor": fastest(results, "factor_s")}
    text = tables(report) if args.tables else json.dumps(report, indent=1)
    if args.out:
        args.out.write_text(json.dumps(report, indent=1))
    print(text)


if __name__ == "__main__":
    main()
