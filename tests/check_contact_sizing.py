#!/usr/bin/python3
"""check_contact_sizing.py RICOCHET   (issue 33 item 6)

Meshes sized by the physics: 'Local refinement levels / direction / radius
= auto' (doc/contact-sizing.md). Asserted:

  1. Axisymmetric steel sphere onto a rigid wall
     (parameter_files/axisymmetric-hertz-wall.prm, every entry auto) at
     0.1, 1 and 10 m/s (Hertz contact radii a/R = 0.017, 0.043, 0.107):
     - the sizing rule, from Hertz's a computed here: the surface element
       at the contact point lies in [a/24, a/6] (every cell of the zone is
       at most a/6 long, surface elements by their faces, interior cells
       by diameter / sqrt(2), which may ask for one level more than the
       surface alone);
     - the filtered peak force and the contact time within 1 % of the
       converged mesh (Q2, 6 levels over 0.25 R, 6,670 cells; stored
       below, with the same force filter time 1e-8 s; measured by the
       command in doc/contact-sizing.md), although the auto mesh has 3 to
       1 levels as the speed grows.
     With the file's own mesh (numbers) at 0.1 m/s: the reported
     predicted contact radius is Hertz's (1e-9) and the surface elements it
     spans, p0_contact_elements_per_radius, are a / p0_contact_element
     (1e-9).
  2. Plane strain, the same disk onto the wall at 1 m/s: the largest
     contact half-width (contact area / 2) within 5 % of the Hertz line
     contact predicted here (Johnson 1985, eq. 5.36, with scipy) and the
     surface element in [b/24, b/6].
  3. The J2 pair of tests/inputs/contact_sizing_j2_pair.prm (100 m/s
     each): the largest contact radius sqrt(area / pi) within 3 % of
     Thornton's (1997) elastic-perfectly plastic a = sqrt(R* delta_max),
     p_y = 1.6 sigma_y, computed here; the surface element in [a/24, a/6].
A failed run, a missing key or a NaN fails."""
import math
import os
import sys

from scipy.optimize import brentq

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks, run_study, summary_value  # noqa: E402

if len(sys.argv) != 2:
    sys.exit(__doc__)
exe = sys.argv[1]
top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
wall_file = os.path.join(top, "parameter_files", "axisymmetric-hertz-wall.prm")
pair_file = os.path.join(top, "tests", "inputs", "contact_sizing_j2_pair.prm")
E, nu, rho, R = 200e9, 0.3, 7850.0, 1e-3
E_prime = E / (1 - nu * nu)
N = 6  # Elements per contact radius (the default)
auto = {"Local refinement levels": "auto",
        "Local refinement direction": "auto",
        "Local refinement radius": "auto"}
# Q2, 6 levels over 0.25 R, force filter time 1e-8 s: F / F_Hertz, t / t_Hertz.
converged = {0.1: (1.0051, 0.9973), 1.0: (1.0163, 0.9891),
             10.0: (1.0451, 0.9717)}
checks = []


def element_checks(name, summary, a):
    h = summary_value(summary, "p0_contact_element")
    checks.append((f"{name}: surface element at the contact over a/{N} "
                   "(in [0.25, 1])", h / (a / N), 0.625, 0.375))


