"""Kills and interrupts (issue 14, items 4 and 8), as a user's shell or a batch system does
them: real processes, real signals.  Each test is the signal; each ends with no process
left behind and no half-written file."""

import os
import re
import signal
import subprocess
import sys
import time

import pytest
from test_errors import WITH_K

#: A run that takes minutes: no blow-up (k = 0), 10^6 steps.
LONG = WITH_K.replace("INPUT k = 1", "INPUT k = 0").replace("TFINAL = 1", "TFINAL = 100000")

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="reads /proc to find the workers")


@pytest.fixture(autouse=True)
def no_process_left(monkeypatch):
    """Kill whatever a failing test leaves running: the alrun it started and its workers."""
    started = []
    monkeypatch.setattr(subprocess, "Popen", _recording(subprocess.Popen, started))
    yield
    for process in started:
        for pid in [*_children(process.pid), process.pid] if _alive(process.pid) else []:
            os.kill(pid, signal.SIGKILL)
        process.wait()


def _recording(popen, started):
    def start(*args, **kwargs):
        started.append(popen(*args, **kwargs))
        return started[-1]

    return start


def _start(tmp_path, *options):
    script = tmp_path / "case.al"
    script.write_text(LONG)
    out = tmp_path / "out"
    environment = {**os.environ, "ALRUN_CACHE_DIR": "off"}
    process = subprocess.Popen([sys.executable, "-m", "alrun", str(script), "-q", "--outdir",
                                str(out), *options], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, env=environment)
    return process, out


def _wait_for(condition, seconds=60.0):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        found = condition()
        if found:
            return found
        time.sleep(0.05)
    raise AssertionError("timed out")


def _children(pid: int) -> list:
    children = []
    for task in os.listdir(f"/proc/{pid}/task") if os.path.exists(f"/proc/{pid}") else []:
        with open(f"/proc/{pid}/task/{task}/children") as stream:
            children += [int(c) for c in stream.read().split()]
    return children


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as stream:
            return stream.read().split()[2] != "Z"  # a zombie has died
    except FileNotFoundError:
        return False


def _temporaries(out) -> list:
    return sorted(p.name for p in out.glob(".*.tmp")) if out.exists() else []


@pytest.mark.parametrize("sent, words", [(signal.SIGTERM, "stopped by SIGTERM"),
                                         (signal.SIGINT, "interrupted")])
def test_a_signal_to_a_sweep_stops_every_worker(tmp_path, sent, words):
    """The workers were orphaned: they went on writing tables, then hung."""
    process, out = _start(tmp_path, "--sweep", "m=1,2,3,4", "--jobs", "2")
    workers = _wait_for(lambda: len(_temporaries(out)) == 2 and _children(process.pid))
    process.send_signal(sent)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 128 + sent
    assert stderr.endswith(f"alrun: {words}; no output file was left half-written\n")
    _wait_for(lambda: not any(_alive(pid) for pid in workers), 10)
    assert _temporaries(out) == [] and sorted(p.name for p in out.iterdir()) == ["case.all"]


def test_sigkill_to_a_sweep_parent_takes_the_workers_with_it(tmp_path):
    process, out = _start(tmp_path, "--sweep", "m=1,2", "--jobs", "2")
    workers = _wait_for(lambda: len(_temporaries(out)) == 2 and _children(process.pid))
    process.kill()
    process.communicate(timeout=60)
    _wait_for(lambda: not any(_alive(pid) for pid in workers), 10)


def test_a_killed_worker_names_its_trial(tmp_path):
    """It was exit 3, 'BrokenProcessPool', naming no trial."""
    process, out = _start(tmp_path, "--sweep", "m=1,2", "--jobs", "2")
    workers = _wait_for(lambda: len(_temporaries(out)) == 2 and _children(process.pid))
    victim = workers[0]
    running = {t.split(".")[3]: t for t in _temporaries(out)}  # pid -> its temporary
    os.kill(victim, signal.SIGKILL)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 1, stderr
    named = re.fullmatch(r".*case.al: error: trial (m=\d): its worker process died \(killed by "
                         r"a signal or out of memory\); the trials still queued were not run\n",
                         stderr)
    assert named, stderr
    assert running[str(victim)].startswith(f".case_{named.group(1).replace('=', '')}.1.")


@pytest.mark.parametrize("sent, code, words", [
    (signal.SIGINT, 130, "alrun: interrupted"),
    (signal.SIGTERM, 143, "alrun: stopped by SIGTERM"),
])
def test_an_interrupted_run_exits_with_the_shells_code_and_leaves_no_temporary(
        tmp_path, sent, code, words):
    """Ctrl-C was exit 1; SIGTERM left a 0-byte .case.1.*.tmp."""
    process, out = _start(tmp_path)
    _wait_for(lambda: _temporaries(out))
    process.send_signal(sent)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == code
    assert stderr == f"{words}; no output file was left half-written\n"
    assert sorted(p.name for p in out.iterdir()) == ["case.all"]
