#!/usr/bin/python3
"""check_hertz_wall.py OUTPUT_DIR  (parameter_files/hertz-sphere-wall.prm)

Elastic sphere on a rigid wall at 1 m/s against Hertz theory
(shared/references/formulas.md), with the mass of the real sphere
(4/3 pi R^3 rho; the FE mass must be within 0.1 % of it):
  peak normal force and contact duration within 3 %,
  rebound ratio >= 0.98, energy balance within 1 % through the collision,
  penetration at the peak below 2 % of the Hertz contact radius.
Measured: F/F_H = 1.0249, t_c/t_H = 0.9816 (8288 cells; axisymmetric
1.0251 / 0.9859, Q2 axisymmetric 1.0171 / 0.9897); with the FE mass one
more level gave 1.0254 and 0.982, so the mesh is converged."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
E, nu, R, v = 200e9, 0.3, 1e-3, 1.0
m = 4 / 3 * math.pi * R ** 3 * 7850
e_star = E / (1 - nu * nu)
delta = (15 * m * v * v / (16 * e_star * math.sqrt(R))) ** 0.4
force = 4 / 3 * e_star * math.sqrt(R) * delta ** 1.5
duration = 2.9433 * delta / v
a = math.sqrt(R * delta)
penetration = 0.0
with open(out + "/timeseries.csv") as f:
    header = f.readline().strip().split(",")
    col = header.index("max_penetration")
    for line in f:
        value = float(line.split(",")[col])
        if not math.isfinite(value):
            sys.exit(f"FAIL: max_penetration is {value} in the time series")
        penetration = max(penetration, value)

checks = [
    ("FE mass / the sphere's - 1", s["p0_mass"] / m - 1, 0.0, 1e-3),
    ("peak force / Hertz", s["wall0_p0_peak_normal_force"] / force, 1.0, 0.03),
    ("contact duration / Hertz", s["wall0_p0_contact_duration"] / duration, 1.0, 0.03),
    ("rebound ratio (>= 0.98)", s["wall0_p0_normal_rebound_ratio"], 0.99, 0.01),
    ("max |energy balance error| (<= 1 %)", s["energy_balance_error_max"], 0.0, 0.01),
    ("max penetration / Hertz contact radius (<= 2 %)", penetration / a, 0.0, 0.02),
]
print(f"Hertz: delta_max/R = {delta / R:.4f}, F_max = {force:.2f} N, t_c = {duration:.4e} s, a = {a:.3e} m")
run_checks(checks)
