"""End-to-end golden tests: alrun's numbers against Autolev's program run in Octave."""

import numpy as np
import pytest
import sympy as sp
from click.testing import CliRunner
from conftest import GOLDEN, PROJECT2
from helpers import read_expression, symbolically_equal, transcript_results

from alrun.cli import main
from alrun.outputs.table import read_table

TABLE7 = ["--set", "LA=1", "--set", "LB=1", "--set", "mLB=1", "--set", "mLC=1",
          "--set", "q1=0", "--set", "q2=0"]


def run_cli(tmp_path, *args):
    result = CliRunner().invoke(main, [str(PROJECT2), "--outdir", str(tmp_path), *args])
    assert result.exit_code == 0, result.output
    return result, read_table(tmp_path / "project2.1")


def assert_table_matches(actual, golden_name, rtol, atol):
    names, units, rows = actual
    g_names, g_units, g_rows = read_table(GOLDEN / golden_name)
    assert names == g_names
    assert units == g_units
    assert rows.shape == g_rows.shape
    np.testing.assert_allclose(rows, g_rows, rtol=rtol, atol=atol)


def test_tfinal_half_second_matches_golden(tmp_path):
    result, table = run_cli(tmp_path, "--tfinal", "0.5")
    assert_table_matches(table, "project2_tfinal0.5.1", rtol=1e-5, atol=1e-6)
    assert "Output is in the file" in result.output
    assert "1.168315E+01" in result.output  # the rows are echoed on stdout too


def test_default_sixteen_seconds_matches_golden(tmp_path):
    _, table = run_cli(tmp_path, "--quiet")
    assert_table_matches(table, "project2_default_16s.1", rtol=1e-3, atol=2e-3)


@pytest.mark.parametrize("tb", [-10, -20])
@pytest.mark.parametrize("tc", [-10, -20])
def test_table7_trials_match_golden(tmp_path, tb, tc):
    _, table = run_cli(tmp_path, "--quiet", "--tfinal", "0.5", *TABLE7,
                       "--set", f"TB={tb}", "--set", f"TC={tc}")
    assert_table_matches(table, f"project2_TB{tb}_TC{tc}.1", rtol=1e-5, atol=1e-6)


def test_heading_is_autolev_text(tmp_path):
    """Autolev's heading, but for the second line (Autolev's is ``%``): it names the script."""
    run_cli(tmp_path, "--quiet", "--tfinal", "0.5")
    ours = (tmp_path / "project2.1").read_text().splitlines()[:5]
    golden = (GOLDEN / "project2_tfinal0.5.1").read_text().splitlines()[:5]
    assert ours[:1] + ours[2:] == golden[:1] + golden[2:]
    assert golden[1] == "%" and ours[1] == f"% SCRIPT: {PROJECT2.resolve()}"


@pytest.mark.parametrize("number, index", [(85, 0), (86, 1), (88, 0), (89, 1)])
def test_zero_equals_report(project2, number, index):
    workspace = project2.workspace
    name, text = transcript_results(GOLDEN / "project2.all")[number]
    assert name.lower() == f"zero[{index + 1}]"
    assert symbolically_equal(project2.zero[index], read_expression(text, workspace))


def matlab_assignments(prefix):
    """{'1,1': text} for lines like ``COEF(1,1) = ...;`` in project2.m."""
    found = {}
    for line in (GOLDEN / "project2.m").read_text().splitlines():
        if line.startswith(prefix + "("):
            left, right = line.split("=", 1)
            found[left[len(prefix) + 1:].strip(" )")] = right.strip().rstrip(";")
    return found


def test_mass_matrix_is_projects_coef(project2):
    coef = matlab_assignments("COEF")
    assert len(coef) == 4
    for key, text in coef.items():
        i, j = (int(k) - 1 for k in key.split(","))
        expected = read_expression(text, project2.workspace, tolerance=1e-12)
        assert symbolically_equal(project2.mass_matrix[i, j], expected), key


def test_forcing_is_projects_rhs(project2):
    rhs = matlab_assignments("RHS")
    assert len(rhs) == 2
    for key, text in rhs.items():
        expected = read_expression(text, project2.workspace)
        assert symbolically_equal(project2.forcing[int(key) - 1], expected), key


def test_state_order_is_autolevs(project2):
    assert [str(s.func) for s in project2.states] == ["q1", "q2", "u1", "u2"]
    assert project2.kindiffs == project2.speeds
    assert isinstance(project2.mass_matrix, sp.MatrixBase)
