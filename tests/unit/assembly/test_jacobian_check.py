"""Coloured forward-difference Jacobians against column-by-column central differences.

Every registered node, element and control type has an entry in CASES (a small
network that uses it) or is used by a network file in jacobian_cases/. Each network
is evaluated at a non-trivial state (the trimmed or initial state, perturbed; nonzero flows; nonzero derivatives of the
differential unknowns) and `System.jacobians` (dF/dy and dF/dyd) is compared
with central differences of `System.residual`, entry by entry, on the scale
|J_fd - J_cd| <= 1e-5 (|J_cd| + rs_i / zs_j). The declared sparsity pattern must
contain every nonzero the central differences find (the pattern is conservative),
and no residual may depend on the derivative of an algebraic unknown.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from hitecc.assembly.system import System
from hitecc.model import registry
from hitecc.model.component import Component
from hitecc.model.declarations import Output, Param, Port
from hitecc.testing.jacobian import build_system, check_network, jacobian_deviation, perturbed_state, set_modes

CASE_DIR = Path(__file__).parent / "jacobian_cases"


def net(nodes: str, elements: str = "", controls: str = "", inputs: str = "") -> str:
    """A network YAML text from indented section bodies."""
    text = "format-version: 1\nname: jac\nnodes:\n" + textwrap.indent(textwrap.dedent(nodes).strip(), "  ")
    for name, body in (("elements", elements), ("controls", controls), ("inputs", inputs)):
        if body.strip():
            text += f"\n{name}:\n" + textwrap.indent(textwrap.dedent(body).strip(), "  ")
    return text + "\n"


LIQ_ENDS = """
supply: {domain: liquid, boundary: {p: 4 bar, T: 300 K}}
drain: {domain: liquid, boundary: {p: 1 bar, T: 320 K}}
"""
GAS_ENDS = """
vessel: {domain: gas, storage: {volume: 0.1 m3}, init: {p: 10 bar, T: 320 K}, trim: freeze}
ambient: {domain: gas, boundary: {p: 1 bar, T: 290 K}}
"""
THERMAL_PLANT = """
mass: {domain: thermal, storage: {capacity: 1 kJ/K}, init: {T: 310 K}}
ambient: {domain: thermal, boundary: {T: 300 K}}
"""
THERMAL_LOSS = """
loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
heater: {type: heat-source, ports: {a: mass}, heat: 200 W}
"""
ROT_NODES = """
motor: {domain: rotational, boundary: {omega: 300 rad/s}}
shaft: {domain: rotational, init: {omega: 200 rad/s}}
rotor: {domain: rotational, storage: {inertia: 0.5 kg*m^2}, init: {omega: 120 rad/s}}
"""
ROT_ELEMENTS = """
c1: {type: test-shaft-coupling, ports: {a: motor, b: shaft}, c: 0.2 N*m*s/rad, c2: 1e-3}
c2: {type: test-shaft-coupling, ports: {a: shaft, b: rotor}, c: 0.1 N*m*s/rad, c2: 2e-3}
"""
ROT_NET = net(ROT_NODES, ROT_ELEMENTS)

LIQUID_PIPES = net(LIQ_ENDS + "j: {domain: liquid, init: {p: 2.5 bar, T: 305 K}}", """
p1: {type: pipe, ports: {a: supply, b: j}, length: 10 m, diameter: 3 cm, roughness: 0.05 mm, k_minor: 1.5,
     dz: 2 m, m_nominal: 2 kg/s}
p2: {type: pipe, ports: {a: drain, b: j}, length: 4 m, diameter: 2 cm, m_nominal: 1 kg/s}
""")
LIQUID_VOLUME = net(LIQ_ENDS + "tank: {domain: liquid, storage: {volume: 0.5 m3}, init: {p: 2 bar, T: 310 K}}", """
in: {type: orifice, ports: {a: supply, b: tank}, area: 1 cm^2, m_nominal: 2 kg/s}
out: {type: orifice, ports: {a: tank, b: drain}, area: 2 cm^2, cd: 0.7, m_nominal: 2 kg/s}
""")
LIQUID_PUMP = net("""
tank: {domain: liquid, storage: {volume: 2 m3}, init: {p: 2 bar, T: 300 K}, trim: freeze}
n1: {domain: liquid, init: {p: 4 bar, T: 301 K}}
""", """
pump: {type: centrifugal-pump, ports: {in: tank, out: n1}, shutoff_head: 40 m, rated_head: 30 m,
       rated_flow: 0.01 m^3/s, reference_speed: 3000 rpm, efficiency: 0.7, speed: 2800 rpm, m_nominal: 10 kg/s}
