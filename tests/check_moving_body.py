#!/usr/bin/python3
"""check_moving_body.py OUTPUT_DIR  (parameter_files/gas-oscillating-cylinder.prm,
                                     gas-two-cylinders.prm)

A rigid body oscillating (translating and turning) in a closed box of gas
on a moving mesh (issue 14): the gas keeps its mass to 1e-12 (relative)
over the run, the cell volumes advanced by the swept volumes stay equal to
the exact volumes of the moved vertices to 1e-11, no cell inverts (the run
completes), and the moving body loads the gas: the force on the hole at
the end is above 1 N (at rest it is 0 to round-off: the gas starts
uniform), and the cells keep their shape: smallest scaled Jacobian over the
run above 0.3. Energy: the gas's total energy changes by the work the
moving wall does, booked per face with the Runge-Kutta stage weights
(summary boundary_work): |E - E0 + W| / E0 <= 1e-12 over the run, while
the energy itself changes by more than 1e-5 (the check is not trivial).
Measured: mass 8.9e-14, volume 2.0e-13, energy balance 1.6e-13 (energy
change 1.2e-4), force 42.6 N, scaled Jacobian 0.51 (the plate mesh's skewed
cells; aspect ratio 2.3). Two bodies (gas-two-cylinders.prm, each with
its own rigid motion, mirror images of each other about x = 0): the same
checks, with the force the larger of the two holes', and the forces mirror
images: |F1x + F2x| and |F1y - F2y| <= 1e-3 |F1| (measured 5.7e-5 and
6.7e-5: the mesh and the limiters are mirror symmetric only to that; a
wrong body's motion is off by its whole force). The cells between the two
cylinders are squeezed: their scaled Jacobian limit is 0.1 there (measured
0.17). --min-jacobian=J replaces the scaled Jacobian limit (the Laplace
mesh motion of a 2.5 cm translation, gas_moving_mesh_laplacian_large_motion:
0.1; measured 0.156, where the blend law folds the mesh and stops,
gas_moving_mesh_quality_stop). A NaN or a missing entry fails."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
two = "final_force_hole2_x" in s
mirror = []
if two:
    f1 = (s["final_force_hole1_x"], s["final_force_hole1_y"])
    f2 = (s["final_force_hole2_x"], s["final_force_hole2_y"])
    force = math.hypot(*f1)
    mirror = [("mirrored x forces |F1x + F2x| / |F1|", abs(f1[0] + f2[0]) / force, 0.0, 1e-3),
              ("mirrored y forces |F1y - F2y| / |F1|", abs(f1[1] - f2[1]) / force, 0.0, 1e-3)]
else:
    force = math.hypot(s["final_force_hole_x"], s["final_force_hole_y"])
jacobian_limit = 0.1 if two else 0.3
for a in sys.argv[2:]:
    if a.startswith("--min-jacobian="):
        jacobian_limit = float(a.split("=", 1)[1])
values = [s["max_relative_mass_change"], s["max_mesh_volume_error"], force,
          s["max_relative_energy_balance_error"], s["max_relative_energy_change"]]
if not all(math.isfinite(v) for v in values):
    sys.exit(f"FAIL: not finite: {values}")
run_checks([
    ("largest relative change of the gas mass", s["max_relative_mass_change"], 0.0, 1e-12),
    ("largest relative cell volume error (swept vs exact)", s["max_mesh_volume_error"], 0.0, 1e-11),
    ("largest relative energy balance error |E - E0 + W| / E0",
     s["max_relative_energy_balance_error"], 0.0, 1e-12),
    ("largest relative energy change > 1e-5 (work done)",
     min(s["max_relative_energy_change"], 1e-5), 1e-5, 0.0),
    ("force of the gas on the moving body > 1 N", min(force, 1.0), 1.0, 0.0),
    ("steps taken > 100", min(s["n_steps"], 101), 101, 0),
    (f"smallest scaled Jacobian of the moving mesh > {jacobian_limit}",
     min(s["min_scaled_jacobian"], jacobian_limit), jacobian_limit, 0.0),
] + mirror)
