"""Evaluator rules, each checked against a hand-derived value."""

import pytest
import sympy as sp
from sympy.physics.vector import dynamicsymbols

from alrun.errors import AlrunError
from alrun.language.syntax import parse
from alrun.mechanics.evaluate import Evaluator

t = dynamicsymbols._t


def run(text):
    evaluator = Evaluator()
    evaluator.run(parse(text, "t.al"))
    return evaluator


def results(text):
    return {r.name: r.value for r in run(text).results}


ARM = """NEWTONIAN A
BODIES B
POINTS O
VARIABLES q1'
MOTIONVARIABLES' u1'
q1' = u1
SIMPROT(B,A,3,q1)
"""


def test_simprot_echoes_the_direction_cosines_f_g():
    dcm = results(ARM)["B_A"]
    q1 = dynamicsymbols("q1")
    assert dcm == sp.Matrix([[sp.cos(q1), -sp.sin(q1), 0], [sp.sin(q1), sp.cos(q1), 0], [0, 0, 1]])


def test_simprot_axis_must_be_one_two_or_three():
    with pytest.raises(AlrunError, match="axis") as caught:
        run("FRAMES A, B\nVARIABLES q\nSIMPROT(A,B,4,q)")
    assert caught.value.loc.line == 3


def test_angular_velocity_comes_from_the_rotation_with_kinematical_equations():
    ev = run(ARM + "W> = W_B_A>\nALF> = ALF_B_A>\n")
    u1 = dynamicsymbols("u1")
    b = ev.ws.frames["b"]
    assert results_of(ev)["W>"] == -u1 * b.z
    assert results_of(ev)["ALF>"] == -u1.diff(t) * b.z


def results_of(ev):
    return {r.name: r.value for r in ev.results}


def test_v2pts_and_a2pts():
    ev = run(ARM + "CONSTANTS L\nV_O_A> = 0>\nA_O_A> = 0>\nP_O_BO> = L*B2>\n"
             "V2PTS(A,B,O,BO)\nA2PTS(A,B,O,BO)\n")
    out = results_of(ev)
    u1, L, b = dynamicsymbols("u1"), sp.Symbol("L"), ev.ws.frames["b"]
    assert out["V_BO_A>"] == L * u1 * b.x
    assert (out["A_BO_A>"] - (L * u1.diff(t) * b.x - L * u1**2 * b.y)).simplify() == 0 * b.x


def test_assigned_velocity_is_taken_as_given():
    ev = run(ARM + "CONSTANTS L\nPOINTS J\nV_J_A> = 7*L*u1*B1>\nX> = V_J_A>\n")
    assert results_of(ev)["X>"] == 7 * sp.Symbol("L") * dynamicsymbols("u1") * ev.ws.frames["b"].x


def test_express_statement_reexpresses_and_echoes():
    ev = run(ARM + "CONSTANTS L\nR> = L*B1>\nEXPRESS(R>, A)\n")
    q1, L, a = dynamicsymbols("q1"), sp.Symbol("L"), ev.ws.frames["a"]
    expressed = ev.results[-1].value
    assert ev.results[-1].name == "R>"
    assert expressed.to_matrix(a) == sp.Matrix([L * sp.cos(q1), -L * sp.sin(q1), 0])


def test_mass_declares_its_constant_and_inertia_is_central():
    ev = run("NEWTONIAN N\nBODIES B\nMASS B=mB\nINERTIA B, I1, I2, I3\n")
    assert ev.ws.kinds["mb"] == "constant"
    b = ev.ws.frames["b"]
    I1, I2, I3 = sp.symbols("I1 I2 I3")
    assert ev.results[-1].name == "I_B_BO>>"
    assert ev.results[-1].value == I1 * (b.x | b.x) + I2 * (b.y | b.y) + I3 * (b.z | b.z)


