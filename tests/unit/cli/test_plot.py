"""`hitecc plot RESULT VAR... --output F.png` from a pi_heater run (.rrd, .csv and .parquet)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from hitecc.cli.main import main
from hitecc.cli.plot import figure_data, render
from hitecc.record.export import export_result, read_result
from hitecc.simulate import Simulation

pytest.importorskip("matplotlib")

NETWORKS = Path(__file__).parents[3] / "networks"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def pi_files(tmp_path_factory):
    out = tmp_path_factory.mktemp("plot")
    result = Simulation.from_file(NETWORKS / "pi_heater.yaml").run(rrd=out / "pi.rrd")
    export_result(result, csv=out / "pi.csv", parquet=out / "pi.parquet")
    return result, {"rrd": out / "pi.rrd", "csv": out / "pi.csv", "parquet": out / "pi.parquet"}


def test_plot_rrd_writes_png(pi_files, tmp_path, capsys):
    png = tmp_path / "figs" / "pi.png"
    assert main(["plot", str(pi_files[1]["rrd"]), "nodes.mass.T", "controls.heater.*", "--output", str(png)]) == 0
    data = png.read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 5000
    assert str(png) in capsys.readouterr().out


@pytest.mark.parametrize("kind", ["rrd", "csv", "parquet"])
def test_figure_data_matches_the_result(pi_files, kind):
    result, files = pi_files
    axes = figure_data(read_result(files[kind]), ["nodes.*.T", "elements.heater.Q_dot"])
    assert [a.unit for a in axes] == ["K", "W"]
    kelvin, watt = axes
    assert [line.name for line in kelvin.lines] == ["nodes.mass.T", "nodes.ambient.T"]
    for line in kelvin.lines + watt.lines:
        np.testing.assert_allclose(line.times, result.times, rtol=0, atol=1e-9)  # the .rrd holds ns
        np.testing.assert_array_equal(line.values, result[line.name])
    # the overheat monitor watches nodes.mass.T: its limit is on the kelvin axis only
    assert [(lim.value, lim.label) for lim in kelvin.limits] == [(330.0, "overheat max 330")]
    assert watt.limits == [] and watt.ylabel == "elements.heater.Q_dot [W]" and kelvin.ylabel == "[K]"


def test_limits_only_with_the_watched_variable(pi_files):
    axes = figure_data(read_result(pi_files[1]["rrd"]), ["nodes.ambient.T"])
    assert axes[0].limits == []  # same unit, but the rrd says the monitor watches nodes.mass.T


def test_rendered_figure_holds_the_data(pi_files, tmp_path):
    result, files = pi_files
    fig = render(figure_data(read_result(files["csv"]), ["nodes.mass.T"]), tmp_path / "f.png")
    (ax,) = fig.axes
    value_line, limit_line = ax.lines
    np.testing.assert_array_equal(value_line.get_xdata(), result.times)
    np.testing.assert_array_equal(value_line.get_ydata(), result["nodes.mass.T"])
    assert limit_line.get_linestyle() == "--" and list(limit_line.get_ydata()) == [330.0, 330.0]
    assert ax.get_ylabel() == "nodes.mass.T [K]" and ax.get_xlabel() == "time [s]"
    assert (tmp_path / "f.png").read_bytes().startswith(PNG_MAGIC)


def test_unknown_variable_exit_2_with_suggestion(pi_files, tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["plot", str(pi_files[1]["rrd"]), "nodes.mass.T", "nodes.mas.T", "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert "nodes.mas.T" in err and "did you mean" in err and "'nodes.mass.T'" in err
    assert not out.exists()
    assert main(["plot", str(pi_files[1]["csv"]), "nodes.*.p", "--output", str(out)]) == 2


def test_bad_result_file_exit_2(tmp_path, capsys):
    assert main(["plot", str(tmp_path / "missing.rrd"), "nodes.mass.T"]) == 2
    (tmp_path / "r.txt").write_text("x")
    assert main(["plot", str(tmp_path / "r.txt"), "nodes.mass.T"]) == 2
    assert "expected .rrd, .csv or .parquet" in capsys.readouterr().err


def test_missing_matplotlib_exit_2(pi_files, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    assert main(["plot", str(pi_files[1]["csv"]), "nodes.mass.T"]) == 2
    assert "pip install matplotlib" in capsys.readouterr().err
