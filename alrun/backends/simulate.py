"""The Autolev driver loop on a Dormand-Prince integrator (SciPy's RK45, in ``integrate.py``).

Autolev's generated program (``project2.m``) prints a row at TINITIAL and after every
PRINTINT steps of length INTEGSTP until TFINAL; each step is one ``ode45`` solve with
``RelTol=RELERR``, ``AbsTol=ABSERR`` and ``MaxStep=INTEGSTP``.  ``run`` does the same
with Dormand-Prince exactly as ``scipy.integrate.solve_ivp(method="RK45")`` steps,
on plain floats (``integrate.py``; a test holds the two together).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import AlrunError
from ..model import Model, degree_factor, matrix_layout, settings
from .integrate import StepTooSmall, integrate
from .numeric import Numeric, compile_model

#: What plain-float arithmetic raises: 1/0, overflow in ``**`` and math's domain errors.
ARITHMETIC = (ZeroDivisionError, OverflowError, ValueError)


@dataclass
class Inputs:
    """Numbers for one run: parameters, initial state, integrator settings."""

    parameters: np.ndarray
    state: np.ndarray
    settings: dict
    missing: list = field(default_factory=list)  # names that defaulted to 0.0
    guesses: np.ndarray | None = None  # CODE NONLINEAR's starting values for the unknowns


def input_key(symbol) -> str:
    """The lower-case INPUT name of a parameter or state (a symbol or a function of t)."""
    return (symbol.name if symbol.is_Symbol else symbol.func.__name__).lower()


def given_inputs(model: Model, overrides: dict | None = None) -> dict:
    """{lower-case name: (value, unit)} in the script's units: INPUT values, then overrides.

    The unit is the INPUT statement's own, else the UNITS statement's.  The emitter
    prints these values as the program's defaults; ``resolve_inputs`` converts them.
    """
    given = {key: (float(value), unit) for key, (value, unit) in model.inputs.items()}
    for key, value in (overrides or {}).items():
        given[key] = (float(value), given.get(key, (None, None))[1])
    return {key: (value, unit or model.units.get(key)) for key, (value, unit) in given.items()}


def resolve_inputs(model: Model, overrides: dict | None = None) -> Inputs:
    """Combine the script's INPUT values with ``overrides`` (lower-case name -> number).

    Values are given in the units the script declares; ``deg`` values become radians.
    A parameter or initial value nobody gave is 0.0, as in Autolev's programs, and is
    listed in ``missing`` so the caller can say so.
    """
    given = given_inputs(model, overrides)
    missing = []

    def value_of(symbol) -> float:
        key = input_key(symbol)
        if key not in given:
            missing.append(model.spelling.get(key, key))
            return 0.0
        value, unit = given[key]
        return value * degree_factor(unit)

    parameters = np.array([value_of(s) for s in model.parameters], dtype=float)
    state = np.array([value_of(s) for s in model.states], dtype=float)
    nonlinear = model.algebraic is not None and model.algebraic[0] == "nonlinear"
    guesses = np.array([value_of(s) for s in model.unknowns], dtype=float) if nonlinear else None
    return Inputs(parameters, state, settings({k: (v, u) for k, (v, u) in given.items()}), missing,
                  guesses)


def violated_constraints(model: Model, inputs: Inputs, tolerance: float = 1e-6) -> list:
    """The configuration constraints (``ZERO[2] = CONFIG[1]``) the initial state breaks,
    as (expression, value): alrun integrates the velocity constraints, which keep a
    configuration constraint only if it holds at the start."""
    import sympy as sp

    from .lower import positional

    mapping, t, y, p = positional(model)
    broken = []
    for constraint in model.constraints:
        plain = sp.S(constraint).xreplace(mapping)
        if plain.atoms(sp.Derivative, sp.core.function.AppliedUndef):
            continue  # holds a rate the script never defines: it has no value to check
        f = sp.lambdify((t, y, p), plain, "numpy")
        with np.errstate(all="ignore"):
            value = float(f(inputs.settings["tinitial"], inputs.state, inputs.parameters))
        if not abs(value) <= tolerance:
            broken.append((constraint, value))
    return broken


@dataclass
class Run:
    """A finished simulation: the output table's columns and rows.

    Columns are NumPy arrays by name, ignoring case: ``run["q2"]``, ``run.q2`` or
    ``run.column("q2")``; ``run.t`` is the time of each row.

    >>> run = alrun.simulate(alrun.load("examples/project2.al"), tfinal=0.5)  # doctest: +SKIP
    >>> run.t[-1], run["q2"].shape  # doctest: +SKIP
    (0.5, (6,))
    """

    names: list
    units: list
    rows: np.ndarray
    times: np.ndarray | None = None  # the driver loop's time at each row

    def column(self, name: str) -> np.ndarray:
        lowered = [n.lower() for n in self.names]
        if name.lower() not in lowered:
            raise KeyError(f"no output column named {name!r}; the columns are "
                           f"{', '.join(self.names)}")
        return self.rows[:, lowered.index(name.lower())]

    __getitem__ = column

    def __getattr__(self, name: str) -> np.ndarray:
        # Only called for names that are not fields; keep dunders (pickle, copy) normal.
        if name.startswith("__") or "names" not in self.__dict__:
            raise AttributeError(name)
        try:
            return self.column(name)
        except KeyError as error:
            raise AttributeError(error.args[0]) from None

    @property
    def t(self) -> np.ndarray:
        return self.times if self.times is not None else self.column("t")

    def matrix(self, name: str, row: int = 0) -> np.ndarray:
        """An OUTPUT or ENCODE matrix (``ENCODE A``: columns ``A[1,1]``, ...) as a NumPy
        array at one row of the table (the first, at TINITIAL, by default)."""
        layout = {k.lower(): v for k, v in matrix_layout(self.names).items()}
        if name.lower() not in layout:
            raise KeyError(f"no matrix named {name!r} among the columns; the matrices are "
                           f"{', '.join(matrix_layout(self.names)) or 'none'}")
        return self.rows[row][np.array(layout[name.lower()])]

    def matrices(self, row: int = 0) -> dict:
        """Every matrix of the table, by name, at one row (see ``matrix``)."""
        return {name: self.matrix(name, row) for name in matrix_layout(self.names)}

    def to_pandas(self):
        """The table as a ``pandas.DataFrame``, one column per output (needs pandas)."""
        try:
            import pandas
        except ImportError:
            raise AlrunError("to_pandas() needs pandas: pip install pandas") from None
        return pandas.DataFrame(self.rows, columns=self.names)


def run(model: Model, inputs: Inputs, numeric: Numeric | None = None,
        progress: Callable[[float], None] | None = None) -> Run:
    """Integrate ``model`` from ``inputs`` with Autolev's driver loop.

    ``progress``, if given, is called after every step with the fraction of the time
    span done (0 to 1), for a progress bar.
    """
    if not model.has_dynamics:
        raise AlrunError("the script has no equations of motion to simulate (no KANE())")
    numeric = numeric or compile_model(model)
    s = inputs.settings
    t0, tf, h = s["tinitial"], s["tfinal"], s["integstp"]
    if h <= 0:
        raise AlrunError(f"INTEGSTP must be positive, not {h:g}")
    p, y, t = inputs.parameters, inputs.state.tolist(), t0
    rows, times, counter = [], [], 0

    try:
        derivative, outputs = numeric.bind(p)
        finite = bool(np.all(np.isfinite(derivative(t0, y))))
    except ARITHMETIC:  # plain floats raise where NumPy would give inf or nan
        finite = False
    if not finite:
        raise AlrunError(f"the equations of motion are not finite at the initial state "
                         f"(t = {t0:g}); check the INPUT values"
                         + (f" ({', '.join(inputs.missing)} defaulted to 0.0)" if inputs.missing
                            else ""))

    while True:
        if (tf >= t0 and t + 0.01 * h >= tf) or (tf <= t0 and t + 0.01 * h <= tf):
            counter = -1
        if counter <= 0.01:
            rows.append(np.array(outputs(t, y), dtype=float) * numeric.factors)
            times.append(t)
            if counter == -1:
                break
            counter = s["printint"]
        try:
            t, y, _ = integrate(derivative, t, y, t + h, s["relerr"], s["abserr"], h)
        except StepTooSmall as error:
            raise AlrunError(f"numerical integration failed: {error}") from None
        except ARITHMETIC as error:  # Python floats raise where NumPy's give inf or nan
            raise AlrunError(f"numerical integration failed after t = {t:g}: the numbers "
                             f"overflowed or left the equations' domain ({error})") from None
        counter -= 1
        if progress is not None:
            progress(min((t - t0) / (tf - t0), 1.0))
    return Run([c.name for c in model.columns], [c.unit for c in model.columns], np.array(rows),
               np.array(times))
