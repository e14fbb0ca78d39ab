#!/usr/bin/python3
"""check_force_direction.py OUTPUT_DIR  (parameter_files/oblique-j2-pair.prm)

Oblique elastic-plastic sphere-sphere impact with friction (issue 13): the
peak contact force and its direction must be readable from one run.
  sampled / filtered peak force - 1                  <= 0.05
  angle between the force at the sampled peak and
  the filtered force at the filtered peak            <= 1 degree
Measured: 1.018 and 0.21 degrees (without the normal damping: 1.059 and
0.24 degrees, which fails the first check). The angle between the force
and the line of centres is printed, not asserted: it is not atan(mu) (8.7
vs 5.7 degrees) because the plastically flattened contact plane is not
normal to the line of centres, which has turned by 11 degrees at the peak
(45 degrees by the end) while the spheres slide past each other.
and no instability, energy balance within 1e-3. A missing or NaN entry
fails."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

s = json.load(open(sys.argv[1] + "/summary.json"))
mu = 0.1
pre = "pair0_1_"
sampled = [s[pre + "peak_force_direction_" + a] for a in "xyz"]
filtered = [s[pre + "peak_filtered_force_direction_" + a] for a in "xyz"]
values = sampled + filtered + [s[pre + "peak_normal_force"],
                               s[pre + "peak_normal_force_filtered"]]
if not all(math.isfinite(v) for v in values):
    sys.exit(f"FAIL: not finite: {values}")
for name, d in (("sampled", sampled), ("filtered", filtered)):
    if abs(math.hypot(*d) - 1) > 1e-9:
        sys.exit(f"FAIL: the {name} peak direction {d} is not a unit vector")
cosine = sum(a * b for a, b in zip(sampled, filtered))
angle = math.degrees(math.acos(min(1.0, cosine)))
rows = read_numbers(sys.argv[1] + "/timeseries.csv")
peak = max(rows, key=lambda r: float(r[pre + "force"]))
centres = [float(peak[f"p0_{a}"]) - float(peak[f"p1_{a}"]) for a in "xyz"]
if not all(math.isfinite(c) for c in centres):
    sys.exit(f"FAIL: not finite: centres {centres}")
line = [c / math.hypot(*centres) for c in centres]  # from 1 to 0
normal_part = sum(a * b for a, b in zip(filtered, line))
friction_angle = math.degrees(math.acos(min(1.0, normal_part)))
turned = math.degrees(math.acos(min(1.0, -line[0])))
print(f"sampled peak direction {sampled}, filtered {filtered}; line of centres at the "
      f"peak (t = {float(peak['time']):.4g} s) turned by {turned:.3f} degrees; the force makes {friction_angle:.3f} degrees with it "
      f"(atan(mu) = {math.degrees(math.atan(mu)):.3f})")
checks = [
    ("sampled / filtered peak force - 1",
     s[pre + "peak_normal_force"] / s[pre + "peak_normal_force_filtered"] - 1, 0.0, 0.05),
    ("angle sampled vs filtered peak direction [deg]", angle, 0.0, 1.0),
    ("instability detected", s["instability_detected"], 0.0, 0.0),
    ("max |energy balance error|", s["energy_balance_error_max"], 0.0, 1e-3),
]
run_checks(checks)
