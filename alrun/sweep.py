"""Trials in one command: every combination of ``--sweep`` values, run in parallel.

The report ran its four torque trials (Table 7) by editing the script four times;
``trials`` makes them from ``{"TB": ["-10", "-20"], "TC": ["-10", "-20"]}`` and
``run_trials`` runs them, each writing its own table (and plots) named after its values
(``project2_TB-10_TC-20.1``).

The equations are derived once, in the parent process.  Lambdified functions do not
pickle, so where the platform forks (Linux) the workers inherit the parent's compiled
functions; elsewhere each worker receives the model (SymPy objects pickle) and compiles
it once.  Measured on the four Table 7 trials with 2 workers: 0.09 s with fork, 2.9 s
with spawn (each worker imports SymPy and SciPy and compiles again); serially 0.1 s.
"""

from __future__ import annotations

import dataclasses
import itertools
import multiprocessing
import os
import signal
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from .api import Outputs, check_overrides, run_and_save
from .backends.numeric import Numeric, compile_model
from .backends.simulate import resolve_inputs
from .errors import AlrunError
from .model import TIME, Model
from .outputs.table import remove_pending


@dataclass(frozen=True)
class Trial:
    """One combination: its file stem, its own values, and everything it overrides."""

    stem: str  # project2_TB-10_TC-20
    values: dict  # this trial's sweep values as written: {"TB": "-10", "TC": "-20"}
    overrides: dict  # name -> number: the --set values, then this trial's

    def describe(self) -> str:
        return " ".join(f"{name}={value}" for name, value in self.values.items())


@dataclass
class Done:
    """A finished trial: the files written, the number of rows and the last row."""

    trial: Trial
    files: list
    rows: int
    last: dict  # column name -> value at the final time
    seconds: float


def _text(value) -> str:
    return value.strip() if isinstance(value, str) else f"{value:g}"


def trials(model: Model, sweeps: dict, base: dict | None = None) -> list:
    """The cartesian product of ``sweeps`` (name -> values), in the order given.

    Values may be numbers or their text; the text, as written, names the files.
    ``base`` (name -> number, e.g. the --set values) applies to every trial, and a swept
    name overrides it.  Unknown names are a usage error.
    """
    base = dict(base or {})
    check_overrides(model, base)
    check_overrides(model, dict.fromkeys(sweeps, 0.0), option="--sweep")
    made = []
    for combination in itertools.product(*([_text(v) for v in vs] for vs in sweeps.values())):
        values = dict(zip(sweeps, combination))
        stem = model.name + "".join(f"_{name}{value}" for name, value in values.items())
        numbers = {name: float(value) for name, value in values.items()}
        made.append(Trial(stem, values, {**base, **numbers}))
    return made


class _Worker:
    """Runs trials of one model: simulate, then write the trial's files."""

    def __init__(self, model: Model, numeric: Numeric | None, outputs: Outputs, script: str):
        self.model, self.outputs, self.script = model, outputs, script
        self.numeric = numeric or compile_model(model)

    def __call__(self, trial: Trial) -> Done:
        start = time.perf_counter()
        try:
            inputs = resolve_inputs(self.model, check_overrides(self.model, trial.overrides))
            changes = {**trial.overrides, **trial.values}
            written = run_and_save(self.model, inputs, self.numeric, self.outputs, trial.stem,
                                   self.script, changes)
        except AlrunError as error:
            raise type(error)(f"trial {trial.describe()}: {error.message}", error.loc) from None
        return Done(trial, written.files, written.rows, written.last, time.perf_counter() - start)


_worker: _Worker | None = None  # the worker of this process, in a pool
_slots = None  # the pool's table of (worker pid, running trial's index or -1) pairs
_slot = -1  # this worker's pair in it


class SweepFailed(AlrunError):
    """A trial failed or its process died; ``done`` holds the trials that finished (their
    files were written), so that the caller can still list them."""

    def __init__(self, message: str, loc=None, done: list | None = None):
        super().__init__(message, loc)
        self.done = done or []


def _start(slots, *args) -> None:
    """A worker's set-up: die with the parent, leave Ctrl-C to it, claim a slot."""
    global _worker, _slots, _slot
    _die_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent stops the sweep
    signal.signal(signal.SIGTERM, _stopped)
    _slots = slots
    with slots.get_lock():
        _slot = next(i for i in range(0, len(slots), 2) if slots[i] == 0)
        slots[_slot], slots[_slot + 1] = os.getpid(), -1
    _worker = _Worker(*args)


