"""Back ends: a ``Model`` -> numbers.

Takes a ``Model`` only (never the parse tree or the evaluator); gives the numeric right-hand
side (``lower`` lowers the equations once, ``module`` prints them as a fast Python module,
``compiled`` uses SymEngine, ``numeric`` picks one), the integration (``integrate``, and
``simulate``: Autolev's driver loop, a ``Run``) and CODE ALGEBRAIC/NONLINEAR (``solve``).
"""