mass = rho * 4 / 3 * math.pi * R ** 3
for v, (force_ref, time_ref) in converged.items():
    delta = (15 * mass * v * v / (16 * E_prime * math.sqrt(R))) ** 0.4
    a = math.sqrt(R * delta)
    force = 4 / 3 * E_prime * math.sqrt(R) * delta ** 1.5
    duration = 2.9432 * delta / v
    s, _ = run_study(exe, wall_file, 1,
                     dict(auto, **{"Velocity": f"{-v}, 0",
                                   "End time": f"{8e-6 * v ** -0.2:.3g}",
                                   "Contact/Force filter time": "1e-8"}),
                     f"{v} m/s")
    name = f"sphere on wall at {v} m/s (a/R {a / R:.3f})"
    element_checks(name, s, a)
    ratio = summary_value(s, "wall0_p0_peak_normal_force_filtered") / force
    checks.append((f"{name}: filtered peak force / Hertz's against the "
                   "converged mesh's (relative)", ratio / force_ref - 1, 0,
                   0.01))
    ratio = summary_value(s, "wall0_p0_contact_duration") / duration
    checks.append((f"{name}: contact time / Hertz's against the converged "
                   "mesh's (relative)", ratio / time_ref - 1, 0, 0.01))
    print(f"{name}: {summary_value(s, 'p0_local_levels'):.0f} local levels, "
          f"{summary_value(s, 'n_cells'):.0f} cells", flush=True)

# 1b. The study's own mesh (numbers, not auto) at 0.1 m/s: the run reports
# the predicted (Hertz) contact radius and how many surface elements it
# spans at the predicted contact point (3.1 here: no warning below 3).
v = 0.1
delta = (15 * mass * v * v / (16 * E_prime * math.sqrt(R))) ** 0.4
a = math.sqrt(R * delta)
s, _ = run_study(exe, wall_file, 1, {"Velocity": f"{-v}, 0", "End time": "2e-7"},
                 "study's mesh")
name = "study's mesh at 0.1 m/s"
checks.append((f"{name}: p0_predicted_contact_radius over Hertz's a "
               "(relative)",
               summary_value(s, "p0_predicted_contact_radius") / a - 1, 0, 1e-9))
checks.append((f"{name}: p0_contact_elements_per_radius against "
               "a / p0_contact_element (relative)",
               summary_value(s, "p0_contact_elements_per_radius")
               / (a / summary_value(s, "p0_contact_element")) - 1, 0, 1e-9))

# 2. Plane strain: the line contact of a disk on a rigid wall at 1 m/s.
v, m = 1.0, rho * math.pi * R * R


def half_width(P):
    return math.sqrt(4 * P * R / (math.pi * E_prime))


def work(P):
    approach = P / (math.pi * E_prime) * (2 * math.log(4 * R / half_width(P)) - 1)
    return 0.5 * P * approach - P * P / (4 * math.pi * E_prime)


b = half_width(brentq(lambda P: work(P) - 0.5 * m * v * v, 1.0, 1e6))
s, _ = run_study(exe, wall_file, 1,
                 dict(auto, **{"Two-dimensional model": "plane strain",
                               "Velocity": f"{-v}, 0", "End time": "4e-6"}),
                 "plane strain")
name = "plane-strain disk on wall at 1 m/s"
element_checks(name, s, b)
checks.append((f"{name}: largest half-width over the predicted b = "
               f"{b:.4g} m (relative)",
               summary_value(s, "wall0_p0_max_contact_area") / 2 / b - 1, 0,
               0.05))

# 3. The J2 pair: Thornton's contact radius.
v, m_star, R_star, E_star = 200.0, mass / 2, R / 2, E_prime / 2
p_y = 1.6 * 1.2e9
delta_y = R_star * (math.pi * p_y / (2 * E_star)) ** 2
F_y = 4 / 3 * E_star * math.sqrt(R_star) * delta_y ** 1.5
rest = 0.5 * m_star * v * v - 8 / 15 * E_star * math.sqrt(R_star) * delta_y ** 2.5
k = math.pi * p_y * R_star
delta = delta_y + (-F_y + math.sqrt(F_y ** 2 + 2 * k * rest)) / k
a = math.sqrt(R_star * delta)
s, _ = run_study(exe, pair_file, 1, {}, "J2 pair")
name = "J2 pair at 100 m/s each"
element_checks(name, s, a)
checks.append((f"{name}: largest contact radius over Thornton's a = "
               f"{a / R:.4f} R (relative)",
               math.sqrt(summary_value(s, "pair0_1_max_contact_area") / math.pi)
               / a - 1, 0, 0.03))
run_checks(checks)
