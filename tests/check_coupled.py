#!/usr/bin/python3
"""check_coupled.py OUT MODE [ARGS]

Checks of a coupled particle-gas study (issue 15) from its summary.json and
timeseries.csv in OUT. A missing key or column, a NaN or a failed run fails.

  lame DIM P R E NU [one-way] [hole-refinement=K]
      An elastic disk (DIM = 2, plane strain) or sphere (DIM = 3, or
      DIM = axisymmetric: the sphere's meridian half disk in the
      axisymmetric gas, extents x and y of the whole sphere) of radius
      R in gas at rest at pressure P, its breathing damped out: its extent
      along every axis changes by 2 u_r, the Lame solution u_r = -P R (1 +
      nu)(1 - 2 nu)/E (2D) or -P R (1 - 2 nu)/E (3D), within 1 %; the gas's
      net force on it (a uniform pressure on a closed surface) is zero to
      round-off (1e-12 of P times its projected area A; axisymmetric: the
      axial force, the radial parts of the rings cancel) over the first
      quarter of the run and within 1e-10 after it (the waves the breathing
      sends out come back from the box, symmetric only to the gas mesh's
      symmetry), and its final speed is below 1e-12 P A t / m (what 1e-12
      of the force would give it over the run t); the gas keeps its mass to
      1e-12. The gas's work on its boundary is P dV, dV the volume the
      particle gives up, within 2 % (2D) or 10 % (3D: the gas's faceted
      hole has less area than the sphere; axisymmetric 2 %: the rings of
      the meridian polygon are nearly the sphere); with hole-refinement=K
      (3D) dV is the change of the faceted hole's own volume (the cube
      sphere refined K times, its vertices moved by u_r), within 2 %;
      with one-way (Coupling/Mode: the gas
      does not see the deformation) it and the gas energy change are zero
      to 1e-12 of P dV.
  conservation TOL [RHO P]
      A particle moving through gas in a closed box before any wave reaches
      the walls: the total momentum (particles + gas) stays within TOL of
      its start relative to the particles' initial momentum, the transfer
      creates no energy (|work the solid received - work the gas gave| <=
      1e-6 of the particles' initial kinetic energy), the gas keeps its mass
      to 1e-12. With the gas's initial density RHO and pressure P (at
      rest, gamma 1.4): the particle started impulsively at U along x, its
      largest drag (in the first gas steps) is linear acoustics' t -> 0
      value F0 = pi rho c U R (disk) or 4/3 pi R^2 rho c U (sphere) within
      10 %; the disk's drag follows the linear-acoustic transient
      (early_drag) within 0.1 F0 over c t / R in [0.25, 2]; and the speed
      it loses is its own drag's impulse over its mass within 1 % (the
      solid receives the gas's force). Without RHO P: the gas slows the
      particle (speed loss above 1e-6 of the initial speed).
  transfer R
      Load held over each gas step: per particle, the force applied to the
      solid's nodes equals the gas's hole force to 1e-12 of its largest
      value at every row, and the moments (about the centroid) agree to
      1e-6 of max |F| R (the nodes are where the solid is, the gas faces
      where the gas put them: apart by the surface prediction's error).
  added-mass LIMIT
      A particle as light as the gas: the coupling's gas-step limit keeps
      the added-mass ratio within 1.1 LIMIT (max_added_mass_ratio), some
      gas steps were shortened, and the run is stable: solid energy balance
      and energy created by the scheme both within 1e-2 of the initial
      energy."""
import json
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from check_tools import (cube_sphere_volume, read_numbers,  # noqa: E402
                         run_checks, summary_value)

out, mode = sys.argv[1], sys.argv[2]
summary = json.load(open(os.path.join(out, "summary.json")))
# Every value a finite number (read_numbers fails otherwise).
rows = read_numbers(os.path.join(out, "timeseries.csv"))
if len(rows) < 3:
    sys.exit(f"FAIL: {out}/timeseries.csv has {len(rows)} rows")


def col(row, name):
    if name not in row:
        sys.exit(f"FAIL: timeseries.csv has no column '{name}'")
    return row[name]


def key(name):
    return summary_value(summary, name)


def early_drag(tau):
    """The drag of a disk started impulsively at speed U in gas at rest, in
    linear acoustics, over pi rho c U R, at tau = c t / R: the inverse
    Laplace transform of -K1(z) / (z K1'(z)) (the 2D dipole's surface
    pressure p = -rho c U cos(theta) K1(z) / K1'(z), z = s R / c; for small
    tau 1 - tau/2 - tau^2/16). The sphere's is exp(-tau) cos(tau) over
    4/3 pi R^2 rho c U."""
    import mpmath
    mpmath.mp.dps = 8  # 1e-9 here; 4x faster than the default 15 digits
    return float(mpmath.invertlaplace(
        lambda z: mpmath.besselk(1, z) /
        (z * (mpmath.besselk(0, z) + mpmath.besselk(1, z) / z)),
        tau, method="talbot"))


