"""Model -> the source of a small Python module computing its numbers fast.

The module has ``bind(p)``: given the parameter values, it returns ``rhs(t, y)`` (the
state derivative, a list) and ``outputs(t, y)`` (the output columns, unscaled).  Why
source and not ``lambdify``: plain Python floats and ``math`` functions on a few dozen
terms cost well under a microsecond, where NumPy's per-call overhead is ~10 us; the
common subexpressions that depend only on parameters are computed once in ``bind``;
and ``COEF * u' = RHS`` is solved by unrolled elimination for small systems (LAPACK's
``dgesv`` for larger ones).  The text is made from the model's SymPy objects, never
from the user's script, and it needs only ``math``, NumPy, SciPy and alrun to run, so it can
be cached on disk and loaded without SymPy.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .frames import fold
from .model import Model

#: Systems with at most this many speeds are solved by unrolled elimination.
SMALL_SOLVE = 4
#: Entries with at most this many operations are tidied (``_tidy``) before printing.
TIDY_LIMIT = 120

HEADER = '''"""alrun's numeric functions for {name}: generated, do not edit."""
{imports}import numpy
from alrun.errors import AlrunError as _AlrunError

NAME = {name!r}


def _solve(t, rows, b):
    from scipy.linalg.lapack import dgesv  # (NumPy's solve costs more per call)

    _, _, x, info = dgesv(numpy.array(rows, dtype=float), numpy.array(b, dtype=float))
    if info:
        raise _AlrunError(f"the mass matrix is singular at t = {{t:g}}")
    return x.tolist()

