#!/usr/bin/python3
"""check_sphere_heat.py RICOCHET [RE ...]  (parameter_files/sphere-heat-transfer.prm)

A sphere held in a warm air stream (axisymmetric gas, isothermal no-slip
wall): its steady heat transfer against Ranz & Marshall (1952),
Nu = 2 + 0.6 Re^(1/2) Pr^(1/3), within 10 % at each Reynolds number
(default 10, 100, 500; the viscosity is set for each). Nu = Q D / (k A
dT) with Q the heat the gas conducts into the sphere (heat_rate_hole1,
averaged over the last fifth of the run, which must be steady within 1 %),
A = pi D^2, k = mu c_p
/ Pr. dT is the stream's recovery temperature T_aw = T + Pr^(1/2) (T_0 - T)
(laminar recovery factor) less the wall's.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(TOP, "tests"))
from check_tools import finish, read_entries, recorder, run_study  # noqa: E402

STUDY = os.path.join(TOP, "parameter_files", "sphere-heat-transfer.prm")
GAMMA, R_GAS = 1.4, 287.0
results = []
check = recorder(results)


def stream(entries):
    """Static and total temperature, density and speed of the subsonic
    inflow's isentropic stream at the outflow's static pressure."""
    p0 = float(entries["Gas/Boundary left/Total pressure"])
    T0 = float(entries["Gas/Boundary left/Total temperature"])
    p = float(entries["Gas/Boundary right/Pressure"])
    mach2 = 2 / (GAMMA - 1) * ((p0 / p) ** ((GAMMA - 1) / GAMMA) - 1)
    T = T0 / (1 + 0.5 * (GAMMA - 1) * mach2)
    return T, T0, p / (R_GAS * T), math.sqrt(mach2 * GAMMA * R_GAS * T)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    exe = sys.argv[1]
    reynolds = [float(r) for r in sys.argv[2:]] or [10.0, 100.0, 500.0]
    entries = read_entries(STUDY)
    T, T0, rho, U = stream(entries)
    D = 2 * float(entries["Gas/Hole radius"])
    Tw = float(entries["Gas/Boundary hole/Wall temperature"])
    Pr = float(entries["Gas/Prandtl number"])
    cp = GAMMA * R_GAS / (GAMMA - 1)
    for Re in reynolds:
        mu = rho * U * D / Re
        summary, rows = run_study(exe, STUDY, 1, {"Gas/Viscosity": repr(mu)},
                                  f"Re {Re}")
        end = rows[-1]["time"]
        tail = [r["heat_rate_hole1"] for r in rows if r["time"] >= 0.8 * end]
        if len(tail) < 3:
            sys.exit(f"FAIL: Re {Re}: only {len(tail)} rows in the last fifth")
        Q = sum(tail) / len(tail)  # conducted out of the gas, into the sphere
        drift = (max(tail) - min(tail)) / abs(sum(tail) / len(tail))
        k = mu * cp / Pr
        recovery = T + math.sqrt(Pr) * (T0 - T)
        Nu = Q * D / (k * math.pi * D * D * (recovery - Tw))
        ranz = 2 + 0.6 * math.sqrt(Re) * Pr ** (1 / 3)
        print(f"Re {Re:g}: U {U:.2f} m/s, T {T:.2f} K, T_aw {recovery:.2f} K, mu {mu:.4g}, Q {Q:.5g} W, "
              f"Nu {Nu:.4f}, Ranz-Marshall {ranz:.4f} ({Nu / ranz - 1:+.2%}), "
              f"drift over the last fifth {drift:.2e}")
        check(f"Re {Re:g}: heat rate steady over the last fifth", drift, 0.0, 0.01)
        check(f"Re {Re:g}: Nu / Ranz-Marshall", Nu / ranz, 1.0, 0.10)
    finish(results)


if __name__ == "__main__":
    main()