axes = "xyz"
checks = []
if mode == "lame":
    axisymmetric = sys.argv[3] == "axisymmetric"
    dim, P, R, E, nu = (2 if axisymmetric else int(sys.argv[3]),
                        *map(float, sys.argv[4:8]))
    # The sphere's solution for DIM 3 and for its meridian half disk.
    sphere = dim == 3 or axisymmetric
    u_r = -P * R * ((1 - 2 * nu) if sphere else (1 + nu) * (1 - 2 * nu)) / E
    for d in range(dim):
        change = key(f"p0_final_extent_{axes[d]}") - 2 * R
        checks.append((f"extent change along {axes[d]} / 2 u_r (Lame)",
                       change / (2 * u_r), 1.0, 0.01))
    area = math.pi * R * R if sphere else 2 * R
    t = key("end_time")

    def net(r):
        return math.sqrt(sum(col(r, f"p0_gas_force_{axes[d]}") ** 2
                             for d in range(dim)))
    early = max(net(r) for r in rows if col(r, "time") <= 0.25 * t)
    checks.append(("largest net gas force, first quarter / (P x area)",
                   early / (P * area), 0.0, 1e-12))
    checks.append(("largest net gas force / (P x area)",
                   max(net(r) for r in rows) / (P * area), 0.0, 1e-10))
    mass = key("p0_mass")
    checks.append(("final speed / (1e-12 P A t / m)",
                   key("p0_final_speed") / (1e-12 * P * area * t / mass),
                   0.0, 1.0))
    checks.append(("gas mass change", key("gas_max_relative_mass_change"),
                   0.0, 1e-12))
    # The work the gas does on its boundary: P dV with dV the volume the
    # particle gives up (two-way), or none when the gas does not see the
    # particle deform (one-way); the particle is loaded either way.
    options = sys.argv[8:]
    hole = [o for o in options if o.startswith("hole-refinement=")]
    if any(o != "one-way" and not o.startswith("hole-refinement=")
           for o in options):
        sys.exit(f"FAIL: unknown lame options {options}")
    dV = -u_r * (4 * math.pi * R * R if sphere else 2 * math.pi * R)
    if hole and dim == 3:
        # The gas hole's own volume change: its vertices move radially by
        # u_r, so the faceted volume V_h R^3 changes by 3 V_h R^2 u_r.
        dV = -u_r * 3 * cube_sphere_volume(int(hole[0].split("=")[1])) * R * R
    work = col(rows[-1], "gas_boundary_work")
    if "one-way" in options:
        checks.append(("gas boundary work / (P dV), one-way", work / (P * dV),
                       0.0, 1e-12))
        checks.append(("gas energy change / (P dV), one-way",
                       (col(rows[-1], "gas_energy") - col(rows[0], "gas_energy")) /
                       (P * dV), 0.0, 1e-12))
    else:
        # The gas's hole is faceted: its volume change is less than the
        # sphere's by the facets' area deficit (coarse in 3D).
        checks.append(("gas boundary work / (P dV)", work / (P * dV), 1.0,
                       0.02 if dim == 2 or hole else 0.1))
    if axisymmetric:
        checks.append(("axisymmetric run (summary axisymmetric = 1)",
                       key("axisymmetric"), 1.0, 0.0))
