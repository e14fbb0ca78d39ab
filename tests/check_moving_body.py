#!/usr/bin/python3
"""check_moving_body.py OUTPUT_DIR  (parameter_files/gas-oscillating-cylinder.prm)

A rigid body oscillating (translating and turning) in a closed box of gas
on a moving mesh (issue 14): the gas keeps its mass to 1e-12 (relative)
over the run, the cell volumes advanced by the swept volumes stay equal to
the exact volumes of the moved vertices to 1e-11, no cell inverts (the run
completes), and the moving body loads the gas: the force on the hole at
the end is above 1 N (at rest it is 0 to round-off: the gas starts
uniform), and the cells keep their shape: smallest scaled Jacobian over the
run above 0.3. Measured: mass 1.3e-13, volume 2.0e-13, force 42.6 N,
scaled Jacobian 0.51 (the plate mesh's skewed cells; aspect ratio 2.3). A
NaN or a missing entry fails."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
force = math.hypot(s["final_force_hole_x"], s["final_force_hole_y"])
values = [s["max_relative_mass_change"], s["max_mesh_volume_error"], force]
if not all(math.isfinite(v) for v in values):
    sys.exit(f"FAIL: not finite: {values}")
run_checks([
    ("largest relative change of the gas mass", s["max_relative_mass_change"], 0.0, 1e-12),
    ("largest relative cell volume error (swept vs exact)", s["max_mesh_volume_error"], 0.0, 1e-11),
    ("force of the gas on the moving body > 1 N", min(force, 1.0), 1.0, 0.0),
    ("steps taken > 100", min(s["n_steps"], 101), 101, 0),
    ("smallest scaled Jacobian of the moving mesh > 0.3", min(s["min_scaled_jacobian"], 0.3), 0.3, 0.0),
])
