#!/usr/bin/python3
"""check_oblique_wall.py OUTPUT_DIR  (parameter_files/oblique-impact.prm)

Oblique impact with Coulomb friction in gross sliding (mu = 0.1, v_n = 10,
v_t = 20 m/s) against rigid-body impulse theory
(shared/references/formulas.md), with e the measured normal rebound ratio:
  change of tangential velocity = mu (1 + e) v_n        (within 5 %)
  rebound spin = R m dv_t / I, with the FE body's inertia I  (within 5 %)
  rebound spin = 5 mu (1 + e) v_n / (2 R), solid sphere  (within 7 %)
The last differs from the one before by the lumped-mass inertia of the
coarse sphere (I = 1.037 x 2/5 m R^2 at 2212 cells). Momentum normal to the
plane of motion stays zero, friction work is positive, energy balances."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
mu, vn, vt, R = 0.1, 10.0, 20.0, 1e-3
e = s["wall0_p0_normal_rebound_ratio"]
m, izz = s["p0_mass"], s["p0_inertia_zz"]
dvt = vt - s["p0_final_vy"]
w = s["p0_final_wz"]
assert abs(vt) > 3.5 * mu * (1 + e) * vn, "not in gross sliding"
checks = [
    ("dv_t / (mu (1+e) v_n)", dvt / (mu * (1 + e) * vn), 1.0, 0.05),
    ("spin / (R m dv_t / I_FE)", w / (R * m * dvt / izz), 1.0, 0.05),
    ("spin / (5 mu (1+e) v_n / 2R)", w / (5 * mu * (1 + e) * vn / (2 * R)), 1.0, 0.07),
    ("out-of-plane velocity / v_n", abs(s["p0_final_vz"]) / vn, 0.0, 1e-6),
    ("friction work > 0 [mJ]", 1e3 * s["p0_friction_work"], 1.0, 1.0),
    ("max |energy balance error|", s["energy_balance_error_max"], 0.0, 0.01),
]
print(f"e = {e:.5f}, dv_t = {dvt:.5f} m/s, spin = {w:.2f} rad/s")
run_checks(checks)