def test_forces_accumulate_and_pairs_are_equal_and_opposite():
    ev = run("NEWTONIAN N\nPOINTS P, Q\nCONSTANTS F\nFORCE(P, F*N1>)\nFORCE(P, F*N2>)\n"
             "FORCE(P/Q, N3>)\n")
    n = ev.ws.frames["n"]
    F = sp.Symbol("F")
    assert ev.results[1].value == F * n.x + F * n.y
    assert ev.ws.forces["p"] == F * n.x + F * n.y - n.z
    assert ev.ws.forces["q"] == n.z


def test_kane_for_a_particle_on_a_spring():
    ev = run("NEWTONIAN N\nPARTICLES P\nPOINTS O\nCONSTANTS m, k\nVARIABLES x'\n"
             "MOTIONVARIABLES' v'\nx' = v\nV_O_N> = 0>\nP_O_P> = x*N1>\nV_P_N> = v*N1>\n"
             "MASS P=m\nFORCE(P, -k*x*N1>)\nKANE()\n")
    m, k = sp.symbols("m k")
    x, v = dynamicsymbols("x v")
    assert ev.results[-1].name == "ZERO[1]"
    assert sp.simplify(ev.results[-1].value - (-k * x - m * v.diff(t))) == 0


def test_names_ignore_case_and_keep_first_spelling():
    ev = run("CONSTANTS mLB\nE = MLB + mlb\n")
    assert ev.results[-1].value == 2 * sp.Symbol("mLB")


def test_undeclared_name_is_an_error_on_its_line():
    with pytest.raises(AlrunError, match="Q is not declared") as caught:
        run("CONSTANTS A\nE = A + Q\n")
    assert (caught.value.loc.line, caught.value.loc.column) == (2, 9)


def test_scalar_plus_vector_is_refused():
    with pytest.raises(AlrunError, match="cannot add a scalar and a vector"):
        run("NEWTONIAN N\nCONSTANTS A\nE> = A + N1>\n")


def test_prime_on_a_constant_is_refused():
    with pytest.raises(AlrunError, match="prime"):
        run("CONSTANTS A\nA' = 3\n")


def test_fr_needs_motion_variables():
    with pytest.raises(AlrunError, match="motion variables"):
        run("NEWTONIAN N\nZ = FR()\n")


def test_newtonian_origin_is_a_point_and_positions_chain_through_defined_ones():
    """``NEWTONIAN N`` declares ``NO``, fixed in N; ``P_NO_CO>`` is the sum along the
    assigned ``P_NO_DO>`` and ``P_DO_CO>`` (Whipple.al's chain), and ``V_CO_N>`` its rate."""
    ev = run("NEWTONIAN N\nBODIES C, D\nVARIABLES q1', q2'\nCONSTANTS L, R\n"
             "SIMPROT(N,C,3,q2)\nP_NO_DO> = q1*N1> - R*N3>\nP_DO_CO> = L*C1>\n"
             "P> = P_NO_CO>\nV> = DT(P_NO_CO>, N)\nW> = V_CO_N>\nZ> = V_NO_N>\n"
             "Q> = P_CO_NO>\n")
    q1, q2 = dynamicsymbols("q1 q2")
    n, c = ev.ws.frames["n"], ev.ws.frames["c"]
    got = results_of(ev)
    L, R = sp.symbols("L R")
    assert got["P>"] == q1 * n.x - R * n.z + L * c.x
    expected = q1.diff(t) * n.x + L * q2.diff(t) * c.y
    assert (got["V>"] - expected).express(n).simplify() == 0
    assert (got["W>"] - expected).express(n).simplify() == 0
    assert got["Z>"] == 0
    assert (got["Q>"] + got["P>"]).express(n).simplify() == 0
    assert ev.ws.kind("no") == "point" and not ev.ws.notes


def test_code_algebraic_with_no_equations_names_the_program_only():
    """``CODE ALGEBRAIC() F.m`` (Whipple.al): Autolev's program evaluates the OUTPUT and
    ENCODE quantities at the inputs; there is nothing to solve."""
    ev = run("CONSTANTS a\nX = 2*a\nCODE ALGEBRAIC() prog.m\n")
    assert ev.ws.code[:2] == ("algebraic", "prog.m") and ev.ws.algebraic == ("algebraic", [], [])
