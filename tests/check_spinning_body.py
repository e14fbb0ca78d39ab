#!/usr/bin/python3
"""check_spinning_body.py RICOCHET PRM RANKS RHO_GAS P_GAS REFINEMENT
                          GAS_STEP_RATIO

A body spinning in inviscid gas at rest (PRM: one elastic disk or sphere,
Angular velocity about z, slip walls; tests/inputs/coupled_spin_*d.prm)
keeps its angular momentum to what the faceting of its surface explains,
with either load exchange, and the load exchange every subcycle is closer
to the converged answer than the load held over each gas step.

PRM runs three times on RANKS ranks: Coupling/Load exchange = every
subcycle and every gas step at Gas/CFL number = 0.5, and every subcycle at
CFL 0.125 (the reference: converged in the gas step, see below). Checks:

  1. No run gains angular momentum: an inviscid gas exerts only normal
     stresses, so it can take angular momentum from a turning faceted
     body (its faces push the gas aside), never give it. Every row's
     (L_z - L_z0) / L_z0 <= 1e-12; the components across the spin axis
     (3D) stay within 1e-9 of L_z0.
  2. The loss is at most what the faceting can radiate. A face moving
     with normal speed v_n meets a gas pressure rise of at most rho c v_n
     (the plane-wave impedance bounds every radiating surface's), so the
     torque is at most rho c omega int (x x n)_z^2 da. 2D (the hole's
     N = 4 2^REFINEMENT faces are chords of length L): N rho c omega
     L^3 / 12. 3D: the integral over the bilinear faces of the hole's
     cube sphere at REFINEMENT (edge midpoints and face centres on the
     sphere, 4 x 4 Gauss points a face). Loss / L_z0 <= that torque times
     the run time / L_z0, with I = L_z0 / omega_0 from the run itself.
  3. The reference is converged in the gas step: every subcycle at CFL
     0.5 loses within 10 % of it.
  4. Every subcycle is closer to it: its error at CFL 0.5 is at most
     GAS_STEP_RATIO times the error of every gas step at CFL 0.5 (the
     held force keeps its direction while the face turns within the
     step).

A failed run, a missing key or column or a NaN fails."""
import itertools
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from check_tools import (cube_sphere_faces, run_checks, run_study,  # noqa: E402
                         summary_value)

if len(sys.argv) != 8:
    sys.exit("FAIL: usage: check_spinning_body.py RICOCHET PRM RANKS RHO_GAS "
             "P_GAS REFINEMENT GAS_STEP_RATIO")
exe, prm, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
rho, p, refinement, ratio = (float(sys.argv[4]), float(sys.argv[5]),
                             int(sys.argv[6]), float(sys.argv[7]))
gamma = 1.4
c = math.sqrt(gamma * p / rho)
def run(exchange, cfl):
    return run_study(exe, prm, ranks, {"Load exchange": exchange,
                                       "Gas/CFL number": cfl},
                     f"{exchange}, CFL {cfl}")


key = summary_value


def col(r, name):
    if name not in r:
        sys.exit(f"FAIL: timeseries.csv has no column '{name}'")
    return r[name]


def faceting_integral_3d(levels):
    """int (x x n)_z^2 da over the bilinear faces of the unit cube sphere
    (4 x 4 Gauss points a face): the torque bound's geometry, R^4."""
    g = [(0.5 - 0.5 * math.sqrt(3 / 7 + 2 / 7 * math.sqrt(6 / 5)),
          (18 - math.sqrt(30)) / 72),
         (0.5 - 0.5 * math.sqrt(3 / 7 - 2 / 7 * math.sqrt(6 / 5)),
          (18 + math.sqrt(30)) / 72)]
    g += [(1 - x, w) for x, w in g]

    def cross(u, v):
        return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0])
    total = 0.0
    for a, b, cc, d in cube_sphere_faces(levels):
        for (s, ws), (t, wt) in itertools.product(g, g):
            x = [(1 - s) * (1 - t) * a[k] + s * (1 - t) * b[k] +
                 (1 - s) * t * cc[k] + s * t * d[k] for k in range(3)]
            xs = [(1 - t) * (b[k] - a[k]) + t * (d[k] - cc[k])
                  for k in range(3)]
            xt = [(1 - s) * (cc[k] - a[k]) + s * (d[k] - b[k])
                  for k in range(3)]
            nda = cross(xs, xt)
            area = math.sqrt(sum(v * v for v in nda))
            total += ws * wt * cross(x, nda)[2] ** 2 / area
    return total


subcycle, subcycle_rows = run("every subcycle", 0.5)
gas_step, gas_step_rows = run("every gas step", 0.5)
reference, reference_rows = run("every subcycle", 0.125)
dim = int(key(subcycle, "dimension"))
R = 0.5 * key(subcycle, "p0_final_extent_x")
checks = []
losses = {}
for name, s, rows in (("every subcycle, CFL 0.5", subcycle, subcycle_rows),
                      ("every gas step, CFL 0.5", gas_step, gas_step_rows),
                      ("every subcycle, CFL 0.125", reference, reference_rows)):
    L0 = col(rows[0], "angular_momentum_z")
    w0 = col(rows[0], "p0_wz")
    if not (L0 > 0 and w0 > 0):
        sys.exit(f"FAIL: {name}: the body does not spin about +z "
                 f"(L_z {L0}, omega_z {w0})")
    inertia = L0 / w0
    t = key(s, "end_time")
    if dim == 2:
        n = 4 * 2 ** refinement
        chord = 2 * R * math.sin(math.pi / n)
        torque = n * rho * c * w0 * chord ** 3 / 12
    else:
        torque = rho * c * w0 * R ** 4 * faceting_integral_3d(refinement)
    bound = torque * t / L0
    change = [(col(r, "angular_momentum_z") - L0) / L0 for r in rows]
    loss = -change[-1]
    losses[name] = loss
    print(f"{name}: angular momentum lost {loss:.4g} of L_z0 in {t:.3g} s "
          f"(faceting bound {bound:.3g}); the largest gain {max(change):.3g}")
    checks.append((f"{name}: largest gain of L_z / L_z0", max(change),
                   0.0, 1e-12))
    checks.append((f"{name}: loss / faceting bound, in [0, 1]",
                   loss / bound, 0.5, 0.5))
    if dim == 3:
        across = max(abs(col(r, f"angular_momentum_{a}"))
                     for r in rows for a in "xy")
        checks.append((f"{name}: largest |L_x|, |L_y| / L_z0",
                       across / L0, 0.0, 1e-9))
ref = losses["every subcycle, CFL 0.125"]
error_subcycle = abs(losses["every subcycle, CFL 0.5"] - ref)
error_gas_step = abs(losses["every gas step, CFL 0.5"] - ref)
print(f"error against the reference: every subcycle {error_subcycle:.3g}, "
      f"every gas step {error_gas_step:.3g} of L_z0")
checks.append(("every subcycle at CFL 0.5: loss / reference loss",
               losses["every subcycle, CFL 0.5"] / ref, 1.0, 0.1))
checks.append(("error every subcycle / error every gas step, in [0, "
               f"{ratio}]", error_subcycle / error_gas_step, 0.5 * ratio,
               0.5 * ratio))
run_checks(checks)
