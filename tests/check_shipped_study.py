#!/usr/bin/python3
"""check_shipped_study.py OUTPUT_DIR  (parameter_files/coupled-collision.prm)

The study `scripts/run` runs, as shipped: two J2 steel disks colliding
head-on at 100 m/s each inside the pressure-driven air flow that crosses
their path. Checks, from summary.json and the run's log:

  Findings against the reference study (shared/seeds/000_):
  - the elastic-plastic pair rebounds at 0.16-0.5 of its impact speed;
  - it flows plastically (largest equivalent plastic strain > 0.01);
  - the gas pushes both disks across their path, along the flow (+y), by
    the same amount (the scene is mirror symmetric about x = 0: equal
    within 1e-4, measured 9e-6);
  - the filtered peak contact force lies on the line of centres (its y
    direction below 1e-6: the symmetry decides here, issue 34);
  - the gas mass and energy bookkeeping close: the open channel's mass
    changes by its net inflow to 1e-12 of the mass (the change itself is
    about 3 %), the total energy balance error is below 1e-3; the log
    holds no WARNING and prints the plane-strain totals per metre of
    depth (N/m, J/m).

  Regression of the numbers it prints (the code's own output at commit
  1e98c4e, not an independent reference): rebound ratio 0.223594, filtered
  peak force 1.86503e6 N/m, contact 2.01783 us, largest plastic strain
  0.266893, p0_final_vy 0.16116 m/s, each within 1 % (measured on 1 and 2
  ranks alike to 1e-9).

A missing key or a NaN fails."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks, summary_value  # noqa: E402

s = json.load(open(os.path.join(sys.argv[1], "summary.json")))


def key(name):
    return summary_value(s, name)


pair = "pair0_1_"
log = os.environ.get("RICOCHET_LOG")
if not log:
    sys.exit("FAIL: RICOCHET_LOG (the run's log) is not set")
text = open(log).read()
warnings = [line for line in text.splitlines() if "WARNING" in line]
vy0, vy1 = key("p0_final_vy"), key("p1_final_vy")
checks = [
    ("J2 rebound ratio in [0.16, 0.5] (seed)",
     key(pair + "normal_rebound_ratio"), 0.33, 0.17),
    ("largest plastic strain > 0.01 (1: yes)",
     1.0 if key("p0_max_equivalent_plastic_strain") > 0.01 else 0.0, 1.0, 0.0),
    ("the flow pushes particle 0 along +y (1: p0_final_vy > 0)",
     1.0 if vy0 > 0 else 0.0, 1.0, 0.0),
    ("p1_final_vy / p0_final_vy (mirror symmetry)", vy1 / vy0, 1.0, 1e-4),
    ("filtered peak force direction, y component",
     key(pair + "peak_filtered_force_direction_y"), 0.0, 1e-6),
    ("largest total energy balance error",
     key("max_total_energy_balance_error"), 0.0, 1e-3),
    ("WARNING lines in the log", len(warnings), 0, 0),
    # The open channel's mass changes by its net inflow (about 3 %): the
    # balance, change less inflow, is the solver's error.
    ("gas mass balance error (change - net inflow) / initial mass",
     key("gas_max_relative_mass_balance_error"), 0.0, 1e-12),
    ("the log prints plane-strain forces and energies per metre (1: N/m "
     "and J/m)", 1.0 if all(u in text for u in (" N/m (filtered", " J/m,"))
     else 0.0, 1.0, 0.0),
]
regression = (("normal_rebound_ratio", pair, 0.223594),
              ("peak_normal_force_filtered", pair, 1.86503e6),
              ("contact_duration", pair, 2.01783e-6),
              ("max_equivalent_plastic_strain", "p0_", 0.266893),
              ("final_vy", "p0_", 0.16116))
for name, prefix, value in regression:
    checks.append((f"regression (commit 1e98c4e): {prefix}{name} / {value}",
                   key(prefix + name) / value, 1.0, 0.01))
run_checks(checks)