back: {type: pipe, ports: {a: n1, b: tank}, length: 20 m, diameter: 5 cm, k_minor: 2, m_nominal: 10 kg/s}
""")
LIQUID_VALVES = net(LIQ_ENDS + "j: {domain: liquid, init: {p: 2.5 bar, T: 310 K}}", """
v1: {type: control-valve, ports: {in: supply, out: j}, kv_max: 20, position: 0.7, m_nominal: 2 kg/s}
v2: {type: control-valve, ports: {in: j, out: drain}, kv_max: 30, characteristic: equal-percentage,
     position: inputs.cmd, m_nominal: 2 kg/s}
""", inputs="cmd: {ramp: {from: 0.2, to: 0.8, start: 0 s, duration: 2 s}}")
GAS_CHAIN = net(GAS_ENDS + "mid: {domain: gas, init: {p: 6.5 bar, T: 310 K}}", """
t1: {type: gas-orifice, ports: {a: vessel, b: mid}, area: 2 cm^2, cd: 0.9, m_nominal: 0.2 kg/s}
t2: {type: gas-orifice, ports: {a: mid, b: ambient}, area: 1 cm^2, m_nominal: 0.2 kg/s}
""")
GAS_SUBSONIC = net("""
vessel: {domain: gas, storage: {volume: 0.1 m3}, init: {p: 2 bar, T: 320 K}, trim: freeze}
ambient: {domain: gas, boundary: {p: 1.6 bar, T: 290 K}}
back: {domain: gas, boundary: {p: 2.5 bar, T: 350 K}}
""", """
out: {type: gas-orifice, ports: {a: vessel, b: ambient}, area: 1 cm^2, m_nominal: 0.1 kg/s}
rev: {type: gas-orifice, ports: {a: vessel, b: back}, area: 0.5 cm^2, m_nominal: 0.1 kg/s}
""")
THERMAL = net(THERMAL_PLANT + "j: {domain: thermal, init: {T: 305 K}}", THERMAL_LOSS + """
link: {type: ideal-thermal-link, ports: {a: mass, b: j}}
g: {type: conductor, ports: {a: j, b: ambient}, conductance: 5 W/K}
""")
SLIDER = net(LIQ_ENDS, """
actuator: {type: slider, mass: 2 kg, damping: 3 N*s/m, x_min: 0 m, x_max: 1 m, force: inputs.push,
           init: {x: 0.4, v: 0.2}}
valve: {type: control-valve, ports: {in: supply, out: drain}, kv_max: 10, position: {from: elements.actuator.x}}
""", inputs="push: {ramp: {from: 0 N, to: 12 N, start: 0 s, duration: 2 s}}")


def controls_net(body: str) -> str:
    return net(THERMAL_PLANT, THERMAL_LOSS, body, inputs="ref: {table: {time: [0, 1, 2], value: [305, 315, 310]}}")


PI = net(THERMAL_PLANT, """
loss: {type: conductor, ports: {a: mass, b: ambient}, conductance: 10 W/K}
heater:
  type: heat-source
  ports: {a: mass}
  heat: 0 W
  control: {type: pi, measure: {from: nodes.mass.T}, setpoint: 320 K, kp: 100, ki: 4, out_min: 0,
            out_max: 1500, init: {I: 150}}
