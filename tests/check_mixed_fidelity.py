#!/usr/bin/python3
"""check_mixed_fidelity.py RICOCHET PRM RANKS SHARE

Mixed fidelity (issue 33 item 4) against the same scene all-FE. PRM is a
many-particle scene with Mixed fidelity/Enabled = true
(parameter_files/mixed-fidelity-cascade.prm); it runs as given and with
Enabled = false, on RANKS ranks. Asserted:

  1. Collisions between bodies that arrive quiet (the first contact of
     both particles, or of a particle with a wall, from the all-FE run's
     contact start times): peak
     filtered normal force and contact duration agree with all-FE within
     1e-6 (the switch to an FE body is exact; what differs is round-off
     in the order of the cells). At least one such pair and one later
     pair must be in the scene.
  2. The later collisions (a body that vibrated after an earlier one
     arrives without its vibration): peak force and duration within 5 %,
     and every particle's final velocity within 1.5 % of the impact speed
     U (the largest initial speed) of all-FE's.
  3. Momentum is kept to round-off over the whole run (1e-12 of sum m|v0|;
     scenes without walls) and, at every row pair across which a particle
     switched and nothing touched, the momentum (the same bound), the
     angular momentum about the origin (1e-12 of sum m |v0| |x|max)
     and the energy balance, which books the discarded kinetic energy:
     it moves by less than 1e-5 across a switch (the balance of vibrating
     FE bodies moves by about 1e-6 between rows by itself; an unbooked
     switch would move it by the 1e-3 of the energy it discards, printed).
     At least 2 such switches must be seen.
  4. The energy balance of the mixed run is no worse than all-FE's plus
     1e-6, and the energy discarded is below 8 % of the initial energy.
  5. Cost: at most SHARE of the particle-steps are finite-element ones
     (the kernel's share of the work; the share measured for each scene
     plus a margin); the kernel and wall times are printed (measured
     only).
A failed run, a missing key or column or a NaN fails."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks, run_study, summary_value  # noqa: E402

if len(sys.argv) != 5:
    sys.exit(__doc__)
exe, prm, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
share = float(sys.argv[4])

mixed, mixed_rows = run_study(exe, prm, ranks, {}, "mixed-fidelity")
fe, fe_rows = run_study(exe, prm, ranks, {"Mixed fidelity/Enabled": "false"},
                        "all-FE")
n = int(summary_value(mixed, "n_particles"))
dim = int(summary_value(mixed, "dimension"))
axes = "xyz"[:dim]

# The contacts that happened (all-FE), particle pairs and particle-wall
# pairs, and which of them were the first contact of their particles.
n_walls = sum(1 for k in fe if k.startswith("wall") and
              k.endswith("_p0_contact_start"))
start = {}
for p in range(n):
    for q in range(p + 1, n):
        if summary_value(fe, f"pair{p}_{q}_contact_duration") > 0:
            start[(f"pair{p}_{q}", (p, q))] = summary_value(
                fe, f"pair{p}_{q}_contact_start")
    for w in range(n_walls):
        if summary_value(fe, f"wall{w}_p{p}_contact_duration") > 0:
            start[(f"wall{w}_p{p}", (p,))] = summary_value(
                fe, f"wall{w}_p{p}_contact_start")
FIRST_PAIRS, LATER_PAIRS = [], []
for (name, members), t in sorted(start.items(), key=lambda i: i[1]):
    earlier = any(t2 < t and set(members) & set(m2)
                  for (n2, m2), t2 in start.items() if n2 != name)
    (LATER_PAIRS if earlier else FIRST_PAIRS).append(name)
if not FIRST_PAIRS or not LATER_PAIRS:
    sys.exit(f"FAIL: the scene needs first and later collisions; first "
             f"{FIRST_PAIRS}, later {LATER_PAIRS}")
print(f"collisions of quiet bodies {FIRST_PAIRS}, later ones {LATER_PAIRS}")


def velocity(s, p, when):
    return [summary_value(s, f"p{p}_{when}_v{a}") for a in axes]


U = max(math.hypot(*velocity(fe, p, "initial")) for p in range(n))
checks = []
for pair in FIRST_PAIRS + LATER_PAIRS:
    tol = 1e-6 if pair in FIRST_PAIRS else 0.05
    for key in ("peak_normal_force_filtered", "contact_duration"):
        ref = summary_value(fe, f"{pair}_{key}")
        checks.append((f"{pair} {key}, mixed / all-FE",
                       summary_value(mixed, f"{pair}_{key}") / ref, 1.0,
                       tol))
for p in range(n):
    dv = [a - b for a, b in zip(velocity(mixed, p, "final"),
                                velocity(fe, p, "final"))]
    checks.append((f"particle {p} final velocity, |mixed - all-FE| / U",
                   math.hypot(*dv) / U, 0.0, 0.015))

# 3. Momentum over the run; angular momentum and energy across switches.
masses = [summary_value(mixed, f"p{p}_mass") for p in range(n)]
scale = sum(m * math.hypot(*velocity(mixed, p, "initial"))
            for p, m in enumerate(masses))
row0 = mixed_rows[0]
if n_walls == 0:  # walls push: then only across switches (below)
    drift = max(math.hypot(*[r[f"momentum_{a}"] - row0[f"momentum_{a}"]
                             for a in axes]) for r in mixed_rows)
    checks.append(("momentum drift / sum m|v0|", drift / scale, 0.0, 1e-12))
reach = max(abs(r[f"p{p}_{a}"]) for r in mixed_rows for p in range(n)
            for a in axes)
spin_axes = "z" if dim == 2 else "xyz"
pair_forces = [k for k in row0 if (k.startswith("pair") and
                                  k.endswith("_force")) or
               (k.startswith("wall") and k.endswith("_normal_force"))]
if not pair_forces:
    sys.exit("FAIL: timeseries.csv has no pair force columns")
jump_p = jump_L = jump_E = jump_discarded = 0.0
switches = 0
for a, b in zip(mixed_rows, mixed_rows[1:]):
    if a["n_deformable"] == b["n_deformable"]:
        continue
    if any(a[k] != 0 or b[k] != 0 for k in pair_forces):
        continue
    switches += 1
    jump_p = max(jump_p, math.hypot(*[b[f"momentum_{c}"] -
                                      a[f"momentum_{c}"] for c in axes]))
    jump_L = max(jump_L, math.sqrt(sum(
        (b[f"angular_momentum_{c}"] - a[f"angular_momentum_{c}"]) ** 2
        for c in spin_axes)))
    jump_E = max(jump_E, abs(b["energy_balance_error"] -
                             a["energy_balance_error"]))
    jump_discarded = max(jump_discarded,
                         b["discarded_energy"] - a["discarded_energy"])
checks.append(("switches seen with no contact (at least 2)",
               min(switches, 2), 2, 0))
checks.append(("momentum change across a switch / sum m|v0|",
               jump_p / scale, 0.0, 1e-12))
checks.append(("angular momentum change across a switch / "
               "(sum m|v0| |x|max)", jump_L / (scale * reach), 0.0, 1e-12))
print(f"largest energy discarded at one such switch: "
      f"{jump_discarded / summary_value(mixed, 'initial_energy'):.3g} of the "
      "initial energy")
checks.append(("energy balance change across a switch", jump_E, 0.0, 1e-5))

# 4. Energy.
e_mixed = summary_value(mixed, "energy_balance_error_max")
e_fe = summary_value(fe, "energy_balance_error_max")
checks.append(("energy balance error, mixed - all-FE (<= 1e-6)",
               max(e_mixed - e_fe, 0.0), 0.0, 1e-6))
checks.append(("discarded energy / initial energy (< 8 %)",
               summary_value(mixed, "mixed_fidelity_discarded_energy") /
               summary_value(mixed, "initial_energy"), 0.04, 0.04))

# 5. Cost.
fraction = summary_value(mixed, "mixed_fidelity_deformable_fraction")
checks.append((f"finite-element share of the particle-steps (<= {share})",
               fraction, share / 2, share / 2))
print(f"measured only: solid kernel {summary_value(mixed, 'solid_kernel_time'):.3g} s "
      f"mixed against {summary_value(fe, 'solid_kernel_time'):.3g} s all-FE; "
      f"wall time {summary_value(mixed, 'wall_time'):.3g} s against "
      f"{summary_value(fe, 'wall_time'):.3g} s")
run_checks(checks)
