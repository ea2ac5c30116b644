"""Test helpers: read Autolev expressions (transcript lines, MATLAB lines) into SymPy."""

from pathlib import Path

import sympy as sp

from alrun.language.syntax import parse_expression
from alrun.mechanics.evaluate import Evaluator


class PrintedNumbers(Evaluator):
    """Reads printed decimals (``0.3333333``) as the nearby simple fraction (1/3)."""

    def __init__(self, workspace, tolerance):
        super().__init__(workspace)
        self.tolerance = tolerance

    def expr_Number(self, node):
        simple = node.value.limit_denominator(1000)
        if abs(simple - node.value) <= self.tolerance * abs(node.value):
            return sp.Rational(simple.numerator, simple.denominator)
        return super().expr_Number(node)


def read_expression(text: str, workspace, tolerance: float = 1e-6):
    """Parse Autolev/MATLAB ``text`` with alrun's own grammar, in ``workspace``'s names."""
    return PrintedNumbers(workspace, tolerance).expr(parse_expression(text))


def symbolically_equal(a, b) -> bool:
    return sp.simplify(sp.expand_trig(sp.expand(a - b))) == 0


def transcript_results(path):
    """{number: (name, expression text)} for every ``-> (n) name = expr`` line."""
    results = {}
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        if line.startswith("-> ("):
            number, rest = line[4:].split(")", 1)
            name, expr = rest.split("=", 1)
            results[int(number)] = (name.strip(), expr.strip())
    return results
