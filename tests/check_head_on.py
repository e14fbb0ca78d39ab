#!/usr/bin/python3
"""check_head_on.py OUTPUT_DIR  (tests/inputs/head_on_coarse.prm)

Two identical elastic spheres head-on at 50 m/s each, element-to-element
penalty contact on a coarse mesh (1.9k cells): total momentum stays zero to
round-off (reactions are applied to the other surface), the collision is
symmetric, the contact ends well before the end time and no force acts
between the separated bodies afterwards (energy balance within 1e-3 over
the whole run), and the elastic rebound ratio is >= 0.98 (measured 0.9940;
the rest of the energy stays as vibration of the coarse spheres)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
m0, m1 = s["p0_mass"], s["p1_mass"]
v = 50.0
# The change of the total momentum (the two FE masses agree only to
# round-off, so the initial momentum is not exactly zero).
momentum = (m0 * (s["p0_final_vx"] - s["p0_initial_vx"]) +
            m1 * (s["p1_final_vx"] - s["p1_initial_vx"]))
checks = [
    ("total momentum / (m v)", abs(momentum) / (m0 * v), 0.0, 1e-12),
    ("symmetry: |v0 + v1| / v", abs(s["p0_final_vx"] + s["p1_final_vx"]) / v, 0.0, 1e-9),
    ("max |energy balance error| over 4 us", s["energy_balance_error_max"], 0.0, 1e-3),
    ("normal rebound ratio in [0.98, 1]", s["pair0_1_normal_rebound_ratio"], 0.99, 0.01),
    ("peak force direction x (force on 0 points -x)", s["pair0_1_peak_force_direction_x"], -1.0, 1e-6),
    ("contact over: in contact at end", s["pair0_1_in_contact_at_end"], 0.0, 0.0),
    ("contact ends before 3 us [us]", 1e6 * s["pair0_1_contact_end"], 2.25, 0.75),
]
run_checks(checks)
