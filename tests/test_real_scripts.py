"""Real Autolev scripts (``../shared/corpus-real/``) against what Autolev made of them.

The scripts and Autolev's outputs are read where they are kept, never copied here; each
test skips, saying why, when the folder (or a C compiler) is absent.

- Pendulum and DoublePendulum (J. Moore's AutolevToolKit) linearize by ``d()`` into A,
  B, C, D and ENCODE them; Autolev's C program (``*Dynamics.c``) computes the four
  matrices in its ``output()``.  The test compiles that program with ``cc``, runs it at
  chosen states, and compares its A-D with alrun's ENCODE columns.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import alrun

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT.parent / "shared" / "corpus-real"


def corpus_file(*parts) -> Path:
    path = CORPUS.joinpath(*parts)
    if not path.is_file():
        pytest.skip(f"{path} is absent (the real-script corpus lives beside the project)")
    return path


# ------------------------------------------------------- Autolev's C programs
def _readf_groups(c_text: str) -> list:
    """The names each ``readf(Fptr[0], &a, &b, NULL)`` of Autolev's C program reads."""
    return [re.findall(r"&(\w+)", call) for call in re.findall(r"readf\(Fptr\[0\],([^;]*)\);",
                                                                 c_text)]


def _input_file(groups: list, values: dict) -> str:
    """Autolev's ``.in`` layout: six heading lines, then one value a line at column 60,
    each group followed by a spare line (what its ``readf`` skips)."""
    lines = ["%"] * 6
    for group in groups:
        lines += [f"{name:<59}{values[name.lower().lstrip('_')]!r}" for name in group] + [""]
    return "\n".join(lines) + "\n"


def _matrix_shapes(c_text: str, names) -> dict:
    return {n: tuple(int(k) for k in re.search(rf"\b{n}\[(\d+)\]\[(\d+)\]", c_text).groups())
            for n in names}


def _unshadowed(c_text: str) -> str:
    """Autolev's ``output()`` declares a local ``int i1;`` it never uses, which hides
    a global of the same name: DoublePendulum's inertia ``i1``, so Autolev's own program
    computes C[3,1] = d(kinetic, omega1) with an uninitialised int (millions, in one run
    here, where its own formula gives 9.55).  The compiled copy drops that unused line."""
    return re.sub(r"\nint +i1;\n", "\n", c_text)


def autolev_c_matrices(c_path: Path, values: dict, tmp_path: Path, names="ABCD") -> dict:
    """Compile Autolev's C program with a driver that runs it (TFINAL = TINITIAL: one
    ``output()`` call at the initial state) and prints its global matrices."""
    if shutil.which("cc") is None:
        pytest.skip("no C compiler (cc) to build Autolev's program")
    text = _unshadowed(c_path.read_text())
    (tmp_path / c_path.name).write_text(text)
    stem = c_path.stem
    shapes = _matrix_shapes(text, names)
    (tmp_path / f"{stem}.in").write_text(_input_file(_readf_groups(text), values))
    prints = "\n".join(
        f'for (int i = 0; i < {r}; i++) for (int j = 0; j < {c}; j++) '
        f'printf("{n} %d %d %.17g\\n", i, j, {n}[i][j]);' for n, (r, c) in shapes.items())
    externs = "\n".join(f"extern double {n}[{r}][{c}];" for n, (r, c) in shapes.items())
    (tmp_path / "driver.c").write_text(
        f'#include <stdio.h>\nint autolev_main(void);\n{externs}\n'
        f'int main(void) {{ autolev_main(); printf("MATRICES\\n"); {prints} return 0; }}\n')
    build = ["cc", "-O0", "-w", "-Dmain=autolev_main", "-c", c_path.name, "-o", "autolev.o"]
    subprocess.run(build, cwd=tmp_path, check=True)
    subprocess.run(["cc", "driver.c", "autolev.o", "-o", "driver", "-lm"], cwd=tmp_path,
                   check=True)
    out = subprocess.run(["./driver"], cwd=tmp_path, check=True, capture_output=True, text=True)
    found = {n: np.full(shape, np.nan) for n, shape in shapes.items()}
    for line in out.stdout.split("MATRICES\n", 1)[1].splitlines():
        name, i, j, value = line.split()
        found[name][int(i), int(j)] = float(value)
    return found


PENDULUMS = {
    "Pendulum": {"omega": 0.3, "theta": 0.7},
    "DoublePendulum": {"omega1": 0.3, "omega2": -0.2, "theta1": 0.7, "theta2": -0.4},
}


@pytest.mark.parametrize("script", sorted(PENDULUMS))
def test_encoded_linear_model_equals_autolevs_c_program(script, tmp_path):
    """A, B, C, D at the script's INPUT values and a state off equilibrium: alrun's
    ENCODE'd matrices equal those Autolev's own C program computes (to 1e-10)."""
    al = corpus_file("autolevtoolkit", f"{script}.al")
    c_path = corpus_file("autolevtoolkit", f"{script}Dynamics.c")
    model = alrun.load(al)
    state = PENDULUMS[script]
    values = {k: float(v) for k, (v, _unit) in model.inputs.items()}
    values.update({"force": 0.0, "tinitial": 0.0, "tfinal": 0.0, "integstp": 0.1,
                   "printint": 1.0, "abserr": 1e-8, "relerr": 1e-7, **state})
    expected = autolev_c_matrices(c_path, values, tmp_path)
    run = alrun.simulate(model, tfinal=0.0, **state)
    got = run.matrices()
    for name, matrix in expected.items():
        np.testing.assert_allclose(got[name if name in got else name.lower()], matrix,
                                   rtol=1e-10, atol=1e-10, err_msg=name)


def test_json_table_holds_the_encoded_matrices_at_the_inputs(tmp_path):
    """``--format json`` gives each ENCODE'd matrix as numbers at the INPUT values."""
    import json

    from click.testing import CliRunner

    from alrun.cli import main

    al = corpus_file("autolevtoolkit", "Pendulum.al")
    result = CliRunner().invoke(main, [str(al), "--quiet", "--no-cache", "--format", "json",
                                       "--outdir", str(tmp_path), "--tfinal", "0",
                                       "--set", "theta=0.5"])
    assert result.exit_code == 0, result.output
    document = json.loads((tmp_path / "PendulumDynamics.json").read_text())
    # B[1,1] = d(omega', torque) = 1/(i + m*l^2/4) = 1/(0.5 + 4*4/4), by hand
    assert document["matrices"]["B"][0][0] == pytest.approx(1 / 4.5, rel=1e-12)
    # A[1,2] = d(omega', theta) = -(g*m*l/2)*cos(theta)/(i + m*l^2/4)
    a12 = -(9.81 * 4.0 * 2.0 / 2) * np.cos(0.5) / 4.5
    assert document["matrices"]["a"][0][1] == pytest.approx(a12, rel=1e-12)
