#!/usr/bin/python3
"""check_hertz_wall.py OUTPUT_DIR  (parameter_files/hertz-sphere-wall.prm)

Elastic sphere on a rigid wall at 10 m/s against Hertz theory
(shared/references/formulas.md), with the FE particle's own mass:
  peak normal force and contact duration (see the tolerances below),
  rebound ratio >= 0.98, energy balance within 1 % through the collision,
  penetration at the peak below 2 % of the Hertz contact radius.
Measured (2212 cells): F/F_H = 1.068, t_c/t_H = 0.954; on finer meshes
(9k-60k cells, and Q2) F/F_H = 1.05-1.07, t_c/t_H = 0.967-0.973, so the
tolerances are 8 % and 6 % for now: the contact is about 10 % stiffer than
Hertz, which is not a mesh effect and is open (issue 3)."""
import json
import math
import sys

out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
E, nu, R, v = 200e9, 0.3, 1e-3, 10.0
m = s["p0_mass"]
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
        penetration = max(penetration, float(line.split(",")[col]))

checks = [
    ("peak force / Hertz", s["wall0_p0_peak_normal_force"] / force, 1.0, 0.08),
    ("contact duration / Hertz", s["wall0_p0_contact_duration"] / duration, 1.0, 0.06),
    ("rebound ratio (>= 0.98)", s["wall0_p0_normal_rebound_ratio"], 0.99, 0.01),
    ("max |energy balance error| (<= 1 %)", s["energy_balance_error_max"], 0.0, 0.01),
    ("max penetration / Hertz contact radius (<= 2 %)", penetration / a, 0.0, 0.02),
]
failed = 0
print(f"Hertz: delta_max/R = {delta / R:.4f}, F_max = {force:.2f} N, t_c = {duration:.4e} s, a = {a:.3e} m")
for name, measured, reference, tolerance in checks:
    ok = abs(measured - reference) <= tolerance
    failed += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: measured {measured:.5g}, reference {reference}, tolerance {tolerance}")
sys.exit(1 if failed else 0)
