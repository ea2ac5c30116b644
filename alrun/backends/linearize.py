"""Linearization: ``A``, ``B`` (and ``C``, ``D`` for the outputs) at numeric values.

``x' = f(x, r)`` with the states ``x`` in Autolev's order (the coordinates, then the
independent speeds) and ``r`` the inputs named by the caller (SPECIFIED quantities or
constants).  ``A = df/dx``, ``B = df/dr``, ``C = dy/dx``, ``D = dy/dr`` for the OUTPUT
columns ``y``, all at one operating point.  Sign convention: the same as SymPy's
``KanesMethod.linearize(A_and_B=True)`` with every coordinate and the independent
speeds as states: ``x' = A dx + B dr`` about the point (mass matrix and forcing as
``mass_matrix_full * x' = forcing_full``, ``mass_matrix * u' = forcing`` as KANE's
``COEF * u' = RHS``).

The derivatives are exact to rounding: each column is one evaluation of the straight-line
code (the z's in order, then the solve ``COEF u' = RHS``) at ``x + i h e_j`` with
``h = 1e-30`` (complex step), so no symbolic Jacobian is formed and no difference is
taken.  ``evaluate`` gives the value of any workspace expressions (a script's own ``aMat``
of ``D(q', q)`` entries) from the same straight-line code.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.printing.numpy import NumPyPrinter

from ..errors import AlrunError
from ..model import TIME, Model

STEP = 1e-30


@dataclass
class Linear:
    """The linear model about one operating point."""

    states: list  # names, in the order of A's rows and columns
    inputs: list
    outputs: list
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray

    @property
    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)


def straight_line(pairs: list, exprs: list, arguments: list):
    """A Python function of one array (``arguments``' values, in order) computing the z
    ``pairs`` in order and returning ``exprs``: printed from SymPy objects whose names
    are all generated here (``a0..``, ``z0..``), never script text."""
    names = {}
    for i, arg in enumerate(arguments):
        names[arg] = sp.Symbol(f"a{i}")
    for i, (z, _) in enumerate(pairs):
        names[z] = sp.Symbol(f"z{i}")
    printer = NumPyPrinter({"fully_qualified_modules": False, "inline": True})
    lines = ["def _f(a):"]
    if arguments:
        lines.append("    " + ", ".join(f"a{i}" for i in range(len(arguments)))
                     + (", = a" if len(arguments) == 1 else " = a"))
    for z, definition in pairs:
        lines.append(f"    {names[z]} = {printer.doprint(_rename(definition, names))}")
    body = ", ".join(printer.doprint(_rename(e, names)) for e in exprs)
    lines.append(f"    return [{body}]")
    namespace = {name: getattr(np, name) for name in dir(np) if not name.startswith("_")}
    exec(compile("\n".join(lines), "<alrun linearize>", "exec"), namespace)  # noqa: S102
    return namespace["_f"]


def _rename(expr, names: dict):
    expr = sp.S(expr)
    mapping = {a: names[a] for a in expr.atoms(AppliedUndef) if a in names}
    mapping.update({s: names[s] for s in expr.free_symbols if s in names})
    if TIME in expr.free_symbols and TIME not in mapping:
        mapping[TIME] = sp.Float(0.0)
    missing = [s for s in expr.atoms(AppliedUndef, sp.Symbol) if s not in mapping and s != TIME]
    if missing:
        raise AlrunError(f"{missing[0]} has no value here")
    return expr.xreplace(mapping)


def _leaves(pairs: list, exprs: list) -> list:
    """Every symbol and function of time the expressions and z's depend on."""
    zs = {z for z, _ in pairs}
    found = set()
    for e in [*exprs, *(d for _, d in pairs)]:
        e = sp.S(e)
        found |= {f for f in e.atoms(AppliedUndef)} | {s for s in e.free_symbols
                                                          if s not in zs and s != TIME}
    functions_args = {s for f in found if isinstance(f, AppliedUndef) for s in f.free_symbols}
    return sorted((f for f in found if f not in functions_args or isinstance(f, AppliedUndef)),
                  key=str)


def _name(thing) -> str:
    return str(thing.func if isinstance(thing, AppliedUndef) else thing).lower()


def _values(leaves: list, values: dict) -> np.ndarray:
    """Each leaf's value by its name (any case); one with none is 0.0, as in Autolev's
    programs (and alrun's runs, which warn about each)."""
    lower = {k.lower(): v for k, v in values.items()}
    return np.array([lower.get(_name(x), 0.0) for x in leaves], dtype=complex)


def evaluate(model: Model, exprs: list, values: dict) -> np.ndarray:
    """The numeric values of workspace expressions (z's and all) at ``values`` (names
    -> numbers, any case: the INPUT values overridden by ``values``)."""
    exprs = list(exprs)
    zees = model.workspace.zees if model.workspace is not None else None
    pairs = []
    if zees is not None:
        exprs, pairs = zees.plain(exprs)
    leaves = _leaves(pairs, exprs)
    f = straight_line(pairs, exprs, leaves)
    result = f(_values(leaves, {**model_values(model), **values}))
    return np.array([complex(v) for v in np.broadcast_arrays(*result)] if result else [])


def model_values(model: Model) -> dict:
    """The INPUT values by name (radians for angles in degrees)."""
    from ..model import degree_factor

    return {k: float(v) * degree_factor(unit) for k, (v, unit) in model.inputs.items()}


def linearize(model: Model, op_point: dict | None = None, inputs=()) -> Linear:
    """``A, B, C, D`` of ``model`` about ``op_point`` (names -> values overriding the INPUT
    values; unnamed states and inputs take their INPUT values, else 0)."""
    if not model.has_dynamics:
        raise AlrunError("linearize needs equations of motion (KANE() or FR()+FRSTAR())")
    states = model.states
    n, nq = len(states), len(model.coordinates)
    chosen = [_input(model, name) for name in inputs]
    columns = [c.expr for c in model.columns]
    exprs = [*model.kindiffs, *model.mass_matrix, *model.forcing, *columns]
    zees = model.workspace.zees if model.workspace is not None else None
    pairs = []
    if zees is not None:
        exprs, pairs = zees.plain(exprs)
    leaves = _leaves(pairs, exprs)
    for extra in [*states, *chosen]:
        if extra not in leaves:
            leaves.append(extra)
    f = straight_line(pairs, exprs, leaves)
    values = {**{_name(s): 0.0 for s in [*states, *chosen]}, **model_values(model),
              **(op_point or {})}
    base = _values(leaves, values)
    speeds = len(model.speeds)

    def rates(point):
        out = f(point)
        qdot = np.array(out[:nq], dtype=complex)
        mass = np.array(out[nq:nq + speeds**2], dtype=complex).reshape(speeds, speeds)
        forcing = np.array(out[nq + speeds**2:nq + speeds**2 + speeds], dtype=complex)
        y = np.array(out[nq + speeds**2 + speeds:], dtype=complex)
        return np.concatenate([qdot, np.linalg.solve(mass, forcing)]), y

    def jacobian(variables):
        parts = []
        for v in variables:
            point = base.copy()
            point[leaves.index(v)] += 1j * STEP
            xdot, y = rates(point)
            parts.append((xdot.imag / STEP, y.imag / STEP))
        if not parts:
            return np.zeros((n, 0)), np.zeros((len(columns), 0))
        return (np.array([p[0] for p in parts]).T, np.array([p[1] for p in parts]).T)

    a, c = jacobian(states)
    b, d = jacobian(chosen)
    return Linear([_name(s) for s in states], [_name(r) for r in chosen],
                  [col.name for col in model.columns], a, b, c, d)


def _input(model: Model, name: str):
    for thing in model.parameters:
        if _name(thing) == name.lower():
            return thing
    raise AlrunError(f"linearize: {name} is not a constant or specified quantity of the model")
