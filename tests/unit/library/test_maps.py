"""Performance maps: file validation, C1 interpolation and extrapolation, design scaling, surge margin, plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hitecc.errors import InputError
from hitecc.library.maps import (
    HermiteGrid,
    MapScalars,
    ScaledMap,
    design_scalars,
    library_map,
    load_map,
)

MAP_DIR = Path(library_map("axi5")).parent
ALL_MAPS = sorted(p.stem for p in MAP_DIR.glob("*.yaml"))


@pytest.fixture(scope="module")
def axi5():
    return load_map(library_map("axi5"))


def test_every_shipped_map_loads_with_a_cited_source():
    assert len(ALL_MAPS) >= 10
    for name in ALL_MAPS:
        pmap = load_map(library_map(name))
        assert "pyCycle" in pmap.meta["source"] and pmap.meta["licence"].startswith("Apache-2.0")
        assert pmap.contains(pmap.design_speed, pmap.design_line)


def test_units_are_converted_to_si(axi5):
    assert axi5.tables["Wc"][7, 5] == pytest.approx(30.0 * 0.45359237, rel=1e-15)  # 30 lbm/s at Nc 1, R 2
    lpt = load_map(library_map("lpt2269"))
    assert lpt.speed[0] == pytest.approx(0.6) and lpt.design_speed == pytest.approx(1.0)  # percent -> fraction


def test_interpolant_reproduces_the_table_at_the_nodes(axi5):
    n, r = np.meshgrid(axi5.speed, axi5.line, indexing="ij")
    at = axi5.evaluate(n, r)
    for name in ("Wc", "PR", "eff"):
        np.testing.assert_allclose(at[name], axi5.tables[name], rtol=1e-13, atol=1e-13)
    assert not at.off_map.any()


def _one_sided(f, x0, h, side):
    """Second-order one-sided first difference of f at x0 from the given side."""
    s = 1.0 if side > 0 else -1.0
    return s * (-3.0 * f(x0) + 4.0 * f(x0 + s * h) - f(x0 + 2 * s * h)) / (2.0 * h)


@pytest.mark.parametrize("name", ["Wc", "PR", "eff"])
def test_derivatives_match_finite_differences_and_are_continuous_across_cells(axi5, name):
    rng = np.random.default_rng(3)
    n = rng.uniform(axi5.speed[0], axi5.speed[-1], 50)
    r = rng.uniform(axi5.line[0], axi5.line[-1], 50)
    h = 1e-6
    at = axi5.evaluate(n, r)
    fd_n = (axi5.evaluate(n + h, r)[name] - axi5.evaluate(n - h, r)[name]) / (2 * h)
    fd_r = (axi5.evaluate(n, r + h)[name] - axi5.evaluate(n, r - h)[name]) / (2 * h)
    scale = np.abs(axi5.tables[name]).max()
    np.testing.assert_allclose(at.d_speed[name], fd_n, atol=1e-6 * scale)
    np.testing.assert_allclose(at.d_line[name], fd_r, atol=1e-6 * scale)
    # C1 across interior cell boundaries: one-sided slopes from both sides agree
    for x_b in axi5.speed[1:-1]:
        f = lambda x: axi5.evaluate(x, 1.7)[name]  # noqa: E731
        left, right = _one_sided(f, x_b, 1e-5, -1), _one_sided(f, x_b, 1e-5, +1)
        assert abs(left - right) < 1e-5 * scale
        assert abs(axi5.evaluate(x_b, 1.7).d_speed[name] - left) < 1e-5 * scale
    for y_b in axi5.line[1:-1]:
        f = lambda y: axi5.evaluate(0.83, y)[name]  # noqa: E731
        left, right = _one_sided(f, y_b, 1e-5, -1), _one_sided(f, y_b, 1e-5, +1)
        assert abs(left - right) < 1e-5 * scale


def test_extrapolation_is_flagged_linear_and_c1_at_the_edge(axi5):
    top, r_hi = axi5.speed[-1], axi5.line[-1]
    at = axi5.evaluate(np.array([top + 0.1, 0.8, top]), np.array([1.5, 1.5, r_hi + 0.2]))
    np.testing.assert_allclose(at.outside_speed, [0.1, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(at.outside_line, [0.0, 0.0, 0.2], atol=1e-15)
    assert list(at.off_map) == [True, False, True]
    notes = at.describe_off_map()
    assert len(notes) == 2 and "axi5" in notes[0] and "corrected speed 0.1 above" in notes[0]
    # linear beyond the edge: equal steps give equal increments, slope equals the edge slope
    edge = axi5.evaluate(top, 1.5)
    xs = top + np.array([0.05, 0.1, 0.2])
    out = axi5.evaluate(xs, 1.5)
    np.testing.assert_allclose(out["PR"], edge["PR"] + edge.d_speed["PR"] * (xs - top), rtol=1e-13)
    inside_slope = _one_sided(lambda x: axi5.evaluate(x, 1.5)["PR"], top, 1e-5, -1)
    assert out.d_speed["PR"][0] == pytest.approx(inside_slope, rel=1e-5)
    # corner region (both coordinates out): derivatives consistent with the values
    h = 1e-6
    x0, y0 = top + 0.07, axi5.line[0] - 0.3
    c = axi5.evaluate(x0, y0)
    assert c.d_speed["Wc"] == pytest.approx((axi5.evaluate(x0 + h, y0)["Wc"] - axi5.evaluate(x0 - h, y0)["Wc"])
                                            / (2 * h), rel=1e-6)
    assert c.d_line["Wc"] == pytest.approx((axi5.evaluate(x0, y0 + h)["Wc"] - axi5.evaluate(x0, y0 - h)["Wc"])
                                           / (2 * h), rel=1e-6)


def test_flat_choke_stretches_stay_flat():
    # Akima-type slopes vanish on a plateau of equal values, so a choked speed line does not ring
    fan = load_map(library_map("hbtf_fan"))
    for k, speed in enumerate(fan.speed):
        wc = fan.tables["Wc"][k]
        flat = np.flatnonzero((np.diff(wc) == 0)[:-1] & (np.diff(wc) == 0)[1:])  # 3 equal values from j
        for j in flat:
            r = np.linspace(fan.line[j], fan.line[j + 2], 21)
            np.testing.assert_allclose(fan.evaluate(np.full_like(r, speed), r)["Wc"], wc[j], rtol=1e-14)
    assert any(np.any(np.diff(row) == 0) for row in fan.tables["Wc"])


def test_scaling_reproduces_the_design_point_exactly(axi5):
    Nc, Wc, PR, eff = 1.02, 55.0, 7.3, 0.86
    scalars = design_scalars(axi5, Nc=Nc, Wc=Wc, eff=eff, PR=PR, speed_map=0.97, line_map=1.9)
    at = ScaledMap(axi5, scalars).evaluate(Nc, 1.9)
    assert at["Wc"] == pytest.approx(Wc, rel=1e-12)
    assert at["PR"] == pytest.approx(PR, rel=1e-12)
    assert at["eff"] == pytest.approx(eff, rel=1e-12)
    # scaled derivatives are the chain rule of the unscaled ones
    raw = axi5.evaluate(0.97, 1.9)
    assert at.d_speed["PR"] == pytest.approx(scalars.s_PR * raw.d_speed["PR"] / scalars.s_Nc, rel=1e-12)
    assert at.d_line["Wc"] == pytest.approx(scalars.s_Wc * raw.d_line["Wc"], rel=1e-12)


def test_turbine_scaling_and_pressure_ratio_parameter():
    lpt = load_map(library_map("lpt2269"))
    scalars = design_scalars(lpt, Nc=1.0, Wc=40.0, eff=0.91, PR=4.2, element="lpt")
    at = ScaledMap(lpt, scalars).evaluate(1.0, lpt.design_line)
    assert at["Wp"] == pytest.approx(40.0, rel=1e-12) and at["eff"] == pytest.approx(0.91, rel=1e-12)
    assert at["PR"] == pytest.approx(4.2, rel=1e-12) and at.d_line["PR"] == pytest.approx(scalars.s_PR)


def test_design_point_outside_the_map_names_file_and_element(axi5):
    with pytest.raises(InputError) as err:
        design_scalars(axi5, Nc=1.0, Wc=20.0, eff=0.85, PR=6.0, speed_map=1.3, element="hpc")
    text = str(err.value)
    assert "axi5.yaml" in text and "'hpc'" in text and "outside map axi5" in text
    with pytest.raises(InputError, match="pressure ratio"):
        design_scalars(axi5, Nc=1.0, Wc=20.0, eff=0.85)


def test_surge_line_and_margin(axi5):
    scaled = ScaledMap(axi5, MapScalars(s_Nc=1.0, s_Wc=2.0, s_PR=1.5, s_eff=1.0))
    n, wc_s, pr_s = scaled.surge_line()
    at = scaled.evaluate(n, axi5.surge_rline)
    np.testing.assert_allclose(wc_s, at["Wc"])
    np.testing.assert_allclose(scaled.surge_margin(n, wc_s, pr_s), 0.0, atol=1e-14)  # zero on the line
    op = scaled.evaluate(1.0, 2.0)
    sm = scaled.surge_margin(1.0, op["Wc"], op["PR"])
    assert sm == pytest.approx(pr_s[7] / op["PR"] * op["Wc"] / wc_s[7] - 1.0, rel=1e-12) and sm > 0.1
    with pytest.raises(TypeError):
        ScaledMap(load_map(library_map("hpt1269"))).surge_line()


BAD_MAP = """\
format: hitecc-map 1
kind: compressor
name: bad
source: test
licence: Apache-2.0
axes:
  speed: {{units: '1', values: {speed}}}
  rline: {{units: '1', values: [1.0, 2.0, 3.0]}}
