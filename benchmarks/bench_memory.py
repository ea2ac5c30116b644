"""Peak memory of a 10^7-row run: the table is streamed to its file, not held.

A one-speed oscillator run with ``--tfinal 1e6 --set INTEGSTP=0.1`` prints 10^7 + 1 rows.
Held in memory at ~220 bytes a row (the way alrun worked before issue 14) that is 2 GB;
written row by row it should stay near the interpreter's own ~80 MB.  The run is a
subprocess so that its peak resident set size (``ru_maxrss`` of the children) is its own.

    python3 benchmarks/bench_memory.py [--tfinal 1e6]   # ~20 minutes on one core
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCRIPT = """\
NEWTONIAN N
POINTS O
PARTICLES P
VARIABLES q'
MOTIONVARIABLES' u'
CONSTANTS k, m
q' = u
P_O_P> = q*N1>
V_O_N> = 0>
V_P_N> = u*N1>
A_P_N> = u'*N1>
MASS P = m
FORCE(P, -k*q*N1>)
KANE()
INPUT m = 1, k = 1, q = 1, u = 0
OUTPUT t, q, u
"""
LIMIT_MB = 200


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tfinal", default="1e6")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        script = Path(folder) / "oscillator.al"
        script.write_text(SCRIPT)
        command = [sys.executable, "-m", "alrun", str(script), "--tfinal", args.tfinal,
                   "--set", "INTEGSTP=0.1", "--quiet", "--outdir", folder]
        started = time.perf_counter()
        subprocess.run(command, check=True, env={**os.environ, "ALRUN_CACHE_DIR": "off"})
        seconds = time.perf_counter() - started
        peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # kB on Linux
        table = Path(folder) / "oscillator.1"
        with open(table, "rb") as stream:
            rows = sum(1 for line in stream if not line.startswith(b"%") and line.strip())
        size_mb = table.stat().st_size / 2**20
    print(f"--tfinal {args.tfinal} --set INTEGSTP=0.1: {rows} rows ({size_mb:.0f} MB table) in "
          f"{seconds:.0f} s; peak resident memory {peak_mb:.0f} MB "
          f"({'under' if peak_mb < LIMIT_MB else 'OVER'} {LIMIT_MB} MB)")


if __name__ == "__main__":
    main()
