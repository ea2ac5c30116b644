"""Source back ends: a ``Model`` written as a program in another language.

``BACKENDS`` maps each ``--emit`` name to its ``Backend``; ``backend(name)`` refuses
unknown names with the list of those that exist.  Each back end takes a ``Model`` and
the input overrides (lower-case name -> value) that become the program's defaults.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from ...errors import UsageError
from . import c, matlab, python


@dataclass(frozen=True)
class Backend:
    """A back end: the program's file suffix and ``emit(model, overrides) -> text``."""

    suffix: str
    emit: Callable


BACKENDS = {
    "c": Backend(".c", c.emit),
    "m": Backend(".m", matlab.emit),
    "py": Backend(".py", python.emit),
}


def backend(name: str) -> Backend:
    if name not in BACKENDS:
        raise UsageError(f"--emit {name}: there is no such back end "
                         f"(the back ends: {', '.join(sorted(BACKENDS))})")
    return BACKENDS[name]
