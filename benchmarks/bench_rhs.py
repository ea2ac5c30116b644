"""Time one right-hand-side evaluation of project2: emitted, hand-written, alrun's own.

    python3 benchmarks/bench_rhs.py

The hand-written function is the ``COEF``/``RHS`` lines of Autolev's ``project2.m``
in plain Python (``math.sin``, an explicit 2x2 solve).  Target: the emitted
``derivatives`` at most 1.5x the hand-written one.  Run by hand; not a test.
"""

import importlib.util
import math
import sys
import tempfile
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # this checkout's alrun, without installing it


def hand_written(t, state, constants):
    """project2.m's mdlDerivatives, line for line."""
    q1, q2, u1, u2 = state
    LA, LB, TB, TC, g, mLB, mLC = constants
    coef11 = -mLC*LA**2 - 0.5833333333333333*mLB*LA**2 - 0.3333333333333333*mLB*LB**2
    coef12 = -0.3333333333333333*LB*(LB*mLB-1.5*LA*mLC*math.cos(q2))
    coef21 = -0.3333333333333333*LB*(LB*mLB-1.5*LA*mLC*math.cos(q2))
    coef22 = -0.25*LB**2*(mLC+1.333333333333333*mLB)
    rhs1 = (TB + TC + g*LA*mLB*math.sin(q1) + g*mLC*(LA*math.sin(q1)+LB*math.sin(q1+q2))
            + 0.5*LA*LB*mLC*math.sin(q2)*u2**2)
    rhs2 = TC + g*LB*mLC*math.sin(q1+q2) + 0.5*LA*LB*mLC*math.sin(q2)*u1**2
    det = coef11*coef22 - coef12*coef21
    u2p = (coef11*rhs2-coef21*rhs1)/det
    u1p = (coef22*rhs1-coef12*rhs2)/det
    return [u1, u2, u1p, u2p]


def emitted_module(model, folder):
    from alrun import api

    path = api.write_program(model, "py", outdir=folder)
    spec = importlib.util.spec_from_file_location("project2_emitted", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def per_call(functions: dict, args, number=20000, repeat=15) -> dict:
    """The best time of one call of each function, in microseconds.

    The functions take turns, so a busy machine slows them alike.
    """
    best = dict.fromkeys(functions, float("inf"))
    for _ in range(repeat):
        for name, function in functions.items():
            seconds = timeit.timeit(lambda f=function: f(*args), number=number)
            best[name] = min(best[name], seconds / number * 1e6)
    return best


def main():
    from alrun import api
    from alrun.backends.numeric import compile_model
    from alrun.backends.simulate import resolve_inputs

    model = api.load(ROOT / "examples" / "project2.al")
    inputs = resolve_inputs(model)
    state = np.array([0.3, 0.7, 1.1, -0.4])
    with tempfile.TemporaryDirectory() as folder:
        emitted = emitted_module(model, folder).derivatives
    alruns = compile_model(model).rhs
    params = inputs.parameters
    check = np.asarray(hand_written(0.0, state, params))
    difference = np.max(np.abs(np.asarray(emitted(0.0, state, params)) - check) / np.abs(check))
    print(f"emitted vs hand-written at a test state: max relative difference {difference:.1e}")
    for label, y, p in [("state as solve_ivp passes it (ndarray)", state, params),
                        ("state and constants as lists of floats", list(state), list(params))]:
        times = per_call({"hand-written": hand_written, "emitted": emitted,
                          "alrun rhs": alruns}, (0.0, y, p))
        print(f"\n{label}:")
        for name, micro in times.items():
            ratio = micro / times["hand-written"]
            print(f"  {name:13s} {micro:8.2f} us/call  {ratio:5.2f}x hand-written")


if __name__ == "__main__":
    main()
