#!/usr/bin/python3
"""check_gas.py MODE RICOCHET PRM [NAME=VALUE ...] [--momentum-tolerance=T]

NAME=VALUE pairs replace the value of every `set NAME = ...` line of PRM
(e.g. Viscosity=1e-3 "Type=no-slip wall" for a viscous closed box).

closed-box: runs PRM (a box with slip walls everywhere) on 2 ranks and
  asserts that total mass and energy change by less than 1e-12 (relative)
  and that the total momentum of the symmetric state stays below 1e-12 of
  mass times sound speed (or T). The walls push on the gas, so the
  momentum is zero by mirror symmetry only; kinks of the limiters and of
  the shock switch amplify the round-off that breaks it (see
  parameter_files/gas-closed-box.prm).
ranks: runs PRM on 1 and on 2 ranks and asserts that every cell's density,
  velocity and pressure are bit-identical (cells.csv prints 17 digits): the
  interior faces are sorted by the global indices of their cells, so every
  cell adds the same fluxes in the same order on any partition. (Before
  that sort, limiter switches amplified the order-dependent round-off to
  4e-5 with HLLE and to 1e-3 with Venkatakrishnan after 264 steps.)
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import write_study  # noqa: E402

mode, exe, prm = sys.argv[1:4]
# --momentum-tolerance=T (closed-box): the bound on the momentum of the
# symmetric state (default 1e-12 of mass times sound speed).
momentum_tolerance = 1e-12
for a in [a for a in sys.argv[4:] if a.startswith("--momentum-tolerance=")]:
    momentum_tolerance = float(a.split("=", 1)[1])
edits = dict(a.split("=", 1) for a in sys.argv[4:] if not a.startswith("--"))
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def run(np, directory):
    os.makedirs(directory)
    study = os.path.join(directory, "study.prm")
    write_study(prm, study, dict(edits, **{"Output directory": directory,
                                           "Field output interval": "0"}))
    result = subprocess.run(["mpirun", "-np", str(np), exe, study],
                            capture_output=True, text=True, env=env)
    print(result.stdout[-600:])
    if result.returncode != 0:
        print(result.stderr)
        sys.exit(f"FAIL: ricochet failed on {np} rank(s)")
    return json.load(open(os.path.join(directory, "summary.json")))


def cells(directory):
    rows = list(csv.DictReader(open(os.path.join(directory, "cells.csv"))))
    key = [k for k in rows[0] if k in ("x", "y", "z")]
    return sorted(rows, key=lambda r: tuple(round(float(r[k]), 12) for k in key))


bad = 0
with tempfile.TemporaryDirectory() as tmp:
    if mode == "closed-box":
        s = run(2, os.path.join(tmp, "box"))
        dim = int(s["dimension"])
        c = math.sqrt(1.4 * 287.05 * 300)
        momentum = math.sqrt(sum(s[f"final_momentum_{a}"] ** 2 for a in "xyz"[:dim]))
        checks = [("mass", s["max_relative_mass_change"], 1e-12),
                  ("energy", s["max_relative_energy_change"], 1e-12),
                  ("momentum / (mass c)", momentum / (s["final_mass"] * c),
                   momentum_tolerance)]
        for name, value, tolerance in checks:
            ok = value <= tolerance
            bad += not ok
            print(f"{'PASS' if ok else 'FAIL'} relative change of {name}: {value:.3e} "
                  f"(tolerance {tolerance:g})")
    else:
        run(1, os.path.join(tmp, "one"))
        run(2, os.path.join(tmp, "two"))
        a, b = cells(os.path.join(tmp, "one")), cells(os.path.join(tmp, "two"))
        if len(a) != len(b):
            sys.exit("FAIL: different numbers of cells")
        for field in [k for k in a[0] if k not in ("x", "y", "z")]:
            scale = max(abs(float(r[field])) for r in a) or 1.0
            worst = max(abs(float(r[field]) - float(q[field])) for r, q in zip(a, b)) / scale
            ok = worst == 0
            bad += not ok
            print(f"{'PASS' if ok else 'FAIL'} {field}: largest 1-vs-2-rank difference "
                  f"{worst:.2e} of its scale (required: 0, bit-identical)")
sys.exit(1 if bad else 0)
