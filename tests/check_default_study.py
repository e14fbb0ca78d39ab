#!/usr/bin/python3
"""check_default_study.py OUTPUT_DIR  (parameter_files/default.prm)

The default study shows the reference study's findings (shared/seeds/000_):
elastic spheres (pair 0-1) rebound at >= 0.9 of their speed; elastic-plastic
ones (pair 2-3) at 0.16-0.5, with a peak force under half the elastic one
and a longer contact; momentum is conserved and the energy balance closes;
the elastic rebound stays below sqrt(1 + energy balance error); the log
holds no WARNING (a newcomer's first run is clean).
Measured (session 7: normal contact damping, refined over 0.5 R): rebound
0.99850 / 0.2234, filtered peak force 6.25 / 2.38 kN (sampled 6.42 / 2.41:
the two within 5 %, asserted), contact 1.97 / 2.61 us."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
elastic, plastic = "pair0_1_", "pair2_3_"
momentum = sum(s[f"p{p}_mass"] * (s[f"p{p}_final_vx"] - s[f"p{p}_initial_vx"]) for p in range(4))
# Energy bound: the elastic pair cannot rebound faster than it came, by
# more than the energy the scheme is allowed to create (the balance error).
e_elastic = s[elastic + "normal_rebound_ratio"]
bound = (1 + s["energy_balance_error_max"]) ** 0.5
warnings = [line for line in open(os.environ["RICOCHET_LOG"]) if "WARNING" in line]
checks = [
    ("elastic rebound ratio (>= 0.9)", min(e_elastic, 0.9), 0.9, 0.0),
    (f"elastic rebound ratio above the energy bound {bound:.6f}", max(e_elastic - bound, 0), 0, 0),
    ("WARNING lines in the log of the default study", len(warnings), 0, 0),
    ("elastic-plastic rebound ratio in [0.16, 0.5]", s[plastic + "normal_rebound_ratio"], 0.33, 0.17),
    ("filtered peak force elastic-plastic / elastic (< 0.5)",
     s[plastic + "peak_normal_force_filtered"] / s[elastic + "peak_normal_force_filtered"], 0.25, 0.25),
    ("sampled peak force elastic-plastic / elastic (< 0.5)", s[plastic + "peak_normal_force"] / s[elastic + "peak_normal_force"], 0.25, 0.25),
    ("elastic pair: sampled / filtered peak force - 1",
     s[elastic + "peak_normal_force"] / s[elastic + "peak_normal_force_filtered"] - 1, 0.0, 0.05),
    ("elastic-plastic pair: sampled / filtered peak force - 1",
     s[plastic + "peak_normal_force"] / s[plastic + "peak_normal_force_filtered"] - 1, 0.0, 0.05),
    ("contact duration elastic-plastic / elastic (> 1)", s[plastic + "contact_duration"] / s[elastic + "contact_duration"], 1.5, 0.5),
    ("pairs 0-1 and 2-3 never touch (contact start)", s["pair0_2_contact_start"], -1, 0),
    ("total momentum / (m v)", abs(momentum) / (s["p0_mass"] * 100), 0.0, 1e-12),
    ("max |energy balance error|", s["energy_balance_error_max"], 0.0, 1e-3),
    ("no instability detected", s["instability_detected"], 0, 0),
]
run_checks(checks)
