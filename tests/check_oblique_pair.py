#!/usr/bin/python3
"""check_oblique_pair.py OUTPUT_DIR  (parameter_files/oblique-pair.prm)

Oblique sphere-sphere impact with Coulomb friction in gross sliding
(mu = 0.1, relative v_n = 10, v_t = 20 m/s). The normal force of two
spheres passes through both centres, so only friction spins them: the
tangential impulse is I w / R (I the FE body's inertia), and in gross
sliding it is mu times the normal impulse |J| (to first order in mu):
  I w / (R |J|) = mu                                          (within 5 %)
  |J| = (m/2) (1 + e) v_n, e the measured rebound ratio      (within 3 %)
The spheres mirror each other (equal and opposite velocity changes and
equal spins to 1e-6), no out-of-plane motion, momentum conserved, friction
work > 0, energy balance within 1 %. (Unlike a wall, the pair's line of
centres turns while the spheres slide 80 um past each other, by about
2 degrees: the normal force then has a component along the initial
tangent, and the tangential velocity changes by only 0.76 of the rigid-body
mu (1 + e) v_n / 2, which is why that is not asserted.)"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
mu, vn, vt, R = 0.1, 10.0, 20.0, 1e-3
e = s["pair0_1_normal_rebound_ratio"]
m0, m1 = s["p0_mass"], s["p1_mass"]
dvt0 = 10.0 - s["p0_final_vy"]
dvt1 = s["p1_final_vy"] + 10.0
jn = m0 * m1 / (m0 + m1) * (1 + e) * vn
if not abs(vt) > 3.5 * mu * (1 + e) * vn:
    sys.exit("FAIL: the impact is not in gross sliding")
momentum = sum(s[f"p{p}_mass"] * (s[f"p{p}_final_v{a}"] - s[f"p{p}_initial_v{a}"])
               for p in (0, 1) for a in "xyz")
impulse = math.hypot(s["pair0_1_impulse_x"], s["pair0_1_impulse_y"])
checks = [
    ("particle 0: I w / (R |J|) / mu",
     abs(s["p0_final_wz"]) * s["p0_inertia_zz"] / (R * impulse) / mu, 1.0, 0.05),
    ("particle 1: I w / (R |J|) / mu",
     abs(s["p1_final_wz"]) * s["p1_inertia_zz"] / (R * impulse) / mu, 1.0, 0.05),
    ("|J| / ((m/2) (1 + e) v_n)", impulse / jn, 1.0, 0.03),
    ("mirror: (dv_t0 - dv_t1) / dv_t0", (dvt0 - dvt1) / dvt0, 0.0, 1e-6),
    ("mirror: (w0 - w1) / w0", (s["p0_final_wz"] - s["p1_final_wz"]) / s["p0_final_wz"], 0.0, 1e-6),
    ("out-of-plane velocity / v_n", abs(s["p0_final_vz"]) / vn, 0.0, 1e-6),
    ("momentum change / (m v_n)", abs(momentum) / (m0 * vn), 0.0, 1e-12),
    ("friction work > 0 [mJ]", 1e3 * (s["p0_friction_work"] + s["p1_friction_work"]), 1.0, 1.0),
    ("max |energy balance error|", s["energy_balance_error_max"], 0.0, 0.01),
]
print(f"e = {e:.5f}, dv_t = {dvt0:.5f} / {dvt1:.5f} m/s, spins {s['p0_final_wz']:.2f} / "
      f"{s['p1_final_wz']:.2f} rad/s")
run_checks(checks)
