"""The Autolev workspace: statement objects -> frames, points, bodies and Kane's equations.

Takes the statements of ``alrun.language``; gives a ``Workspace`` (the symbol table,
frames, points, bodies, forces, the echoed results and ZERO) with Autolev's semantics:
``evaluate`` dispatches each statement and expression, ``functions`` and ``commands``
hold the vocabulary, ``kinematics``/``dynamics``/``frames`` the physics.
"""
