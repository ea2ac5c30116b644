"""alrun's Dormand-Prince takes SciPy's RK45 steps: same evaluations, same answers."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from alrun.backends.integrate import StepTooSmall, integrate
from alrun.backends.numeric import compile_model
from alrun.backends.simulate import resolve_inputs


def scipy_end(fun, t0, y0, t1, rtol, atol, max_step):
    solution = solve_ivp(fun, (t0, t1), y0, method="RK45", rtol=rtol, atol=atol,
                         max_step=max_step)
    assert solution.success
    return solution.y[:, -1], solution.nfev


@pytest.mark.parametrize("t0, t1", [(0.0, 0.1), (1.0, 1.1), (0.3, 0.0)])
def test_project2_interval_matches_solve_ivp(project2, t0, t1):
    inputs = resolve_inputs(project2)
    rhs, _ = compile_model(project2).bind(inputs.parameters)
    y0 = inputs.state + np.array([0.2, -0.1, 0.5, -0.3])
    t, y, calls = integrate(rhs, t0, y0.tolist(), t1, 1e-7, 1e-7, 0.1)
    expected, nfev = scipy_end(rhs, t0, y0, t1, 1e-7, 1e-7, 0.1)
    assert t == t1
    assert calls == nfev
    np.testing.assert_allclose(y, expected, rtol=1e-12, atol=1e-14)


def test_stiff_decay_with_rejections_matches_solve_ivp():
    def fun(t, y):
        return [-50.0 * (y[0] - math.cos(t)), y[0] - y[1]]

    _, y, calls = integrate(fun, 0.0, [0.0, 1.0], 2.0, 1e-6, 1e-9, math.inf)
    expected, nfev = scipy_end(fun, 0.0, [0.0, 1.0], 2.0, 1e-6, 1e-9, np.inf)
    assert calls == nfev
    np.testing.assert_allclose(y, expected, rtol=1e-12)


def test_exponential_is_accurate():
    _, y, _ = integrate(lambda t, y: [y[0]], 0.0, [1.0], 1.0, 1e-10, 1e-12, math.inf)
    assert y[0] == pytest.approx(math.e, rel=1e-9)


def test_a_blow_up_stops_with_a_step_too_small():
    def fun(t, y):
        return [1.0 / (1.0 - t)]

    with pytest.raises(StepTooSmall, match="too small at t = 1$"):  # (0.99999... as %g)
        integrate(fun, 0.0, [0.0], 2.0, 1e-8, 1e-10, math.inf)
    assert not solve_ivp(fun, (0.0, 2.0), [0.0], rtol=1e-8, atol=1e-10).success


def nlink_path():
    import sys

    from conftest import ROOT

    sys.path.insert(0, str(ROOT / "benchmarks"))
    import nlink

    return nlink


def test_outputs_keep_numpys_inf_and_nan():
    from alrun import api

    text = nlink_path().script(1).replace(
        "OUTPUT t, q1", "RATIO = 1/q1\nROOT = SQRT(q1 - 0.5)\nOUTPUT t, RATIO, ROOT")
    run = api.simulate(api.loads(text), tfinal=0.1, q1=0)
    assert math.isinf(run.column("RATIO")[0]) and math.isnan(run.column("ROOT")[0])


@pytest.mark.parametrize("overrides, message", [
    (["--set", "mLB=0", "--set", "mLC=0"], "error: the mass matrix is singular at t = 0\n"),
    (["--set", "g=1e300", "--set", "TB=1e300"],
     "error: numerical integration failed after t = 0: the numbers overflowed"),
])
def test_cli_reports_numeric_failures_without_a_traceback(tmp_path, overrides, message):
    from click.testing import CliRunner
    from conftest import PROJECT2, PROJECT2_WARNING

    from alrun.cli import main

    result = CliRunner().invoke(main, [str(PROJECT2), "--quiet", "--tfinal", "0.2",
                                       "--outdir", str(tmp_path), *overrides])
    assert result.exit_code == 1
    assert result.output.startswith(PROJECT2_WARNING + f"{PROJECT2}: {message}")
    assert "Traceback" not in result.output
