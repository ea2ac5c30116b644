"""Table formats: Autolev's .1 (default), CSV with a header row, JSON; each reads back."""

import csv
import json

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import GOLDEN, PROJECT2

from alrun import api
from alrun.cli import main
from alrun.errors import UsageError
from alrun.outputs import formats
from alrun.outputs.table import read_table

NAMES = ["t", "q1", "q2", "u1", "u2", "R_OE_x", "R_OE_y"]


def run_cli(tmp_path, *args):
    result = CliRunner().invoke(main, [str(PROJECT2), "--outdir", str(tmp_path),
                                       "--tfinal", "0.5", *args])
    assert result.exit_code == 0, result.output
    return result


@pytest.fixture(scope="module")
def half_second(project2):
    return api.simulate(project2, tfinal=0.5)


def test_csv_round_trip_is_exact(tmp_path, half_second):
    result = run_cli(tmp_path, "--format", "csv")
    path = tmp_path / "project2.csv"
    with open(path, newline="") as stream:
        header, *rows = list(csv.reader(stream))
    assert header == NAMES
    assert len(rows) == 6
    names, units, table = formats.read(path)
    assert names == NAMES and units == [None] * 7
    assert np.array_equal(table, half_second.rows)
    _, _, golden = read_table(GOLDEN / "project2_tfinal0.5.1")
    np.testing.assert_allclose(table, golden, rtol=1e-5, atol=1e-6)
    assert result.stdout == path.read_text()  # the same text on stdout, nothing else


def test_json_round_trip_keeps_names_units_columns(tmp_path, half_second):
    run_cli(tmp_path, "--format", "JSON", "--quiet")
    path = tmp_path / "project2.json"
    document = json.loads(path.read_text())
    assert document["file"] == "project2.json"
    assert document["names"] == NAMES
    assert document["units"] == ["sec", "rad/sec", "deg", None, "rad/sec", None, None]
    assert document["columns"][2] == half_second.rows[:, 2].tolist()
    names, units, table = formats.read(path)
    assert (names, units) == (NAMES, document["units"])
    assert np.array_equal(table, half_second.rows)


def test_autolev_stays_the_default(tmp_path):
    run_cli(tmp_path, "--quiet")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["project2.1", "project2.all"]
    assert formats.read(tmp_path / "project2.1")[0] == NAMES


def test_json_writes_non_finite_numbers_as_null(tmp_path):
    text = formats.json_text("x.json", ["t", "y"], [None, "m"], [[0.0, np.nan], [1.0, np.inf]])
    assert json.loads(text)["columns"] == [[0.0, 1.0], [None, None]]
    (tmp_path / "x.json").write_text(text)
    assert np.isnan(formats.read(tmp_path / "x.json")[2][:, 1]).all()


def test_write_table_by_format_and_stem(tmp_path, project2, half_second):
    path = api.write_table(project2, half_second, tmp_path, "csv", stem="trial")
    assert path == tmp_path / "trial.csv"
    assert path.read_text().splitlines()[0] == ",".join(NAMES)


def test_unknown_format_is_a_usage_error():
    with pytest.raises(UsageError, match="unknown table format 'xlsx'; use one of autolev, csv"):
        formats.table_format("xlsx")


def test_cli_refuses_unknown_format(tmp_path):
    result = CliRunner().invoke(main, [str(PROJECT2), "--format", "xlsx"])
    assert result.exit_code == 2
    assert "'xlsx' is not one of 'autolev', 'csv', 'json'" in result.stderr


def test_cli_offers_exactly_the_formats_there_are():
    (option,) = [p for p in main.params if p.name == "table_format"]
    assert list(option.type.choices) == list(formats.FORMATS)