""")

CASES: dict[str, str] = {
    # nodes
    "liquid-boundary": LIQUID_PIPES,
    "liquid-junction": LIQUID_PIPES,
    "liquid-volume": LIQUID_VOLUME,
    "gas-boundary": GAS_CHAIN,
    "gas-junction": GAS_CHAIN,
    "gas-volume": GAS_SUBSONIC,
    "thermal-boundary": THERMAL,
    "thermal-junction": THERMAL,
    "thermal-capacity": THERMAL,
    # no library element has a rotational port: these use the test-only coupling below
    "rotational-boundary": ROT_NET,
    "rotational-junction": ROT_NET,
    "rotational-inertia": ROT_NET,
    # elements
    "pipe": LIQUID_PIPES,
    "centrifugal-pump": LIQUID_PUMP,
    "control-valve": LIQUID_VALVES,
    "orifice": LIQUID_VOLUME,
    "gas-orifice": GAS_CHAIN,
    "conductor": THERMAL,
    "heat-source": THERMAL,
    "ideal-thermal-link": THERMAL,
    "slider": SLIDER,
    # controls
    "pi": PI,
    "lag": controls_net("f: {type: lag, u: {from: nodes.mass.T}, tau: 2 s, gain: 1.5, init: {y: 400}}"),
    "gain": controls_net("k: {type: gain, u: {from: elements.loss.Q_dot}, gain: 3, offset: 1}"),
    "product": controls_net("x: {type: product, u1: {from: nodes.mass.T}, u2: {from: elements.loss.Q_dot}}"),
    "sum": controls_net("""
k: {type: gain, u: {from: nodes.mass.T}, gain: 2}
s: {type: sum, u1: {from: nodes.mass.T}, u2: {from: controls.k.y}, u3: inputs.ref, w1: 2, w2: -0.5}
"""),
    "min-select": controls_net("lo: {type: min-select, a: {from: nodes.mass.T}, b: inputs.ref, width: 2}"),
    "max-select": controls_net("hi: {type: max-select, a: {from: nodes.mass.T}, b: 309, width: 2}"),
    "table-1d": controls_net("""
tp: {type: table-1d, u: {from: nodes.mass.T}, x: [290, 300, 320, 340], values: [0, 1, 5, 6]}
tl: {type: table-1d, u: {from: elements.loss.Q_dot}, x: [0, 1000], values: [2, -3], interpolation: linear}
tq: {type: table-1d, u: {from: nodes.mass.T}, x: [280, 305, 315, 330, 360], values: [1, 2, 4, 3, 0]}
"""),
    "table-2d": controls_net("""
t2: {type: table-2d, u1: {from: nodes.mass.T}, u2: inputs.ref, x1: [300, 320], x2: [300, 305, 320],
     values: [1, 2, 4, 3, 5, 9]}
