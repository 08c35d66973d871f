"""CSV / Parquet export of a Result (`hitecc solve --csv --parquet`) and reading it back."""

import csv
import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from hitecc.cli.main import main
from hitecc.record.export import (
    column_header,
    export_result,
    header_unit,
    read_result,
    split_header,
)
from hitecc.record.readback import read_rrd
from hitecc.simulate import Simulation

NETWORKS = Path(__file__).parents[3] / "networks"
PI_HEATER = NETWORKS / "pi_heater.yaml"


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    out = tmp_path_factory.mktemp("export")
    result = Simulation.from_file(PI_HEATER).run()
    paths = export_result(result, csv=out / "pi.csv", parquet=out / "sub" / "pi.parquet")
    return result, paths[0], paths[1]


def expected_headers(result):
    return (["time [s]"] + [column_header(n, result.units[n]) for n in result.names]
            + ["monitors.overheat.limit_max [K]"])


def test_csv_header_units_and_values(exported):
    result, csv_path, _ = exported
    with csv_path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header == expected_headers(result)
    for h in ("time [s]", "nodes.mass.T [K]", "elements.heater.Q_dot [W]", "controls.heater.u [1]",
              "controls.heater.mode [1]", "monitors.overheat [1]", "monitors.overheat.limit_max [K]"):
        assert h in header
    values = np.array(rows[1:], dtype=float)
    assert values.shape == (len(result.times), len(result.names) + 2)  # one row per output time
    np.testing.assert_array_equal(values[:, 0], result.times)  # shortest round-trip text: exact
    np.testing.assert_array_equal(values[:, 1:-1], result.data)
    np.testing.assert_array_equal(values[:, -1], 330.0)


def test_parquet_columns_and_values(exported):
    result, _, pq_path = exported
    table = pq.read_table(pq_path)
    assert table.column_names == expected_headers(result)
    assert table.num_rows == len(result.times)
    np.testing.assert_array_equal(table.column("time [s]").to_numpy(), result.times)
    for k, name in enumerate(result.names):
        np.testing.assert_array_equal(table.column(column_header(name, result.units[name])).to_numpy(),
                                      result.data[:, k])
    field = table.schema.field("controls.heater.mode [1]")
    assert field.metadata[b"unit"] == b"index: free, high, low"  # the original unit is kept
    meta = table.schema.metadata
    assert json.loads(meta[b"hitecc.monitors"]) == {"overheat": "nodes.mass.T"}
    assert json.loads(meta[b"hitecc.units"]) == result.units


@pytest.mark.parametrize("kind", ["csv", "parquet"])
def test_read_result_round_trip(exported, kind):
    result, csv_path, pq_path = exported
    table = read_result(csv_path if kind == "csv" else pq_path)
    assert table.names == result.names + ["monitors.overheat.limit_max"]
    for name in result.names:
        t, v = table.series[name]
        np.testing.assert_array_equal(t, result.times)
        np.testing.assert_array_equal(v, result[name])
    assert table.units["nodes.mass.T"] == "K"
    assert table.monitors == ({} if kind == "csv" else {"overheat": "nodes.mass.T"})


def test_solve_cli_writes_both_tables(tmp_path):
    rrd, c, p = tmp_path / "r.rrd", tmp_path / "t.csv", tmp_path / "t.parquet"
    code = main(["solve", str(PI_HEATER), "--quiet", "--rrd", str(rrd), "--csv", str(c), "--parquet", str(p),
                 "--t-end", "10"])
    assert code == 0
    recorded = read_rrd(rrd)
    for path in (c, p):
        table = read_result(path)
        for name in ("nodes.mass.T", "controls.heater.mode", "elements.heater.Q_dot"):
            np.testing.assert_allclose(table.series[name][0], recorded[name][0], rtol=0, atol=1e-9)  # rrd: ns
            np.testing.assert_array_equal(table.series[name][1], recorded[name][1])
        assert table.series["nodes.mass.T"][0][-1] == 10.0


@pytest.mark.parametrize(("unit", "shown"), [("K", "K"), ("", "1"), ("1", "1"), ("exceeded", "1"),
                                             ("index: free, high, low", "1"), ("kg/s", "kg/s")])
def test_header_unit(unit, shown):
    assert header_unit(unit) == shown
    assert split_header(column_header("nodes.a.b", unit)) == ("nodes.a.b", shown)


def test_split_header_without_unit():
    assert split_header("time") == ("time", "")
