#!/usr/bin/python3
"""check_gas.py MODE RICOCHET PRM [NAME=VALUE ...] [--momentum-tolerance=T]
                [--ranks=N,M,...] [--gmsh-ogrid]

NAME=VALUE pairs change PRM (tests/check_tools.py:write_study): a plain
NAME replaces every `set NAME = ...` line and must exist in PRM; a path
('Gas/Viscosity=0.5') also inserts the entry where PRM does not set it.

closed-box: runs PRM (a box with slip walls everywhere) on 2 ranks and
  asserts that total mass and energy change by less than 1e-12 (relative)
  and that the total momentum of the symmetric state stays below 1e-12 of
  mass times sound speed (or T). The walls push on the gas, so the
  momentum is zero by mirror symmetry only; kinks of the limiters and of
  the shock switch amplify the round-off that breaks it (see
  parameter_files/gas-closed-box.prm).
--gmsh-ogrid: the study runs on the O-grid .msh of tests/make_ogrid_msh.py
  (Domain = gmsh; for parameter_files/gas-cylinder-mach3.prm).

ranks: runs PRM on 1 and on 2 ranks (--ranks: 1 and each of these) and
  asserts that every cell's density,
  velocity and pressure are bit-identical (cells.csv prints 17 digits): the
  interior faces are sorted by the global indices of their cells, so every
  cell adds the same fluxes in the same order on any partition. (Before
  that sort, limiter switches amplified the order-dependent round-off to
  4e-5 with HLLE and to 1e-3 with Venkatakrishnan after 264 steps.)
"""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import command, read_numbers, write_study  # noqa: E402

mode, exe, prm = sys.argv[1:4]
# --momentum-tolerance=T (closed-box): the bound on the momentum of the
# symmetric state (default 1e-12 of mass times sound speed).
momentum_tolerance = 1e-12
for a in [a for a in sys.argv[4:] if a.startswith("--momentum-tolerance=")]:
    momentum_tolerance = float(a.split("=", 1)[1])
rank_counts = [2]
for a in [a for a in sys.argv[4:] if a.startswith("--ranks=")]:
    rank_counts = [int(n) for n in a.split("=", 1)[1].split(",")]
edits = dict(a.split("=", 1) for a in sys.argv[4:] if not a.startswith("--"))
gmsh_ogrid = "--gmsh-ogrid" in sys.argv[4:]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def run(np, directory):
    os.makedirs(directory)
    study = os.path.join(directory, "study.prm")
    mesh = {}
    if gmsh_ogrid:
        mesh = {"Domain": "gmsh", "Mesh file": os.path.join(directory, "ogrid.msh"),
                "Boundary ids": "left: 1; right: 2; bottom: 3; top: 4; hole: 5"}
        subprocess.run([sys.executable, os.path.join(os.path.dirname(
            os.path.abspath(__file__)), "make_ogrid_msh.py"), mesh["Mesh file"]],
            check=True)
    write_study(prm, study, dict(edits, **mesh, **{"Output directory": directory,
                                                   "Field output interval": "0"}))
    result = subprocess.run(command(exe, study, np),
                            capture_output=True, text=True, env=env)
    print(result.stdout[-600:])
    if result.returncode != 0:
        print(result.stderr)
        sys.exit(f"FAIL: ricochet failed on {np} rank(s)")
    return json.load(open(os.path.join(directory, "summary.json")))


def cells(directory):
    rows = read_numbers(os.path.join(directory, "cells.csv"))
    key = [k for k in rows[0] if k in ("x", "y", "z")]
    return sorted(rows, key=lambda r: tuple(round(float(r[k]), 12) for k in key))


bad = 0
with tempfile.TemporaryDirectory() as tmp:
    if mode == "closed-box":
        s = run(2, os.path.join(tmp, "box"))
        dim = int(s["dimension"])
        c = math.sqrt(1.4 * 287.05 * 300)
        momentum = math.sqrt(sum(s[f"final_momentum_{a}"] ** 2 for a in "xyz"[:dim]))
        if not all(math.isfinite(s[k]) for k in ("max_relative_mass_change",
                                                 "max_relative_energy_change",
                                                 "final_mass")):
            sys.exit("FAIL: the summary holds values that are not finite")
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
        run(1, os.path.join(tmp, "1"))
        a = cells(os.path.join(tmp, "1"))
        for n in rank_counts:
            run(n, os.path.join(tmp, str(n)))
            b = cells(os.path.join(tmp, str(n)))
            if len(a) != len(b) or not a:
                sys.exit(f"FAIL: {len(a)} cells on 1 rank, {len(b)} on {n}")
            for field in [k for k in a[0] if k not in ("x", "y", "z")]:
                values = [(float(r[field]), float(q[field])) for r, q in zip(a, b)]
                if not all(math.isfinite(u) and math.isfinite(v) for u, v in values):
                    sys.exit(f"FAIL: {field} is not finite in some cell")
                scale = max(abs(u) for u, _ in values) or 1.0
                worst = max(abs(u - v) for u, v in values) / scale
                ok = worst == 0
                bad += not ok
                print(f"{'PASS' if ok else 'FAIL'} {field}: largest 1-vs-{n}-rank "
                      f"difference {worst:.2e} of its scale (required: 0, bit-identical)")
sys.exit(1 if bad else 0)