def _stopped(signum, frame) -> None:
    """SIGTERM (the parent stopping the pool): free the slot, so that the trial it ran is
    not blamed for dying, remove the table being written, then die of the signal."""
    _slots[_slot + 1] = -1
    remove_pending()
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    os.kill(os.getpid(), signal.SIGTERM)


def _die_with_parent() -> None:
    """Linux: have the kernel send SIGTERM to this worker when its parent dies (even by
    SIGKILL), so that no orphan goes on writing tables."""
    if sys.platform.startswith("linux"):
        import ctypes

        PR_SET_PDEATHSIG = 1
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        if os.getppid() == 1:  # the parent died before the request was made
            os._exit(1)


def _call(index: int, trial: Trial) -> Done:
    _slots[_slot + 1] = index
    try:
        return _worker(trial)
    finally:
        _slots[_slot + 1] = -1


def default_jobs() -> int:
    """The number of cores this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _context():
    """Fork where it is safe (Linux and the like: not macOS), else spawn."""
    methods = multiprocessing.get_all_start_methods()
    fork = "fork" in methods and sys.platform != "darwin"
    return multiprocessing.get_context("fork" if fork else "spawn")


def run_trials(model: Model, planned: list, outputs: Outputs | None = None, script: str = "",
               jobs: int | None = None, finished: Callable[[int], None] | None = None) -> list:
    """Run ``planned`` trials on up to ``jobs`` processes; the ``Done`` list, in order.

    ``finished(count)`` is called as trials finish (for a progress bar).  The first
    failing trial stops the rest: the trials still queued are cancelled, those running
    finish, and ``SweepFailed`` names the trial and carries every finished one.
    """
    outputs = outputs or Outputs()
    jobs = min(jobs or default_jobs(), len(planned))
    model = dataclasses.replace(model, workspace=None)  # the workers need only the equations
    if jobs <= 1:
        return _serial(_Worker(model, None, outputs, script), planned, finished)
    context = _context()
    numeric = compile_model(model) if context.get_start_method() == "fork" else None
    slots = context.Array("q", 2 * jobs)
    results = {}
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_start,
                             initargs=(slots, model, numeric, outputs, script)) as pool:
        futures = {pool.submit(_call, index, trial): index
                   for index, trial in enumerate(planned)}
        try:
            for future in as_completed(futures):
                results[futures[future]] = future.result()
                if finished:
                    finished(len(results))
        except (AlrunError, BrokenProcessPool) as error:
            pool.shutdown(cancel_futures=True)  # the running trials finish
            done = [f.result() for f in sorted(futures, key=futures.get)
                    if f.done() and not f.cancelled() and f.exception() is None]
            raise SweepFailed(_failure(error, slots, planned), getattr(error, "loc", None),
                              done) from None
        except BaseException:  # Ctrl-C or SIGTERM: stop the workers now
            _stop_workers(slots)
            pool.shutdown(cancel_futures=True)
            raise
    return [results[index] for index in range(len(planned))]


def _serial(worker: _Worker, planned: list, finished) -> list:
    results = []
    for trial in planned:
        try:
            results.append(worker(trial))
        except AlrunError as error:
            raise SweepFailed(error.message, error.loc, results) from None
        if finished:
            finished(len(results))
    return results


def _failure(error: Exception, slots, planned: list) -> str:
    """The message for a failed trial, or for a worker that died (killed, out of memory)
    naming the trial it was running."""
    if isinstance(error, AlrunError):
        return error.message
    running = [planned[slots[i + 1]].describe() for i in range(0, len(slots), 2)
               if slots[i] and slots[i + 1] >= 0]
    which = f"trial {' and '.join(running)}" if running else "a trial"
    return (f"{which}: its worker process died (killed by a signal or out of memory); "
            "the trials still queued were not run")


def _stop_workers(slots) -> None:
    """SIGTERM to every worker of the pool (each frees its slot and dies)."""
    for i in range(0, len(slots), 2):
        if slots[i]:
            try:
                os.kill(slots[i], signal.SIGTERM)
            except ProcessLookupError:
                pass


def summary(model: Model, done: Done) -> str:
    """One line for a finished trial: its values, its table, the final coordinates."""
    coordinates = [c.name for c in model.columns if c.expr in set(model.coordinates)]
    times = [c.name for c in model.columns if c.expr == TIME]
    line = f"{done.trial.describe()}: {done.rows} rows -> {done.files[0]}"
    if times:
        line += f"; at {times[0]} = {done.last[times[0]]:g}"
    if coordinates:
        line += ": " + ", ".join(f"{name} = {done.last[name]:.6g}" for name in coordinates)
    return line
