"""Whipple's bicycle end to end: alrun on Whipple.al vs SymPy's KanesMethod bicycle vs
GNU Octave running Autolev's WhippleAlgebraic.m, timed side by side in one run.

    python3 benchmarks/bench_whipple.py [--no-sympy] [--no-octave]

Each contender derives (or, for Octave, evaluates) the linear model and gives the
eigenvalues of roll/steer at v = 5 m/s, printed beside Meijaard et al. (2007)'s Table 2.
The SymPy model is written here after SymPy's public bicycle test
(``sympy/physics/mechanics/tests/test_kane3.py``): Moore's parametrization, KanesMethod
with a configuration constraint and three velocity constraints, then ``linearize``.
Run by hand; the numbers go to benchmarks/RESULTS.md.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "corpus-real"
WHIPPLE = SHARED / "autolevtoolkit" / "Whipple.al"
MEIJAARD = [-14.07838969279820, -0.77534188219585 + 4.46486771378823j,
            -0.77534188219585 - 4.46486771378823j, -0.32286642900409]


def timed(label, work):
    start = time.perf_counter()
    value = work()
    seconds = time.perf_counter() - start
    print(f"{label}: {seconds:.2f} s", flush=True)
    return seconds, value


def alrun_whipple():
    """alrun: parse, derive (AUTOZ), the script's aMat evaluated, its roll/steer block's
    eigenvalues; the stages timed."""
    import alrun
    from alrun.backends.linearize import evaluate

    stages = {}
    start = time.perf_counter()
    model = alrun.load(WHIPPLE)
    stages["parse and derive"] = time.perf_counter() - start
    start = time.perf_counter()
    amat = model.workspace.values["amat"]
    a = evaluate(model, list(amat), {"v": 5.0, "u6": -5.0 / 0.3}).real.reshape(amat.shape)
    stages["evaluate aMat"] = time.perf_counter() - start
    rows = [3, 6, 8, 10]
    return np.linalg.eigvals(a[np.ix_(rows, rows)]), stages, len(model.workspace.zees)


def sympy_bicycle():
    """SymPy's bicycle: KanesMethod and linearize (after SymPy's test_kane3)."""
    import sympy as sp
    from sympy.physics.mechanics import (
        KanesMethod,
        Point,
        ReferenceFrame,
        RigidBody,
        dot,
        dynamicsymbols,
        inertia,
    )

    q1, q2, q4, q5 = dynamicsymbols("q1 q2 q4 q5")
    q1d, q2d, q4d, q5d = dynamicsymbols("q1 q2 q4 q5", 1)
    u1, u2, u3, u4, u5, u6 = dynamicsymbols("u1 u2 u3 u4 u5 u6")
    (wf_rad, wr_rad, htangle, forkoffset, forklength, framelength, forkcg1, forkcg3,
     framecg1, framecg3, iwr11, iwr22, iwf11, iwf22, iframe11, iframe22, iframe33,
     iframe31, ifork11, ifork22, ifork33, ifork31, g, mframe, mfork, mwf, mwr) = sp.symbols(
        "WFrad WRrad htangle forkoffset forklength framelength forkcg1 forkcg3 framecg1 "
        "framecg3 Iwr11 Iwr22 Iwf11 Iwf22 Iframe11 Iframe22 Iframe33 Iframe31 Ifork11 "
        "Ifork22 Ifork33 Ifork31 g mframe mfork mwf mwr")
    n = ReferenceFrame("N")
    yaw = n.orientnew("Y", "Axis", [q1, n.z])
    roll = yaw.orientnew("R", "Axis", [q2, yaw.x])
    frame = roll.orientnew("Frame", "Axis", [q4 + htangle, roll.y])
    wheel_r = ReferenceFrame("WR")
    temp_frame = frame.orientnew("TempFrame", "Axis", [-htangle, frame.y])
    fork = frame.orientnew("Fork", "Axis", [q5, frame.x])
    temp_fork = fork.orientnew("TempFork", "Axis", [-htangle, fork.y])
    wheel_f = ReferenceFrame("WF")

    wr_cont = Point("WR_cont")
    wr_mc = wr_cont.locatenew("WR_mc", wr_rad * roll.z)
    steer = wr_mc.locatenew("Steer", framelength * frame.z)
    frame_mc = wr_mc.locatenew("Frame_mc", -framecg1 * frame.x + framecg3 * frame.z)
    fork_mc = steer.locatenew("Fork_mc", -forkcg1 * fork.x + forkcg3 * fork.z)
    wf_mc = steer.locatenew("WF_mc", forklength * fork.x + forkoffset * fork.z)
    wf_cont = wf_mc.locatenew("WF_cont", wf_rad * (dot(fork.y, yaw.z) * fork.y
                                                   - yaw.z).normalize())
    yaw.set_ang_vel(n, u1 * yaw.z)
    roll.set_ang_vel(yaw, u2 * roll.x)
    wheel_r.set_ang_vel(frame, u3 * frame.y)
    frame.set_ang_vel(roll, u4 * frame.y)
    fork.set_ang_vel(frame, u5 * fork.x)
    wheel_f.set_ang_vel(fork, u6 * fork.y)
    wr_cont.set_vel(n, 0)
    wr_mc.v2pt_theory(wr_cont, n, wheel_r)
    steer.v2pt_theory(wr_mc, n, frame)
    frame_mc.v2pt_theory(wr_mc, n, frame)
    fork_mc.v2pt_theory(steer, n, fork)
    wf_mc.v2pt_theory(steer, n, fork)
    wf_cont.v2pt_theory(wf_mc, n, wheel_f)

    bodies = [
        RigidBody("BodyFrame", frame_mc, frame, mframe,
                  (inertia(temp_frame, iframe11, iframe22, iframe33, 0, 0, iframe31),
                   frame_mc)),
        RigidBody("BodyFork", fork_mc, fork, mfork,
                  (inertia(temp_fork, ifork11, ifork22, ifork33, 0, 0, ifork31), fork_mc)),
        RigidBody("BodyWR", wr_mc, wheel_r, mwr, (inertia(frame, iwr11, iwr22, iwr11), wr_mc)),
        RigidBody("BodyWF", wf_mc, wheel_f, mwf, (inertia(fork, iwf11, iwf22, iwf11), wf_mc)),
    ]
    loads = [(frame_mc, -mframe * g * yaw.z), (fork_mc, -mfork * g * yaw.z),
             (wf_mc, -mwf * g * yaw.z), (wr_mc, -mwr * g * yaw.z)]
    kane = KanesMethod(
        n, q_ind=[q1, q2, q5], q_dependent=[q4],
        configuration_constraints=[wf_cont.pos_from(wr_cont) & yaw.z],
        u_ind=[u2, u3, u5], u_dependent=[u1, u4, u6],
        velocity_constraints=[wf_cont.vel(n) & yaw.x, wf_cont.vel(n) & yaw.y,
                              wf_cont.vel(n) & yaw.z],
        kd_eqs=[q1d - u1, q2d - u2, q4d - u4, q5d - u5], constraint_solver="CRAMER")
    kane.kanes_equations(bodies, loads)

    # Meijaard et al.'s benchmark parameters in this parametrization (as SymPy's test)
    rad_r, rad_f, trail, wheelbase = 0.3, 0.35, 0.08, 1.02
    hta = float(sp.pi / 2 - sp.pi / 10)
    rake = -(trail * np.sin(hta) - rad_f * np.cos(hta))
    frame_cg_x, frame_cg_z, fork_cg_x, fork_cg_z = 0.3, 0.9, 0.9, 0.7
    frame_length = wheelbase * np.sin(hta) - (rake - (rad_f - rad_r) * np.cos(hta))
    frame_cg_norm = (frame_cg_z - rad_r - (frame_cg_x / np.sin(hta)) * np.cos(hta)) * np.sin(hta)
    frame_cg_par = (frame_cg_x / np.sin(hta)
                    + (frame_cg_z - rad_r - frame_cg_x / np.sin(hta) * np.cos(hta))
                    * np.cos(hta))
    tempa, tempb = fork_cg_z - rad_f, wheelbase - fork_cg_x
    tempc = np.hypot(tempa, tempb)
    fork_l = wheelbase * np.cos(hta) - (rad_f - rad_r) * np.sin(hta)
    fork_cg_norm = rake + tempc * np.sin(np.pi / 2 - hta - np.arccos(tempa / tempc))
    fork_cg_par = tempc * np.cos((np.pi / 2 - hta) - np.arccos(tempa / tempc)) - fork_l
    v = sp.Symbol("v")
    values = {wf_rad: rad_f, wr_rad: rad_r, htangle: hta, forkoffset: rake, forklength: fork_l,
              framelength: frame_length, forkcg1: fork_cg_par, forkcg3: fork_cg_norm,
              framecg1: frame_cg_norm, framecg3: frame_cg_par, iwr11: 0.0603, iwr22: 0.12,
              iwf11: 0.1405, iwf22: 0.28, ifork11: 0.05892, ifork22: 0.06, ifork33: 0.00708,
              ifork31: 0.00756, iframe11: 9.2, iframe22: 11, iframe33: 2.8, iframe31: -2.4,
              mfork: 4, mframe: 85, mwf: 3, mwr: 2, g: 9.81}
    point = {q1: 0, q2: 0, q4: 0, q5: 0, u1: 0, u2: 0, u3: v / rad_r, u4: 0, u5: 0,
             u6: v / rad_f}
    a = kane.linearize(op_point=[kane.kindiffdict(), point], A_and_B=True,
                       linear_solver="CRAMER")[0]
    a = a.subs(point).xreplace(values).xreplace({v: 5.0}).evalf()
    left = a.free_symbols | a.atoms(sp.Function)
    if left:
        raise RuntimeError(f"the linear model still holds {sorted(map(str, left))}")
    a = np.array([[complex(x) for x in a.row(i)] for i in range(a.rows)])
    if np.max(np.abs(a.imag)) > 1e-12 * max(1.0, np.max(np.abs(a.real))):
        raise RuntimeError("the linear model is complex")
    a = a.real
    # roll q2, steer q5 and their rates u2, u5, in KanesMethod's state order:
    # [q1, q2, q5, u2, u3, u5] (independent states) or with q4 (and u1, u4, u6) as well
    rows = {6: [1, 2, 3, 5], 7: [1, 2, 4, 6], 10: [1, 2, 5, 7]}[a.shape[0]]
    return np.linalg.eigvals(a[np.ix_(rows, rows)])


#: A state away from rest, for the entry-by-entry comparison (at rest most entries are 0).
AWAY = {"q4": 0.1, "q7": 0.2, "u4": 0.3, "u6": -50 / 3, "u7": -0.2}


def octave_whipple(values=None):
    """GNU Octave running Autolev's WhippleAlgebraic.m (a copy in a scratch folder, its
    input lines set to ``values``); its aMat read back entry by entry."""
    import re

    text = (SHARED / "autolevtoolkit" / "WhippleAlgebraic.m").read_text()
    for name, value in (values or {}).items():
        text = re.sub(rf"^({name}\s+=\s+)[^;]+;", rf"\g<1>{value!r};", text, count=1,
                      flags=re.MULTILINE)
    with tempfile.TemporaryDirectory() as scratch:
        (Path(scratch) / "WhippleAlgebraic.m").write_text(text)
        done = subprocess.run(["octave", "--no-gui", "--quiet", "--eval",
                               "WhippleAlgebraic; global aMat; fprintf('%.17g\\n', aMat');"],
                              check=False, cwd=scratch, capture_output=True, text=True,
                              timeout=600)  # it complains on exit after printing
    numbers = []
    for line in done.stdout.split():
        try:
            numbers.append(float(line))
        except ValueError:
            continue
    return np.array(numbers[-121:]).reshape(11, 11)


def alrun_at(values):
    """alrun's aMat at the script's INPUT values with ``values`` changed."""
    import alrun
    from alrun.backends.linearize import evaluate

    model = alrun.load(WHIPPLE)
    amat = model.workspace.values["amat"]
    return evaluate(model, list(amat), values).real.reshape(amat.shape)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-sympy", action="store_true")
    parser.add_argument("--no-octave", action="store_true")
    options = parser.parse_args()
    if not WHIPPLE.exists():
        print(f"Whipple.al is not in {WHIPPLE.parent}")
        return 1
    rows = []
    seconds, (found, stages, count) = timed("alrun Whipple.al", alrun_whipple)
    rows.append(("alrun Whipple.al (parse, derive, linearize, evaluate)", seconds, found))
    for stage, s in stages.items():
        print(f"  {stage}: {s:.2f} s")
    print(f"  z's: {count}")
    if not options.no_sympy:
        seconds, found = timed("SymPy KanesMethod bicycle", sympy_bicycle)
        rows.append(("SymPy KanesMethod + linearize (test_kane3's bicycle)", seconds, found))
    if not options.no_octave and shutil.which("octave"):
        seconds, octave = timed("Octave WhippleAlgebraic.m", octave_whipple)
        rows.append(("GNU Octave running Autolev's WhippleAlgebraic.m", seconds, None))
        for values in ({}, AWAY):
            octave, ours = octave_whipple(values), alrun_at(values)
            error = np.max(np.abs(ours - octave) / np.maximum(np.abs(octave), 1.0))
            print(f"  aMat at the INPUT values with {values or 'no change'}: alrun vs Octave, "
                  f"max |difference| / max(|entry|, 1) = {error:.1e} over 121 entries, "
                  f"{np.count_nonzero(octave)} non-zero")
    expected = sorted(MEIJAARD, key=lambda z: (z.real, z.imag))
    print("\n| run | wall s | x alrun | max eigenvalue error vs Meijaard |\n|---|---|---|---|")
    for label, s, values in rows:
        error = ("" if values is None else f"{max(abs(a - b) for a, b in zip(sorted(values, key=lambda z: (z.real, z.imag)), expected)):.1e}")
        print(f"| {label} | {s:.2f} | {s / rows[0][1]:.1f} | {error} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
