#!/usr/bin/python3
"""check_decomposition.py RICOCHET

Rigid particles on 1 rank and on 3 ranks with Decomposition =
spatial (slabs, ghosts, particles moving between ranks with their contact
histories), on three scenes poured from tests/dem/settled_bed.prm:
 - 300 spheres with friction 0.5, rolling friction 0.02 and Mindlin-
   Deresiewicz's springs (8 per contact): 1 rank replicated, 3 spatial;
 - 300 ellipsoids (semi-axes 1.5, 1.2, 0.9 mm) with Table 1's friction
   0.5: 1 rank replicated, 3 spatial;
 - 24 spheres falling apart before they land (free flight: rows without
   a contact), friction 0.5: 1 and 3 ranks, both spatial (the spatial
   free-flight step bound is not the replicated one, doc/dem.md).
Each owned particle's forces are summed in the order of the 1-rank run (the
local indices follow the global ones) and every copy of a contact is
resolved from the same inputs, so the particles' final states (every
number of the last particles-*.csv, written with 17 digits) must agree bit
for bit; the sums over particles in the time series (kinetic energy, ...)
are summed over ranks in another order and must agree to 1e-12 relative.
The multi-rank runs must have moved particles between ranks and held
ghosts, and shared the particles within 2 % of n/N per rank (the dense
scenes) or within one particle (24 on 4 ranks)."""
import csv
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                ".."))
from check_tools import run_checks, run_study  # noqa: E402

EXE = sys.argv[1]
BASE = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                    "settled_bed.prm")
COMMON = {"End time": 0.03, "Time series interval": 200,
          "Particles/Bed/Count": 300,
          "Contact/Static friction": 0.5, "Contact/Dynamic friction": 0.5}
DENSE = ((1, "replicated"), (3, "automatic"))
SCENES = {
    "spheres": ({"Rolling friction": 0.02,
                 "Rigid particles/Tangential law": "mindlin deresiewicz",
                 "Rigid particles/Tangential springs": 8}, DENSE),
    "ellipsoids": ({"Particles/Bed/Shape": "ellipsoid",
                    "Particles/Bed/Semi-axes": "1.5e-3, 1.2e-3, 0.9e-3"},
                   DENSE),
    "dilute": ({"Particles/Bed/Count": 24, "End time": 0.08,
                "Particles/Bed/Spacing margin": 1.0},
               ((1, "spatial"), (3, "spatial"))),
}


def last_fields(out):
    fields = sorted(glob.glob(os.path.join(out, "particles-*.csv")))
    if not fields:
        sys.exit(f"FAIL: no particles-*.csv in {out}")
    rows = list(csv.reader(open(fields[-1])))
    return fields[-1], np.array([[float(v) for v in r] for r in rows[1:]])


checks = []
for name, (entries, pair) in SCENES.items():
    runs = []
    for ranks, decomposition in pair:
        summary, series, out = run_study(
            EXE, BASE, ranks,
            dict(COMMON, **entries,
                 **{"Rigid particles/Decomposition": decomposition}),
            name=f"{name} on {ranks} rank(s)", keep=True)
        runs.append((summary, series, last_fields(out)))
    (s1, t1, (f1, a)), (s3, t3, (f3, b)) = runs
    N = pair[1][0]
    if a.shape != b.shape or a.shape[0] != int(s1["n_particles"]):
        sys.exit(f"FAIL: {name}: fields {a.shape} and {b.shape} for "
                 f"{int(s1['n_particles'])} particles")
    if os.path.basename(f1) != os.path.basename(f3):
        sys.exit(f"FAIL: {name}: last fields {f1} and {f3}")
    print(f"{name}: {int(s1['final_n_contacts'])} contacts at the end; "
          f"{N} ranks: {int(s3['particle_migrations'])} migrations in "
          f"{int(s3['redistributions'])} redistributions, "
          f"{int(s3['ghost_particles'])} ghosts, owned "
          f"{int(s3['rank_owned_particles_min'])}-"
          f"{int(s3['rank_owned_particles_max'])}")
    # (read_numbers fails on a missing column or a value that is no number.)
    ke1 = np.array([r["total_kinetic_energy"] for r in t1])
    ke3 = np.array([r["total_kinetic_energy"] for r in t3])
    if len(ke1) != len(ke3):
        sys.exit(f"FAIL: {name}: time series of {len(ke1)} and {len(ke3)} "
                 "rows")
    share = s3["n_particles"] / N
    # Dense: owned counts within 2 % of n/N; dilute: within one particle.
    balance = 0.02 if share > 50 else 1 / share
    touching = 50 if share > 50 else 5
    checks += [
        (f"{name}: largest difference of the final states, 1 vs {N} ranks",
         float(np.abs(a - b).max()), 0, 0),
        (f"{name}: contacts at the end, {N} ranks minus 1 rank",
         s3["final_n_contacts"] - s1["final_n_contacts"], 0, 0),
        (f"{name}: largest relative difference of the kinetic energy rows",
         float(np.max(np.abs(ke3 - ke1) / ke1.max())), 0, 1e-12),
        (f"{name}: the 1-rank run touched (contacts at the end > "
         f"{touching})",
         min(1.0, s1["final_n_contacts"] / touching), 1, 0),
        (f"{name}: particles moved between ranks (at least 1)",
         min(1.0, s3["particle_migrations"]), 1, 0),
        (f"{name}: ghosts held (at least 1)",
         min(1.0, s3["ghost_particles"]), 1, 0),
        (f"{name}: largest owned count / (n / {N})",
         s3["rank_owned_particles_max"] / share, 1, balance),
        (f"{name}: smallest owned count / (n / {N})",
         s3["rank_owned_particles_min"] / share, 1, balance),
    ]
    if name == "dilute":
        free = sum(1 for r in t1[1:] if r["n_contacts"] == 0)
        checks.append(("dilute: rows in free flight (no contact) >= 3",
                       min(1.0, free / 3), 1, 0))
run_checks(checks)
