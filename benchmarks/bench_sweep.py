"""How to run sweep trials: serially, on forked workers, on spawned workers (run by hand).

    python3 benchmarks/bench_sweep.py [--plot]

Derives project2 once, then runs the report's four Table 7 trials (0.5 s each) every way.
Forked workers inherit the compiled functions; spawned ones import alrun and compile.
"""

import multiprocessing
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import alrun
from alrun import sweep
from alrun.api import Outputs

BASE = {"TFINAL": 0.5, "LA": 1, "LB": 1, "mLB": 1, "mLC": 1, "q1": 0, "q2": 0}


def main():
    plot = "--plot" in sys.argv
    start = time.perf_counter()
    model = alrun.load(Path(__file__).resolve().parent.parent / "examples" / "project2.al")
    print(f"derive once: {time.perf_counter() - start:.2f} s")
    planned = sweep.trials(model, {"TB": [-10, -20], "TC": [-10, -20]}, BASE)
    ways = [("serial", 1, None), ("fork, 2 jobs", 2, "fork"), ("spawn, 2 jobs", 2, "spawn")]
    for label, jobs, method in ways:
        if method:
            sweep._context = lambda method=method: multiprocessing.get_context(method)
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            sweep.run_trials(model, planned, Outputs(folder, plot=plot), jobs=jobs)
            print(f"{label}{' with plots' if plot else ''}: {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
