#!/usr/bin/python3
"""check_gas_extremes.py RICOCHET PRM RATIOS BOUNDARIES [--cells N] [--np P]

Strong shocks leaving the gas through every boundary type (issue 16 item
5). PRM is the 1D tube parameter_files/gas-sod.prm; each run puts the
blast (rho, u, p) = (1, 0, p_L) | (0.125, 0, p_R), p_L / p_R = RATIO (p_R =
0.01, gas constant 1), at x0 = 0.5 and gives the right end the boundary
type named (transmissive, subsonic outflow at p_R, slip wall, symmetry,
no-slip wall, supersonic inflow and subsonic inflow holding the right
state), and runs until twice the time the exact shock needs to reach the
right end: the shock and the contact have left (or reflected), the
boundary cells have seen the whole jump. RATIOS and BOUNDARIES are
comma-separated lists; every combination is run.

Per run it checks what can fail:
  - the run completes (the solver stops with a message when a density or
    pressure goes non-positive or non-finite);
  - every final density and pressure is positive and finite (cells.csv);
  - the total energy balances the boundary fluxes (summary.json
    max_relative_energy_balance_error < 1e-9: the boundary faces' fluxes
    are what the cells lost);
  - the shock reached the right end when it should: the exact solution
    (check_riemann.py's solver) has it at x = 1 at half the end time; the
    right-end cell's pressure at the end is above p_R by more than a
    factor of 10 (it is at the post-shock level or above), unless the
    boundary holds the pressure (subsonic outflow, supersonic inflow).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_riemann import exact_solver  # noqa: E402
from check_tools import command, read_numbers, write_study  # noqa: E402

GAMMA, RHO_R, P_R, X0 = 1.4, 0.125, 0.01, 0.5
# The boundary data that hold the right initial state (gas at rest).
HOLD = {
    "transmissive": {},
    "slip wall": {},
    "symmetry": {},
    "no-slip wall": {},
    "subsonic outflow": {"Pressure": P_R},
    "supersonic inflow": {"Density": RHO_R, "Velocity": "0, 0", "Pressure": P_R},
    "subsonic inflow": {"Total pressure": P_R, "Total temperature": P_R / RHO_R,
                        "Flow direction": "-1, 0"},
}
PRESSURE_HELD = ("subsonic outflow", "supersonic inflow")


def shock_speed(ratio):
    """Speed of the right-running shock of the blast (Toro 4.2.2)."""
    left, right = (1.0, 0.0, ratio * P_R), (RHO_R, 0.0, P_R)
    p_star, _ = exact_solver(left, right, GAMMA)
    c_r = math.sqrt(GAMMA * P_R / RHO_R)
    return c_r * math.sqrt((GAMMA + 1) / (2 * GAMMA) * p_star / P_R + (GAMMA - 1) / (2 * GAMMA))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("exe")
    parser.add_argument("prm")
    parser.add_argument("ratios")
    parser.add_argument("boundaries")
    parser.add_argument("--cells", type=int, default=200)
    parser.add_argument("--np", type=int, default=1)
    args = parser.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    bad = 0
    ratios = [float(r) for r in args.ratios.split(",")]
    boundaries = args.boundaries.split(",")
    for boundary in boundaries:
        if boundary not in HOLD:
            sys.exit(f"FAIL: unknown boundary type '{boundary}' (have {', '.join(HOLD)})")
    n = args.cells
    for ratio in ratios:
        end = 2 * (1 - X0) / shock_speed(ratio)
        for boundary in boundaries:
            with tempfile.TemporaryDirectory() as tmp:
                prm = os.path.join(tmp, "study.prm")
                entries = {"Subdivisions": f"{n}, 1", "Upper corner": f"1, {1.0 / n}",
                           "Initial density": f"x < {X0} ? 1 : {RHO_R}",
                           "Initial pressure": f"x < {X0} ? {ratio * P_R!r} : {P_R}",
                           "Initial velocity": "0; 0", "End time": repr(end),
                           "Output directory": os.path.join(tmp, "output"),
                           "Gas/Boundary right/Type": boundary}
                for key, value in HOLD[boundary].items():
                    entries[f"Gas/Boundary right/{key}"] = value
                write_study(args.prm, prm, entries)
                run = subprocess.run(command(args.exe, prm, args.np),
                                     capture_output=True, text=True, env=env)
                name = f"ratio {ratio:.0e}, right end {boundary}"
                if run.returncode != 0:
                    tail = (run.stdout + run.stderr).strip().splitlines()[-6:]
                    print(f"FAIL {name}: the run failed\n  " + "\n  ".join(tail))
                    bad += 1
                    continue
                rows = read_numbers(os.path.join(tmp, "output", "cells.csv"))
                summary = json.load(open(os.path.join(tmp, "output", "summary.json")))
            if len(rows) != n:
                print(f"FAIL {name}: {len(rows)} cells, expected {n}")
                bad += 1
                continue
            rho = [float(r["rho"]) for r in rows]
            p = [float(r["p"]) for r in rows]
            last = max(range(n), key=lambda i: float(rows[i]["x"]))
            balance = summary["max_relative_energy_balance_error"]
            checks = [
                ("positive, finite states",
                 all(math.isfinite(v) and v > 0 for v in rho + p),
                 f"min rho {min(rho):.3g}, min p {min(p):.3g}"),
                ("energy balances the boundary fluxes", balance < 1e-9,
                 f"{balance:.1e} (< 1e-9)")]
            if boundary not in PRESSURE_HELD:
                checks.append(("the shock reached the right end", p[last] > 10 * P_R,
                               f"p there {p[last]:.4g} (> {10 * P_R:g})"))
            for what, ok, detail in checks:
                bad += not ok
                print(f"{'PASS' if ok else 'FAIL'} {name}: {what}: {detail}")
    print("PASS" if bad == 0 else f"FAILED ({bad})")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
