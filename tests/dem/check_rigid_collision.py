#!/usr/bin/python3
"""check_rigid_collision.py OUTPUT_DIR  (parameter_files/rigid-collision.prm)

The default study as rigid particles (Particles/Model = rigid, Normal law
= from materials): the elastic pair 0-1 at 200 m/s relative against
Hertz's peak force and duration (within 0.5 %) and a rebound of 1 (within
1e-4); the J2 pair 2-3 (yield stress 1.2 GPa) against Thornton's (1997)
restitution at V / V_y (within 1 %), with Thornton's law chosen from the
material (a permanent overlap > 0)."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                ".."))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
E, nu, rho, R, v = 200e9, 0.3, 7850.0, 1e-3, 200.0
m_star = 4 / 3 * math.pi * R ** 3 * rho / 2
e_star, r_star = E / (2 * (1 - nu * nu)), R / 2
delta = (15 * m_star * v * v / (16 * e_star * math.sqrt(r_star))) ** 0.4
force = 4 / 3 * e_star * math.sqrt(r_star) * delta ** 1.5
duration = 2.9433 * delta / v
p_y = 1.6 * 1.2e9
vy = (math.pi / (2 * e_star)) ** 2 * math.sqrt(
    8 * math.pi * r_star ** 3 * p_y ** 5 / (15 * m_star))
r = vy / v
e = math.sqrt(6 * math.sqrt(3) / 5) * math.sqrt(1 - r * r / 6) * \
    (r / (r + 2 * math.sqrt(6 / 5 - r * r / 5))) ** 0.25
print(f"Hertz: F = {force:.1f} N, t_c = {duration:.4e} s; Thornton: "
      f"V_y = {vy:.4g} m/s, e = {e:.4f}")
run_checks([
    ("elastic pair: peak force / Hertz",
     s["pair0_1_peak_normal_force"] / force, 1, 5e-3),
    ("elastic pair: contact duration / Hertz",
     s["pair0_1_contact_duration"] / duration, 1, 5e-3),
    ("elastic pair: normal rebound ratio", s["pair0_1_normal_rebound_ratio"],
     1, 1e-4),
    ("J2 pair: rebound / Thornton's e",
     s["pair2_3_normal_rebound_ratio"] / e, 1, 1e-2),
    ("J2 pair: Thornton's law chosen (permanent overlap > 0)",
     min(1.0, s["pair2_3_permanent_overlap"] / 1e-6), 1, 0),
])
