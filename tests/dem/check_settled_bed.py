#!/usr/bin/python3
"""check_settled_bed.py OUTPUT_DIR PHI TOLERANCE  (tests/dem/settled_bed.prm)

A bed of rigid spheres settled under gravity in a box:
 - the kinetic energy decays: at the end below 1e-3 of its largest value;
 - the contacts never create energy: the dissipated energy (initial energy
   plus wall work minus kinetic, stored and potential energy) never falls
   by more than 1e-6 of its final value from one row to the next;
 - the packing fraction of the core of the bed (three largest diameters
   away from the walls and from the bed's top, the floor) is PHI within
   TOLERANCE, measured as the share of a 48^3 grid of points that lies
   inside a sphere (the exact volume, not a count of centres).
References: random close packing of frictionless spheres 0.64 (Scott &
Kilgour 1969, J. Phys. D 2:863; Berryman 1983: 0.64 +- 0.02); poured
spheres with mu = 0.5, 0.59-0.60 (Silbert et al. 2002, Phys. Rev. E
65:031304, random loose packing with friction)."""
import csv
import glob
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                ".."))
from check_tools import run_checks  # noqa: E402

out, phi, tolerance = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
s = json.load(open(os.path.join(out, "summary.json")))
rows = list(csv.DictReader(open(os.path.join(out, "timeseries.csv"))))
ke = np.array([float(r["total_kinetic_energy"]) for r in rows])
dissipated = np.array([float(r["dissipated_energy"]) for r in rows])
fields = sorted(glob.glob(os.path.join(out, "particles-*.csv")))
if not fields:
    sys.exit("FAIL: no particles-*.csv field output")
p = np.array([[float(r[k]) for k in ("x", "y", "z", "a")]
              for r in csv.DictReader(open(fields[-1]))])
if len(p) != int(s["n_particles"]):
    sys.exit(f"FAIL: {len(p)} particles in {fields[-1]}, "
             f"{int(s['n_particles'])} in the summary")
centres, radii = p[:, :3], p[:, 3]
d = 2 * radii.max()
top = np.percentile(centres[:, 2] + radii, 95)
low = np.array([3 * d, 3 * d, 3 * d])
high = np.array([0.03 - 3 * d, 0.03 - 3 * d, top - 3 * d])
if np.any(high <= low):
    sys.exit(f"FAIL: no core: the bed is {top:.4g} m high")
n = 48
axes = [np.linspace(low[k], high[k], n) for k in range(3)]
grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
inside = np.zeros(len(grid), bool)
near = np.all((centres > low - d) & (centres < high + d), axis=1)
for c, r in zip(centres[near], radii[near]):
    inside |= np.sum((grid - c) ** 2, axis=1) < r * r
measured = inside.mean()
print(f"bed top {top:.4g} m, core {low} .. {high}, {near.sum()} spheres "
      f"near it; packing fraction {measured:.4f}")
drops = np.diff(dissipated)
run_checks([
    ("final / largest kinetic energy", ke[-1] / ke.max(), 0, 1e-3),
    ("largest fall of the dissipated energy / its final value",
     max(0.0, -drops.min()) / dissipated[-1], 0, 1e-6),
    ("core packing fraction", measured, phi, tolerance),
])
