"""A disk cache of derived models, so a second run of a script skips parse and derivation.

The key is a hash of the script's text and name, alrun's version and code and SymPy's (a pickle
of SymPy objects is only read back by the SymPy that wrote it), so editing the script or
upgrading either invalidates it.  An entry holds the model (without its workspace and
echoed results, which hold frames, but with its transcript's text) and the generated numeric module's text (None where
SymEngine compiles the model instead, which it does again on reading).

The folder is ``$ALRUN_CACHE_DIR``, else ``$XDG_CACHE_HOME/alrun``, else
``~/.cache/alrun``; ``ALRUN_CACHE_DIR=off`` (or ``--no-cache``) turns the cache off.  The
entries are alrun's own pickles in the user's own folder; a damaged or unreadable entry
counts as a miss and a folder that cannot be written is skipped silently.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import os
import pickle
from pathlib import Path

from . import __version__

ENVIRONMENT = "ALRUN_CACHE_DIR"
OFF = {"off", "0", "no", "false", "none"}


def directory() -> Path | None:
    """The cache folder, or None when the cache is turned off."""
    chosen = os.environ.get(ENVIRONMENT)
    if chosen is not None:
        return None if chosen.strip().lower() in OFF or not chosen.strip() else Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "alrun"


def key(text: str, path: str) -> str:
    """The entry's name: what the model depends on, hashed."""
    import sympy  # (loaded either way: a cached model is made of SymPy objects)

    parts = [__version__, _source_fingerprint(), sympy.__version__, Path(path).name, text]
    return hashlib.sha256("\0".join(parts).encode("utf-8")).hexdigest()


@functools.cache
def _source_fingerprint() -> str:
    """A hash of alrun's own code and grammar: a changed alrun (even at the same version
    number, as in a development checkout) never reads another's pickles."""
    package = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for file in sorted([*package.rglob("*.py"), *package.rglob("*.lark")]):
        digest.update(file.read_bytes())
    return digest.hexdigest()


def load(text: str, path: str, use_cache: bool = True):
    """``(model, numeric)`` for the script ``text``: from the cache, else derived and stored.

    ``numeric`` is None for a script without equations of motion.
    """
    folder = directory() if use_cache else None
    entry = folder / f"{key(text, path)}.pickle" if folder else None
    cached = _read(entry) if entry else None
    if cached is not None:
        return cached
    from .api import loads
    from .backends.numeric import compile_model

    model = loads(text, path)
    numeric = compile_model(model) if model.has_dynamics else None
    if entry:
        _write(entry, model, numeric)
    return model, numeric


def _read(entry: Path):
    from .backends.numeric import compile_model

    try:
        with open(entry, "rb") as handle:
            model, source = pickle.load(handle)
    except (OSError, EOFError, ValueError, TypeError, AttributeError, ImportError,
            IndexError, pickle.UnpicklingError):  # a missing, damaged or stale entry: a miss
        return None
    return model, (compile_model(model, source) if model.has_dynamics else None)


def _write(entry: Path, model, numeric) -> None:
    from .api import transcript

    slim = dataclasses.replace(model, workspace=None, results=[], log=transcript(model))
    data = (slim, numeric.source if numeric else None)
    temporary = entry.with_suffix(f".{os.getpid()}.tmp")
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        with open(temporary, "wb") as handle:
            pickle.dump(data, handle, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(temporary, entry)
    except (OSError, pickle.PicklingError, TypeError, AttributeError):
        temporary.unlink(missing_ok=True)
