"""Whipple's bicycle (J. Moore's Whipple.al, AUTOZ ON, nonholonomic, linearized by its own
``aMat[i,j] = D(qi', qj)``) against Meijaard et al. (2007), Table 2, and the AUTOZ rules
on a small system worked by hand."""

import numpy as np
import pytest
import sympy as sp
from conftest import ROOT
from scipy.optimize import brentq
from sympy.physics.vector import dynamicsymbols

from alrun import api
from alrun.backends.linearize import evaluate, linearize
from alrun.language.syntax import parse
from alrun.mechanics.evaluate import Evaluator

WHIPPLE = ROOT.parent / "shared" / "corpus-real" / "autolevtoolkit" / "Whipple.al"
#: Roll, steer, roll rate, steer rate: aMat's rows and columns 4, 7, 9, 11 (1-based).
REDUCED = [3, 6, 8, 10]
#: Meijaard et al. (2007), Table 2, v = 5 m/s.
AT_FIVE = [-14.07838969279820, -0.77534188219585 + 4.46486771378823j,
           -0.77534188219585 - 4.46486771378823j, -0.32286642900409]
WEAVE, CAPSIZE = 4.29238253634111, 6.02426201538837


@pytest.fixture(scope="module")
def whipple():
    if not WHIPPLE.exists():
        pytest.skip(f"Whipple.al is not in {WHIPPLE.parent} (the shared real corpus)")
    return api.load(WHIPPLE)


def reduced_eigenvalues(model, amat, v):
    values = {"v": v, "u6": -v / 0.3}
    a = evaluate(model, list(amat), values).real.reshape(amat.shape)
    return np.linalg.eigvals(a[np.ix_(REDUCED, REDUCED)])


def test_whipple_eigenvalues_at_five_metres_per_second(whipple):
    amat = whipple.workspace.values["amat"]
    assert amat.shape == (11, 11)
    found = sorted(reduced_eigenvalues(whipple, amat, 5.0), key=lambda z: (z.real, z.imag))
    expected = sorted(AT_FIVE, key=lambda z: (z.real, z.imag))
    assert np.allclose(found, expected, rtol=0, atol=1e-10)


def test_whipple_weave_and_capsize_speeds(whipple):
    amat = whipple.workspace.values["amat"]

    def weave(v):  # the real part of the oscillating pair
        e = reduced_eigenvalues(whipple, amat, v)
        return max(z.real for z in e if abs(z.imag) > 1e-9)

    def capsize(v):  # the real eigenvalue nearest zero
        e = reduced_eigenvalues(whipple, amat, v)
        return max(z.real for z in e if abs(z.imag) < 1e-9)

    assert abs(brentq(weave, 3.0, 5.0, xtol=1e-13) - WEAVE) < 1e-8
    assert abs(brentq(capsize, 5.5, 6.5, xtol=1e-13) - CAPSIZE) < 1e-8


def test_linearize_api_agrees_with_the_scripts_own_amat(whipple):
    """The complex-step A of ``linearize`` is the script's ``D(q', q)`` matrix."""
    amat = whipple.workspace.values["amat"]
    values = {"v": 5.0, "u6": -5.0 / 0.3}
    script = evaluate(whipple, list(amat), values).real.reshape(amat.shape)
    linear = linearize(whipple, values, inputs=["Tphi", "Tdelta"])
    assert linear.states == ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8", "u4", "u6", "u7"]
    assert np.allclose(linear.A, script, rtol=1e-9, atol=1e-9)
    bmat = whipple.workspace.values["bmat"]
    b = evaluate(whipple, list(bmat), values).real.reshape(bmat.shape)
    assert np.allclose(linear.B, b, rtol=1e-9, atol=1e-9)


# ------------------------------------------------------------ AUTOZ, by hand
def run(text):
    evaluator = Evaluator()
    evaluator.run(parse(text, "t.al"))
    return evaluator


def written_out(zees, expr):
    """``expr`` with every z replaced by its definition, recursively."""
    return sp.S(expr).xreplace({z: written_out(zees, zees.definition(z.number))
                                for z in sp.S(expr).atoms(zees.Z)})


def test_autoz_names_sums_and_differentiates_through_them_by_the_chain_rule():
    ev = run("AUTOZ ON\nVARIABLES q\nCONSTANTS a, b\nE = (a + SIN(q))*(b + COS(q))\n"
             "F = D(E, q)\nG = D(F, q)\n")
    q = dynamicsymbols("q")
    a, b = sp.symbols("a b")
    got = {r.name: r.value for r in ev.results}
    e = (a + sp.sin(q)) * (b + sp.cos(q))
    assert got["E"] == e  # an assignment is kept as written; D() names its result
    assert got["F"].atoms(ev.ws.zees.Z) and got["G"].atoms(ev.ws.zees.Z)
    assert sp.simplify(written_out(ev.ws.zees, got["F"]) - e.diff(q)) == 0
    assert sp.simplify(written_out(ev.ws.zees, got["G"]) - e.diff(q, 2)) == 0
    names = [r.name for r in ev.results]
    assert names.index("E") < names.index("z1") < names.index("F")  # z's echoed first
    assert set(names) - {"E", "F", "G"} == {f"z{k}" for k in range(1, len(ev.ws.zees) + 1)}


def test_autoz_constrain_solves_without_a_determinant_and_the_rates_follow():
    """A rolling disc's two contact constraints: u1 = r*cos(q3)*u3, u2 = r*sin(q3)*u3,
    with a pivot (cos(q3)) that vanishes nowhere at the sample points."""
    ev = run("AUTOZ ON\nNEWTONIAN N\nVARIABLES q{3}'\nMOTIONVARIABLES' u{3}'\n"
             "CONSTANTS r\nq1' = u1\nq2' = u2\nq3' = u3\n"
             "DEP[1] = COS(q3)*u1 + SIN(q3)*u2 - r*u3\n"
             "DEP[2] = -SIN(q3)*u1 + COS(q3)*u2\nCONSTRAIN(DEP[u1, u2])\n"
             "X = D(q1', q3)\n")
    q3, u3 = dynamicsymbols("q3 u3")
    r = sp.Symbol("r")
    u1, u2 = dynamicsymbols("u1 u2")
    dep = ev.ws.dependent
    assert sp.simplify(written_out(ev.ws.zees, dep[u1]) - r * sp.cos(q3) * u3) == 0
    assert sp.simplify(written_out(ev.ws.zees, dep[u2]) - r * sp.sin(q3) * u3) == 0
    rate = written_out(ev.ws.zees, dep[u1.diff()])
    expected = sp.diff(r * sp.cos(q3) * u3, dynamicsymbols._t).subs(q3.diff(), u3)
    assert sp.simplify(rate - expected) == 0
    x = {r.name: r.value for r in ev.results}["X"]
    assert sp.simplify(written_out(ev.ws.zees, x) + r * sp.sin(q3) * u3) == 0
