#!/usr/bin/python3
"""check_bar_impact.py OUTPUT_DIR  (parameter_files/bar-impact.prm)

A bar of length L = 10 mm and height h = 1 mm (plane strain, nu = 0: one-
dimensional waves) hits a rigid wall end-on at v = 1 m/s. Elementary wave
theory: wave speed c = sqrt(E / rho), contact time 2 L / c, contact force
rho c v h during the whole contact. Asserts: contact duration within 2 %
of 2 L / c (the penalty spring adds a little), the mean force impulse /
duration within 3 % and the mean force over the middle half of the
contact within 2 % of rho c v h, the filtered peak force within 5 % of it,
rebound ratio >= 0.97 (dispersion of the discrete waves leaves some energy
in vibration). Measured: +1.1 %, -1.8 %, +0.7 %, -0.2 %, 0.987."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
E, rho, L, h, v = 200e9, 7850.0, 10e-3, 1e-3, 1.0
c = math.sqrt(E / rho)
force = rho * c * v * h
duration = 2 * L / c
start, end = s["wall0_p0_contact_start"], s["wall0_p0_contact_end"]
rows = read_numbers(out + "/timeseries.csv")
middle = [float(r["wall0_p0_normal_force"]) for r in rows
          if start + 0.25 * (end - start) <= float(r["time"]) <= start + 0.75 * (end - start)]
if len(middle) < 10:
    sys.exit(f"FAIL: only {len(middle)} time-series rows in the middle of the contact")
plateau = sum(middle) / len(middle)
print(f"wave theory: c = {c:.2f} m/s, 2 L / c = {duration:.4e} s, rho c v h = {force:.1f} N/m")
run_checks([
    ("contact duration / (2 L / c)", s["wall0_p0_contact_duration"] / duration, 1.0, 0.02),
    ("impulse / duration / (rho c v h)",
     s["wall0_p0_impulse_x"] / s["wall0_p0_contact_duration"] / force, 1.0, 0.03),
    ("mean force over the middle half / (rho c v h)", plateau / force, 1.0, 0.02),
    ("filtered peak force / (rho c v h)", s["wall0_p0_peak_normal_force_filtered"] / force,
     1.0, 0.05),
    ("rebound ratio (in [0.97, 1])", s["wall0_p0_normal_rebound_ratio"], 0.985, 0.015),
])
