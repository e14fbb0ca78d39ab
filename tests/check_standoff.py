#!/usr/bin/python3
"""check_standoff.py OUTPUT_DIR MACH RADIUS [TOLERANCE]

Bow-shock stand-off in front of a circular cylinder (centre at the origin,
flow along +x) from cells.csv: on the stagnation line (the row of cells
along y = 0 upstream of the cylinder) the shock is where the density first
crosses the mean of the free-stream value and the value behind a normal
shock, rho2/rho1 = (gamma+1) M^2 / ((gamma-1) M^2 + 2), linearly
interpolated between cell centres. Compared with Billig (1967),
Delta/R = 0.386 exp(4.67/M^2) (shared/references/formulas.md; an empirical
fit with a few percent scatter). Free stream: the first cell of the line. Exits 1 beyond TOLERANCE (relative).
"""
import csv
import math
import sys

directory, mach, radius = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
tolerance = float(sys.argv[4]) if len(sys.argv) > 4 else 0.05
gamma = 1.4
# The stagnation line: the row of cells along y = 0 upstream of the
# cylinder (the mesh is symmetric about it), i.e. centres with |y| below
# 0.9 sqrt(cell area) (half a cell height for cells of aspect ratio < 3).
rows = [(float(r["x"]), float(r["y"]), float(r["rho"]), float(r["volume"]))
        for r in csv.DictReader(open(directory + "/cells.csv"))]
line = sorted((x, rho, math.sqrt(area)) for x, y, rho, area in rows
              if x < -radius and abs(y) < 0.9 * math.sqrt(area))
points = [(x, rho) for x, rho, _ in line]
rho_inf = points[0][1]
ratio = (gamma + 1) * mach ** 2 / ((gamma - 1) * mach ** 2 + 2)
level = 0.5 * (1 + ratio) * rho_inf
shock = None
for (x0, r0), (x1, r1) in zip(points, points[1:]):
    if r0 < level <= r1:
        shock = x0 + (level - r0) / (r1 - r0) * (x1 - x0)
        spacing = next(h for x, _, h in line if x == x1)
        break
if shock is None:
    sys.exit("FAIL: no shock found on the stagnation line")
standoff = (-radius - shock) / radius
billig = 0.386 * math.exp(4.67 / mach ** 2)
deviation = standoff / billig - 1
print(f"stand-off Delta/R = {standoff:.4f} (Billig {billig:.4f}, deviation "
      f"{deviation:+.2%}, tolerance {tolerance:.0%}); cell size at the "
      f"shock {spacing / radius:.4f} R")
sys.exit(0 if abs(deviation) <= tolerance else 1)
