"""Synthetic networks for the benchmarks: pipe chains, pipe trees, 2-D pipe grids, thermal chains.

Each generator returns YAML text; sizes are given in elements, and the
resulting unknown count is reported by the benchmark.
"""

from __future__ import annotations


def _header(name: str, t_end: float = 1.0) -> list[str]:
    return ["format-version: 1", f"name: {name}", f"solver: {{t_end: {t_end} s, rtol: 1e-4, output_interval: 0.1 s}}"]


def pipe_chain(n: int) -> str:
    """Boundary -> n pipes through n-1 junctions -> boundary, with a valve ramp at the end."""
    lines = _header(f"pipe_chain_{n}") + ["nodes:",
             "  src: {domain: liquid, fluid: water, boundary: {p: 5 bar, T: 300 K}}",
             "  dst: {domain: liquid, fluid: water, boundary: {p: 1 bar, T: 300 K}}"]
    lines += [f"  j{i}: {{domain: liquid, fluid: water}}" for i in range(1, n + 1)]
    lines += ["elements:"]
    for i in range(n):
        a = "src" if i == 0 else f"j{i}"
        b = f"j{i + 1}"
        lines.append(f"  p{i}: {{type: pipe, ports: {{a: {a}, b: {b}}}, length: 1 m, diameter: 5 cm}}")
    lines.append(f"  v: {{type: control-valve, ports: {{in: j{n}, out: dst}}, kv_max: 50, position: inputs.cmd}}")
    lines += ["inputs:", "  cmd: {ramp: {from: 1.0, to: 0.5, start: 0.1 s, duration: 0.5 s}}"]
    return "\n".join(lines) + "\n"


def pipe_tree(depth: int) -> str:
    """A binary tree of pipes from one supply to 2^depth outlets at a drain pressure."""
    lines = _header(f"pipe_tree_{depth}") + ["nodes:",
             "  src: {domain: liquid, fluid: water, boundary: {p: 5 bar, T: 300 K}}",
             "  dst: {domain: liquid, fluid: water, boundary: {p: 1 bar, T: 300 K}}"]
    nodes, elements = [], []
    frontier = ["src"]
    k = 0
    for level in range(depth):
        nxt = []
        for parent in frontier:
            for side in (0, 1):
                node = f"t{level}_{len(nxt)}"
                nodes.append(f"  {node}: {{domain: liquid, fluid: water}}")
                elements.append(f"  e{k}: {{type: pipe, ports: {{a: {parent}, b: {node}}}, length: 2 m, "
                                f"diameter: {0.1 / (1.4 ** level):.4f} m}}")
                k += 1
                nxt.append(node)
                del side
        frontier = nxt
    for leaf in frontier:
        elements.append(f"  e{k}: {{type: orifice, ports: {{a: {leaf}, b: dst}}, area: 1 cm^2}}")
        k += 1
    return "\n".join(lines + nodes + ["elements:"] + elements) + "\n"


def pipe_grid(nx: int, ny: int) -> str:
    """An nx x ny grid of junctions joined by pipes; supply at one corner, drain at the opposite."""
    lines = _header(f"pipe_grid_{nx}x{ny}") + ["nodes:",
             "  src: {domain: liquid, fluid: water, boundary: {p: 5 bar, T: 300 K}}",
             "  dst: {domain: liquid, fluid: water, boundary: {p: 1 bar, T: 300 K}}"]
    lines += [f"  g{i}_{j}: {{domain: liquid, fluid: water}}" for i in range(nx) for j in range(ny)]
    lines.append("elements:")
    k = 0

    def pipe(a, b):
        nonlocal k
        lines.append(f"  e{k}: {{type: pipe, ports: {{a: {a}, b: {b}}}, length: 1 m, diameter: 5 cm}}")
        k += 1

    pipe("src", "g0_0")
    for i in range(nx):
        for j in range(ny):
            if i + 1 < nx:
                pipe(f"g{i}_{j}", f"g{i + 1}_{j}")
            if j + 1 < ny:
                pipe(f"g{i}_{j}", f"g{i}_{j + 1}")
    pipe(f"g{nx - 1}_{ny - 1}", "dst")
    return "\n".join(lines) + "\n"


def thermal_chain(n: int) -> str:
    """n heat capacities joined by conductors, heated at one end, cooled at the other."""
    lines = _header(f"thermal_chain_{n}", t_end=100.0) + ["nodes:",
             "  amb: {domain: thermal, boundary: {T: 300 K}}"]
    lines += [f"  c{i}: {{domain: thermal, storage: {{capacity: 100 J/K}}, init: {{T: 300 K}}}}" for i in range(n)]
    lines += ["elements:", "  q: {type: heat-source, ports: {a: c0}, heat: inputs.q}"]
    lines += [f"  g{i}: {{type: conductor, ports: {{a: c{i}, b: c{i + 1}}}, conductance: 50 W/K}}"
              for i in range(n - 1)]
    lines.append(f"  gout: {{type: conductor, ports: {{a: c{n - 1}, b: amb}}, conductance: 50 W/K}}")
    lines += ["inputs:", "  q: {step: {from: 0 W, to: 1 kW, at: 1 s}}"]
    return "\n".join(lines) + "\n"
