"""An optional compiled back end: SymEngine's LLVM ``Lambdify``, when it is installed.

For systems with more speeds than ``module.SMALL_SOLVE`` the plain-Python module spends
most of its time on arithmetic, and NumPy's ``solve`` costs several microseconds more.
With SymEngine (``pip install symengine``; never required) the equations are compiled
to machine code, and ``COEF * u' = RHS`` is solved by LAPACK directly: ~10 us per call
at n = 10 in place of ~50-100.
"""

from __future__ import annotations

import numpy as np

from ..errors import AlrunError


def available() -> bool:
    try:
        import symengine  # noqa: F401
    except ImportError:
        return False
    return True


def make_bind(model):
    """``bind(p) -> (rhs, outputs)`` compiled by SymEngine; None where it cannot be."""
    import symengine as se
    import sympy as sp

    from .lower import positional

    mapping, t, y, p = positional(model)
    n, nq = len(model.speeds), len(model.kindiffs)

    def plain(exprs):
        return [sp.S(e).xreplace(mapping) for e in exprs]

    arguments = [t, *y, *p]
    try:
        equations = se.Lambdify(arguments, plain([*model.kindiffs, *model.mass_matrix,
                                                  *model.forcing]), cse=True, backend="llvm")
        solve = _solver()
        columns = se.Lambdify(arguments, plain(c.expr for c in model.columns), cse=True,
                              backend="llvm")
    except (RuntimeError, TypeError, ValueError, NotImplementedError, AttributeError):
        return None
    size = 1 + len(y)

    def bind(params):
        buffer = np.empty(size + len(p))
        buffer[size:] = params

        def rhs(time, state):
            buffer[0] = time
            buffer[1:size] = state
            values = equations(buffer)
            speeds, info = solve(values[nq:nq + n * n].reshape(n, n), values[nq + n * n:])[2:]
            if info:
                raise AlrunError(f"the mass matrix is singular at t = {time:g}")
            return np.concatenate((values[:nq], speeds))

        def outputs(time, state):
            buffer[0] = time
            buffer[1:size] = state
            return columns(buffer)

        return rhs, outputs

    return bind


def _solver():
    """LAPACK's ``dgesv`` (partial pivoting), called directly: NumPy's ``solve`` wrapper costs
    several times as much for a 10x10 system."""
    from scipy.linalg.lapack import dgesv

    return dgesv
