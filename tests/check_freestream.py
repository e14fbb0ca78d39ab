#!/usr/bin/python3
"""check_freestream.py OUTPUT_DIR RHO U,V[,W] P [TOLERANCE]  (issue 14)

Free-stream preservation on a moving mesh: every cell of cells.csv (the
gas at the end time) must hold the uniform state (RHO, velocity, P) to the
relative TOLERANCE (default 1e-12; velocity relative to its magnitude, or
for a gas at rest to its sound speed), and the cell volumes advanced by the swept volumes must equal the exact
volumes of the moved vertices at every time-series row to 1e-11
(summary.json max_mesh_volume_error; the volume recurrence accumulates
round-off: measured 7e-14 in 2D and 7e-13 in 3D after 300 steps). The run
must have taken steps and cells.csv must have cells. A NaN fails."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

out = sys.argv[1]
rho0, p0 = float(sys.argv[2]), float(sys.argv[4])
u0 = [float(v) for v in sys.argv[3].split(",")]
tolerance = float(sys.argv[5]) if len(sys.argv) > 5 else 1e-12
rows = read_numbers(os.path.join(out, "cells.csv"))
if not rows:
    sys.exit("FAIL: cells.csv has no cells")
# Velocity errors relative to the flow speed, or for a gas at rest to its
# sound speed.
speed = math.sqrt(sum(v * v for v in u0)) or math.sqrt(1.4 * p0 / rho0)
axes = "xyz"[:len(u0)]
errors = {"density": 0.0, "velocity": 0.0, "pressure": 0.0}
for r in rows:
    values = [float(r["rho"]), float(r["p"])] + [float(r["u" + a]) for a in axes]
    if not all(math.isfinite(v) for v in values):
        sys.exit(f"FAIL: not finite in cells.csv: {r}")
    errors["density"] = max(errors["density"], abs(values[0] / rho0 - 1))
    errors["pressure"] = max(errors["pressure"], abs(values[1] / p0 - 1))
    du = math.sqrt(sum((v - w) ** 2 for v, w in zip(values[2:], u0)))
    errors["velocity"] = max(errors["velocity"], du / speed)
s = json.load(open(os.path.join(out, "summary.json")))
checks = [(f"largest relative {k} error over {len(rows)} cells", v, 0.0, tolerance)
          for k, v in errors.items()]
checks.append(("largest relative cell volume error (swept vs exact)",
               s["max_mesh_volume_error"], 0.0, 1e-11))
checks.append(("steps taken > 10", min(s["n_steps"], 11), 11, 0))
run_checks(checks)
