"""Progress: a bar only for long runs on a terminal, and a one-line summary on stderr."""

import io
import re

import numpy as np
from click.testing import CliRunner
from conftest import PROJECT2, PROJECT2_WARNING

from alrun.backends.simulate import resolve_inputs, run
from alrun.cli import main
from alrun.progress import LazyBar


class Terminal(io.StringIO):
    def isatty(self):
        return True


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_bar_appears_on_a_terminal_once_the_delay_has_passed():
    stream, clock = Terminal(), Clock()
    with LazyBar(100, "simulating", delay=1.0, stream=stream, clock=clock) as bar:
        bar.fraction(0.3)
        assert stream.getvalue() == ""  # not yet a second
        clock.now = 1.5
        bar.fraction(0.5)
        bar.fraction(1.0)
    assert "simulating" in stream.getvalue()
    assert "100%" in stream.getvalue()
    assert bar.position == 100


def test_no_bar_when_not_a_terminal_or_disabled():
    piped = io.StringIO()
    with LazyBar(10, "trials", delay=0, stream=piped) as bar:
        bar.update(10)
    quiet = Terminal()
    with LazyBar(10, "trials", enabled=False, delay=0, stream=quiet) as bar:
        bar.update(10)
    assert piped.getvalue() == quiet.getvalue() == ""


def test_driver_loop_reports_the_fraction_done(project2):
    fractions = []
    result = run(project2, resolve_inputs(project2, {"tfinal": 0.5}), progress=fractions.append)
    np.testing.assert_allclose(fractions, [0.2, 0.4, 0.6, 0.8, 1.0], rtol=1e-9)
    assert len(result.rows) == 6


def test_summary_line_on_stderr_and_no_bar_when_piped(tmp_path):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.5",
                                       "--outdir", str(tmp_path)])
    assert result.exit_code == 0
    code_note = r"CODE DYNAMICS\(\) project2\.m: alrun ran the dynamics .*\n"  # issue 6
    folder = re.escape(str(tmp_path))
    assert re.fullmatch(re.escape(PROJECT2_WARNING) + code_note + rf"alrun: 6 rows, 2 files \({folder}/project2\.1, "
                        rf"{folder}/project2\.all\); derived in \d+\.\d s, ran in \d+\.\d s\n",
                        result.stderr)


def test_quiet_prints_nothing(tmp_path):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.5", "--quiet",
                                       "--outdir", str(tmp_path)])
    assert result.exit_code == 0
    assert result.stdout == ""
    assert result.stderr == PROJECT2_WARNING  # warnings are still said
