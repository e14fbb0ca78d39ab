#!/usr/bin/python3
"""check_hertz_spheres.py OUTPUT_DIR  (parameter_files/hertz-elastic-spheres.prm)

Two identical elastic spheres head-on at 0.5 m/s each against Hertz theory
(shared/references/formulas.md) with R* = R/2, m* = m/2 of the real sphere
(m = 4/3 pi R^3 rho; the FE masses must be within 0.1 % of it) and
1/E* = 2 (1 - nu^2)/E: peak normal force and contact duration within 3 %,
rebound ratio >= 0.98, energy balance within 1 %, total momentum conserved
to round-off. Measured (11k cells, the default set): F/F_H = 1.0162,
t_c/t_H = 0.9784."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
E, nu, R, v = 200e9, 0.3, 1e-3, 1.0  # v: relative speed
mass = 4 / 3 * math.pi * R ** 3 * 7850
m_star = mass / 2
r_star = R / 2
e_star = E / (2 * (1 - nu * nu))
delta = (15 * m_star * v * v / (16 * e_star * math.sqrt(r_star))) ** 0.4
force = 4 / 3 * e_star * math.sqrt(r_star) * delta ** 1.5
duration = 2.9433 * delta / v
# The change of the total momentum (the FE masses agree to round-off).
momentum = (s["p0_mass"] * (s["p0_final_vx"] - s["p0_initial_vx"]) +
            s["p1_mass"] * (s["p1_final_vx"] - s["p1_initial_vx"]))
checks = [
    ("FE mass of particle 0 / the sphere's - 1", s["p0_mass"] / mass - 1, 0.0, 1e-3),
    ("FE mass of particle 1 / the sphere's - 1", s["p1_mass"] / mass - 1, 0.0, 1e-3),
    ("peak force / Hertz", s["pair0_1_peak_normal_force"] / force, 1.0, 0.03),
    ("contact duration / Hertz", s["pair0_1_contact_duration"] / duration, 1.0, 0.03),
    ("normal rebound ratio (>= 0.98)", s["pair0_1_normal_rebound_ratio"], 0.99, 0.01),
    ("max |energy balance error| (<= 1 %)", s["energy_balance_error_max"], 0.0, 0.01),
    ("total momentum / (m v)", abs(momentum) / (s["p0_mass"] * 0.5), 0.0, 1e-12),
]
print(f"Hertz: delta_max/R = {delta / R:.5f}, F_max = {force:.3f} N, t_c = {duration:.4e} s")
run_checks(checks)
