#!/usr/bin/python3
"""check_patch.py OUTPUT_DIR TOLERANCE  (parameter_files/contact-patch.prm)

Contact patch test: two blocks stacked between frictionless walls and
compressed (uniaxial stress is exact). At the last step every interface
contact point must carry the same pressure: max |p / mean - 1| <= TOLERANCE,
and the mean must equal the transmitted pair force / width (0.5 %: mass
damping makes the wall forces differ a little from the interface force).
The blocks start touching: they must remain two bodies (an interface
force), not be glued into one mesh.
Measured: matching meshes 0.16 % (tolerance 1 %); non-matching meshes
(12 against 8 cells) 1.7 % (tolerance 2 %): the Gauss-point-to-segment
two-pass law integrates the other body's kinked shape functions inexactly,
which leaves a +-1.7 % ripple with the period of the two meshes."""
import glob
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers, run_checks  # noqa: E402

out, tolerance = sys.argv[1], float(sys.argv[2])
last = sorted(glob.glob(out + "/contact-points-*.csv"))[-1]
points = [r for r in read_numbers(last) if r["other"] in (0, 1)]
pressure = [float(r["pressure"]) for r in points]
mean = sum(pressure) / len(pressure)
width = 1e-3
series = read_numbers(out + "/timeseries.csv")[-1]
pair_force = float(series["pair0_1_force"])
checks = [
    ("interface points found (both bodies)", min(len([r for r in points if r["body"] == b]) for b in (0, 1)) > 0, 1, 0),
    ("max |p / mean - 1|", max(abs(p / mean - 1) for p in pressure), 0.0, tolerance),
    ("mean pressure / (pair force / width)", mean / (pair_force / width), 1.0, 0.005),
]
run_checks(checks)
