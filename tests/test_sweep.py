"""--sweep: the report's four Table 7 trials from one command, in parallel processes."""

import multiprocessing

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import GOLDEN, PROJECT2, PROJECT2_WARNING

from alrun import sweep
from alrun.api import Outputs
from alrun.cli import main
from alrun.errors import AlrunError, UsageError
from alrun.outputs.table import read_table

TABLE7 = ["--tfinal", "0.5", "--set", "LA=1", "--set", "LB=1", "--set", "mLB=1",
          "--set", "mLC=1", "--set", "q1=0", "--set", "q2=0"]
BASE = {"TFINAL": 0.5, "LA": 1, "LB": 1, "mLB": 1, "mLC": 1, "q1": 0, "q2": 0}
STEMS = ["project2_TB-10_TC-10", "project2_TB-10_TC-20", "project2_TB-20_TC-10",
         "project2_TB-20_TC-20"]


def test_table7_trials_from_one_command(tmp_path):
    result = CliRunner().invoke(main, [str(PROJECT2), *TABLE7, "--sweep", "TB=-10,-20",
                                       "--sweep", "TC=-10,-20", "--outdir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == sorted([f"{s}.1" for s in STEMS] + ["project2.all", "project2_summary.csv"])
    for stem in STEMS:
        names, units, rows = read_table(tmp_path / f"{stem}.1")
        g_names, g_units, g_rows = read_table(GOLDEN / f"{stem}.1")
        assert (names, units) == (g_names, g_units)
        np.testing.assert_allclose(rows, g_rows, rtol=1e-5, atol=1e-6)
    lines = result.stdout.splitlines()
    assert lines[1] == (f"TB=-10 TC=-20: 6 rows -> {tmp_path / STEMS[1]}.1; at t = 0.5: "
                        "q1 = 0.454561, q2 = 230.178")
    assert [line.split(":")[0] for line in lines[:4]] == [
        "TB=-10 TC=-10", "TB=-10 TC=-20", "TB=-20 TC=-10", "TB=-20 TC=-20"]
    assert lines[4:] == [f"4 trials -> {tmp_path / 'project2_summary.csv'}"]
    assert "alrun: 24 rows, 6 files" in result.stderr  # 4 tables, the summary, project2.all


def test_trials_are_the_cartesian_product(project2):
    planned = sweep.trials(project2, {"TB": ["-10", " -20"], "tc": [-10, 2.5]}, {"LA": 1})
    assert [t.stem for t in planned] == ["project2_TB-10_tc-10", "project2_TB-10_tc2.5",
                                         "project2_TB-20_tc-10", "project2_TB-20_tc2.5"]
    assert planned[3].values == {"TB": "-20", "tc": "2.5"}
    assert planned[3].overrides == {"LA": 1, "TB": -20.0, "tc": 2.5}


def test_swept_value_overrides_set(project2):
    (trial,) = sweep.trials(project2, {"TB": ["-20"]}, {"TB": 5, "TC": 1})
    assert trial.overrides == {"TB": -20.0, "TC": 1}


@pytest.mark.parametrize("jobs", [1, 2])
def test_serial_and_parallel_trials_write_the_golden_tables(tmp_path, project2, jobs):
    planned = sweep.trials(project2, {"TB": [-10, -20], "TC": [-20]}, BASE)
    done = sweep.run_trials(project2, planned, Outputs(tmp_path), jobs=jobs)
    assert [d.trial.stem for d in done] == ["project2_TB-10_TC-20", "project2_TB-20_TC-20"]
    for finished in done:
        assert finished.files == [tmp_path / f"{finished.trial.stem}.1"]
        assert finished.rows == 6
        _, _, golden = read_table(GOLDEN / f"{finished.trial.stem}.1")
        assert finished.last["q2"] == pytest.approx(golden[-1, 2], rel=1e-5)


def test_spawned_workers_compile_the_model_themselves(tmp_path, project2, monkeypatch):
    """Where fork is unsafe (macOS, Windows), workers get the model and compile it."""
    monkeypatch.setattr(sweep, "_context", lambda: multiprocessing.get_context("spawn"))
    planned = sweep.trials(project2, {"TB": [-10, -20], "TC": [-10]}, BASE)
    done = sweep.run_trials(project2, planned, Outputs(tmp_path), jobs=2)
    for finished in done:
        golden = read_table(GOLDEN / f"{finished.trial.stem}.1")
        np.testing.assert_allclose(read_table(finished.files[0])[2], golden[2],
                                   rtol=1e-5, atol=1e-6)


def test_progress_is_reported_per_trial(tmp_path, project2):
    planned = sweep.trials(project2, {"TB": [-10, -20, -30]}, BASE)
    counts = []
    sweep.run_trials(project2, planned, Outputs(tmp_path), jobs=1, finished=counts.append)
    assert counts == [1, 2, 3]


def test_failing_trial_is_named(tmp_path, project2):
    planned = sweep.trials(project2, {"INTEGSTP": ["0.1", "0"]}, BASE)
    with pytest.raises(AlrunError, match="^trial INTEGSTP=0: INTEGSTP must be positive, not 0$"):
        sweep.run_trials(project2, planned, Outputs(tmp_path), jobs=2)


def test_unknown_swept_name_is_a_usage_error(project2):
    with pytest.raises(UsageError, match="--sweep TBX: the script has no input named TBX"):
        sweep.trials(project2, {"TBX": [1]})


@pytest.mark.parametrize("args, message", [
    (["--sweep", "TB"], "'TB' is not NAME=VALUE,VALUE,..."),
    (["--sweep", "TB=1,,2"], "'TB=1,,2' is not NAME=VALUE,VALUE,..."),
    (["--sweep", "TB=1,x"], "'TB=1,x': 'x' is not a number"),
    (["--sweep", "TB=1", "--sweep", "tb=2"], "tb is swept twice"),
    (["--sweep", "TB=1", "--jobs", "0"], "0 is not in the range x>=1"),
])
def test_bad_sweep_options_exit_2(args, message):
    result = CliRunner().invoke(main, [str(PROJECT2), *args])
    assert result.exit_code == 2
    assert message in result.stderr


def test_failing_trial_from_the_command_line_exits_1(tmp_path):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.2", "--sweep",
                                       "INTEGSTP=0", "--outdir", str(tmp_path)])
    assert result.exit_code == 1
    assert result.stderr == PROJECT2_WARNING + (f"{PROJECT2}: error: trial INTEGSTP=0: "
                                                "INTEGSTP must be positive, not 0\n")
