"""--plot: one PNG per group, and the plotted data are the table's columns."""

import struct
import sys

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import PROJECT2

from alrun import api
from alrun.cli import main
from alrun.outputs import plot
from alrun.outputs.table import read_table

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
GROUPS = ["coordinates", "speeds", "outputs", "R_OE_path"]


@pytest.fixture(scope="module")
def matplotlib():
    return pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def run_and_figures(project2, matplotlib):
    result = api.simulate(project2, tfinal=0.5, TB=-10)
    return result, plot.figures(project2, result, "project2.al", {"TB": -10, "TC": "-20"})


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_cli_writes_one_png_per_group(tmp_path, matplotlib):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.5", "--quiet", "--plot",
                                       "--set", "TB=-10", "--outdir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(["project2.1", "project2.all"] + [f"project2_{g}.png" for g in GROUPS])
    for group, rows in [("coordinates", 2), ("speeds", 2), ("outputs", 2), ("R_OE_path", 0)]:
        width, height = png_size(tmp_path / f"project2_{group}.png")
        assert width == 700  # 7 inches at 100 dpi
        assert height == (560 if rows == 0 else 100 + 190 * rows)
    from matplotlib.image import imread

    image = imread(tmp_path / "project2_coordinates.png")
    assert image.shape[:2] == (480, 700)
    assert image.std() > 0.05  # something is drawn, not a blank page


def test_figures_hold_the_table_columns(tmp_path, project2, run_and_figures):
    result, drawn = run_and_figures
    assert list(drawn) == GROUPS
    names, _, table = read_table(api.write_table(project2, result, tmp_path))
    labels = {"coordinates": ["q1 (rad/sec)", "q2 (deg)"], "speeds": ["u1", "u2 (rad/sec)"],
              "outputs": ["R_OE_x", "R_OE_y"]}
    for group, expected in labels.items():
        axes = drawn[group].axes
        assert [ax.get_ylabel() for ax in axes] == expected
        assert axes[-1].get_xlabel() == "t (sec)"
        for ax, label in zip(axes, expected):
            x, y = ax.lines[0].get_data()
            np.testing.assert_allclose(x, table[:, 0], rtol=5e-7, atol=1e-12)
            column = table[:, names.index(label.split()[0])]
            np.testing.assert_allclose(y, column, rtol=5e-7, atol=1e-12)
    (path_axes,) = drawn["R_OE_path"].axes
    x, y = path_axes.lines[0].get_data()
    np.testing.assert_allclose(x, table[:, 5], rtol=5e-7, atol=1e-12)
    np.testing.assert_allclose(y, table[:, 6], rtol=5e-7, atol=1e-12)
    assert (path_axes.get_xlabel(), path_axes.get_ylabel()) == ("R_OE_x", "R_OE_y")


def test_titles_name_the_script_and_the_changes(run_and_figures):
    _, drawn = run_and_figures
    assert drawn["coordinates"].get_suptitle() == "project2.al: coordinates (TB=-10, TC=-20)"
    assert drawn["R_OE_path"].get_suptitle() == "project2.al: R_OE path (TB=-10, TC=-20)"


def test_long_titles_wrap():
    changes = {f"NAME{i}": i for i in range(12)}
    lines = plot.title("project2.al", "speeds", changes).split("\n")
    assert len(lines) == 2 and max(map(len, lines)) <= plot.TITLE_WIDTH
    assert " ".join(lines).endswith("NAME10=10, NAME11=11)")


def test_paths_pair_x_and_y_columns():
    assert plot.paths(["t", "R_OE_x", "r_oe_Y", "P_x", "Q_y"]) == {"R_OE": (1, 2)}


def test_groups_skip_time_and_empty_groups(project2):
    assert plot.groups(project2) == {"coordinates": [1, 2], "speeds": [3, 4], "outputs": [5, 6]}


def test_plot_without_matplotlib_is_a_usage_error(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.figure", None)
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.1", "--plot",
                                       "--outdir", str(tmp_path)])
    assert result.exit_code == 2
    assert "--plot needs matplotlib: pip install 'alrun[plot]'" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_curves_follow_the_integrator_between_the_rows(project2, matplotlib):
    """Dense output: the drawn curve passes through the solution between PRINTINT rows."""
    result = api.run_inputs(project2, api.resolve_inputs(project2, {"tfinal": 0.5}), dense=True)
    drawn = plot.figures(project2, result)
    rows_line, curve_line = drawn["coordinates"].axes[1].lines
    t_rows, _ = rows_line.get_data()
    t_curve, q2_curve = curve_line.get_data()
    assert len(t_rows) == 6 and len(t_curve) > 6 * 8
    exact = api.simulate(project2, times=t_curve)  # integrated to each time itself
    np.testing.assert_allclose(q2_curve, exact.column("q2"), rtol=1e-4, atol=1e-4)
    assert rows_line.get_linestyle() == "None" and rows_line.get_marker() == "o"


@pytest.mark.parametrize("fmt, signature", [("pdf", b"%PDF-"), ("svg", b"<?xml")])
def test_plot_format_writes_pdf_or_svg(tmp_path, matplotlib, fmt, signature):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.2", "--quiet",
                                       "--plot-format", fmt, "--outdir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    figures = sorted(p.name for p in tmp_path.glob(f"*.{fmt}"))
    assert figures == sorted(f"project2_{g}.{fmt}" for g in GROUPS)
    assert (tmp_path / f"project2_coordinates.{fmt}").read_bytes().startswith(signature)
    assert not list(tmp_path.glob("*.png"))


def test_sweep_draws_one_overlay_per_group(tmp_path, matplotlib):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.5", "--quiet", "--plot",
                                       "--sweep", "TB=-10,-20", "--jobs", "1",
                                       "--outdir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for group in ("coordinates", "speeds", "outputs"):
        assert (tmp_path / f"project2_sweep_{group}.png").exists()
    project2 = api.load(PROJECT2)
    trials = [(f"TB={tb}", api.run_inputs(
        project2, api.resolve_inputs(project2, {"tfinal": 0.5, "tb": tb}), dense=True))
        for tb in (-10, -20)]
    drawn = plot.overlays(project2, trials, "project2.al")
    assert list(drawn) == ["sweep_coordinates", "sweep_speeds", "sweep_outputs"]
    ax = drawn["sweep_coordinates"].axes[0]
    assert [line.get_label() for line in ax.lines] == ["TB=-10", "TB=-20"]
    for line, (_, run) in zip(ax.lines, trials):
        np.testing.assert_allclose(line.get_ydata(), run.curve[1][:, 1])
    assert drawn["sweep_coordinates"].get_suptitle() == "project2.al: coordinates, 2 trials"


def test_every_unit_the_script_gives_labels_its_axis(tmp_path, matplotlib):
    from test_emit import PENDULUM

    script = tmp_path / "pendulum.al"
    script.write_text(PENDULUM.format(L="L", m="m").replace("units q=deg, u=rad/sec",
                                                            "units q=deg, u=rad/sec, t=s"))
    model = api.load(script)
    drawn = plot.figures(model, api.simulate(model))
    assert [ax.get_ylabel() for ax in drawn["coordinates"].axes] == ["q (deg)"]
    assert [ax.get_ylabel() for ax in drawn["speeds"].axes] == ["u (rad/sec)"]
    assert drawn["speeds"].axes[-1].get_xlabel() == "t (s)"
