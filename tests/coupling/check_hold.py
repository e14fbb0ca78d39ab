#!/usr/bin/python3
"""check_hold.py RICOCHET [released|wake]  (parameter_files/coupled-collision.prm)

The developed flow before the collision (issue 34 item 2).

released: with
Coupling/Hold time = 100 us the gas runs first with the two J2 disks held
where they start, at rest; then its clock restarts at 0 and the disks are
released into the developed flow. Asserts:
- the hold is the gas alone: the loads on the holes at its end
  (hold_force_hole<h>_<axis> in summary.json) equal those of a gas-only run
  of the same mesh with the holes fixed to 1e-12 of the force;
- the coupled run starts from the hold's end: its first row (t = 0) has the
  hold's last loads on the holes (1e-13), and each disk's initial speed,
  100 m/s (1e-12);
- what the gas integrated during the hold is not booked after it: the gas
  mass and energy balances of the coupled run stay at round-off (1e-11;
  a clock restart that kept the hold's boundary work or outflow fails
  here by the hold's inflow, about 0.3 of the gas's mass), and the total
  energy balance (gas + particles) of the released run stays below 5e-4
  (measured 1.5e-4; 7.1e-5 without the hold: the developed flow's
  unsteady loads exchange more work);
- the developed flow is not the impulsively started one: p0_final_vy
  with the hold differs from the run without by more than 30 % (measured
  0.065 against 0.161 m/s: the uniform initial flow's start-up transient,
  356 N/m on each disk at the first step against 38 +- 35 N/m in the
  developed flow, gives most of the push across the path).

wake: the hold alone for 1 ms (4.5 flow-throughs of the channel; the
collision after it is not run): the two held disks shed vortices. Asserts
- the shedding is periodic and mirror symmetric: the loads across the
  flow (x, along the line of centres: the lift) on the two disks are
  opposite within 1e-3 of their amplitude at the end, and their
  frequencies (summary's hold_force_hole<h>_x_frequency) agree within 1 %;
- the lift's Strouhal number St = f D / U with the inflow speed U = 216
  m/s lies within 10 % of 0.20, a bluff cylinder's over 1e3 < Re < 1e5
  (Roshko 1954, NACA TN 3169; side-by-side cylinders 2 D apart shed as
  single ones, Sumner 2010, J. Fluids Struct. 26: 849). Measured 0.194;
  one gas refinement more gives 0.186 (measured only: Gas/Global
  refinement 4 with the particles' Global refinement 4, 80 s), so the
  mesh moves St by 4 %. After a 0.1 ms hold the wake is not yet periodic
  (lift frequencies 71 and 43 kHz on the two disks): this check fails.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import (finish, read_numbers, recorder, run_study,  # noqa: E402
                         summary_value)

TOP = os.path.dirname(os.path.dirname(HERE))
STUDY = os.path.join(TOP, "parameter_files", "coupled-collision.prm")
HOLD = 1e-4
results = []
check = recorder(results)


def gas_alone(exe):
    """The gas of the scene with the holes fixed where the disks start and
    no particles, run for the hold time: its last row."""
    import subprocess
    import tempfile
    from check_tools import command, write_gas_only_study
    d = tempfile.mkdtemp()
    study = os.path.join(d, "gas.prm")
    write_gas_only_study(STUDY, study, {
        "Simulation/Output directory": os.path.join(d, "out"),
        "Simulation/End time": HOLD, "Simulation/Field output interval": 0})
    r = subprocess.run(command(exe, study, 1), cwd=d, capture_output=True,
                       text=True)
    if r.returncode != 0:
        raise SystemExit(f"FAIL: the gas-only run failed:\n{r.stdout}\n{r.stderr}")
    return read_numbers(os.path.join(d, "out", "timeseries.csv"))[-1]


def wake(exe):
    summary, _ = run_study(exe, STUDY, 1, {"Coupling/Hold time": 1e-3,
                                           "Simulation/End time": 1e-8},
                           "wake")
    value = lambda k: summary_value(summary, "hold_force_hole" + k)  # noqa: E731
    amplitude = value("1_x_amplitude")
    check("lift on disk 2 / lift on disk 1 at the hold's end, + 1, over the "
          "amplitude", (value("1_x") + value("2_x")) / amplitude, 0.0, 1e-3)
    f1, f2 = value("1_x_frequency"), value("2_x_frequency")
    check("lift frequency disk 2 / disk 1", f2 / f1, 1.0, 0.01)
    strouhal = f1 * 2e-3 / 216
    print(f"  lift: {f1:.0f} Hz, amplitude {amplitude:.1f} N/m; St = {strouhal:.4f}")
    check("Strouhal number of the lift (D = 2 mm, U = 216 m/s)", strouhal, 0.20,
          0.02)
    finish(results)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    exe = sys.argv[1]
    if len(sys.argv) == 3 and sys.argv[2] == "wake":
        return wake(exe)
    if len(sys.argv) == 3 and sys.argv[2] != "released":
        sys.exit(__doc__)
    summary, rows, out = run_study(exe, STUDY, 1, {"Coupling/Hold time": HOLD},
                                   "hold", keep=True)
    hold = read_numbers(os.path.join(out, "hold.csv"))
    check("hold time reached [s]", hold[-1]["time"], HOLD, 1e-12 * HOLD)
    alone = gas_alone(exe)
    check("gas-only run reached the hold time [s]", alone["time"], HOLD,
          1e-12 * HOLD)
    keys = [f"force_hole{h}_{a}" for h in (1, 2) for a in ("x", "y")]
    scale = max(abs(alone[k]) for k in keys)
    for k in keys:
        check(f"hold's end against the gas alone: {k} / max |force|",
              (summary_value(summary, "hold_" + k) - alone[k]) / scale,
              0.0, 1e-12)
        check(f"hold.csv's last row against the summary: {k} / max |force|",
              (hold[-1]["gas_" + k] - summary_value(summary, "hold_" + k)) /
              scale,
              0.0, 1e-14)
        check(f"first coupled row (t = 0) against the hold's end: {k} / max "
              "|force|", (rows[0]["gas_" + k] - hold[-1]["gas_" + k]) / scale,
              0.0,
              1e-13)
    check("first coupled row's time [s]", rows[0]["time"], 0.0, 0.0)
    for p, sign in ((0, 1), (1, -1)):
        check(f"particle {p}: x velocity at release [m/s]",
              rows[0][f"p{p}_vx"], sign * 100.0, 1e-10)
    for name in ("gas_max_relative_mass_balance_error",
                 "gas_max_relative_energy_balance_error"):
        check(f"{name} after the hold", summary_value(summary, name), 0.0,
              1e-11)
    check("total energy balance error after the hold (largest)",
          summary_value(summary, "max_total_energy_balance_error"), 0.0,
          5e-4)
    plain, _ = run_study(exe, STUDY, 1, {}, "no hold")
    vy_hold = summary_value(summary, "p0_final_vy")
    vy_plain = summary_value(plain, "p0_final_vy")
    print(f"  p0_final_vy: {vy_hold:.4f} m/s with the hold, {vy_plain:.4f} "
          "without")
    check("|p0_final_vy with the hold - without| > 0.3 |without| (1: yes)",
          float(abs(vy_hold - vy_plain) > 0.3 * abs(vy_plain)), 1.0, 0.0)
    finish(results)


if __name__ == "__main__":
    main()
