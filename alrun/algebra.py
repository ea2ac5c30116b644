"""SymPy helpers that every stage shares (the evaluator, the code generator, the printer).

``fold`` is Autolev's habit of keeping trigonometric entries short: Kane's method leaves
sums like ``L*sin(q)**2 + L*cos(q)**2`` and products of sines and cosines of relative
angles, which folding turns into ``L`` and ``cos(q1+q2)`` in milliseconds where
``trigsimp`` costs seconds.
"""

from __future__ import annotations

import sympy as sp
from sympy.simplify.fu import TR10i


def fold(entry):
    """Expand, write ``sin(x)^2`` as ``1 - cos(x)^2``, fold sums of angles; keep the shorter.

    A quotient with sines or cosines below the line (a solved acceleration, its
    derivatives in a linear model) has its top and bottom folded apart: TR10i on the
    expanded sum of such fractions takes minutes for a double pendulum's A matrix.
    """
    if not entry.has(sp.sin, sp.cos):
        return entry
    numerator, denominator = sp.fraction(sp.together(entry))
    if denominator.has(sp.sin, sp.cos):
        folded = _fold_sum(numerator) / _fold_sum(denominator)
    else:
        folded = _fold_sum(entry)
    return folded if sp.count_ops(folded) < sp.count_ops(entry) else entry


def _fold_sum(entry):
    expanded = sp.expand(entry)
    squares = {s: (1 - sp.cos(s.base.args[0]) ** 2) * s.base ** (s.exp - 2)
               for s in expanded.atoms(sp.Pow)
               if isinstance(s.base, sp.sin) and s.exp.is_Integer and s.exp >= 2}
    return TR10i(sp.expand(expanded.xreplace(squares)))
