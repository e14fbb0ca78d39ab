#!/usr/bin/python3
"""check_channel.py RICOCHET PRM [--tolerance TOL]

Runs the subsonic channel PRM (parameter_files/gas-subsonic-channel.prm:
subsonic inflow from a reservoir p0, T0 on the left, subsonic outflow at
static pressure p on the right, slip walls) and asserts that every cell
of cells.csv holds the uniform isentropic state of p0/p:
  M^2 = 2/(gamma - 1) ((p0/p)^((gamma - 1)/gamma) - 1),
  T = T0 / (1 + (gamma - 1)/2 M^2),  u = M sqrt(gamma R T),
to the relative tolerance TOL (default 1e-3).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, write_study  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("exe")
parser.add_argument("prm")
parser.add_argument("--tolerance", type=float, default=1e-3)
args = parser.parse_args()
GAMMA, R, P0, T0, P = 1.4, 287.05, 1.2e5, 300.0, 1e5
M2 = 2 / (GAMMA - 1) * ((P0 / P) ** ((GAMMA - 1) / GAMMA) - 1)
T = T0 / (1 + 0.5 * (GAMMA - 1) * M2)
U = math.sqrt(M2 * GAMMA * R * T)
print(f"exact: Mach {math.sqrt(M2):.6f}, T = {T:.4f} K, u = {U:.4f} m/s, p = {P:g} Pa")

with tempfile.TemporaryDirectory() as tmp:
    prm = os.path.join(tmp, "study.prm")
    write_study(args.prm, prm, {"Output directory": tmp})
    run = subprocess.run([args.exe, prm], capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        sys.exit("FAIL: ricochet failed")
    rows = read_numbers(os.path.join(tmp, "cells.csv"))

failed = 0
for name, exact, values in (
        ("pressure", P, [float(r["p"]) for r in rows]),
        ("velocity", U, [float(r["ux"]) for r in rows]),
        ("temperature", T, [float(r["p"]) / (float(r["rho"]) * R) for r in rows])):
    worst = max(abs(v / exact - 1) for v in values)
    ok = worst <= args.tolerance
    failed += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: largest relative deviation "
          f"{worst:.3e} over {len(rows)} cells (tolerance {args.tolerance:g})")
sys.exit(1 if failed else 0)
