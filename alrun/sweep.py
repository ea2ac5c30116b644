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
import sys
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass

from .api import Outputs, check_overrides, save
from .backends.numeric import Numeric, compile_model
from .backends.simulate import Run, resolve_inputs, run
from .errors import AlrunError
from .model import TIME, Model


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
    run: Run | None = None  # the run itself, when plotting (for the sweep's overlays)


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
            result = run(self.model, inputs, self.numeric, dense=self.outputs.plot)
            changes = {**trial.overrides, **trial.values}
            files = save(self.model, result, self.outputs, trial.stem, self.script, changes)
        except AlrunError as error:
            raise type(error)(f"trial {trial.describe()}: {error.message}", error.loc) from None
        last = dict(zip(result.names, result.rows[-1].tolist()))
        return Done(trial, files, len(result.rows), last, time.perf_counter() - start,
                    result if self.outputs.plot else None)


_worker: _Worker | None = None  # the worker of this process, in a pool


def _start(*args) -> None:
    global _worker
    _worker = _Worker(*args)


def _call(trial: Trial) -> Done:
    return _worker(trial)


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
    failing trial stops the rest and its error is raised, naming the trial.
    """
    jobs = min(jobs or default_jobs(), len(planned))
    outputs = outputs or Outputs()
    model = dataclasses.replace(model, workspace=None)  # the workers need only the equations
    if jobs <= 1:
        worker = _Worker(model, None, outputs, script)
        results = []
        for trial in planned:
            results.append(worker(trial))
            if finished:
                finished(len(results))
        return results
    context = _context()
    numeric = compile_model(model) if context.get_start_method() == "fork" else None
    results = {}
    with ProcessPoolExecutor(jobs, mp_context=context, initializer=_start,
                             initargs=(model, numeric, outputs, script)) as pool:
        futures = {pool.submit(_call, trial): index for index, trial in enumerate(planned)}
        try:
            for future in as_completed(futures):
                results[futures[future]] = future.result()
                if finished:
                    finished(len(results))
        except BaseException:
            pool.shutdown(cancel_futures=True)
            raise
    return [results[index] for index in range(len(planned))]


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
