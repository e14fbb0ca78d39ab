#!/usr/bin/python3
"""check_couette.py RICOCHET PRM N1,N2,N3 [--case C] [--min-order P]

Runs the compressible Couette flow PRM (parameter_files/gas-couette-heat.prm)
with N cells across the channel and compares cells.csv with the exact
steady Navier–Stokes solution (constant p; H, U, T0, T1, Pr, c_p as in the
parameter file):
  isothermal       walls at T0 (y = 0) and T1 (y = H), constant viscosity:
                   u = U y/H, T = T0 + (T1 - T0) y/H + Pr U^2/(2 c_p) y/H (1 - y/H)
  adiabatic        the wall at y = 0 adiabatic:
                   u = U y/H, T = T1 + Pr U^2/(2 c_p) (1 - (y/H)^2)
  annular          axisymmetric (Two-dimensional model = axisymmetric): the
                   gas between coaxial cylinders r = a = H and r = b = 2 H,
                   the outer one sliding along the axis at U, isothermal at
                   T0 (inner) and T1 (outer), constant viscosity:
                   u = U ln(r/a)/ln(b/a), and with C = U/ln(b/a),
                   T = T0 + D ln(r/a) - Pr C^2/(2 c_p) ln^2(r/a) (D from
                   T(b) = T1); the axial shear force on each wall is
                   2 pi mu C L (L the tube's length) within 1e-3 on the
                   finest mesh (ring areas, the v/r part of div u: zero here)
  sutherland       isothermal walls, Sutherland's law
                   mu = mu_ref (T/T_ref)^(3/2) (T_ref + S)/(T + S): the energy
                   equation integrates to T(u) = T0 + a u - Pr u^2/(2 c_p)
                   for any mu(T) (a from T(U) = T1), the error of T is
                   T_cell - T(u_cell); the shear stress tau = mu(T(u)) du/dy
                   is constant, so y(u) = H I(u)/I(U), I(u) = int_0^u mu dv,
                   and tau = I(U)/H: the velocity profile and the wall shear
                   are exact only for the right mu(T).
Prints the L1 errors (cell average) of u and T and the observed orders;
fails when an order between the two finest meshes is below P, or when the
wall shear force (time series) differs from mu U / H times the wall area by
more than 1e-6 relative (isothermal case) or from tau A by more than 1e-4 on
the finest mesh (Sutherland; measured 5e-6 at 64 cells, while tau A of a
constant mu_ref is 10 % off and that of mu(T0) 3 %; with S = 0 instead of
110.4 K the test fails: L1(u) stops converging and the shear is 3.6 % off).
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, write_study  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("exe")
parser.add_argument("prm")
parser.add_argument("cells")
parser.add_argument("--case", default="isothermal",
                    choices=["isothermal", "adiabatic", "sutherland", "annular"])
parser.add_argument("--min-order", type=float, default=1.8)
args = parser.parse_args()

H, U, T0, T1, PR, GAMMA, R, MU, P = 1e-3, 200.0, 300.0, 320.0, 0.72, 1.4, 287.05, 1.8e-5, 1000.0
CP = GAMMA * R / (GAMMA - 1)
HEAT = PR * U ** 2 / (2 * CP)


A, B = H, 2 * H  # annular: the cylinders' radii
C_LOG = U / math.log(B / A)
D_LOG = (T1 - T0 + PR * C_LOG ** 2 / (2 * CP) * math.log(B / A) ** 2) / math.log(B / A)


def exact(y):
    s = y / H
    if args.case == "annular":
        z = math.log(y / A)
        return C_LOG * z, T0 + D_LOG * z - PR * C_LOG ** 2 / (2 * CP) * z * z
    if args.case == "adiabatic":
        return U * s, T1 + HEAT * (1 - s * s)
    return U * s, T0 + (T1 - T0) * s + HEAT * s * (1 - s)


def temperature_of_velocity(u):
    a = (T1 - T0 + PR * U ** 2 / (2 * CP)) / U
    return T0 + a * u - PR * u ** 2 / (2 * CP)


T_REF, S_SUTHERLAND = 273.15, 110.4  # the defaults of the parameter file


def sutherland(T):
    return MU * (T / T_REF) ** 1.5 * (T_REF + S_SUTHERLAND) / (T + S_SUTHERLAND)


# Sutherland case: y(u) = H I(u) / I(U) on a fine grid of u (trapezoidal
# rule, error ~1e-12 of U), inverted by interpolation; tau = I(U) / H.
U_GRID = np.linspace(0, U, 200001)
I_GRID = np.concatenate(([0], np.cumsum(0.5 * np.diff(U_GRID) * (
    sutherland(temperature_of_velocity(U_GRID[1:])) +
    sutherland(temperature_of_velocity(U_GRID[:-1]))))))
Y_GRID = H * I_GRID / I_GRID[-1]
TAU_SUTHERLAND = I_GRID[-1] / H


entries = {}
if args.case == "adiabatic":
    entries["Initial density"] = (f"{P} / ({R} * ({T1} + {HEAT} * (1 - (y / {H})^2)))")
    entries["Gas/Boundary bottom/Wall temperature"] = "adiabatic"
if args.case == "sutherland":
    entries["Viscosity law"] = "sutherland"
if args.case == "annular":
    entries.update({
        "Simulation/Two-dimensional model": "axisymmetric",
        "Lower corner": f"0, {A}", "Upper corner": f"1e-4, {B}",
        "Initial velocity": f"{C_LOG} * log(y / {A}); 0",
        "Initial density": (f"{P} / ({R} * ({T0} + {D_LOG} * log(y / {A}) - "
                            f"{PR * C_LOG ** 2 / (2 * CP)} * log(y / {A})^2))"),
    })

def wall_shear(directory, shear, tolerance, what, names, wall):
    """The axial shear forces on the bottom and top walls (the last row of
    the time series; the top's sign turned) against `shear`, relative
    `tolerance`; prints each and returns whether both pass."""
    last = read_numbers(os.path.join(directory, "timeseries.csv"))[-1]
    ok_all = True
    for name, value in ((names[0], float(last["force_bottom_x"])),
                        (names[1], -float(last["force_top_x"]))):
        ok = abs(value / shear - 1) <= tolerance
        ok_all &= ok
        print(f"  {'PASS' if ok else 'FAIL'} shear force on the {name} {wall} "
              f"{value:.9e} N vs {what} = {shear:.9e} N (rel. tol. {tolerance:g})")
    return ok_all


errors = []
failed = False
with tempfile.TemporaryDirectory() as tmp:
    last_n = int(args.cells.split(",")[-1])
    for n in (int(v) for v in args.cells.split(",")):
        directory = os.path.join(tmp, str(n))
        os.makedirs(directory)
        prm = os.path.join(directory, "study.prm")
        write_study(args.prm, prm, dict(entries, **{
            "Subdivisions": f"2, {n}", "Output directory": directory}))
        # write_study fails when the file lacks one of these entries.
        run = subprocess.run([args.exe, prm], capture_output=True, text=True)
        if run.returncode != 0:
            print(run.stdout, run.stderr)
            sys.exit(f"FAIL: ricochet failed at {n} cells")
        rows = read_numbers(os.path.join(directory, "cells.csv"))
        eu = eT = 0
        for r in rows:
            y, u = float(r["y"]), float(r["ux"])
            T = float(r["p"]) / (float(r["rho"]) * R)
            if args.case == "sutherland":
                eT += abs(T - temperature_of_velocity(u))
                eu += abs(u - np.interp(y, Y_GRID, U_GRID))
            else:
                ue, Te = exact(y)
                eu += abs(u - ue)
                eT += abs(T - Te)
        eu /= len(rows)
        eT /= len(rows)
        errors.append((n, eu, eT))
        line = f"{n:4d} cells across: L1(u) = {eu:.4e} m/s, L1(T) = {eT:.4e} K"
        if len(errors) > 1:
            (n0, u0, t0), (n1, u1, t1) = errors[-2], errors[-1]
            line += f", order(u) {math.log(u0 / u1) / math.log(n1 / n0):.3f}"
            line += f", order(T) {math.log(t0 / t1) / math.log(n1 / n0):.3f}"
        print(line, flush=True)
        if args.case == "sutherland" and n == last_n:
            print(f"  (tau A of constant mu_ref: {MU * U / H * 1e-4:.6e} N, of mu(T0): "
                  f"{sutherland(T0) * U / H * 1e-4:.6e} N)")
            failed |= not wall_shear(directory, TAU_SUTHERLAND * 1e-4, 1e-4,
                                     "Sutherland's tau A", ("bottom", "top"), "wall")
        if args.case == "annular" and n == last_n:
            failed |= not wall_shear(directory, 2 * math.pi * MU * C_LOG * 1e-4, 1e-3,
                                     "2 pi mu C L", ("inner", "outer"), "cylinder")
        if args.case == "isothermal":
            failed |= not wall_shear(directory, MU * U / H * 1e-4, 1e-6, "mu U/H A",
                                     ("bottom", "top"), "wall")

(n0, u0, t0), (n1, u1, t1) = errors[-2], errors[-1]
orders = [("T", math.log(t0 / t1) / math.log(n1 / n0)),
          ("u", math.log(u0 / u1) / math.log(n1 / n0))]
for name, order in orders:
    ok = order >= args.min_order
    failed |= not ok
    print(f"{'PASS' if ok else 'FAIL'} observed order of L1({name}) between {n0} "
          f"and {n1} cells: {order:.3f} >= {args.min_order}")
sys.exit(1 if failed else 0)
