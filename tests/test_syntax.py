"""The grammar and the statement objects it builds."""

from fractions import Fraction

import pytest
from conftest import PROJECT2

from alrun.errors import AlrunError, format_error
from alrun.language import statements as st
from alrun.language.syntax import parse, parse_expression


def one(text):
    (statement,) = parse(text, "t.al").statements
    return statement


def test_project2_parses_into_its_statements():
    script = parse(PROJECT2.read_text(), "project2.al")
    kinds = [type(s).__name__ for s in script.statements]
    assert len(script.statements) == 57  # 66 lines, 10 of them comments, one with two statements
    assert kinds.count("Declaration") == 6
    assert kinds[-6:] == ["UnitsStatement", "InputStatement", "InputStatement",
                          "InputStatement", "OutputStatement", "CodeStatement"]
    assert script.statements[-1].filename == "project2.m"


def test_keywords_and_names_ignore_case():
    a, b = parse("newtonian a\nNEWTONIAN A", "t.al").statements
    assert a.keyword == b.keyword == "newtonian"
    assert one("Bodies B,C").keyword == "bodies"


def test_declarations_with_primes_ranges_signs_and_values():
    decl = one("CONSTANTS F = 3, S2+, S4-, K{4}, P{1:2,1:3}")
    f, s2, s4, k, p = decl.items
    assert f.value == st.Number(None, Fraction(3), "3")
    assert (s2.sign, s4.sign) == ("+", "-")
    assert k.ranges == [(1, 4)]
    assert p.ranges == [(1, 2), (1, 3)]
    motion = one("MOTIONVARIABLES' u{3}'")
    assert motion.primed and motion.items[0].primes == 1


def test_two_statements_on_one_line_keep_their_columns():
    first, second = parse("q1' = u1; q2' = u2", "t.al").statements
    assert first.target == st.Name(None, "q1", 1)
    assert (second.loc.line, second.loc.column) == (1, 11)


def test_operator_precedence_and_unary_minus():
    expr = parse_expression("-a^2*b + c/d")
    assert isinstance(expr, st.BinOp) and expr.op == "+"
    product = expr.left
    assert product.op == "*" and isinstance(product.left, st.Neg)
    assert product.left.operand.op == "^"


def test_vectors_dyadics_and_zero_vector():
    expr = parse_expression("V_J_A> + 0> + b3>")
    assert expr.right == st.VectorName(None, "b3")
    assert expr.left.right == st.VectorName(None, "0")
    assert parse_expression("I_B_BO>> + 1>>").right == st.DyadicName(None, "1")


def test_matrix_index_and_calls():
    m = parse_expression("[a, b; c, d]")
    assert [[x.name for x in row] for row in m.rows] == [["a", "b"], ["c", "d"]]
    index = parse_expression("zero[1]")
    assert index.base == st.Name(None, "zero") and index.args[0].value == 1
    call = parse_expression("SIMPROT(B,A,3,q1)")
    assert call.name == "SIMPROT" and len(call.args) == 4


def test_pair_forms_parse_as_point_slash_point():
    call = one("FORCE(P/Q, F>)").expr
    assert call.args[0] == st.BinOp(None, "/", st.Name(None, "P"), st.Name(None, "Q"))


def test_units_input_output_code():
    units = one("units g=m/sec^2, TB = N*m")
    assert [(n, u) for n, _, u in units.items] == [("g", "m/sec^2"), ("TB", "N*m")]
    item = one("INPUT THETA = 90 DEG").items[0]
    assert (item.name, item.value.value, item.unit) == ("THETA", 90, "DEG")
    code = one("code dynamics() project2.m,subs")
    assert (code.kind, code.filename, code.options) == ("dynamics", "project2.m", ["subs"])


def test_numbers_are_exact_fractions():
    assert parse_expression("1.0E-07").value == Fraction(1, 10**7)
    assert parse_expression(".1").value == Fraction(1, 10)


def test_comments_and_continuation_lines():
    script = parse("% a comment\nE = A + &\n B % tail\n", "t.al")
    (assign,) = script.statements
    assert assign.value.right == st.Name(None, "B")


def test_syntax_error_names_file_line_column_with_caret():
    text = "NEWTONIAN A\nSIMPROT(B,A,3,q1\n"
    with pytest.raises(AlrunError) as caught:
        parse(text, "bad.al")
    message = format_error(caught.value, text)
    assert message.startswith("bad.al:2:")
    assert "error:" in message
    assert message.splitlines()[1].strip() == "SIMPROT(B,A,3,q1"
    assert message.splitlines()[2].strip() == "^"


def test_a_trailing_comma_continues_the_list_on_the_next_line():
    """The report's appendix copy wraps its UNITS statement after a comma."""
    (units,) = parse("units g=m/sec^2,la=m, mlC=kg,\nt=sec,q1=deg\n", "t.al").statements
    assert [name for name, _, _ in units.items] == ["g", "la", "mlC", "t", "q1"]
