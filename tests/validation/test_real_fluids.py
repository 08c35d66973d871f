"""The CoolProp property tables (library/liquid/real_fluids.py) against direct CoolProp calls.

States are seeded random points off the grid nodes over each table's valid region (compressed
liquid below the critical pressure, any temperature above it), plus a dense sweep through
hydrogen's pseudo-critical region. The bounds are the measured worst errors (20 000 points, see
docs/fluids.md) rounded up: the test fails if the tables get worse.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hitecc.library.liquid.fluids import FLUIDS
from hitecc.library.liquid.real_fluids import COOLPROP_FLUIDS, build_nodes, load_nodes, tabulated

CP = pytest.importorskip("CoolProp.CoolProp")
REPO = Path(__file__).resolve().parents[2]
NAMES = tuple(COOLPROP_FLUIDS)

# Worst relative error outside the near-critical box |p/p_c - 1| < 0.1 and |T/T_c - 1| < 0.1.
# Hydrogen's conductivity figure comes from a slope break of CoolProp's correlation near 49.7 K
# (above p_c), which the table rounds off.
BOUNDS = {
    "n-dodecane": {"rho": 4e-5, "cp": 5e-4, "mu": 3e-4, "k": 2e-4, "T": 2e-6},
    "hydrogen": {"rho": 1e-5, "cp": 6e-4, "mu": 3e-5, "k": 4e-3, "T": 4e-5},
    "parahydrogen": {"rho": 1e-5, "cp": 6e-5, "mu": 2e-5, "k": 3e-3, "T": 1e-5},
}
# Pseudo-critical sweep, p from 1.01 p_c (resp. 1.1 p_c) to 2 MPa, T from 28 K to 45 K.
PSEUDO_CRITICAL = {1.01: {"rho": 5e-5, "cp": 5e-2, "T": 5e-6}, 1.1: {"rho": 3e-6, "cp": 3e-4, "T": 3e-6}}
# Right at the critical point: 0.95 p_c < p < 1.01 p_c, 0.97 T_c < T < 1.05 T_c (valid states).
CRITICAL = {"rho": 1e-2, "cp": 0.3, "T": 5e-4}


@pytest.fixture(scope="module", params=NAMES)
def fluid(request):
    return FLUIDS[request.param]


def coolprop(model, p, T) -> np.ndarray:
    """Columns h, rho, cp, mu, k from CoolProp at (p, T) (liquid root below p_c)."""
    state = CP.AbstractState("HEOS", model.spec.coolprop)
    out = np.empty((len(p), 5))
    for n, (pp, TT) in enumerate(zip(p, T, strict=True)):
        if pp < model.p_critical:
            state.specify_phase(CP.iphase_liquid)
        state.update(CP.PT_INPUTS, float(pp), float(TT))
        state.unspecify_phase()
        out[n] = state.hmass(), state.rhomass(), state.cpmass(), state.viscosity(), state.conductivity()
    return out


def valid_states(model, n: int, seed: int):
    """Random (p, T) in the valid region, log-uniform in p."""
    rng = np.random.default_rng(seed)
    p = np.exp(rng.uniform(np.log(model.p_min), np.log(model.p_max), n))
    top = np.where(p < model.p_critical, model.saturation_temperature(p), model.T_max)
    return p, model.T_min + rng.uniform(0.0, 1.0, n) * (top - model.T_min)


def relative_errors(model, p, T) -> dict[str, np.ndarray]:
    ref = coolprop(model, p, T)
    props = model.properties(p, ref[:, 0])
    errors = {key: np.abs(props[key] / ref[:, i] - 1) for i, key in enumerate(("rho", "cp", "mu", "k"), start=1)}
    errors["T"] = np.abs(props["T"] / T - 1)
    return errors


def test_tables_match_coolprop_away_from_the_critical_point(fluid):
    p, T = valid_states(fluid, 2000, seed=11)
    far = np.maximum(np.abs(p / fluid.p_critical - 1), np.abs(T / fluid.T_critical - 1)) >= 0.1
    errors = relative_errors(fluid, p[far], T[far])
    worst = {key: float(e.max()) for key, e in errors.items()}
    assert all(worst[key] <= bound for key, bound in BOUNDS[fluid.name].items()), worst


@pytest.mark.parametrize("name", ["hydrogen", "parahydrogen"])
@pytest.mark.parametrize("lowest", sorted(PSEUDO_CRITICAL))
def test_pseudo_critical_sweep(name, lowest):
    model = FLUIDS[name]
    p, T = np.meshgrid(np.linspace(lowest * model.p_critical, 2.0e6, 25), np.linspace(28.0, 45.0, 60))
    errors = relative_errors(model, p.ravel(), T.ravel())
    worst = {key: float(errors[key].max()) for key in PSEUDO_CRITICAL[lowest]}
    assert all(worst[key] <= bound for key, bound in PSEUDO_CRITICAL[lowest].items()), worst


def test_errors_at_the_critical_point_stay_bounded(fluid):
    """The one singular point: cp and k diverge there; the table must stay finite and close."""
    p, T = np.meshgrid(np.linspace(0.95, 1.01, 31) * fluid.p_critical, np.linspace(0.97, 1.05, 41) * fluid.T_critical)
    p, T = p.ravel(), T.ravel()
    valid = ((p >= fluid.p_critical) | (T < fluid.saturation_temperature(p) - 1e-3)) & (
        np.abs(p / fluid.p_critical - 1) > 1e-4)
    errors = relative_errors(fluid, p[valid], T[valid])
    worst = {key: float(errors[key].max()) for key in CRITICAL}
    assert all(worst[key] <= bound for key, bound in CRITICAL.items()), worst


def test_density_derivatives_are_those_of_the_interpolant(fluid):
    """drho_dp and drho_dh against central differences of the table's own rho, on both sides
    of the seam, in the two-phase band and outside the table."""
    p, T = valid_states(fluid, 200, seed=3)
    h = fluid.h_from_T(p, T)
    rng = np.random.default_rng(4)
    h_band = fluid.h_from_T(1.5 * fluid.p_min, fluid.saturation_temperature(1.5 * fluid.p_min)) + 1e3
    p = np.concatenate([p, rng.uniform(fluid.p_min, fluid.p_max, 50), [1.5 * fluid.p_min, 0.5 * fluid.p_min]])
    h = np.concatenate([h, fluid.h_from_T(p[200:250], rng.uniform(fluid.T_min, fluid.T_max, 50)),
                        [h_band, h[0]]])
    props = fluid.properties(p, h)
    dp, dh = 1e-6 * p, 1e-6 * np.maximum(np.abs(h), 1e4)
    fd_p = (fluid.properties(p + dp, h)["rho"] - fluid.properties(p - dp, h)["rho"]) / (2 * dp)
    fd_h = (fluid.properties(p, h + dh)["rho"] - fluid.properties(p, h - dh)["rho"]) / (2 * dh)
    scale_p = np.abs(props["drho_dp"]) + props["rho"] / p * 1e-6
    scale_h = np.abs(props["drho_dh"]) + props["rho"] / np.maximum(np.abs(h), 1e5) * 1e-6
    assert np.max(np.abs(fd_p - props["drho_dp"]) / scale_p) < 1e-4
    assert np.max(np.abs(fd_h - props["drho_dh"]) / scale_h) < 1e-4


def test_h_from_T_and_T_of_p_h_are_inverses(fluid):
    p, T = valid_states(fluid, 500, seed=5)
    T_back = fluid.properties(p, fluid.h_from_T(p, T))["T"]
    assert np.max(np.abs(T_back / T - 1)) < 1e-12
    # also beyond saturation (vapour side) and outside the table (the linear extension)
    p2 = np.array([1.5 * fluid.p_min, fluid.p_max * 1.2, fluid.p_min * 0.8, fluid.p_max])
    T2 = np.array([0.5 * (fluid.T_max + fluid.T_critical), fluid.T_max + 20, fluid.T_min - 2, 0.5 * fluid.T_max])
    assert np.max(np.abs(fluid.properties(p2, fluid.h_from_T(p2, T2))["T"] / T2 - 1)) < 1e-12


@pytest.mark.parametrize("name, p, T_boil", [
    ("n-dodecane", 101325.0, 489.44),  # normal boiling point (CoolProp 489.44 K; NIST WebBook 489.5 K)
    ("hydrogen", 101325.0, 20.37),
    ("parahydrogen", 101325.0, 20.27),
])
def test_boiling_guard_at_known_saturation_states(name, p, T_boil):
    model = FLUIDS[name]
    assert float(model.saturation_temperature(p)) == pytest.approx(T_boil, abs=0.01)
    assert float(model.saturation_pressure(T_boil)) == pytest.approx(p, rel=1e-3)
    below, above = model.h_from_T(p, T_boil - 0.5), model.h_from_T(p, T_boil + 0.5)
    # inside the dome: saturated liquid plus a tenth of the heat of vaporisation (from CoolProp)
    h_l = CP.PropsSI("H", "P", p, "Q", 0, model.spec.coolprop)
    h_v = CP.PropsSI("H", "P", p, "Q", 1, model.spec.coolprop)
    h_datum = h_l - float(model.h_from_T(p, float(model.saturation_temperature(p)) - 1e-6))  # datum vs CoolProp
    wet = h_l + 0.1 * (h_v - h_l) - h_datum
    assert model.boiling(np.array([p, p, p]), np.array([below, wet, above])).tolist() == [False, True, False]
    assert "saturation temperature" in model.describe(p, wet)


def test_saturation_curve_against_coolprop(fluid):
    T = np.linspace(fluid.T_min, fluid.T_critical * 0.999, 37)
    p_ref = np.array([CP.PropsSI("P", "T", t, "Q", 0, fluid.spec.coolprop) for t in T])
    assert np.max(np.abs(fluid.saturation_pressure(T) / p_ref - 1)) < 1e-4
    p = p_ref[(p_ref > fluid.p_min) & (p_ref < 0.99 * fluid.p_critical)]
    T_ref = np.array([CP.PropsSI("T", "P", pp, "Q", 0, fluid.spec.coolprop) for pp in p])
    assert np.max(np.abs(fluid.saturation_temperature(p) - T_ref)) < 2e-3


def test_supercritical_states_never_boil(fluid):
    p = np.full(5, 1.5 * fluid.p_critical)
    h = fluid.h_from_T(p, np.linspace(fluid.T_min, fluid.T_max, 5))
    assert not fluid.boiling(p, h).any()
    assert np.isnan(fluid.saturation_pressure(fluid.T_critical + 1.0))
    assert "above the critical pressure" in fluid.describe(p[0], h[0])


def test_out_of_range_detection(fluid):
    p_in = 0.5 * (fluid.p_min + fluid.p_max)
    p = np.array([p_in, fluid.p_min * 0.9, fluid.p_max * 1.1, p_in, p_in, fluid.p_min, fluid.p_max])
    T = np.array([0.5 * (fluid.T_min + fluid.T_max), fluid.T_min + 1, fluid.T_min + 1, fluid.T_min - 1,
                  fluid.T_max + 1, fluid.T_min, fluid.T_max])
    assert fluid.out_of_range(p, fluid.h_from_T(p, T)).tolist() == [False, True, True, True, True, False, False]
    props = fluid.properties(p, fluid.h_from_T(p, T))  # outside, the extension stays finite and positive
    assert all(np.all(np.isfinite(v)) for v in props.values()) and np.all(props["rho"] > 0)


def test_properties_continuous_across_the_two_phase_band(fluid):
    p = np.full(3, 1.5 * fluid.p_min)
    h_l = fluid.h_from_T(p[0], fluid.saturation_temperature(p[0]))
    eps = 1e-6 * abs(h_l) + 1e-3
    below, at = fluid.properties(p, h_l + np.array([-eps, 0.0, eps])), fluid.properties(p[:1], h_l)
    for key in ("T", "rho", "cp"):
        assert below[key][0] == pytest.approx(at[key][0], rel=1e-5)
        assert below[key][2] == pytest.approx(at[key][0], rel=1e-5)


def test_cached_and_fresh_tables_agree(tmp_path, monkeypatch):
    monkeypatch.setenv("HITECC_CACHE_DIR", str(tmp_path))
    spec = COOLPROP_FLUIDS["parahydrogen"]
    fresh = build_nodes(spec)
    first = load_nodes("parahydrogen", spec)  # builds and writes the cache file
    assert list((tmp_path / "fluids").glob("parahydrogen-*.npz"))
    again = load_nodes("parahydrogen", spec)  # reads it
    for key, value in fresh.items():
        np.testing.assert_array_equal(first[key], value)
        np.testing.assert_array_equal(again[key], value)
    model = tabulated("parahydrogen")
    assert model.properties(np.array([3e6]), np.array([0.0]))["rho"][0] > 0


def test_a_water_network_does_not_import_coolprop(tmp_path):
    code = (
        "import sys\n"
        "from hitecc.testing.jacobian import build_system\n"
        f"build_system({str(REPO / 'networks' / 'liquid_loop.yaml')!r})\n"
        "assert 'CoolProp' not in sys.modules, 'CoolProp imported by a water network'\n"
        "assert 'hitecc.library.liquid.real_fluids' in sys.modules\n"
    )
    # not from the repository root: there `import hitecc` would find the source tree, not the installed
    # package (whose hitecc.library maps to library/)
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tmp_path)


def test_registry_names_and_the_constant_liquid_guard():
    assert tuple(FLUIDS)[:1] == ("water",) and set(NAMES) <= set(FLUIDS)
    water = FLUIDS["water"]
    p, h = np.array([1e5, 2e5]), np.array([0.0, 1e5])
    assert not water.boiling(p, h).any() and not water.out_of_range(p, h).any()
    assert water.describe(1e5, 0.0) == "p = 0.1 MPa, T = 298.1 K"


def test_a_real_fluid_without_coolprop_is_a_located_input_error(tmp_path):
    """No CoolProp and no cached table: `hitecc solve` names the node's `fluid` line and the package, exit 2."""
    net = tmp_path / "net.yaml"
    net.write_text("format-version: 1\nnodes:\n"
                   "  a: {domain: liquid, fluid: n-dodecane, boundary: {p: 3 bar, T: 300 K}}\n"
                   "  b: {domain: liquid, fluid: n-dodecane, boundary: {p: 1 bar, T: 300 K}}\n"
                   "elements:\n  pipe: {type: pipe, ports: {a: a, b: b}, length: 1 m, diameter: 1 cm}\n")
    code = (
        "import sys\n"
        "sys.modules['CoolProp'] = None  # as if not installed\n"
        "from hitecc.cli.main import main\n"
        f"sys.exit(main(['check', {str(net)!r}]))\n"
    )
    env = {**os.environ, "HITECC_CACHE_DIR": str(tmp_path / "empty-cache")}
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    assert f"{net}:3:" in done.stderr and "nodes.a.fluid" in done.stderr and "hitecc[real-fluids]" in done.stderr
    assert "Traceback" not in done.stderr
