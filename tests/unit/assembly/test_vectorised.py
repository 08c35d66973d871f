"""A generated chain of 1000 pipes: one kernel call per class per residual, a trim that
conserves mass and matches the friction law, few colours, and the Jacobian's exact cost."""

from __future__ import annotations

import time
from collections import Counter

import numpy as np
import pytest
from fluids.friction import Churchill_1977

from hitecc.assembly.initial import initial_state
from hitecc.assembly.layout import Layout
from hitecc.assembly.system import System
from hitecc.loader.network import load_network
from hitecc.solve.steady import trim

N_PIPES = 1000
P_IN, P_OUT, T_IN = 5e5, 2e5, 300.0
LENGTH, DIAMETER, ROUGHNESS = 1.0, 0.05, 5e-5


def chain_yaml(n: int) -> str:
    lines = ["format-version: 1", f"name: chain{n}", "nodes:",
             f"  inlet: {{domain: liquid, boundary: {{p: {P_IN}, T: {T_IN}}}}}",
             f"  outlet: {{domain: liquid, boundary: {{p: {P_OUT}, T: {T_IN}}}}}"]
    lines += [f"  j{k}: {{domain: liquid}}" for k in range(1, n)]
    lines.append("elements:")
    for k in range(n):
        a = "inlet" if k == 0 else f"j{k}"
        b = "outlet" if k == n - 1 else f"j{k + 1}"
        lines.append(f"  p{k}: {{type: pipe, ports: {{a: {a}, b: {b}}}, length: {LENGTH}, diameter: {DIAMETER}, "
                     f"roughness: {ROUGHNESS}, m_nominal: 5.0}}")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def chain_network(tmp_path_factory):
    path = tmp_path_factory.mktemp("chain") / "chain.yaml"
    path.write_text(chain_yaml(N_PIPES))
    return load_network(path)


def build(network) -> System:
    layout = Layout(network)
    system = System(layout)
    system.initial_y = initial_state(layout)
    return system


def index(system: System, paths: list[str]) -> np.ndarray:
    return np.array([system.layout.variables[p].index for p in paths])


def test_chain_size(chain_network):
    system = build(chain_network)
    assert system.n == N_PIPES + 2 * (N_PIPES - 1) + 2 * 2
    assert {g.cls.type_name: g.n for g in system.layout.groups} == {
        "liquid-boundary": 2, "liquid-junction": N_PIPES - 1, "pipe": N_PIPES}


def test_one_kernel_call_per_class_per_residual(chain_network, monkeypatch):
    system = build(chain_network)
    calls: Counter = Counter()
    for g in system.layout.groups:
        cls = g.cls
        for method in ("evaluate", "properties") if g.kind == "node" else ("evaluate",):
            original = getattr(cls, method)

            def wrapper(self, v, _original=original, _key=(cls.__name__, method)):
                calls[_key] += 1
                assert v.n == v.group.n  # every instance of the class at once
                return _original(self, v)

            monkeypatch.setattr(cls, method, wrapper)
    y = system.initial_y
    before = system.residual_evaluations
    r = system.residual(0.0, y, np.zeros_like(y))
    assert system.residual_evaluations == before + 1
    assert r.shape == (system.n,)
    assert calls == Counter({("Pipe", "evaluate"): 1, ("LiquidJunction", "evaluate"): 1,
                             ("LiquidJunction", "properties"): 1, ("LiquidBoundary", "evaluate"): 1,
                             ("LiquidBoundary", "properties"): 1})


def test_trim_conserves_mass_and_matches_friction(chain_network):
    system = build(chain_network)
    start = time.perf_counter()
    y, yd = trim(system, 0.0, system.initial_y)
    elapsed = time.perf_counter() - start
    assert elapsed < 5.0
    r = system.residual(0.0, y, yd)
    assert np.max(np.abs(r / system.residual_scale)) < 1e-8
    m = y[index(system, [f"elements.p{k}.m_dot" for k in range(N_PIPES)])]
    assert m[0] > 0
    np.testing.assert_allclose(m, m[0], rtol=1e-10)  # mass conservation along the chain
    ctx = system.evaluate(0.0, y, yd)
    dp = np.array([ctx.outputs[g.gid]["dp"] for g in system.layout.groups if g.cls.type_name == "pipe"][0])
    assert dp.sum() == pytest.approx(P_IN - P_OUT, rel=1e-9)
    np.testing.assert_allclose(dp, (P_IN - P_OUT) / N_PIPES, rtol=1e-3)  # identical pipes, nearly rigid liquid
    # junction pressures fall (nearly) linearly; enthalpy is carried unchanged (adiabatic pipes)
    p_j = y[index(system, [f"nodes.j{k}.p" for k in range(1, N_PIPES)])]
    np.testing.assert_allclose(p_j, P_IN - (P_IN - P_OUT) * np.arange(1, N_PIPES) / N_PIPES, rtol=1e-4)
    assert np.all(np.diff(p_j) < 0)
    h = y[index(system, [f"nodes.j{k}.h" for k in range(1, N_PIPES)])]
    h_in = y[index(system, ["nodes.inlet.h"])][0]
    np.testing.assert_allclose(h, h_in, rtol=1e-9, atol=1e-6)
    # each pipe's flow matches Darcy-Weisbach with the Churchill friction factor from `fluids`,
    # at the mean density of its two end nodes
    values = system.values(ctx)
    names = ["inlet"] + [f"j{k}" for k in range(1, N_PIPES)] + ["outlet"]
    rho_node = np.array([values[f"nodes.{n}.rho"] for n in names])
    rho = 0.5 * (rho_node[:-1] + rho_node[1:])
    area = np.pi * DIAMETER**2 / 4
    mu = 853.8e-6
    re = m[0] * DIAMETER / (area * mu)
    f = Churchill_1977(re, ROUGHNESS / DIAMETER)
    np.testing.assert_allclose(f * LENGTH / DIAMETER * m**2 / (2 * rho * area**2), dp, rtol=1e-6)


def test_colours_stay_few_as_the_chain_grows(chain_network, tmp_path):
    big = build(chain_network)
    path = tmp_path / "small.yaml"
    path.write_text(chain_yaml(20))
    small = build(load_network(path))
    assert big.fd_full.n_colours <= 10
    assert big.fd_full.n_colours == small.fd_full.n_colours
    assert big.fd_diff.n_colours == 0  # no differential unknowns in the chain


def test_one_jacobian_costs_colours_plus_one_residuals(chain_network):
    system = build(chain_network)
    y = system.initial_y + 0.01 * system.scale
    yd = np.zeros_like(y)
    before = system.residual_evaluations
    jy, jyd = system.jacobians(0.0, y, yd)
    assert system.residual_evaluations - before == system.fd_full.n_colours + system.fd_diff.n_colours + 1
    assert jy.shape == (system.n, system.n)
    assert jy.nnz == system.pattern.nnz
    assert jyd.nnz == 0
