#!/usr/bin/python3
"""check_reference_asymmetry.py shock [MACH] | impact [B]
(scripts/reference-study --gas --shock-mach / --impact-parameter; issue 34
item 3)

Mechanisms that break the reference scene's mirror symmetry, in 2D
(parameter_files/coupled-collision.prm: J2 disks at 100 m/s each), with
the drivers none (still air), moderate and strong, and vacuum.

shock: a plane shock (Mach MACH, default 1.5) runs along the line of
centres, placed so that it reaches the first contact point as the disks
touch: it sweeps disk 0, the contact and disk 1 during the collision.
Asserts:
- the symmetric scene stays symmetric: with still air the shock runs along
  the line of centres, and the peak contact force stays on it within
  1e-6 degrees (measured 6e-8: the channel's inflow and outflow ends
  differ, the only asymmetry);
- the shock and the cross-flow together tilt the force, by more with the
  stronger driver: the angle exceeds 1e-4 degrees with the moderate
  driver (8.1e-4) and is larger with the strong one (1.15e-3) (without
  the shock both stay below 1e-11: MACH = 1 fails here);
- and by little: below 0.01 degrees with the strong driver.

impact: the centres meet offset by B R (default 0.25) along the flow, an
oblique collision (its force lies 8.76 degrees off the x axis in vacuum);
the gas mesh is rezoned (Gas/Rezone at 0.3: without it the shearing gap
stops the run at 16.7 us). Asserts that the gas turns the force by more
with the stronger driver (measured 1.9e-4, 7.4e-4, 2.0e-3 degrees for
still air, moderate, strong: |moderate| > |still|, |moderate| > 1e-4 and
|strong| > |moderate|; B = 0 fails: still air then keeps the force on the
line to 5e-13 degrees, the driven flows to 1.7e-7 and 2.7e-7, the
round-off of the symmetric scene, which a relaxation's accept-or-not
decision can amplify) and by little (below 0.01 degrees).

Both: rebound and peak force within 3e-3 of vacuum (measured at most
2.2e-3 and 2.1e-4) and the gas + particles energy balance below 1e-3
(2e-4). About 25 s on 2 cores each (four runs).
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import finish, recorder, reference_study  # noqa: E402

results = []
check = recorder(results)


def main():
    if len(sys.argv) not in (2, 3) or sys.argv[1] not in ("shock", "impact"):
        sys.exit(__doc__)
    mode = sys.argv[1]
    if mode == "shock":
        extra = ["--shock-mach", sys.argv[2] if len(sys.argv) > 2 else "1.5"]
    else:
        extra = ["--impact-parameter", sys.argv[2] if len(sys.argv) > 2 else "0.25",
                 "--set", "Gas/Rezone/Rezone below scaled Jacobian=0.3"]
    value = reference_study(["--gas", "--materials", "elastic-plastic", "--speeds", "100"] +
                            extra, ("vacuum", "none", "moderate", "strong"))

    key = "peak_force_angle_deg" if mode == "shock" else "peak_force_angle_change_vs_vacuum_deg"
    angle = {d: abs(value(d, key)) for d in ("none", "moderate", "strong")}
    print(f"  |{key}|: " + ", ".join(f"{d} {a:.3g}" for d, a in angle.items()))
    if mode == "shock":
        check("still air: peak force angle to the line of centres [deg]", angle["none"], 0.0,
              1e-6)
        check("moderate driver: angle > 1e-4 deg (1: yes)", float(angle["moderate"] > 1e-4),
              1.0, 0.0)
    else:
        check("the moderate driver turns the force more than still air (1: yes)",
              float(angle["moderate"] > angle["none"] > 0), 1.0, 0.0)
        check("moderate driver: turn > 1e-4 deg (1: yes)", float(angle["moderate"] > 1e-4),
              1.0, 0.0)
    check("the strong driver turns it more than the moderate (1: yes)",
          float(angle["strong"] > angle["moderate"] > 1e-9), 1.0, 0.0)
    check("strong driver: angle [deg], below 0.01", angle["strong"], 0.0, 0.01)
    for d in ("none", "moderate", "strong"):
        check(f"{d}: rebound ratio / vacuum - 1", value(d, "rebound_change_vs_vacuum"), 0.0, 3e-3)
        check(f"{d}: peak force / vacuum - 1", value(d, "peak_force_change_vs_vacuum"), 0.0, 3e-3)
        check(f"{d}: energy balance of gas + particles (largest)",
              value(d, "energy_balance_error"), 0.0, 1e-3)
    finish(results)


if __name__ == "__main__":
    main()
