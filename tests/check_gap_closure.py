#!/usr/bin/python3
"""check_gap_closure.py OUTPUT_DIR  (parameter_files/gas-gap-closure.prm)

Gap closure on the moving gas mesh (issue 14): two cylinders driven
together until their prescribed gap is negative, held, and driven apart.
Checks: the run completes (no cell inverts or degenerates: the quality
monitor would stop it); the gas mass is kept to 1e-12 and the energy
balance |E - E0 + W| / E0 (W: the work of the moving walls and of the
closed cells' walls) to 1e-12 over the run; the cell volumes equal the
exact volumes of the moved vertices to 1e-11; the gap closes (closed_area >
0 in every row of the hold, 1.0e-4 <= t <= 1.5e-4 s) and opens again (0 at
the end, and before 5e-5 s); the time step never falls below 1e-9 s (the
closed cells leave the CFL condition). Measured: mass 1.1e-13, energy
balance 1.3e-13, volumes 2.1e-13, closed 7.9e-5 .. 1.75e-4 s at 2.38 cm of
wall, smallest dt 7.5e-9 s, smallest scaled Jacobian 0.14, largest aspect
ratio 89. A NaN, a missing entry or column fails."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

out = sys.argv[1]
s = json.load(open(os.path.join(out, "summary.json")))
rows = read_numbers(os.path.join(out, "timeseries.csv"))
t = [float(r["time"]) for r in rows]
area = [float(r["closed_area"]) for r in rows]
dt = [float(r["dt"]) for r in rows[1:]]
values = [s["max_relative_mass_change"], s["max_relative_energy_balance_error"],
          s["max_mesh_volume_error"]] + area + dt
if not all(math.isfinite(v) for v in values):
    sys.exit("FAIL: a value is not finite")
hold = [a for ti, a in zip(t, area) if 1.0e-4 <= ti <= 1.5e-4]
early = [a for ti, a in zip(t, area) if ti < 5e-5]
if not hold or not early:
    sys.exit("FAIL: the time series has no rows in the hold or before 5e-5 s")
print(f"closed area: max {max(area):.4g} m, in the hold min {min(hold):.4g}; "
      f"final {area[-1]}; smallest dt {min(dt):.3g} s; scaled Jacobian "
      f"{s['min_scaled_jacobian']:.3f}, aspect ratio {s['max_aspect_ratio']:.1f}")
run_checks([
    ("largest relative change of the gas mass", s["max_relative_mass_change"], 0.0, 1e-12),
    ("largest relative energy balance error", s["max_relative_energy_balance_error"], 0.0, 1e-12),
    ("largest relative cell volume error", s["max_mesh_volume_error"], 0.0, 1e-11),
    ("the gap is closed throughout the hold (smallest closed area > 0)",
     min(min(hold), 1e-3) > 0, True, 0),
    ("the gap is open before it closes (closed area before 5e-5 s)", max(early), 0.0, 0.0),
    ("the gap opens again (closed area at the end)", area[-1], 0.0, 0.0),
    ("the run reaches its end time 2.5e-4 s", t[-1], 2.5e-4, 1e-12),
    ("smallest time step >= 1e-9 s", min(min(dt), 1e-9), 1e-9, 0.0),
])
