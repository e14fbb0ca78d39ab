#!/usr/bin/python3
"""check_coupled_study.py MATERIAL REFERENCE [update]   (issue 15, item 8)

Runs the reference study in the gas (scripts/reference-study --gas) for one
material (elastic or elastic-plastic) at 50, 100 and 150 m/s with the
moderate and the strong driver and in vacuum, and compares its key numbers
with the golden table REFERENCE (tests/references/coupled_study_*.csv: a
regression, the code's own output at the commit its header names):

  rebound ratio, filtered peak force, flattening, largest plastic strain,
  cross-flow velocity and drift at separation      within 1e-5 (relative)
  contact duration                                  within 2e-3 (a contact
                                                    start or end moves by a
                                                    solid step)
  direction of the peak force                       within 1e-6 degrees of
                                                    the line of centres (the
                                                    scene is mirror
                                                    symmetric)

and asserts the physics the study is for: in either cross flow the disks
leave the contact moving along the flow (vy > 0.01 m/s at separation, none
in vacuum: below 1e-9 m/s), faster in the strong flow than in the moderate
one, while the collision itself changes by less than 1 % (rebound ratio
and peak force against vacuum).
A missing row or column, a NaN or a failed run fails. With "update" it
rewrites REFERENCE (after a deliberate change of the physics) headed by the
commit that wrote it.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
material, reference = sys.argv[1], sys.argv[2]
update = len(sys.argv) > 3 and sys.argv[3] == "update"
RELATIVE = ["rebound_ratio", "peak_force_N_per_m", "flattening_um",
            "max_plastic_strain", "vy_at_separation_m_per_s",
            "drift_at_separation_um"]
TOLERANCE = {k: 1e-5 for k in RELATIVE}
TOLERANCE["contact_duration_us"] = 2e-3
KEYS = ["speed_m_per_s", "driver"] + RELATIVE + ["contact_duration_us",
                                                 "peak_force_angle_deg"]

with tempfile.TemporaryDirectory() as out:
    run = subprocess.run(["/usr/bin/python3", os.path.join(top, "scripts", "reference-study"),
                          "--gas", "--drivers", "moderate,strong", "--materials", material,
                          "--out", out], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit("FAIL: scripts/reference-study --gas failed:\n" + run.stdout[-3000:] +
                 run.stderr[-3000:])
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    # Vacuum first, then the drivers, at each speed.
    order = {"vacuum": 0, "moderate": 1, "strong": 2}
    rows.sort(key=lambda r: (float(r["speed_m_per_s"]), order.get(r["driver"], 3)))


def number(row, key):
    if key not in row:
        sys.exit(f"FAIL: no column {key}")
    value = float(row[key])
    if not math.isfinite(value):
        sys.exit(f"FAIL: {key} = {value} at {row['speed_m_per_s']} m/s, {row['driver']}")
    return value


if len(rows) != 9:
    sys.exit(f"FAIL: {len(rows)} cases, expected 9 (3 speeds; vacuum, moderate, strong)")
if update:
    commit = subprocess.run(["git", "-C", top, "describe", "--always", "--dirty"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    with open(reference, "w", newline="") as f:
        f.write(f"# written by tests/check_coupled_study.py {material} REFERENCE update "
                f"at commit {commit}\n")
        writer = csv.DictWriter(f, fieldnames=KEYS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    print("updated", reference)
    sys.exit(0)

golden = list(csv.DictReader(line for line in open(reference) if not line.startswith("#")))
bad = 0


def check(name, value, target, tolerance, relative=True):
    global bad
    deviation = abs(value / target - 1) if relative and target != 0 else abs(value - target)
    ok = math.isfinite(value) and deviation <= tolerance
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {value:.9g} vs {target:.9g}, "
          f"{'relative ' if relative else ''}deviation {deviation:.2e} (tolerance {tolerance:g})")


if len(golden) != len(rows):
    sys.exit(f"FAIL: {len(rows)} cases against {len(golden)} in {reference}")
for mine, ref in zip(rows, golden):
    case = f"{mine['speed_m_per_s']} m/s, {mine['driver']}"
    if (mine["speed_m_per_s"], mine["driver"]) != (ref["speed_m_per_s"], ref["driver"]):
        sys.exit(f"FAIL: case {case} against {ref['speed_m_per_s']} m/s, {ref['driver']}")
    for key, tolerance in TOLERANCE.items():
        target = number(ref, key)
        value = number(mine, key)
        # Quantities that vanish in vacuum (cross-flow speed, drift) are
        # round-off there: compared absolutely.
        check(f"{case} {key}", value, target,
              tolerance if target != 0 and abs(target) > 1e-9 else 1e-9,
              relative=abs(target) > 1e-9)
    check(f"{case} peak force direction [deg]", number(mine, "peak_force_angle_deg"), 0.0,
          1e-6, relative=False)
for vacuum, moderate, strong in zip(rows[0::3], rows[1::3], rows[2::3]):
    case = f"{moderate['speed_m_per_s']} m/s"
    check(f"{case} vacuum: cross-flow speed at separation [m/s]",
          number(vacuum, "vy_at_separation_m_per_s"), 0.0, 1e-9, relative=False)
    for gas in (moderate, strong):
        vy = number(gas, "vy_at_separation_m_per_s")
        ok = vy > 0.01
        bad += not ok
        print(f"{'PASS' if ok else 'FAIL'} {case} {gas['driver']} flow: disks pushed "
              f"along it, vy at separation {vy:.4g} m/s > 0.01")
        check(f"{case} {gas['driver']}: rebound ratio, gas vs vacuum",
              number(gas, "rebound_ratio"), number(vacuum, "rebound_ratio"), 0.01)
        check(f"{case} {gas['driver']}: peak force, gas vs vacuum",
              number(gas, "peak_force_N_per_m"), number(vacuum, "peak_force_N_per_m"),
              0.01)
    faster = (number(strong, "vy_at_separation_m_per_s") >
              number(moderate, "vy_at_separation_m_per_s"))
    bad += not faster
    print(f"{'PASS' if faster else 'FAIL'} {case}: the strong flow pushes the disks "
          "faster than the moderate one")
sys.exit(1 if bad else 0)
