#!/usr/bin/python3
"""check_sliding_block.py OUTPUT_DIR slide|stick  (parameter_files/sliding-block.prm)

A block pressed between a fixed wall (wall 0: mu_s = 0.3, mu_d = 0.2) and a
moving wall (wall 1, mu = 1) that drags it sideways.
slide (drag 3 m/s): once sliding, the bottom tangential force is mu_d x the
  normal force (every contact point slides: exact to round-off, tolerance
  1e-6), and it never exceeds mu_s x normal force.
stick (drag 0.3 m/s): the force ratio stays below mu_s, so the block must
  not slide: friction dissipates less than 2 % of the work the moving wall
  puts in (sliding dissipates ~20 %), and the block's centroid moves at
  half the drag speed (the block shears, its bottom stays; 0.15 m/s +-20 %,
  the residual ringing)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

out, mode = sys.argv[1], sys.argv[2]
rows = read_numbers(out + "/timeseries.csv")
s = json.load(open(out + "/summary.json"))
mu_s, mu_d = 0.3, 0.2
ratio = []
for r in rows:
    n = float(r["wall0_p0_normal_force"])
    if n > 0:
        ratio.append((float(r["time"]), float(r["wall0_p0_tangential_force"]) / n))
late = [q for t, q in ratio if t > 0.5e-6]
peak = max(q for t, q in ratio)
if mode == "slide":
    checks = [
        ("max |F_t/F_n - mu_d| after 0.5 us", max(abs(q - mu_d) for q in late), 0.0, 1e-6 * mu_d),
        ("peak F_t/F_n <= mu_s", max(peak - mu_s, 0.0), 0.0, 1e-9),
        ("friction work / wall work (sliding dissipates)", s["p0_friction_work"] / s["p0_wall_work"], 0.2, 0.1),
    ]
else:
    checks = [
        ("peak F_t/F_n below mu_s (margin)", max(peak - mu_s, 0.0), 0.0, 0.0),
        ("friction work / wall work", s["p0_friction_work"] / s["p0_wall_work"], 0.0, 0.02),
        ("centroid velocity / (drag / 2)", s["p0_final_vx"] / 0.15, 1.0, 0.2),
    ]
run_checks(checks)
