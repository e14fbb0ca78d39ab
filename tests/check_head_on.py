#!/usr/bin/python3
"""check_head_on.py OUTPUT_DIR  (tests/inputs/head_on_coarse.prm)

Two identical elastic spheres head-on at 50 m/s each, element-to-element
penalty contact: total momentum stays zero to round-off (reactions are
applied to the other surface), the collision is symmetric, the energy
balance closes within 1 %, and the elastic rebound ratio lies in [0.9, 1]
(measured 0.9504 on this coarse mesh: vibration keeps about 9 % of the energy)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
m0, m1 = s["p0_mass"], s["p1_mass"]
v = 50.0
momentum = m0 * s["p0_final_vx"] + m1 * s["p1_final_vx"]
checks = [
    ("total momentum / (m v)", abs(momentum) / (m0 * v), 0.0, 1e-12),
    ("symmetry: |v0 + v1| / v", abs(s["p0_final_vx"] + s["p1_final_vx"]) / v, 0.0, 1e-9),
    ("max |energy balance error|", s["energy_balance_error_max"], 0.0, 0.01),
    ("normal rebound ratio in [0.9, 1]", s["pair0_1_normal_rebound_ratio"], 0.95, 0.05),
    ("peak force direction x (force on 0 points -x)", s["pair0_1_peak_force_direction_x"], -1.0, 1e-6),
    ("contact ended: duration > 0 [us]", 1e6 * s["pair0_1_contact_duration"], 1.5, 1.0),
]
run_checks(checks)