design: {{speed: 1.0, rline: 2.0}}
tables:
  Wc:
    units: kg/s
    values:
      - [1.0, 1.5, 2.0]
      - {row}
      - [3.0, 3.5, 4.0]
  PR:
    units: '1'
    values: [[1.5, 1.4, 1.3], [2.0, 1.8, 1.6], [2.5, 2.2, 1.9]]
  eff:
    units: '1'
    values: [[0.8, 0.85, 0.8], [0.8, 0.85, 0.8], [0.8, 0.85, 0.8]]
"""


def _write(tmp_path, speed="[0.5, 0.8, 1.0]", row="[2.0, 2.5, 3.0]", name="bad.yaml"):
    path = tmp_path / name
    path.write_text(BAD_MAP.format(speed=speed, row=row))
    return path


def test_a_good_small_map_loads(tmp_path):
    pmap = load_map(_write(tmp_path))
    assert pmap.evaluate(0.8, 2.0)["Wc"] == pytest.approx(2.5)


def test_non_monotonic_speed_axis_is_an_error_at_the_value(tmp_path):
    path = _write(tmp_path, speed="[0.5, 1.0, 0.8]")
    with pytest.raises(InputError) as err:
        load_map(path, element="hpc")
    e = err.value
    assert e.location.file == str(path) and e.location.line == 7 and e.location.yaml_path == "axes.speed.values[2]"
    assert "'hpc'" in e.message and "not strictly increasing" in e.message


def test_crossing_speed_lines_are_an_error_at_the_row(tmp_path):
    path = _write(tmp_path, row="[2.0, 1.2, 3.0]")  # Wc(0.8, R=2) below Wc(0.5, R=2)
    with pytest.raises(InputError) as err:
        load_map(path, element="fan")
    e = err.value
    assert e.location.line == 15 and "cross" in e.message and "'fan'" in e.message
    assert "bad.yaml:15" in str(e)


@pytest.mark.parametrize("row, words", [("[2.0, .nan, 3.0]", "finite"), ("[2.0, 2.5]", "needs 3 values")])
def test_bad_values_name_the_row(tmp_path, row, words):
    with pytest.raises(InputError, match=words) as err:
        load_map(_write(tmp_path, row=row))
    assert err.value.location.line == 15


def test_hermite_grid_rejects_unsorted_axes():
    with pytest.raises(ValueError):
        HermiteGrid([0.0, 2.0, 1.0], [0.0, 1.0], np.zeros((3, 2)))


def test_plot_writes_a_non_blank_png(tmp_path, axi5):
    pytest.importorskip("matplotlib")
    from hitecc.library.maps.plot import plot_compressor_map

    scalars = design_scalars(axi5, Nc=1.0, Wc=20.0, eff=0.85, PR=8.0)
    n = np.linspace(0.6, 1.0, 5)
    op = ScaledMap(axi5, scalars).evaluate(n, np.full_like(n, 2.0))
    out = plot_compressor_map(axi5, tmp_path / "map.png", scalars, (op["Wc"], op["PR"]), resolution=15)
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    import matplotlib.image

    pixels = matplotlib.image.imread(out)
    assert pixels[..., :3].std() > 0.05  # not a blank canvas


def test_surface_on_a_speed_line_is_scipys_makima_spline_of_that_line():
    """On a grid line x = x_i the bicubic surface is the 1-D modified-Akima spline of the line's values
    (module docstring); scipy's Akima1DInterpolator(method="makima") is the independent answer."""
    from scipy.interpolate import Akima1DInterpolator

    from hitecc.library.maps.hermite import HermiteGrid

    rng = np.random.default_rng(7)
    x = np.array([0.3, 0.5, 0.7, 0.8, 0.9, 1.0, 1.1])
    y = np.sort(rng.uniform(1.0, 3.0, 9))
    tables = rng.normal(size=(2, x.size, y.size)).cumsum(axis=2)
    grid = HermiteGrid(x, y, tables)
    points = rng.uniform(y[0], y[-1], 200)
    for i in (0, 3, x.size - 1):
        found = grid(np.full(points.size, x[i]), points)
        for k in range(2):
            expected = Akima1DInterpolator(y, tables[k, i], method="makima")(points)
            np.testing.assert_allclose(found.f[k], expected, rtol=1e-12, atol=1e-12)
            slope = Akima1DInterpolator(y, tables[k, i], method="makima").derivative()(points)
            np.testing.assert_allclose(found.f_y[k], slope, rtol=1e-10, atol=1e-10)
