"""Model -> the source of a small Python module computing its numbers fast.

The module has ``bind(p)``: given the parameter values, it returns ``rhs(t, y)`` (the
state derivative, a list) and ``outputs(t, y)`` (the output columns, unscaled).  It is
printed from ``lower.py``'s lowered system, like the programs of ``--emit``; what this
printer adds is speed.  Why source and not ``lambdify``: plain Python floats and
``math`` functions on a few dozen terms cost well under a microsecond, where NumPy's
per-call overhead is ~10 us; the steps that depend only on parameters are computed
once in ``bind``; and a dense solve of ``COEF * u' = RHS`` is unrolled elimination for
small systems (LAPACK's ``dgesv`` for larger ones).  The text holds no script text but
checked identifiers and needs only ``math``, NumPy, SciPy and alrun to run, so it can
be cached on disk and loaded without SymPy.
"""

from __future__ import annotations

import builtins
import math

from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from ..model import Model
from .lower import Block, Names, Solve, lower

#: Dense solves of at most this many speeds are unrolled elimination.
SMALL_SOLVE = 4
#: Names the module uses for itself, and the shapes of its own generated names.
RESERVED = set(dir(builtins)) | set(dir(math)) | {
    "numpy", "bind", "rhs", "outputs", "p", "y", "t", "dq", "f", "NAME", "_solve", "_AlrunError"}
GENERATED = r"a\d+_\d+|b\d+|s\d+"

HEADER = '''"""alrun's numeric functions for one model: generated, do not edit."""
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
SINGULAR = 'raise _AlrunError(f"the mass matrix is singular at t = {t:g}")'


class Unprintable(Exception):
    """The model holds a function that has no plain-Python spelling."""


def generate(model: Model) -> str:
    """The module's source; raises ``Unprintable`` for functions Python cannot spell."""
    names = Names(model, RESERVED, GENERATED)
    lowered = lower(model, names, order="none")
    parameters = [names.symbols[p] for p in model.parameters]
    states = [names.symbols[s] for s in model.states]
    printer = PythonCodePrinter({"fully_qualified_modules": False, "strict": True})
    constant, varying = _bind_time(lowered.derivatives.steps, set(parameters))
    lines = ["def bind(p):", '    """rhs(t, y) and outputs(t, y) for the parameter values p."""']
    if parameters:
        lines.append(f"    {_names(parameters)}, = p.tolist()")
    lines += [f"    {s} = {_print(printer, e)}" for s, e in constant]
    lines += ["", "    def rhs(t, y):",
              f"        {_names(states)}, = y if y.__class__ is list else y.tolist()  # floats"]
    lines += [f"        {s} = {_print(printer, e)}" for s, e in varying]
    dq = [_print(printer, e) for e in lowered.derivatives.values]
    lines += _solution(printer, dq, lowered.solve)
    lines += ["", *_outputs(lowered.outputs, states, parameters), "", "    return rhs, outputs", ""]
    used = sorted(printer.module_imports.get("math", ()))
    imports = f"from math import {', '.join(used)}\n" if used else ""
    return HEADER.format(name=model.name, imports=imports) + "\n".join(lines)


def _bind_time(steps: list, parameters: set) -> tuple[list, list]:
    """The steps of parameters only (computed once per ``bind``), and the rest."""
    known = set(parameters)
    constant, varying = [], []
    for symbol, expr in steps:
        if expr.free_symbols <= known:
            constant.append((symbol, expr))
            known.add(symbol)
        else:
            varying.append((symbol, expr))
    return constant, varying


def _outputs(block: Block, states: list, parameters: list) -> list:
    """``outputs(t, y)`` on NumPy scalars: called once a row, it keeps NumPy's meaning of
    ``1/0`` (inf) and ``sqrt(-1)`` (nan) for the table, where Python floats would raise."""
    printer = NumPyPrinter({"fully_qualified_modules": True, "strict": True})
    lines = ["    def outputs(t, y):", "        with numpy.errstate(all='ignore'):",
             f"            {_names(states)}, = numpy.asarray(y, dtype=float)"]
    if parameters:
        lines.append(f"            {_names(parameters)}, = numpy.asarray(p, dtype=float)")
    lines += [f"            {s} = {_print(printer, e)}" for s, e in block.steps]
    return lines + [f"            return [{', '.join(_print(printer, e) for e in block.values)}]"]


def _names(symbols) -> str:
    return ", ".join(str(s) for s in symbols) if symbols else "_"


def _print(printer, expr) -> str:
    try:
        return printer.doprint(expr)
    except (NotImplementedError, TypeError, ValueError) as error:  # SymPy's printers' kinds
        raise Unprintable(str(error)) from None


def _solution(printer, dq: list, solve: Solve | None) -> list:
    """Lines that solve ``COEF * u' = RHS`` and return ``[q'..., u'...]``."""
    if solve is None:
        return [f"        return [{', '.join(dq)}]"]
    lines = [f"        dq = [{', '.join(dq)}]"]
    unknowns = ", ".join(str(u) for u in solve.unknowns)
    if solve.values is not None:  # closed form
        lines += [f"        {s} = {_print(printer, e)}" for s, e in solve.steps]
        if not solve.det.is_Number:
            lines += [f"        if {solve.det} == 0.0:", f"            {SINGULAR}"]
        lines += [f"        {s} = {_print(printer, e)}" for s, e in solve.values]
        return lines + [f"        return dq + [{unknowns}]"]
    n = solve.matrix.rows
    coef = [_print(printer, e) for e in solve.matrix]
    b = [str(r) for r in solve.rhs]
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
