"""Autolev's output table (``project2.1``): heading, units, rows of ``' %- 14.6E'``.

``format_table`` gives the exact text Autolev's program wrote; ``write_atomic`` puts a
file in place only once it is complete; ``read_table`` reads a table back (tests, and
users comparing runs).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np


def _cell(text: str) -> str:
    """A 15-character heading cell: the text cut to 14, left-padded by (15 - len) // 2."""
    text = text[:14]
    return (" " * ((15 - len(text)) // 2) + text).ljust(15)


def heading(names: list, units: list) -> str:
    """The two heading lines and the blank line that follows them."""
    top = "%" + "".join(_cell(n) for n in names)
    bottom = "%" + "".join(_cell(f"({u or 'UNITS'})") for u in units)
    return f"{top.rstrip()}\n{bottom.rstrip()}\n\n"


#: One number of a row, as Autolev's ``WriteOutput`` printed it.
CELL_FORMAT = " %- 14.6E"


def format_row(values) -> str:
    """One row, by a single ``%`` of the whole row's format: a sweep writes 161,000 rows
    for 1,000 trials, and this takes about half the time of formatting cell by cell."""
    values = tuple(values)
    return (CELL_FORMAT * len(values)) % values + "\n"


#: How the second line of alrun's tables names the script that made them.
SCRIPT_LINE = "% SCRIPT: "


def format_table(filename: str, names: list, units: list, rows, script: str | None = None) -> str:
    """The whole ``.1`` file as Autolev wrote it; alrun names the ``script`` on the second
    line (Autolev left it ``%``), so that a run can tell whose table it would replace."""
    body = "".join(map(format_row, np.asarray(rows, dtype=float).tolist()))
    second = f"{SCRIPT_LINE}{_one_line(script)}" if script else "%"
    return f"% FILE: {filename}\n{second}\n{heading(names, units)}{body}"


def _one_line(text: str) -> str:
    return "".join(c if c.isprintable() else "?" for c in text)


def table_script(path) -> str | None:
    """The script an Autolev-format table at ``path`` names, if it names one."""
    try:
        with open(path, encoding="utf-8", errors="replace") as stream:
            stream.readline()
            second = stream.readline().rstrip("\n")
    except OSError:
        return None
    return second[len(SCRIPT_LINE):] if second.startswith(SCRIPT_LINE) else None


def write_atomic(path: Path, text: str | bytes) -> None:
    """Write ``text`` (or bytes: an image) to ``path`` through a temporary file and a rename."""
    path = Path(path)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    binary = isinstance(text, bytes)
    try:
        with (os.fdopen(handle, "wb") if binary else
              os.fdopen(handle, "w", encoding="utf-8", newline="\n")) as stream:
            stream.write(text)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes 0600; outputs are ordinary files
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_table(path) -> tuple[list, list, np.ndarray]:
    """Names, units and rows of an Autolev ``.1`` table."""
    lines = Path(path).read_text(encoding="utf-8").splitlines()
    comments = [line for line in lines if line.startswith("%")]
    names = comments[-2][1:].split()
    units = [u.strip("()") for u in comments[-1][1:].split()]
    rows = [[float(x) for x in line.split()] for line in lines if line.strip() and line[0] != "%"]
    return names, units, np.array(rows)
