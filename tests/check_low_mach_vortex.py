#!/usr/bin/python3
"""check_low_mach_vortex.py RICOCHET PRM   (issue 15, the low-Mach correction)

Runs the stationary isentropic vortex PRM (parameter_files/
gas-low-mach-vortex.prm: Mach 0.055, one revolution of the core) with
'Gas/Low Mach correction' true and false and compares each end state with
the exact (steady, initial) vortex: the velocity error L1(|u - u_exact|) /
u_max over the cells and the kinetic energy kept, sum rho |u|^2 against the
exact one. With the correction: error <= 4e-3 (measured 1.45e-3) and >= 99 %
of the kinetic energy kept (99.79 %); the correction must cut the error at
least 4-fold (measured 7.3-fold: the upwind flux's O(c/u) dissipation,
Guillard & Viozat 1999, is what it removes). A failed run, a missing
column or a NaN fails.
"""
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import command, read_numbers, write_study  # noqa: E402

exe, template = sys.argv[1], sys.argv[2]
GAMMA, B = 1.4, 0.25
U_MAX = B / (2 * math.pi)  # the velocity scale (peak speed e^0.5 U_MAX = 0.0656)


def exact(x, y):
    """rho, ux, uy of the steady vortex at (x, y)."""
    f = B / (2 * math.pi) * math.exp((1 - x * x - y * y) / 2)
    rho = (1 - (GAMMA - 1) * B * B / (8 * GAMMA * math.pi ** 2)
           * math.exp(1 - x * x - y * y)) ** (1 / (GAMMA - 1))
    return rho, -f * y, f * x


results = {}
with tempfile.TemporaryDirectory() as tmp:
    for correction in ("true", "false"):
        out = os.path.join(tmp, correction)
        study = os.path.join(tmp, correction + ".prm")
        write_study(template, study, {"Low Mach correction": correction,
                                      "Output directory": out})
        run = subprocess.run(command(exe, study, 1), capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"FAIL: the run with the correction {correction} failed\n"
                     f"{run.stdout[-2000:]}{run.stderr[-2000:]}")
        rows = read_numbers(os.path.join(out, "cells.csv"))
        if not rows or any(k not in rows[0] for k in ("x", "y", "rho", "ux", "uy")):
            sys.exit("FAIL: cells.csv has no rows or lacks x, y, rho, ux, uy")
        error = energy = exact_energy = 0.0
        for r in rows:
            x, y, rho, ux, uy = (float(r[k]) for k in ("x", "y", "rho", "ux", "uy"))
            if not all(math.isfinite(v) for v in (rho, ux, uy)):
                sys.exit(f"FAIL: a cell state is not finite at ({x}, {y})")
            rho0, ux0, uy0 = exact(x, y)
            error += math.hypot(ux - ux0, uy - uy0)
            energy += rho * (ux * ux + uy * uy)
            exact_energy += rho0 * (ux0 * ux0 + uy0 * uy0)
        results[correction] = (error / len(rows) / U_MAX, energy / exact_energy)
        print(f"Low Mach correction {correction}: L1(u) / u_max = "
              f"{results[correction][0]:.4e}, kinetic energy kept "
              f"{results[correction][1]:.5f}")
with_fix, without = results["true"], results["false"]
ratio = without[0] / with_fix[0]
bad = 0
for name, ok, text in (
        ("velocity error with the correction", with_fix[0] <= 4e-3,
         f"{with_fix[0]:.4e} (at most 4e-3)"),
        ("kinetic energy kept with the correction", with_fix[1] >= 0.99,
         f"{with_fix[1]:.5f} (at least 0.99)"),
        ("error without / with the correction", ratio >= 4, f"{ratio:.2f} (at least 4)")):
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {text}")
sys.exit(1 if bad else 0)