"""),
    "rate-limiter": controls_net("r: {type: rate-limiter, u: {from: nodes.mass.T}, rate: 20, tau: 0.5 s, "
                                 "init: {y: 305}}"),
}

# Extra states: (case name, YAML, {type name: mode index for all its instances}).
MODE_CASES = [
    ("pi@high", PI, {"pi": 1}),
    ("pi@low", PI, {"pi": 2}),
    ("slider@at_max", SLIDER, {"slider": 1}),
    ("afterburner@lit", (CASE_DIR / "engine_afterburner.yaml").read_text(), {"afterburner-stage": 1}),
]


class ShaftCoupling(Component):
    """Test-only viscous coupling between two shafts: torque_a = c (w_a - w_b) + c2 (w_a^2 - w_b^2) = -torque_b.

    Ports: a, b (rotational). Equation: none (explicit torque law). Output: torque [N*m].
    """

    type_name = "test-shaft-coupling"
    ports = {"a": Port("rotational"), "b": Port("rotational")}
    params = {"c": Param("N*m*s/rad", 0.1), "c2": Param("N*m*s^2/rad^2", 0.0)}
    outputs = {"torque": Output("N*m", 10.0)}

    def evaluate(self, v) -> None:
        wa, wb = v.port("a").omega, v.port("b").omega
        q = v["c"] * (wa - wb) + v["c2"] * (wa * wa - wb * wb)
        v.flow("a", torque=q)
        v.flow("b", torque=-q)
        v.output("torque", q)


@pytest.fixture
def shaft_element(monkeypatch):
    monkeypatch.setitem(registry._TYPES["element"], ShaftCoupling.type_name, ShaftCoupling)


def build(yaml_text: str, tmp_path, name: str = "net") -> System:
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml_text)
    return build_system(path)


def case_files() -> list[Path]:
    """Extra cases as network files: one file may cover several types (library work adds files here)."""
    return sorted(CASE_DIR.glob("*.yaml"))


def types_used(system: System) -> set[str]:
    return {g.cls.type_name for g in system.layout.groups}


def test_cases_cover_every_registered_type():
    covered = set(CASES)
    for path in case_files():
        covered |= types_used(build_system(path))
    for kind in ("node", "element", "control"):
        missing = sorted(set(registry.all_types(kind)) - covered)
        assert not missing, f"registered {kind} types without a Jacobian check: {missing}"


@pytest.mark.parametrize("path", case_files(), ids=lambda p: p.stem)
def test_jacobian_of_case_file(path):
    check_network(path)


@pytest.mark.parametrize("type_name", sorted(CASES))
def test_jacobian_matches_central_differences(type_name, tmp_path, shaft_element):
    system = build(CASES[type_name], tmp_path)
    assert type_name in {g.cls.type_name for g in system.layout.groups}
    y, yd = perturbed_state(system)
    r = system.residual(0.5, y, yd)
    assert np.max(np.abs(r / system.residual_scale)) > 1e-6  # a non-trivial point, not a solution
    deviation = jacobian_deviation(system, 0.5, y, yd)
    assert all(d <= 1.0 for d in deviation.values())


@pytest.mark.parametrize("label, text, modes", MODE_CASES, ids=[c[0] for c in MODE_CASES])
def test_jacobian_in_switched_modes(label, text, modes, tmp_path):
    system = build(text, tmp_path)
    y, yd = perturbed_state(system)
    set_modes(system, modes)
    jacobian_deviation(system, 0.5, y, yd)


def test_jacobian_cost_is_colours_plus_one(tmp_path, shaft_element):
    for name in ("liquid-volume", "gas-volume", "pi", "slider", "rotational-inertia"):
        system = build(CASES[name], tmp_path)
        y, yd = perturbed_state(system)
        before = system.residual_evaluations
        system.jacobians(0.0, y, yd)
        assert system.residual_evaluations - before == 1  # all columns in one replica evaluation
        system.batched_jacobians = False
        before = system.residual_evaluations
        system.jacobians(0.0, y, yd)
        assert system.residual_evaluations - before == system.fd_full.n_colours + system.fd_diff.n_colours + 1


class HiddenCoupling(Component):
    """Test-only faulty element: Q_a = G (T_a - T_ref) plus a coupling to every thermal node that it
    reads behind the layout's back (not through a port or input), so the declared pattern misses it.

    Ports: a (thermal).
    """

    type_name = "test-hidden-coupling"
    ports = {"a": Port("thermal")}
    params = {"conductance": Param("W/K", 1.0)}

    def evaluate(self, v) -> None:
        every_t = v.ctx.y[v.ctx.layout.across_idx["thermal"]["T"]]
        q = v["conductance"] * (v.port("a").T - 300.0) + 0.5 * every_t.sum()
        v.flow("a", Q_dot=q)


def test_the_check_catches_a_coupling_missing_from_the_pattern(tmp_path, monkeypatch):
    monkeypatch.setitem(registry._TYPES["element"], HiddenCoupling.type_name, HiddenCoupling)
    text = net(THERMAL_PLANT + "j: {domain: thermal, init: {T: 305 K}}", """
link: {type: conductor, ports: {a: mass, b: j}, conductance: 3 W/K}
g: {type: conductor, ports: {a: j, b: ambient}, conductance: 5 W/K}
bad: {type: test-hidden-coupling, ports: {a: mass}, conductance: 2 W/K}
""")
    system = build(text, tmp_path)
    y, yd = perturbed_state(system)
    with pytest.raises(AssertionError, match="central"):
        jacobian_deviation(system, 0.0, y, yd)
