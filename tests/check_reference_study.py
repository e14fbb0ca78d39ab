#!/usr/bin/python3
"""check_reference_study.py clean-forces | mesh-convergence  (issue 13)

Runs scripts/reference-study (two steel spheres head-on; axisymmetric,
local refinement 0.5 R, time step safety factor 0.8, the 3D default) and
asserts that the contact forces of the reference collisions are readable.

clean-forces: the six collisions (elastic and J2 at 50, 100, 150 m/s each),
2 local levels. For every case
  sampled / filtered peak force <= 1.05      (measured 1.004-1.031)
  energy created by the scheme <= 1e-3       (stable at the 3D safety
                                              factor; undamped: 1.8e-2)
and for the elastic ones the energy the normal contact damping dissipates
  <= 0.5 % of the impact energy              (measured 6e-5-1.1e-4)
  rebound ratio >= 0.995                     (measured 0.9961-0.9992)

mesh-convergence: J2 at 150 m/s on 2 and 3 local levels (1442 and 4202
cells): filtered peak forces within 3 % (measured 3350 / 3320 N: 0.9 %),
rebound ratios within 1 % (0.1724 / 0.1734), contact times within 1 %.

A missing, NaN or infinite number fails.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def study(directory, *arguments):
    command = [os.path.join(top, "scripts", "reference-study"), "--axisymmetric",
               "--np", "2", "--out", directory, *arguments]
    r = subprocess.run(command, capture_output=True, text=True)
    print(r.stdout)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)}\n{r.stderr}")
    rows = list(csv.DictReader(open(os.path.join(directory, "results.csv"))))
    for row in rows:
        for key, value in row.items():
            if key != "material" and not math.isfinite(float(value)):
                sys.exit(f"FAIL: {key} = {value} in {row['material']} {row['speed_m_per_s']}")
    return rows


def case(row):
    return f"{row['material']} {row['speed_m_per_s']} m/s"


mode = sys.argv[1] if len(sys.argv) > 1 else ""
checks = []
with tempfile.TemporaryDirectory() as tmp:
    if mode == "clean-forces":
        rows = study(tmp)
        if len(rows) != 6:
            sys.exit(f"FAIL: {len(rows)} cases instead of 6")
        for row in rows:
            ratio = float(row["peak_force_sampled_N"]) / float(row["peak_force_N"])
            checks.append((f"{case(row)}: sampled / filtered peak force - 1",
                           ratio - 1, 0.0, 0.05))
            checks.append((f"{case(row)}: energy created / impact energy",
                           max(0.0, float(row["energy_created"])), 0.0, 1e-3))
            if row["material"] == "elastic":
                checks.append((f"{case(row)}: contact damping / impact energy",
                               float(row["contact_damping_fraction"]), 0.0, 0.005))
                checks.append((f"{case(row)}: 1 - rebound ratio",
                               max(0.0, 1 - float(row["rebound_ratio"])), 0.0, 0.005))
    elif mode == "mesh-convergence":
        coarse, fine = (study(os.path.join(tmp, str(levels)), "--materials", "elastic-plastic",
                              "--speeds", "150", "--local-levels", str(levels))[0]
                        for levels in (2, 3))
        for key, tolerance in (("peak_force_N", 0.03), ("rebound_ratio", 0.01),
                               ("contact_duration_us", 0.01)):
            checks.append((f"J2 150 m/s, {key}: 2 / 3 local levels - 1",
                           float(coarse[key]) / float(fine[key]) - 1, 0.0, tolerance))
    else:
        sys.exit(__doc__)
run_checks(checks)
