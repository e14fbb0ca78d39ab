#!/usr/bin/python3
"""check_rezone.py RICOCHET  (parameter_files/coupled-collision-fast.prm)

The rezone of the gas mesh in a collision beyond the seed's speeds (issue 34
item 6): the J2 disks at 300 m/s each in the driven cross-flow. Asserts:
- without a rezone (Gas/Rezone/Rezone below scaled Jacobian = 0) the run
  stops on the gas mesh's quality limit, naming the cell, early in the
  contact (before 5 us of the 25; measured 3.9 us): the case needs the
  rezone;
- with it the run reaches its end time (2.5e-5 s, 1e-12), rezoning at
  least once (measured 3);
- the remap conserves: the gas mass and energy balances stay at round-off
  (1e-11; measured 1.2e-13 and 9e-14), and the total energy balance of
  gas and particles below 1e-4 (measured 1.6e-5);
- the rezoned gas does not disturb the collision: the rebound ratio and
  the filtered peak contact force differ from those of the same collision
  in vacuum (Gas/Model = none) by less than 2 % (measured: rebound
  0.09381 in both, peak force 1e-4 lower), and the force stays on
  the line of centres (its component across, relative, below 1e-6: the
  scene is mirror symmetric; measured 4e-10).
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import (command, finish, recorder, run_study,  # noqa: E402
                         summary_value, write_study)

TOP = os.path.dirname(os.path.dirname(HERE))
STUDY = os.path.join(TOP, "parameter_files", "coupled-collision-fast.prm")
END = 2.5e-5
results = []
check = recorder(results)


def without_rezone(exe):
    """The run with the rezone off: the time at which it stops (the message
    must name the gas mesh's quality), else END."""
    import re
    d = tempfile.mkdtemp()
    study = os.path.join(d, "study.prm")
    write_study(STUDY, study, {
        "Simulation/Output directory": os.path.join(d, "out"),
        "Gas/Rezone/Rezone below scaled Jacobian": 0})
    r = subprocess.run(command(exe, study, 1), cwd=d, capture_output=True,
                       text=True)
    text = r.stdout + r.stderr
    found = re.search(r"the moving gas mesh degenerates at t = ([0-9.e+-]+) s: "
                      r"the cell at \(", text)
    if r.returncode == 0:
        return END
    if not found:
        raise SystemExit(f"FAIL: the run without rezone failed otherwise:\n{text}")
    return float(found.group(1))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    exe = sys.argv[1]
    stop = without_rezone(exe)
    check("without a rezone the run stops on the gas mesh before 5 us (1: "
          "yes)", float(stop < 5e-6), 1.0, 0.0)
    summary, rows = run_study(exe, STUDY, 1, {}, "rezoned")
    check("end time reached with the rezone [s]", rows[-1]["time"], END,
          1e-12)
    rezones = summary_value(summary, "gas_rezones")
    print(f"  {rezones:.0f} rezones, {summary_value(summary, 'gas_remap_substeps'):.0f}"
          " remap sub-steps, cost share "
          f"{summary_value(summary, 'gas_rezone_cost_share'):.4f}")
    check("at least one rezone (1: yes)", float(rezones >= 1), 1.0, 0.0)
    for name in ("gas_max_relative_mass_balance_error",
                 "gas_max_relative_energy_balance_error"):
        check(name, summary_value(summary, name), 0.0, 1e-11)
    check("total energy balance error (largest)",
          summary_value(summary, "max_total_energy_balance_error"), 0.0, 1e-4)
    vacuum, _ = run_study(exe, STUDY, 1, {"Gas/Model": "none"}, "vacuum")
    for key in ("p0_rebound_ratio", "pair0_1_peak_normal_force_filtered"):
        gas, plain = summary_value(summary, key), summary_value(vacuum, key)
        print(f"  {key}: {gas:.6g} in the gas, {plain:.6g} in vacuum")
        check(f"{key}: gas / vacuum", gas / plain, 1.0, 0.02)
    check("peak filtered force across the line of centres (direction y)",
          summary_value(summary, "pair0_1_peak_filtered_force_direction_y"),
          0.0, 1e-6)
    finish(results)


if __name__ == "__main__":
    main()
