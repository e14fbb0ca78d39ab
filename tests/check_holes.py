#!/usr/bin/python3
"""check_holes.py MODE RICOCHET PRM

symmetric: runs PRM (parameter_files/gas-two-holes-blast.prm: two holes
  placed mirror-symmetrically about x = 0, a blast between them, slip walls)
  and asserts from the last row of timeseries.csv that the gas forces on
  the holes are equal and opposite in x (relative difference <= 1e-5) with
  y components below 1e-5 of them, and from summary.json that mass and
  energy change by less than 1e-12.
sphere-volume: runs a 3D box [-2R, 2R]^3 with one spherical hole of radius
  R (Domain = channel with holes) at 1, 2, 3 refinements for one step and
  asserts that the gas volume (sum of cells.csv volumes) approaches
  64 R^3 - 4/3 pi R^3 at second order (observed order >= 1.8; the faces are
  flat, so the hole is a polyhedron inscribed in the sphere).
two-radii: runs PRM's 2D channel with its two hole centres but the radii
  R and R/2 ('Hole radius = R, R/2') at 2, 3, 4 refinements for one step
  and asserts that the gas area approaches the box's minus pi (R^2 + R^2/4)
  at second order (observed order >= 1.8): each hole gets its own radius.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, write_study  # noqa: E402

mode, exe, prm = sys.argv[1:4]
failed = 0


def check(name, ok, detail):
    global failed
    failed += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}")


def run(directory, entries):
    study = os.path.join(directory, "study.prm")
    write_study(prm, study, dict(entries, **{"Output directory": directory}))
    result = subprocess.run([exe, study], capture_output=True, text=True)
    if result.returncode != 0:
        print(result.stdout, result.stderr)
        sys.exit("FAIL: ricochet failed")


def gas_volume_order(tmp, levels, exact, entries):
    """Runs PRM with entries(level) at each refinement level; returns the
    relative errors of the gas volume (sum of cells.csv volumes) against
    `exact` and the observed order between the two finest levels."""
    errors = []
    for level in levels:
        directory = os.path.join(tmp, str(level))
        os.makedirs(directory)
        run(directory, entries(level))
        volume = sum(float(r["volume"]) for r in
                     read_numbers(os.path.join(directory, "cells.csv")))
        errors.append(abs(volume / exact - 1))
        print(f"{level} refinements: gas volume {volume:.9e}, relative error {errors[-1]:.3e}")
    return errors, math.log(errors[-2] / errors[-1]) / math.log(2)


with tempfile.TemporaryDirectory() as tmp:
    if mode == "symmetric":
        run(tmp, {})
        last = read_numbers(os.path.join(tmp, "timeseries.csv"))[-1]
        f1, f2 = float(last["force_hole1_x"]), float(last["force_hole2_x"])
        print(f"forces on the holes at t = {float(last['time']):.3g} s: "
              f"{f1:.9g} N, {f2:.9g} N (per metre)")
        check("equal and opposite x forces", abs(f1 + f2) <= 1e-5 * abs(f1),
              f"|F1 + F2| / |F1| = {abs(f1 + f2) / abs(f1):.2e} (tolerance 1e-5)")
        fy = max(abs(float(last["force_hole1_y"])), abs(float(last["force_hole2_y"])))
        check("no y force", fy <= 1e-5 * abs(f1),
              f"max |F_y| / |F1| = {fy / abs(f1):.2e} (tolerance 1e-5)")
        s = json.load(open(os.path.join(tmp, "summary.json")))
        for name in ("mass", "energy"):
            value = s[f"max_relative_{name}_change"]
            check(f"conservation of {name}", value <= 1e-12,
                  f"relative change {value:.2e} (tolerance 1e-12)")
    elif mode == "two-radii":
        R = 1e-3
        errors, order = gas_volume_order(
            tmp, (2, 3, 4), 16e-3 * 12e-3 - math.pi * (R ** 2 + (R / 2) ** 2),
            lambda level: {"Hole radius": f"{R}, {R / 2}",
                           "Global refinement": str(level), "End time": "1e-9"})
        check("area of the channel with holes of radii R and R/2",
              order >= 1.8 and errors[-1] < 1e-3,
              f"observed order {order:.3f} (>= 1.8), finest error {errors[-1]:.2e} (< 1e-3)")
    else:
        R = 1e-3
        errors, order = gas_volume_order(
            tmp, (1, 2, 3), 64 * R ** 3 - 4 / 3 * math.pi * R ** 3,
            lambda level: {"Dimension": "3", "Domain": "channel with holes",
                           "Hole centers": "0, 0, 0", "Hole radius": str(R),
                           "Block size": str(4 * R), "Global refinement": str(level),
                           "Lower corner": f"{-2 * R}, {-2 * R}, {-2 * R}",
                           "Upper corner": f"{2 * R}, {2 * R}, {2 * R}",
                           "Initial velocity": "0; 0; 0", "End time": "1e-9",
                           "Initial density": "1.2", "Initial pressure": "1e5"})
        check("volume of the box with a spherical hole", order >= 1.8,
              f"observed order {order:.3f} (>= 1.8)")
sys.exit(1 if failed else 0)
