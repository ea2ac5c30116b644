"""alrun: run Autolev scripts with SymPy, NumPy and SciPy.

``alrun.load(path)`` gives a ``Model``; ``alrun.simulate(model, tfinal=...)`` runs it.
Submodules are imported on first use so that ``alrun --help`` starts quickly.
"""

__version__ = "0.1.0"

_API = {"load", "loads", "simulate", "emit", "transcript", "save", "write_table", "Model",
        "Outputs", "Run"}


def __getattr__(name):
    if name in _API:
        from . import api

        globals().update({key: getattr(api, key) for key in _API})
        return globals()[name]
    raise AttributeError(f"module 'alrun' has no attribute {name!r}")


__all__ = sorted(_API)  # noqa: PLE0605 (a sorted list)
