"""The four pydy scripts simulate to the same physics as models written directly.

Each independent model below is built with ``sympy.physics.mechanics.KanesMethod``
from the system's description (not through alrun), integrated with DOP853 at
rtol 1e-10 / atol 1e-12, and compared with alrun's table at a few times.  alrun runs
with each script's own integrator settings (Autolev's RELERR 1e-7, ABSERR 1e-8), so
the tolerance is 1e-5 (absolute, on angles in radians, lengths and speeds).
"""

import numpy as np
import pytest
import sympy as sp
import sympy.physics.mechanics as me
from conftest import shared_script
from helpers import integrate

from alrun import api
from alrun.errors import AlrunError

TIMES = [0.5, 1.0, 2.0]
TOL = 1e-5


def alrun_rows(script, times, **overrides):
    model = api.load(shared_script(script))
    run = api.simulate(model, tfinal=max(times), **overrides)
    t = run.column("t")
    picks = [int(np.argmin(abs(t - time))) for time in times]
    assert np.allclose(t[picks], times)
    return model, run, run.rows[picks]


def test_double_pendulum():
    q1, q2, u1, u2 = me.dynamicsymbols("q1 q2 u1 u2")
    l, m, g = sp.symbols("l m g")
    n = me.ReferenceFrame("n")
    a = n.orientnew("a", "Axis", [q1, n.z])
    b = n.orientnew("b", "Axis", [q2, n.z])
    a.set_ang_vel(n, u1 * n.z)
    b.set_ang_vel(n, u2 * n.z)
    o = me.Point("o")
    o.set_vel(n, 0)
    p = o.locatenew("p", l * a.x)
    r = p.locatenew("r", l * b.x)
    p.v2pt_theory(o, n, a)
    r.v2pt_theory(p, n, b)
    bodies = [me.Particle("pp", p, m), me.Particle("pr", r, m)]
    kane = me.KanesMethod(n, [q1, q2], [u1, u2], kd_eqs=[q1.diff() - u1, q2.diff() - u2])
    kane.kanes_equations(bodies, [(p, m * g * n.x), (r, m * g * n.x)])
    expected = integrate(kane, {l: 1, m: 1, g: 9.81}, [0.1, 0.2, 0, 0], TIMES)
    model, run, rows = alrun_rows("pydy_double_pendulum.al", TIMES)
    assert run.names == ["t", "Q1", "Q2", "U1", "U2"]
    assert model.name == "some_filename"  # CODE DYNAMICS() some_filename.c -> some_filename.1
    np.testing.assert_allclose(rows[:, 1:], expected, atol=TOL)


def test_chaos_pendulum_second_order_declarations():
    theta, phi, omega, alpha = me.dynamicsymbols("theta phi omega alpha")
    g, lb, w, h, ma, mb = sp.symbols("g lb w h ma mb")
    la = (lb - h / 2) / 2
    n = me.ReferenceFrame("n")
    a = n.orientnew("a", "Axis", [theta, n.y])
    b = a.orientnew("b", "Axis", [phi, a.z])
    a.set_ang_vel(n, omega * n.y)
    b.set_ang_vel(a, alpha * a.z)
    o = me.Point("o")
    o.set_vel(n, 0)
    ao, bo = o.locatenew("ao", la * a.z), o.locatenew("bo", lb * a.z)
    ao.v2pt_theory(o, n, a)
    bo.v2pt_theory(o, n, a)
    ia = me.inertia(a, ma * (2 * la) ** 2 / 12, ma * (2 * la) ** 2 / 12, 0)
    ib = me.inertia(b, mb * h**2 / 12, mb * (w**2 + h**2) / 12, mb * w**2 / 12)
    bodies = [me.RigidBody("A", ao, a, ma, (ia, ao)), me.RigidBody("B", bo, b, mb, (ib, bo))]
    kane = me.KanesMethod(n, [theta, phi], [omega, alpha],
                          kd_eqs=[theta.diff() - omega, phi.diff() - alpha])
    kane.kanes_equations(bodies, [(ao, ma * g * n.z), (bo, mb * g * n.z)])
    values = {lb: 0.2, h: 0.1, w: 0.2, ma: 0.01, mb: 0.1, g: 9.81}
    expected = integrate(kane, values, [np.pi / 2, np.radians(0.5), 0, 0], TIMES)
    _, run, rows = alrun_rows("pydy_chaos_pendulum.al", TIMES)
    assert run.names == ["t", "THETA", "PHI", "OMEGA", "ALPHA"]
    np.testing.assert_allclose(rows[:, 1:], expected, atol=TOL)  # THETA = 90 DEG arrived


