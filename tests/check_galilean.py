#!/usr/bin/python3
"""check_galilean.py RICOCHET PRM RANKS [--tolerance=T] [Entry=value ...]

Galilean check of the moving gas mesh (issue 14). PRM moves a body (hole 1,
Gas/Mesh motion/Type = rigid body, 'Translation = -U * t; 0[; 0]') through
gas at rest. The same body at rest in a stream of speed U on the fixed
mesh (Mesh motion/Type = none, Initial velocity U, a supersonic inflow on
the left) is the same problem seen from the body, so

  1. the force histories agree: max_t |F_moving(t) - F_rest(t)| over
     max_t |F_rest| <= T (default 1 %), the moving run's history
     interpolated to the times of the one at rest, after the first 5 % of
     the run (the impulsive start's first steps, of different sizes);
  2. the surface pressures agree: the cells next to the body (the N closest
     to its centre, N the number of its surface faces) matched by their
     position relative to the body, max |p_moving - p_rest| / max p_rest
     <= T.

The speed U and the other entries come from PRM; extra Entry=value pairs
change both runs. A failed run, a NaN, an unmatched cell or a missing
column fails."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from check_tools import command, read_numbers, run_checks, write_study  # noqa: E402

exe, prm, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
tolerance = 0.01
edits = {}
for a in sys.argv[4:]:
    if a.startswith("--tolerance="):
        tolerance = float(a.split("=", 1)[1])
    else:
        key, value = a.split("=", 1)
        edits[key] = value
text = open(prm).read()


def entry(name):
    m = re.search(r"^\s*set " + re.escape(name) + r"\s*=\s*(.*)$", text, re.M)
    if not m:
        sys.exit(f"FAIL: {prm} sets no '{name}'")
    return edits.get(name, m.group(1).strip())


dim = int(entry("Dimension"))
m = re.match(r"\s*-\s*([0-9.eE+-]+)\s*\*\s*t\s*;", entry("Translation"))
if not m:
    sys.exit("FAIL: the translation must read '-U * t; 0...'")
U = float(m.group(1))
center = np.array([float(v) for v in entry("Hole centers").split(",")][:dim])
radius = float(entry("Hole radius"))
level = int(entry("Global refinement"))
end = float(entry("End time"))
n_surface = 2 * dim * (2 ** level) ** (dim - 1)
zeros = "; 0" * (dim - 1)
density = entry("Initial density")
rest = {"Gas/Mesh motion/Type": "none", "Initial velocity": f"{U}{zeros}",
        "Gas/Boundary left/Type": "supersonic inflow",
        "Gas/Boundary left/Density": str(eval(density)),
        "Gas/Boundary left/Velocity": f"{U}" + ", 0" * (dim - 1),
        "Gas/Boundary left/Pressure": entry("Initial pressure")}
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def run(directory, changes):
    os.makedirs(directory)
    study = os.path.join(directory, "study.prm")
    write_study(prm, study, dict(edits, **changes, **{"Output directory": directory}))
    r = subprocess.run(command(exe, study, ranks), capture_output=True,
                       text=True, env=env)
    print(r.stdout[-400:])
    if r.returncode != 0:
        print(r.stderr[-2000:])
        sys.exit(f"FAIL: ricochet failed ({directory})")
    rows = read_numbers(os.path.join(directory, "timeseries.csv"))
    columns = [f"force_hole1_{a}" for a in "xyz"[:dim]]
    t = np.array([float(r["time"]) for r in rows])
    F = np.array([[float(r[c]) for c in columns] for r in rows])
    cells = read_numbers(os.path.join(directory, "cells.csv"))
    x = np.array([[float(c[a]) for a in "xyz"[:dim]] for c in cells])
    p = np.array([float(c["p"]) for c in cells])
    s = json.load(open(os.path.join(directory, "summary.json")))
    return t, F, x, p, s


with tempfile.TemporaryDirectory() as tmp:
    tm, Fm, xm, pm, sm = run(os.path.join(tmp, "moving"), {})
    tr, Fr, xr, pr, sr = run(os.path.join(tmp, "rest"), rest)
if not all(np.isfinite(a).all() for a in (Fm, Fr, pm, pr)):
    sys.exit("FAIL: a force or a pressure is not finite")
if abs(tm[-1] - end) > 1e-9 * end or abs(tr[-1] - end) > 1e-9 * end:
    sys.exit(f"FAIL: the runs end at {tm[-1]}, {tr[-1]}, not {end}")

# 1. Force histories (the moving run at the times of the run at rest).
keep = tr >= 0.05 * end
Fm_at = np.column_stack([np.interp(tr[keep], tm, Fm[:, d]) for d in range(dim)])
scale = np.max(np.linalg.norm(Fr[keep], axis=1))
force_error = np.max(np.linalg.norm(Fm_at - Fr[keep], axis=1)) / scale

# 2. Surface pressures: the cells next to the body, by position relative to
# the body (the moving body is at center - U t at the end).
shift = np.zeros(dim)
shift[0] = -U * end
rel_m = xm - (center + shift)
rel_r = xr - center
near_r = np.argsort(np.linalg.norm(rel_r, axis=1))[:n_surface]
worst_match, dp = 0.0, []
for i in near_r:
    d = np.linalg.norm(rel_m - rel_r[i], axis=1)
    j = int(np.argmin(d))
    worst_match = max(worst_match, d[j] / radius)
    dp.append(abs(pm[j] - pr[i]))
if worst_match > 1e-6:
    sys.exit(f"FAIL: a surface cell of the body at rest has no moving match "
             f"(distance {worst_match:.2e} radii)")
pressure_error = max(dp) / np.max(pr[near_r])
print(f"force history: max |F| {scale:.6g} N, largest difference {force_error:.3e} of it; "
      f"surface pressure: {n_surface} cells, max {np.max(pr[near_r]):.6g} Pa, "
      f"largest difference {pressure_error:.3e} of it; final force moving "
      f"{Fm[-1]} at rest {Fr[-1]}; the body moved by {shift[0] / radius:.3g} radii; "
      f"moving mesh volume error {sm['max_mesh_volume_error']:.2e}")
run_checks([
    ("force history, moving body vs body at rest (max difference / max force)",
     force_error, 0.0, tolerance),
    ("surface pressure, moving body vs body at rest (max difference / max)",
     pressure_error, 0.0, tolerance),
])
