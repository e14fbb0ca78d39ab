#!/usr/bin/python3
"""check_step_halving.py RICOCHET TEMPLATE SPEED

Time-step convergence of a collision: runs the head-on study TEMPLATE
(tests/inputs/rebound_3d_j2.prm, SPEED replaced) at time step safety
factors 0.8, 0.4 and 0.2 and asserts that, between the two smaller steps,
the rebound ratio, the plastic work and the contact duration agree within
1 % (measured with the default normal contact damping: 1e-5, 4e-5, 3e-4;
without it 0.6 %, 0.05 %, 0.8 %), and that the energy balance error
(work-integral consistency of the central-difference scheme) falls by at
least 2.5x from safety 0.8 to 0.4 and stays below 1e-5 at the smaller steps.
Measured 1.2e-5 / 3.6e-6 / 2.9e-6: it falls at second order (3.3x) down to
a floor of about 3e-6 of the impact energy; without damping it was 3.4e-4 /
9.1e-5 / 2.7e-5 (the undamped ringing carried most of it). The filtered
peak force is printed but not asserted: on this coarse mesh (one local
level over 0.3 R) the contact spreads past the refined zone and every ring
of coarse nodes that touches down spikes the force (2213 / 2397 / 2491 N;
doc/validation.md, contact-force histories).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

exe, template, speed = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
text = open(template).read().replace("SPEED", speed)
if "set Time step safety factor = 0.8" not in text:
    sys.exit("FAIL: the template sets no 'Time step safety factor = 0.8'")
results = []
with tempfile.TemporaryDirectory() as tmp:
    for factor in ("0.8", "0.4", "0.2"):
        open(os.path.join(tmp, "s.prm"), "w").write(
            text.replace("set Time step safety factor = 0.8",
                         f"set Time step safety factor = {factor}"))
        r = subprocess.run([exe, "s.prm"], cwd=tmp, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL: ricochet failed at safety factor {factor}:\n{r.stdout}{r.stderr}")
        s = json.load(open(os.path.join(tmp, "output", "summary.json")))
        results.append(s)
        print(f"safety {factor}: rebound {s['pair0_1_normal_rebound_ratio']:.6f}, plastic work "
              f"{s['p0_plastic_work']:.6f} J, duration {s['pair0_1_contact_duration']:.6e} s, "
              f"filtered peak force {s['pair0_1_peak_normal_force_filtered']:.1f} N, energy "
              f"balance error {s['energy_balance_error_max']:.3e}")
bad = 0
a, b = results[1], results[2]
for key in ("pair0_1_normal_rebound_ratio", "p0_plastic_work", "pair0_1_contact_duration"):
    change = abs(b[key] / a[key] - 1)
    ok = math.isfinite(change) and change <= 0.01
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {key}: change {change:.2e} from safety 0.4 to 0.2 "
          "(tolerance 0.01)")
errors = [s["energy_balance_error_max"] for s in results]
ratio = errors[0] / errors[1] if errors[1] > 0 else math.inf
ok = math.isfinite(ratio) and ratio >= 2.5
bad += not ok
print(f"{'PASS' if ok else 'FAIL'} energy balance error falls by {ratio:.2f}x from safety 0.8 "
      "to 0.4 (>= 2.5)")
for k in (1, 2):
    ok = math.isfinite(errors[k]) and errors[k] <= 1e-5
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} energy balance error {errors[k]:.2e} at safety "
          f"{0.8 / 2 ** k} (<= 1e-5)")
sys.exit(1 if bad else 0)