def test_mass_spring_damper_with_a_time_function():
    x, v = me.dynamicsymbols("x v")
    m, k, b, g, o = sp.symbols("m k b g o")
    t = me.dynamicsymbols._t
    ceiling = me.ReferenceFrame("ceiling")
    block = me.Point("block")
    block.set_vel(ceiling, v * ceiling.x)
    load = (m * g - k * x - b * v + o * sp.sin(t)) * ceiling.x
    kane = me.KanesMethod(ceiling, [x], [v], kd_eqs=[x.diff() - v])
    kane.kanes_equations([me.Particle("p", block, m)], [(block, load)])
    values = {m: 1.0, k: 1.0, b: 0.2, g: 9.8, o: 2}
    expected = integrate(kane, values, [0.1, -1.0], TIMES)
    model, run, rows = alrun_rows("pydy_mass_spring_damper.al", TIMES)
    assert run.names == ["t", "POSITION", "SPEED"]
    assert "O" in [str(p.func) for p in model.parameters if not p.is_Symbol]  # O(t), INPUT O=2
    np.testing.assert_allclose(rows[:, 1:], expected, atol=TOL)


def test_non_minimal_pendulum_with_a_velocity_constraint():
    """The script assigns V_P_N> = DT(P_P_PN>, N), the negative of P's velocity; Autolev
    takes it as given.  That flips FR() and leaves FRSTAR(), so it is the physical
    pendulum under gravity -G*N1>: the independent model is that pendulum.  The script has
    no INPUT, so the test gives L, M, G and a start on the circle near the bottom."""
    q1, q2, u1, u2 = me.dynamicsymbols("q1 q2 u1 u2")
    length, m, g = sp.symbols("l m g")
    n = me.ReferenceFrame("n")
    pn = me.Point("pn")
    pn.set_vel(n, 0)
    p = pn.locatenew("p", q1 * n.x + q2 * n.y)
    p.set_vel(n, u1 * n.x + u2 * n.y)
    kane = me.KanesMethod(n, [q1, q2], [u2], u_dependent=[u1],
                          kd_eqs=[q1.diff() - u1, q2.diff() - u2],
                          velocity_constraints=[q1 * u1 + q2 * u2])
    kane.kanes_equations([me.Particle("pp", p, m)], [(p, -m * g * n.x)])
    start = {"Q1": -np.sqrt(1 - 0.2**2), "Q2": 0.2, "Q2'": 0.3}
    y0 = [start["Q1"], 0.2, 0.3, -0.2 * 0.3 / start["Q1"]]
    expected = integrate(kane, {length: 1, m: 1, g: 9.81}, y0, TIMES)
    model, run, rows = alrun_rows("pydy_non_min_pendulum.al", TIMES, L=1, M=1, G=9.81,
                                  INTEGSTP=0.01, **start)
    assert run.names == ["t", "Q1", "Q2", "Q2'"]
    np.testing.assert_allclose(rows[:, 1:], expected[:, :3], atol=TOL)
    # ZERO[2] = CONFIG[1] is the configuration constraint MAG(P_P_PN>) - L: kept, = 0.
    (constraint,) = model.constraints
    radius = np.hypot(rows[:, 1], rows[:, 2])
    np.testing.assert_allclose(radius, 1.0, atol=TOL)
    q1a, q2a = (s for s in model.states[:2])
    assert sp.simplify(constraint - (sp.sqrt(q1a**2 + q2a**2) - sp.Symbol("L"))) == 0


def test_code_dynamics_to_c_runs_in_python_and_says_so(tmp_path):
    from click.testing import CliRunner

    from alrun.cli import main

    result = CliRunner().invoke(main, [str(shared_script("pydy_double_pendulum.al")),
                                       "--tfinal", "0.05", "--outdir", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert result.stderr.startswith("CODE DYNAMICS() some_filename.c: alrun ran the dynamics "
                                    "with its Python back end instead of writing some_filename.c")
    assert (tmp_path / "some_filename.1").exists()
    assert not (tmp_path / "some_filename.c").exists()


def test_non_minimal_pendulum_without_inputs_is_an_error_not_nans():
    model = api.load(shared_script("pydy_non_min_pendulum.al"))  # it has no INPUT: Q1 = 0
    with pytest.raises(AlrunError, match="not finite at the initial state") as caught:
        api.simulate(model, tfinal=0.1)
    assert "Q1" in caught.value.message


def test_a_start_off_the_configuration_constraint_is_reported():
    from alrun.backends.simulate import resolve_inputs, violated_constraints

    model = api.load(shared_script("pydy_non_min_pendulum.al"))
    on = resolve_inputs(model, {"l": 1, "m": 1, "g": 9.81, "q1": 0.6, "q2": 0.8})
    assert violated_constraints(model, on) == []
    off = resolve_inputs(model, {"l": 1, "m": 1, "g": 9.81, "q1": 0.6, "q2": 0.6})
    ((_, residual),) = violated_constraints(model, off)
    assert residual == pytest.approx(np.hypot(0.6, 0.6) - 1)  # MAG(P_P_PN>) - L


def test_a_constraint_with_an_undefined_rate_is_not_checked():
    """Found by the fuzz hunt: it used to crash inside the start-of-run check."""
    from alrun import api
    from alrun.backends.simulate import resolve_inputs, violated_constraints

    text = "VARIABLES Z'\n" + shared_script("pydy_non_min_pendulum.al").read_text().replace(
        "CONFIG[1]=F_C", "CONFIG[1]=F_C + Z'")
    model = api.loads(text, "mutated.al")
    inputs = resolve_inputs(model, {"l": 1, "m": 1, "g": 9.81, "q1": 1, "q2": 0})
    assert violated_constraints(model, inputs) == []
