"""Time the emitted programs of project2 against alrun itself, on one long run.

    python3 benchmarks/bench_emit.py [TFINAL]

Each program (``--emit py``, ``--emit c`` built with ``cc -O2``, ``--emit m`` in
``octave-cli``) runs project2 to TFINAL (default 100 s: 1001 rows) writing its table;
alrun runs the same with a warm model cache.  Wall-clock seconds of the whole process,
best of three; a program whose tool is missing is skipped.  Run by hand; not a test.
"""

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # this checkout's alrun, without installing it

import alrun
from alrun import api


def best(command, folder, repeats=3) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(command, cwd=folder, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return min(times)


def main(tfinal: float) -> None:
    model = alrun.load(ROOT / "examples" / "project2.al")
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        commands = {"alrun": [sys.executable, "-m", "alrun", str(ROOT / "examples/project2.al"),
                              "--tfinal", str(tfinal), "--quiet", "--outdir", "alrun"]}
        commands["py"] = [sys.executable, str(api.write_program(model, "py", outdir=folder)),
                          "--tfinal", str(tfinal), "--quiet"]
        if shutil.which("cc"):
            source = api.write_program(model, "c", outdir=folder)
            subprocess.run(["cc", "-O2", "-o", "project2", str(source), "-lm"], cwd=folder,
                           check=True)
            commands["c"] = ["./project2", "--tfinal", str(tfinal), "--quiet"]
        if shutil.which("octave-cli"):
            api.write_program(model, "m", outdir=folder)
            commands["m"] = ["octave-cli", "-q", "--eval", f"project2('TFINAL', {tfinal}, '-quiet')"]
        subprocess.run(commands["alrun"], cwd=folder, check=True, capture_output=True)  # cache
        for label, command in commands.items():
            print(f"{label:6s} {best(command, folder):7.2f} s")


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 100.0)
