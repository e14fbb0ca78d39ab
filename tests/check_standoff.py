#!/usr/bin/python3
"""check_standoff.py RICOCHET PRM [--mach M] [--refinement N] [--ranks P]
                    [--billig-tolerance T] [--reference D --reference-tolerance T]
                    [--output DIR] [--end-time T] [--ogrid "ARGS"]
                    [--set NAME=VALUE ...]

Runs the cylinder study PRM (parameter_files/gas-cylinder-mach3.prm; the
free-stream Mach number M and the global refinement N replace its values)
and measures the bow-shock stand-off in front of the circular cylinder
(centre at the origin, radius 'Hole radius', flow along +x) from cells.csv:
on the stagnation line (the two rows of cells next to y = 0 upstream of
the cylinder) the shock is where the density first crosses the mean of the
free-stream value and the value behind a normal shock, rho2/rho1 =
(gamma+1) M^2 / ((gamma-1) M^2 + 2), linearly interpolated between cell
centres. Checks:
  - symmetry: the rows above and below y = 0 agree to 1e-2 (relative
    density; HLLE: up to 3.4e-3 in the cell at the stagnation point, which
    wobbles slightly, 2e-4 at the shock; the HLLC carbuncle: 1.1 at the
    shock);
  - Billig (1967), Delta/R = 0.386 exp(4.67/M^2) (an empirical fit with a
    few per cent scatter), within T (relative);
  - a reference D, within its tolerance: an independent solver's
    mesh-converged value (rhoCentralFoam, issue 16: 0.700 at Mach 3, 0.447
    at Mach 6).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import command, read_numbers, write_study  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("exe")
parser.add_argument("prm")
parser.add_argument("--mach", type=float, default=3.0)
parser.add_argument("--refinement", type=int)
parser.add_argument("--ranks", type=int, default=2)
parser.add_argument("--billig-tolerance", type=float, default=0.05)
parser.add_argument("--reference", type=float)
parser.add_argument("--reference-tolerance", type=float, default=0.01)
parser.add_argument("--output")
parser.add_argument("--end-time")
parser.add_argument("--ogrid", help="arguments of make_ogrid_msh.py: run on "
                    "a Gmsh O-grid mesh (Domain = gmsh) made by it")
parser.add_argument("--set", action="append", default=[],
                    help="NAME=VALUE: replace the value of 'set NAME' lines")
args = parser.parse_args()
GAMMA, R_GAS, T_INF, P_INF = 1.4, 287.05, 300.0, 1e5
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")

radius = None
for line in open(args.prm):
    if line.strip().startswith("set Hole radius"):
        radius = float(line.split("=")[1])
u_inf = args.mach * math.sqrt(GAMMA * R_GAS * T_INF)

with tempfile.TemporaryDirectory() as tmp:
    directory = args.output or tmp
    os.makedirs(directory, exist_ok=True)
    study = os.path.join(directory, "study.prm")
    mesh = {}
    if args.ogrid is not None:
        msh = os.path.join(directory, "ogrid.msh")
        subprocess.run([sys.executable, os.path.join(os.path.dirname(
            os.path.abspath(__file__)), "make_ogrid_msh.py"), msh] + args.ogrid.split(),
            check=True)
        mesh = {"Domain": "gmsh", "Mesh file": msh,
                "Global refinement": args.refinement or 0,
                "Boundary ids": "left: 1; right: 2; bottom: 3; top: 4; hole: 5"}
    write_study(args.prm, study, {
        "Global refinement": args.refinement,
        **mesh,
        **dict(a.split("=", 1) for a in args.set),
        "End time": args.end_time,
        "Output directory": directory,
        "Initial velocity": f"{u_inf!r}; 0",
        "Velocity": f"{u_inf!r}, 0"})
    run = subprocess.run(command(args.exe, study, args.ranks),
                         capture_output=True, text=True, env=env)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        sys.exit("FAIL: ricochet failed")
    rows = [(float(r["x"]), float(r["y"]), float(r["rho"]), float(r["volume"]))
            for r in read_numbers(os.path.join(directory, "cells.csv"))]

# The two rows of cells next to y = 0 upstream of the cylinder (the mesh is
# symmetric about it): among the cells within half a radius of the axis,
# those with no cell closer to the axis at about the same x (within 0.3 of
# their size; works for stretched cells of O-grids).
band = [(x, y, rho, math.sqrt(a)) for x, y, rho, a in rows
        if x < -radius and abs(y) < 0.5 * radius]
near = [c for c in band
        if not any(abs(o[1]) < abs(c[1]) and o[1] * c[1] > 0
                   and abs(o[0] - c[0]) < 0.3 * c[3] for o in band)]
upper = sorted((x, rho, h) for x, y, rho, h in near if y > 0)
lower = sorted((x, rho, h) for x, y, rho, h in near if y < 0)
checks = []
asymmetry = max(abs(a[1] - b[1]) / b[1] for a, b in zip(upper, lower))
checks.append(("symmetry about the stagnation line", asymmetry <= 1e-2,
               f"largest relative density difference {asymmetry:.2e} (tolerance 1e-2)"))
rho_inf = P_INF / (R_GAS * T_INF)
ratio = (GAMMA + 1) * args.mach ** 2 / ((GAMMA - 1) * args.mach ** 2 + 2)
level = 0.5 * (1 + ratio) * rho_inf
shock = spacing = None
for (x0, r0, _), (x1, r1, h1) in zip(upper, upper[1:]):
    if r0 < level <= r1:
        shock = x0 + (level - r0) / (r1 - r0) * (x1 - x0)
        spacing = h1
        break
if shock is None:
    sys.exit("FAIL: no shock found on the stagnation line")
standoff = (-radius - shock) / radius
billig = 0.386 * math.exp(4.67 / args.mach ** 2)
print(f"Mach {args.mach:g}, {len(rows)} cells: stand-off Delta/R = {standoff:.4f}; "
      f"cell size at the shock {spacing / radius:.4f} R")
deviation = standoff / billig - 1
checks.append((f"Billig Delta/R = {billig:.4f}", abs(deviation) <= args.billig_tolerance,
               f"deviation {deviation:+.2%} (tolerance {args.billig_tolerance:.0%})"))
if args.reference is not None:
    deviation = standoff / args.reference - 1
    checks.append((f"reference Delta/R = {args.reference}",
                   abs(deviation) <= args.reference_tolerance,
                   f"deviation {deviation:+.2%} (tolerance {args.reference_tolerance:.0%})"))
for name, ok, detail in checks:
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}")
sys.exit(0 if all(ok for _, ok, _ in checks) else 1)
