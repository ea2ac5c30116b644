"""What every source back end needs: safe names and lean expressions.

A back end turns a ``Model``'s SymPy expressions into statements of another language.
``Names`` gives each state and parameter a plain symbol spelled as in the script (made
unique and kept clear of the target's reserved words); ``lean`` shortens the
expressions Kane's method produces (their ``sin**2 + cos**2`` sums) before
``sympy.cse`` names their common parts with ``Names.temporaries``.
"""

from __future__ import annotations

import itertools
import math
import re

import sympy as sp

from ..errors import AlrunError
from ..frames import fold
from ..model import TIME, Model

#: The most terms ``lean`` lets an expansion produce.
LEAN_LIMIT = 200


class Names:
    """Unique target-language names: the script's spellings first, then generated ones.

    ``reserved`` holds words the target language or the program itself uses; a script
    name that collides with one (or with a name already given) gets ``_`` appended.
    """

    def __init__(self, model: Model, reserved: set, reserved_pattern: str = r"(?!)"):
        self.reserved = reserved
        self.pattern = re.compile(reserved_pattern)
        self.taken: set = set()
        self.symbols = {TIME: sp.Symbol("t")}
        for thing in model.states + model.parameters:
            self.symbols[thing] = sp.Symbol(self.take(self.script(thing), generated=False))

    def take(self, preferred: str, generated: bool = True) -> str:
        """``preferred``, or it with ``_`` appended until it is free.

        Script names (``generated=False``) also keep clear of ``reserved_pattern``,
        the shape of the program's own generated names.
        """
        name = preferred
        while name in self.taken or name in self.reserved or (
                not generated and self.pattern.fullmatch(name)):
            name += "_"
        self.taken.add(name)
        return name

    def of(self, thing) -> str:
        """The name given to a state or parameter of the model in the program's code."""
        return self.symbols[thing].name

    @staticmethod
    def script(thing) -> str:
        """The script's own spelling of a state or parameter (for users and ``--set``)."""
        return thing.name if thing.is_Symbol else thing.func.__name__

    def plain(self, expr) -> sp.Expr:
        """``expr`` with functions of time replaced by their plain symbols."""
        expr = sp.S(expr)
        derivatives = sorted(expr.atoms(sp.Derivative), key=sp.default_sort_key)
        if derivatives:
            raise AlrunError(f"cannot write code for {derivatives[0]}: the equations still "
                             "hold a time derivative")
        return expr.xreplace(self.symbols)

    @staticmethod
    def temporaries(prefix: str):
        """Symbols ``prefix0``, ``prefix1``, ... for one function's temporaries.

        Each function numbers its own from 0; ``reserved_pattern`` must match these
        names so that no script name is spelled like one.
        """
        return (sp.Symbol(f"{prefix}{i}") for i in itertools.count())


def lean(expr: sp.Expr) -> sp.Expr:
    """``expr`` or an equal form with fewer operations (``frames.fold``: Kane's method
    leaves sums like ``LA*sin(q1)**2 + LA*cos(q1)**2``, which folding cancels in
    milliseconds where ``trigsimp`` costs seconds).  An expression whose expansion
    would exceed ``LEAN_LIMIT`` terms (a product of many sums) is left to ``cse`` alone.
    """
    if _expanded_terms(expr) > LEAN_LIMIT:
        return expr
    return fold(expr)


def _expanded_terms(expr: sp.Expr) -> int:
    """An upper bound on the number of terms of ``expand(expr)``, without expanding."""
    if expr.is_Add:
        return sum(_expanded_terms(a) for a in expr.args)
    if expr.is_Mul:
        return math.prod(_expanded_terms(a) for a in expr.args)
    if expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        return _expanded_terms(expr.base) ** int(expr.exp)
    return 1
