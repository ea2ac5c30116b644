"""--scheduler: sweeps on a Dask cluster (a LocalCluster of two worker processes here)
write the same files as a local sweep, name a failing trial, and stop on Ctrl-C."""

import filecmp
import sys
import time

import numpy as np
import pytest
from click.testing import CliRunner
from conftest import GOLDEN, PROJECT2, PROJECT2_WARNING
from test_sweep import BASE, STEMS, TABLE7

from alrun import cluster, sweep
from alrun.api import Outputs
from alrun.cli import main
from alrun.errors import AlrunError, UsageError
from alrun.outputs.table import read_table

distributed = pytest.importorskip("distributed", reason="needs dask.distributed: "
                                  "pip install 'alrun[dask]'")


@pytest.fixture(scope="module")
def local_cluster():
    """Two single-threaded worker processes and their scheduler, on this machine."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as started:
        yield started


@pytest.fixture
def client(local_cluster):
    with distributed.Client(local_cluster) as connected:
        yield connected


def same_files(left, right) -> list:
    """The names of the files in folder ``left``, after checking ``right`` holds the same
    names with the same bytes."""
    names = sorted(p.name for p in left.iterdir())
    assert names == sorted(p.name for p in right.iterdir())
    different = [n for n in names if not filecmp.cmp(left / n, right / n, shallow=False)]
    assert different == []
    return names


def test_table7_through_the_scheduler_writes_the_local_sweeps_bytes(tmp_path, local_cluster):
    sweeps = ["--sweep", "TB=-10,-20", "--sweep", "TC=-10,-20"]
    remote, local = tmp_path / "remote", tmp_path / "local"
    result = CliRunner().invoke(main, [str(PROJECT2), *TABLE7, *sweeps, "--outdir", str(remote),
                                       "--scheduler", local_cluster.scheduler_address])
    assert result.exit_code == 0, result.output
    assert CliRunner().invoke(main, [str(PROJECT2), *TABLE7, *sweeps, "--outdir", str(local),
                                     "-j", "2"]).exit_code == 0
    names = same_files(remote, local)
    assert names == sorted([f"{s}.1" for s in STEMS] + ["project2.all", "project2_summary.csv"])
    for stem in STEMS:
        np.testing.assert_allclose(read_table(remote / f"{stem}.1")[2],
                                   read_table(GOLDEN / f"{stem}.1")[2], rtol=1e-5, atol=1e-6)
    assert result.stdout.splitlines()[1].startswith(f"TB=-10 TC=-20: 6 rows -> {remote}")


def test_batched_chunks_on_the_cluster_equal_the_local_pool(tmp_path, project2, client):
    planned = sweep.trials(project2, {"TB": np.linspace(-10, -20, 8),
                                      "TC": np.linspace(-10, -20, 8)}, BASE)
    assert len(sweep.chunks(planned, 2)[0]) == 32  # batched on both sides
    counts = []
    remote = sweep.run_trials(project2, planned, Outputs(tmp_path / "remote"), client=client,
                              finished=counts.append)
    local = sweep.run_trials(project2, planned, Outputs(tmp_path / "local"), jobs=2)
    assert len(same_files(tmp_path / "remote", tmp_path / "local")) == 64
    assert [d.trial for d in remote] == planned
    assert [d.last for d in remote] == [d.last for d in local]
    assert sorted(counts) == [32, 64]


def test_summary_only_writes_one_table(tmp_path, local_cluster):
    args = [str(PROJECT2), *TABLE7, "--sweep", "TB=-10:-20:2", "--sweep", "TC=-10,-20",
            "--summary-only", "--quiet"]
    for folder, where in (("remote", ["--scheduler", local_cluster.scheduler_address]),
                          ("local", [])):
        result = CliRunner().invoke(main, [*args, *where, "--outdir", str(tmp_path / folder)])
        assert result.exit_code == 0, result.output
        assert result.stdout == ""
    assert same_files(tmp_path / "remote", tmp_path / "local") == ["project2.all",
                                                                   "project2_summary.csv"]


def test_a_failing_trial_on_the_cluster_is_named(tmp_path, project2, client):
    planned = sweep.trials(project2, {"INTEGSTP": ["0.1", "0"]}, BASE)
    with pytest.raises(AlrunError, match="^trial INTEGSTP=0: INTEGSTP must be positive, not 0$"):
        sweep.run_trials(project2, planned, Outputs(tmp_path), client=client)


def test_a_failing_trial_from_the_command_line_exits_1(tmp_path, local_cluster):
    result = CliRunner().invoke(main, [str(PROJECT2), "--tfinal", "0.2", "--sweep",
                                       "INTEGSTP=0.1,0", "--outdir", str(tmp_path),
                                       "--scheduler", local_cluster.scheduler_address])
    assert result.exit_code == 1
    assert result.stderr == PROJECT2_WARNING + (
        f"{PROJECT2}: error: trial INTEGSTP=0: INTEGSTP must be positive, not 0\n")


def test_ctrl_c_cancels_the_queued_trials(tmp_path, project2, client):
    planned = sweep.trials(project2, {"TB": [-1, -2, -3, -4, -5, -6, -7, -8]},
                           {"TFINAL": 3.0})

    def interrupt(count):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep.run_trials(project2, planned, Outputs(tmp_path), client=client, finished=interrupt)

    def queued(dask_scheduler):
        return sorted(k for k in map(str, dask_scheduler.tasks) if k.startswith("_remote"))

    deadline = time.monotonic() + 30
    while client.run_on_scheduler(queued) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert client.run_on_scheduler(queued) == []
    assert len(list(tmp_path.glob("*.1"))) == 1  # only the first finished trial's table


def test_without_distributed_the_error_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(UsageError, match=r"pip install 'alrun\[dask\]'"):
        cluster.require_distributed()
    result = CliRunner().invoke(main, [str(PROJECT2), "--sweep", "TB=1,2", "--outdir",
                                       str(tmp_path / "out"), "--scheduler",
                                       "tcp://127.0.0.1:8786"])
    assert result.exit_code == 2
    assert "--scheduler needs Dask's distributed scheduler: pip install 'alrun[dask]'" in (
        result.stderr)
    assert not (tmp_path / "out").exists()  # nothing written


def test_an_unreachable_scheduler_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="^--scheduler tcp://127.0.0.1:9: cannot reach a Dask "
                                         "scheduler there"):
        cluster.connect("tcp://127.0.0.1:9", timeout=1)
    result = CliRunner().invoke(main, [str(PROJECT2), "--sweep", "TB=1,2", "--outdir",
                                       str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:9"])
    assert result.exit_code == 2
    assert "cannot reach a Dask scheduler there" in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, message", [
    (["--scheduler", "tcp://127.0.0.1:8786"],
     "--scheduler is for sweeps: give --sweep or --sweep-file too"),
    (["--summary-only"], "--summary-only is for sweeps"),
    (["--sweep", "TB=1,2", "--scheduler", "tcp://127.0.0.1:8786", "-j", "2"],
     "--jobs sets local processes"),
])
def test_cluster_options_need_a_sweep(args, message):
    result = CliRunner().invoke(main, [str(PROJECT2), *args])
    assert result.exit_code == 2
    assert message in result.stderr


def test_a_chunk_whose_workers_died_is_named_by_its_trials(project2):
    planned = sweep.trials(project2, {"TB": ["-1", "-2", "-3"]})
    assert cluster.lost(planned).message == (
        "trial TB=-1 (and the 2 after it in its chunk): the Dask workers running it died "
        "(out of memory, or killed)")
    assert cluster.lost(planned[2:]).message == (
        "trial TB=-3: the Dask workers running it died (out of memory, or killed)")