elif mode == "conservation":
    tol = float(sys.argv[3])
    dim = int(key("dimension"))
    p0 = [col(rows[0], f"momentum_{axes[d]}") for d in range(dim)]
    scale = math.sqrt(sum(p * p for p in p0))
    for d in range(dim):
        start = col(rows[0], f"momentum_{axes[d]}") + \
            col(rows[0], f"gas_momentum_{axes[d]}")
        drift = max(abs(col(r, f"momentum_{axes[d]}") +
                        col(r, f"gas_momentum_{axes[d]}") - start)
                    for r in rows)
        checks.append((f"total momentum {axes[d]} drift / initial |P|",
                       drift / scale, 0.0, tol))
    ke0 = col(rows[0], "total_kinetic_energy")
    total0 = col(rows[0], "total_energy") + col(rows[0], "gas_energy")
    transfer = max(abs(col(r, "transfer_energy_error")) for r in rows)
    checks.append(("transfer energy error / initial kinetic energy",
                   transfer * total0 / ke0, 0.0, 1e-6))
    checks.append(("gas mass change", key("gas_max_relative_mass_change"),
                   0.0, 1e-12))
    v0 = math.sqrt(sum(key(f"p0_initial_v{axes[d]}") ** 2
                       for d in range(dim)))
    slowed = (v0 - key("p0_final_speed")) / v0
    print(f"relative speed loss (drag) {slowed:.6g}")
    if len(sys.argv) == 6:
        rho, P = float(sys.argv[4]), float(sys.argv[5])
        c = math.sqrt(1.4 * P / rho)
        U = key("p0_initial_vx")
        R = 0.5 * key("p0_final_extent_y")
        F0 = (math.pi * R * rho * c * U if dim == 2
              else 4 / 3 * math.pi * R * R * rho * c * U)
        drag = [-col(r, "p0_gas_force_x") for r in rows]
        checks.append(("largest drag / linear acoustics' F0 (t -> 0)",
                       max(drag) / F0, 1.0, 0.1))
        if dim == 2:
            window = [(c * col(r, "time") / R, f) for r, f in zip(rows, drag)
                      if 0.25 <= c * col(r, "time") / R <= 2]
            if len(window) < 5:
                sys.exit(f"FAIL: {len(window)} rows in c t / R in [0.25, 2]"
                         " (set Time series interval = 1)")
            # At most 16 rows of the window (each exact value is a
            # numerical inverse Laplace transform, about 0.2 s).
            window = window[::max(1, len(window) // 16)]
            worst = max(abs(f / F0 - early_drag(tau)) for tau, f in window)
            checks.append(("drag - linear-acoustic transient, c t / R in "
                           "[0.25, 2], / F0", worst, 0.0, 0.1))
        # The impulse of the drag the rows saw (trapezoids) over the mass.
        impulse = sum(0.5 * (a + b) * (col(r1, "time") - col(r0, "time"))
                      for r0, r1, a, b in zip(rows, rows[1:], drag, drag[1:]))
        m = key("p0_mass")
        checks.append(("speed loss / (drag impulse / m U)",
                       slowed / (impulse / (m * U)), 1.0, 0.01))
    else:
        checks.append(("the gas slows the particle (1: speed loss > 1e-6)",
                       1.0 if slowed > 1e-6 else 0.0, 1.0, 0.0))
elif mode == "transfer":
    # Held load (every gas step): the force the solid's nodes get equals
    # the gas's step-averaged hole force to round-off; the moment (nodes
    # where the solid is, gas faces where the gas ended the step: they
    # differ by the surface prediction's error) to 1e-6 of |F| R.
    R = float(sys.argv[3])
    dim = int(key("dimension"))
    n = int(key("n_particles"))
    nm = 1 if dim == 2 else 3
    for p in range(n):
        names = [f"force_{axes[d]}" for d in range(dim)] + \
            (["moment"] if dim == 2 else [f"moment_{a}" for a in axes])
        scale = max(math.sqrt(sum(col(r, f"p{p}_gas_side_force_{axes[d]}")
                                  ** 2 for d in range(dim))) for r in rows)
        if not scale > 0:
            sys.exit(f"FAIL: particle {p} felt no gas force")
        df = max(abs(col(r, f"p{p}_gas_{c}") - col(r, f"p{p}_gas_side_{c}"))
                 for r in rows[1:] for c in names[:dim])
        dm = max(abs(col(r, f"p{p}_gas_{c}") - col(r, f"p{p}_gas_side_{c}"))
                 for r in rows[1:] for c in names[dim:])
        checks.append((f"particle {p}: applied - gas force / max |F|",
                       df / scale, 0.0, 1e-12))
        checks.append((f"particle {p}: applied - gas moment / (max |F| R)",
                       dm / (scale * R), 0.0, 1e-6))
        mmax = max(abs(col(r, f"p{p}_gas_side_{c}")) for r in rows
                   for c in names[dim:])
        print(f"particle {p}: largest gas moment / (max |F| R) "
              f"{mmax / (scale * R):.3g}")
elif mode == "added-mass":
    limit = float(sys.argv[3])
        # In [0, 1.1]: the limit uses the impedance before the step.
    checks.append(("largest added-mass ratio / limit, within [0, 1.1]",
                   key("max_added_mass_ratio") / limit, 0.55, 0.55))
    checks.append(("gas steps shortened by the limit (1: some)",
                   1.0 if key("gas_steps_limited_by_added_mass") > 0 else 0.0,
                   1.0, 0.0))
    checks.append(("solid energy balance error", key("energy_balance_error_max"),
                   0.0, 1e-2))
    checks.append(("energy created (instability detector)",
                   key("max_energy_created"), 0.0, 1e-2))
else:
    sys.exit(f"FAIL: unknown mode {mode}")
run_checks(checks)
