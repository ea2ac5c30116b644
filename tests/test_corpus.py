"""Every script written by others (SymPy's, in ../shared/corpus) parses and evaluates; a few
of the ruletests' results are checked against values worked by hand.  The tests skip when
../shared is absent; tests/test_own_corpus.py covers the same statements on a fresh clone."""

import pytest
import sympy as sp
from conftest import shared_script
from sympy.physics.vector import dynamicsymbols

from alrun import api

SCRIPTS = sorted([*(f"ruletest{n}.al" for n in range(1, 13)), "double_pendulum_with_responses.al",
                  *(f"pydy_{name}.al" for name in ("chaos_pendulum", "double_pendulum",
                                                   "mass_spring_damper", "non_min_pendulum"))])


def test_the_corpus_is_all_there():
    assert sorted(p.name for p in shared_script().glob("*.al")) == SCRIPTS


@pytest.fixture(scope="module")
def models():
    return {}


def load(name, cache):
    if name not in cache:
        cache[name] = api.load(shared_script(name))
    return cache[name]


@pytest.mark.parametrize("name", SCRIPTS)
def test_script_parses_and_evaluates(name, models):
    model = load(name, models)  # any AlrunError ("... is not supported yet") fails here
    assert model.results or model.workspace.definitions


def echoed(model, name):
    return [r.value for r in model.results if r.name == name]


def test_ruletest1_constants(models):
    model = load("ruletest1.al", models)
    a, s2, k2, k3 = (model.workspace.symbols[k] for k in ("a", "s2", "k2", "k3"))
    assert echoed(model, "E1") == [3 * a + s2 - sp.Rational(981, 100)]  # A*F + S2 - G
    assert echoed(model, "E2") == [9 + sp.Rational(981, 100) * k3 * k2]  # F^2 + K3*K2*G


def test_ruletest6_matrices(models):
    model = load("ruletest6.al", models)
    # det(M + I) = (l1 + 1)(l2 + 1) with l1 + l2 = 34, l1 l2 = -80 (M's other eigenvalues
    # are 0): -80 + 34 + 1 = -45; plus TRACE of the 2 x 2 identity: -43
    assert echoed(model, "E")[-1] == -43
    assert echoed(model, "F") == [7]  # ELEMENT(M, 2, 3)
    assert echoed(model, "A")[-1] == 4  # COLS(M)
    z = dynamicsymbols("Z")
    # E = Q1 + Q2 with Q1 = X^2 + Y^2, Q2 = X - Y at X = 2, Y = Z^2: 4 + Z^4 + 2 - Z^2
    assert echoed(model, "A")[3] == z**4 - z**2 + 6


def test_ruletest7_functions(models):
    model = load("ruletest7.al", models)
    assert echoed(model, "A")[0] == 4  # ABS(-1) + INT(1.5) + ROUND(1.9)
    assert echoed(model, "AM")[0] == sp.Matrix([[2, 3], [1, 1]])  # COEF([E1;E2], [X,Y])
    assert echoed(model, "D")[0] == 5 * sp.sqrt(14)  # MAG(2 V1>) + MAG(3 V1>), |V1>| = sqrt 14


def test_ruletest10_solve_and_rhs(models):
    model = load("ruletest10.al", models)
    assert echoed(model, "RHS_Y") == [0]  # A X + B Y = 0, 2 A X - 3 B Y = 0: X = Y = 0
    values = sorted(float(v) for v in model.workspace.values["eigvalue"])
    assert values == pytest.approx([-2.0, 3.0], abs=1e-12)  # of [1, 2; 3, 0]


def test_ruletest8_centre_of_mass(models):
    model = load("ruletest8.al", models)
    ws = model.workspace
    m1, m2, mr, c1, c2, c3 = (ws.symbols[k] for k in ("m1", "m2", "mr", "c1", "c2", "c3"))
    a = ws.frames["a"]
    first = echoed(model, "B>")[0]  # CM(O): P1, P2, RO at -C1 a1, -C2 a2, -C3 a3 from O
    expected = -(m1 * c1 * a.x + m2 * c2 * a.y + mr * c3 * a.z) / (m1 + m2 + mr)
    assert all(sp.simplify(e) == 0 for e in (first - expected).to_matrix(a))

