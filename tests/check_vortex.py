#!/usr/bin/python3
"""check_vortex.py RICOCHET PRM N1,N2,N3 [--limiter L] [--min-order P]

Runs the isentropic vortex PRM on N x N cells, compares the density of
cells.csv with the exact solution (the initial vortex moved by the uniform
velocity (0.5, 0) for the end time 2) and prints the L1 error (domain
average) and the observed order between successive meshes. Fails when the
order between the two finest meshes is below P.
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
parser.add_argument("cells")
parser.add_argument("--limiter")
parser.add_argument("--min-order", type=float)
args = parser.parse_args()
GAMMA, BETA, T_END, U0 = 1.4, 5.0, 2.0, 0.5


def exact_density(x, y):
    x -= U0 * T_END
    r2 = x * x + y * y
    temperature = 1 - (GAMMA - 1) * BETA ** 2 / (8 * GAMMA * math.pi ** 2) * math.exp(1 - r2)
    return temperature ** (1 / (GAMMA - 1))


errors = []
with tempfile.TemporaryDirectory() as tmp:
    for n in (int(v) for v in args.cells.split(",")):
        directory = os.path.join(tmp, str(n))
        os.makedirs(directory)
        prm = os.path.join(directory, "study.prm")
        write_study(args.prm, prm, {"Subdivisions": f"{n}, {n}",
                                    "Output directory": directory,
                                    "Limiter": args.limiter})
        run = subprocess.run([args.exe, prm], capture_output=True, text=True)
        if run.returncode != 0:
            print(run.stdout, run.stderr)
            sys.exit(f"FAIL: ricochet failed at {n} cells")
        rows = read_numbers(os.path.join(directory, "cells.csv"))
        error = sum(abs(float(r["rho"]) - exact_density(float(r["x"]), float(r["y"])))
                    for r in rows) / len(rows)
        errors.append((n, error))
        order = ""
        if len(errors) > 1:
            (n0, e0), (n1, e1) = errors[-2], errors[-1]
            order = f", observed order {math.log(e0 / e1) / math.log(n1 / n0):.3f}"
        print(f"{n:4d}^2 cells: L1(rho) = {error:.4e}{order}", flush=True)
(n0, e0), (n1, e1) = errors[-2], errors[-1]
order = math.log(e0 / e1) / math.log(n1 / n0)
if args.min_order is not None and order < args.min_order:
    print(f"FAIL: observed order {order:.3f} < {args.min_order}")
    sys.exit(1)
print("PASS")