'''


class Unprintable(Exception):
    """The model holds a function that has no plain-Python spelling."""


def plain_symbols(model: Model) -> tuple[dict, sp.Symbol, list, list]:
    """Functions of time -> plain symbols ``t``, ``y0...`` (states), ``p0...`` (parameters)."""
    from sympy.physics.vector import dynamicsymbols

    t = sp.Symbol("t")
    y = [sp.Symbol(f"y{i}") for i in range(len(model.states))]
    p = [sp.Symbol(f"p{i}") for i in range(len(model.parameters))]
    mapping = {**dict(zip(model.states, y)), **dict(zip(model.parameters, p)),
               dynamicsymbols._t: t}
    return mapping, t, y, p


def generate(model: Model) -> str:
    """The module's source; raises ``Unprintable`` for functions Python cannot spell."""
    mapping, _, y, p = plain_symbols(model)

    def plain(exprs):
        return [_tidy(sp.S(e).xreplace(mapping)) for e in exprs]

    n = len(model.speeds)
    derivative = plain(model.kindiffs)
    if n:
        derivative += plain(model.mass_matrix) + plain(model.forcing)
    printer = PythonCodePrinter({"fully_qualified_modules": False, "strict": True})
    constant, steps, values = _shared(derivative, set(p))
    lines = ["def bind(p):",
             '    """rhs(t, y) and outputs(t, y) for the parameter values p."""']
    if p:
        lines.append(f"    {_names(p)}, = p.tolist()")
    lines += [f"    {s} = {_print(printer, e)}" for s, e in constant]
    lines += ["", "    def rhs(t, y):",
              f"        {_names(y)}, = y if y.__class__ is list else y.tolist()  # floats"]
    lines += [f"        {s} = {_print(printer, e)}" for s, e in steps]
    lines += _solution([_print(printer, e) for e in values], len(model.kindiffs), n)
    lines += ["", *_outputs(plain(c.expr for c in model.columns), y, p),
              "", "    return rhs, outputs", ""]
    used = sorted(printer.module_imports.get("math", ()))
    imports = f"from math import {', '.join(used)}\n" if used else ""
    return HEADER.format(name=model.name, imports=imports) + "\n".join(lines)


def _outputs(exprs, y, p) -> list:
    """``outputs(t, y)`` on NumPy scalars: called once a row, it keeps NumPy's meaning of
    ``1/0`` (inf) and ``sqrt(-1)`` (nan) for the table, where Python floats would raise."""
    printer = NumPyPrinter({"fully_qualified_modules": True, "strict": True})
    steps, values = sp.cse(exprs, symbols=sp.numbered_symbols("w"), order="none")
    lines = ["    def outputs(t, y):", "        with numpy.errstate(all='ignore'):",
             f"            {_names(y)}, = numpy.asarray(y, dtype=float)"]
    if p:
        lines.append(f"            {_names(p)}, = numpy.asarray(p, dtype=float)")
    lines += [f"            {s} = {_print(printer, e)}" for s, e in steps]
    return lines + [f"            return [{', '.join(_print(printer, e) for e in values)}]"]


def _tidy(expr):
    """Fold ``sin^2 + cos^2`` and angle sums in a small entry that has such squares
    (project2's COEF shrinks from 101 operations to 40, Autolev's own form); large
    entries are left as derived, since expanding them costs more than it saves."""
    squares = any(isinstance(power.base, (sp.sin, sp.cos)) for power in expr.atoms(sp.Pow))
    return fold(expr) if squares and sp.count_ops(expr) <= TIDY_LIMIT else expr


def _names(symbols) -> str:
    return ", ".join(str(s) for s in symbols) if symbols else "_"


def _print(printer, expr) -> str:
    try:
        return printer.doprint(expr)
    except (NotImplementedError, TypeError, ValueError) as error:  # SymPy's printers' kinds
        raise Unprintable(str(error)) from None


def _shared(exprs, parameters: set):
    """Common subexpressions: (those of parameters only, once per ``bind``; the rest; values)."""
    steps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="none")
    known = set(parameters)
    constant, varying = [], []
    for symbol, expr in steps:
        if expr.free_symbols <= known:
            constant.append((symbol, expr))
            known.add(symbol)
        else:
            varying.append((symbol, expr))
    names = sp.numbered_symbols("k")
    for i, value in enumerate(reduced):  # whole values of parameters only: once, too
        if not value.is_Number and value.free_symbols <= known:
            name = next(names)
            constant.append((name, value))
            reduced[i] = name
    return constant, _needed(varying, reduced), reduced


def _needed(steps, values) -> list:
    """The steps that ``values`` depend on, in order (outputs need few of rhs's)."""
    wanted = set().union(*(sp.S(v).free_symbols for v in values)) if values else set()
    kept = []
    for symbol, expr in reversed(steps):
        if symbol in wanted:
            kept.append((symbol, expr))
            wanted |= expr.free_symbols
    return kept[::-1]


def _solution(values: list, nq: int, n: int) -> list:
    """Lines that solve ``COEF * u' = RHS`` and return ``[q'..., u'...]``."""
    dq = values[:nq]
    if not n:
        return [f"        return [{', '.join(dq)}]"]
    coef, b = values[nq:nq + n * n], values[nq + n * n:]
    lines = [f"        dq = [{', '.join(dq)}]"]
    if n > SMALL_SOLVE:
        rows = ", ".join("[" + ", ".join(coef[i * n:(i + 1) * n]) + "]" for i in range(n))
        return lines + [f"        return dq + _solve(t, [{rows}], [{', '.join(b)}])"]
    lines += [f"        a{i}_{j} = {coef[i * n + j]}" for i in range(n) for j in range(n)]
    lines += [f"        b{i} = {b[i]}" for i in range(n)]
    return lines + _elimination(n) + [
        "        return dq + [" + ", ".join(f"s{i}" for i in range(n)) + "]"]


def _elimination(n: int) -> list:
    """Unrolled Gaussian elimination without pivoting, then back substitution.

    KANE()'s mass matrices are definite, so no pivot vanishes unless the matrix is
    singular; a zero pivot falls back to LAPACK's pivoting solve, which says so.
    """
    lines = []
    for k in range(n):
        lines.append(f"        if a{k}_{k} == 0.0:")
        rows = ", ".join("[" + ", ".join(f"a{i}_{j}" for j in range(n)) + "]" for i in range(n))
        current = ", ".join(f"b{i}" for i in range(n))  # an equivalent system
        lines.append(f"            return dq + _solve(t, [{rows}], [{current}])")
        for i in range(k + 1, n):
            lines.append(f"        f = a{i}_{k} / a{k}_{k}")
            lines += [f"        a{i}_{j} -= f * a{k}_{j}" for j in range(k + 1, n)]
            lines.append(f"        b{i} -= f * b{k}")
    for i in reversed(range(n)):
        terms = "".join(f" - a{i}_{j} * s{j}" for j in range(i + 1, n))
        lines.append(f"        s{i} = (b{i}{terms}) / a{i}_{i}")
    return lines
