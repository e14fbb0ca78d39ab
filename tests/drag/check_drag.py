#!/usr/bin/python3
"""check_drag.py RICOCHET CHECK

The point-particle gas coupling of issue 32 (rigid particles in the gas,
drag laws), against theory and published values. Each CHECK runs variants
of tests/drag/box.prm (three particles in a closed box) or stream.prm
(one particle at rest in a uniform stream) changed with
check_tools.write_study.

  conservation        two-way coupling in a closed box: the momentum and
                      energy of gas plus particles change only by what the
                      gas's boundaries took, to round-off (relative to what
                      the drag exchanged)
  conservation_ranks  the same on 2 ranks, and the same numbers as 1 rank,
                      in the dilute gas and with the voidage in the gas
  conservation_voidage  the same with the voidage in the gas's equations
                      (larger particles, trilinear deposition): momentum
                      to round-off, energy to the discretisation's error
  laws                the force on a particle at rest in a uniform stream
                      against each law's formula (Schiller-Naumann, Di
                      Felice, Hoelzer-Sommerfeld for a sphere, Gidaspow's
                      Wen-Yu branch) and against
                      the implementation-check values of Parmar et al. 2010
                      and Loth 2008 at Re = 1e4 (shared/references/
                      coupling.md), and against tests/drag_laws.py over
                      Re 50 - 5000, M 0.5 - 2.5; the pressure-gradient
                      force of a linear pressure field against -V grad p
  ellipsoid           Hoelzer-Sommerfeld on a prolate spheroid at 0, 30, 60
                      and 90 degrees to the flow against an independent
                      evaluation (closed-form surface, numerical averages of
                      the projected areas); the force is along the flow
  ellipsoid_lift      Lift force = cross flow: prolate and oblate spheroids
                      at 30 - 60 degrees, the force across the flow
                      against -(F_90 - F_0) sin cos of the independent
                      evaluation, its sign, the drag unchanged
  glide               a tilted prolate spheroid settling in still air with
                      the cross-flow lift glides towards its lower end at
                      the angle the force balance gives
  terminal            spheres settling in still air (one-way) reach the
                      terminal velocity of Schiller-Naumann at Re 1 - 500
                      within 1 % (the issue's bound), and of Di Felice
  shock               a sphere picked up by a Mach 1.5 shock (shock.prm)
                      against the integrated law of Parmar et al. in the
                      exact post-shock state
  voidage_rest        the voidage in the gas's equations (bed.prm, a
                      packed bed): a gas at rest stays at rest
  voidage_smoothing   one particle's voidage smoothed by the Gaussian
                      kernel (Voidage smoothing length): its solid volume
                      kept, its mean and variance those of the kernel
  packed_bed          air driven through the bed: the pressure gradient
                      in its interior against the drag law's, the mass
                      flux against the open duct's (Ergun printed beside)
  packed_bed_ergun    the same with Gidaspow's law and a velocity inflow:
                      the pressure gradient against Ergun's within 10 %
  fluidized_bed       parameter_files/fluidized-bed.prm (glass beads in a
                      water-like fluid) at three superficial velocities:
                      the mean bed height against Richardson & Zaki's
                      correlation within 10 % (long)
  low_mach_warning    bed.prm (the voidage in the gas) warns once at
                      start-up that the low-Mach correction is off, and
                      not when it is on
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                ".."))
import drag_laws  # noqa: E402
from check_tools import (command, finish, named_check,  # noqa: E402
                         read_numbers, recorder, run_study, summary_value,
                         write_study)

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = os.path.join(HERE, "box.prm")
STREAM = os.path.join(HERE, "stream.prm")
results = []
RHO_P = 1000.0
check = recorder(results)


def balances(rows):
    """Relative momentum and energy balance errors of gas + particles:
    the change less what left through the gas's boundaries, over what the
    drag exchanged."""
    first, last = rows[0], rows[-1]
    errors = []
    for d in "xyz":
        change = (last[f"mixture_momentum_{d}"] +
                  last[f"gas_boundary_impulse_{d}"] -
                  first[f"mixture_momentum_{d}"])
        errors.append(abs(change) / abs(last[f"drag_momentum_{d}"]))
    change = (last["mixture_energy"] + last["gas_boundary_work"] -
              first["mixture_energy"])
    return errors, abs(change) / abs(last["drag_work"]), last


def conservation(ranks=1):
    summary, rows = run_study(EXE, BASE, ranks, {})
    momentum, energy, last = balances(rows)
    for d, error in zip("xyz", momentum):
        # Round-off of the gas's momentum sums, 1e-12 (1 rank) to 2e-10
        # (2 ranks) of the exchange.
        check(f"{ranks} rank(s): momentum {d} balance / drag impulse",
              error, 0, 1e-8)
    # The gas holds 128 J of internal energy, the drag exchanges 3e-4 J:
    # round-off of the gas's total is 1e-14 of it, 4e-9 of the exchange.
    check(f"{ranks} rank(s): energy balance / drag work", energy, 0, 1e-7)
    check(f"{ranks} rank(s): drag work < 0 (the still gas slows them)",
          min(last["drag_work"], 0), last["drag_work"], 0)
    check(f"{ranks} rank(s): gas energy balance error (gas alone, with the "
          "received impulses)",
          summary_value(summary, "gas_max_relative_energy_balance_error"), 0,
          1e-13)
    return summary


def conservation_voidage(ranks=1):
    """box.prm's particles, larger (d = 4.8 mm in 1 cm cells), with the
    voidage in the gas's equations (deposited trilinearly): their
    volume moves through the cells at 100 m/s and each voidage change is
    a pressure pulse that pushes them back. The gas's momentum changes
    only by face fluxes (the open area's and the particles' share of each
    face) and by the reaction of the particles' drag and pressure forces,
    so gas plus particles conserve momentum to round-off, as in the
    dilute gas. Energy: the pressure's work on the particles enters the
    gas as the work -p d(eps) V of the voidage changes; the two differ by
    the discretisation of a divergence (2.4 % of the drag's work here)."""
    entries = {"Point particles/Voidage in the gas": "true",
               "Point particles/Voidage deposition": "trilinear"}
    for i in range(3):
        entries[f"Particles/Particle {i}/Radius"] = 2.4e-3
    summary, rows = run_study(EXE, BASE, ranks, entries)
    momentum, energy, last = balances(rows)
    # Over the magnitude of the exchanged impulse: the z component is a
    # fifth of the others, and the gas's pressure pulses make its momentum
    # sums' round-off on 2 ranks 2e-11 of the magnitude.
    size = math.sqrt(sum(last[f"drag_momentum_{d}"] ** 2 for d in "xyz"))
    for d, error in zip("xyz", momentum):
        check(f"voidage in the gas, {ranks} rank(s): momentum {d} balance "
              "/ |exchanged impulse|",
              error * abs(last[f"drag_momentum_{d}"]) / size, 0, 1e-8)
    check(f"voidage in the gas, {ranks} rank(s): energy balance / drag work "
          "(the discretisation's error, bound 5 %)", energy, 0, 0.05)
    check(f"voidage in the gas, {ranks} rank(s): smallest voidage below "
          "0.99 (the particles' volume is in the gas)",
          max(summary_value(summary, "min_voidage"), 0.99), 0.99, 0)
    return summary


def conservation_ranks():
    compare_ranks(conservation(1), conservation(2), "dilute gas")
    compare_ranks(conservation_voidage(1), conservation_voidage(2),
                  "voidage in the gas")


def compare_ranks(one, two, name):
    for key in ("p0_final_vx", "p1_final_vy", "p2_final_vz", "drag_work",
                "gas_final_energy"):
        a, b = summary_value(one, key), summary_value(two, key)
        check(f"{name}, 1 vs 2 ranks: {key} (relative)", abs(a - b) / abs(a),
              0, 1e-13)


# One particle at rest in the middle of cell (4, 4, 4) of the 8^3 box of
# 1 cm cells, in a uniform stream along x.
CELL = 0.01 ** 3


def stream(law, re, mach, d=2e-3, extra=None):
    """Runs a particle of diameter d at rest in a stream of Re and Mach;
    returns the force's x component at t = 0 and (rho, u, mu, A, eps)."""
    return streams(law, (re,), mach, d, extra)[0]


def streams(law, res, mach, d=2e-3, extra=None):
    """One run for several Reynolds numbers: particles at rest in cells
    (4, 4, 4), (2, 4, 4), (6, 4, 4), ... of the stream, the first of
    diameter d at res[0], the others of the diameters that give theirs in
    the same gas; per particle the force's x component at t = 0 and (rho,
    u, mu, A, eps)."""
    if len(res) > 4:
        raise SystemExit("FAIL: at most 4 particles in the stream's cells")
    rho, p, gamma = 1.2, 1e5, 1.4
    u = mach * math.sqrt(gamma * p / rho)
    mu = rho * u * d / res[0]
    entries = {"Gas/Initial velocity": f"{u}; 0; 0", "Gas/Viscosity": mu,
               "Drag law": law, "Number of particles": len(res)}
    diameters = [re * mu / (rho * u) for re in res]
    for k, dk in enumerate(diameters):
        section = f"Particles/Particle {k}/"
        entries[section + "Radius"] = dk / 2
        entries[section + "Center"] = f"{(0.045, 0.025, 0.065, 0.005)[k]}, " \
            "0.045, 0.045"
        entries[section + "Material"] = "grain"
    entries.update(extra or {})
    _, rows = run_study(EXE, STREAM, 1, entries)
    out = []
    for k, dk in enumerate(diameters):
        volume = math.pi * dk ** 3 / 6
        out.append((rows[0][f"p{k}_gas_force_x"],
                    (rho, u, mu, math.pi * dk * dk / 4, 1 - volume / CELL)))
    return out


def coefficients(law, res, mach):
    return [force / (0.5 * rho * u * u * area)
            for force, (rho, u, _, area, _) in streams(law, res, mach)]


def coefficient(law, re, mach):
    return coefficients(law, (re,), mach)[0]


def laws():
    # Each law in one run over Re 1e4, 100, 1 (particles of 2 mm, 20 um
    # and 0.2 um in the same gas).
    res = (1e4, 100.0, 1.0)
    for re, value in zip(res, coefficients("schiller naumann", res, 0.2)):
        cd = 24 / re * (1 + 0.15 * re ** 0.687) if re < 1000 else 0.44
        check(f"schiller naumann C_D at Re {re:g}", value, cd, 1e-9 * cd)
    runs = {law: streams(law, res, 0.2)
            for law in ("di felice", "holzer sommerfeld", "gidaspow")}
    for k, re in enumerate(res):
        force, (rho, u, _, area, eps) = runs["di felice"][k]
        rei = eps * re
        chi = 3.7 - 0.65 * math.exp(-(1.5 - math.log10(rei)) ** 2 / 2)
        cd = (0.63 + 4.8 / math.sqrt(rei)) ** 2
        ref = 0.5 * cd * rho * area * u * u * eps ** (2 - chi)
        check(f"di felice force at Re {re:g} (eps = {eps:.6f})", force, ref,
              1e-9 * ref)
        force = runs["holzer sommerfeld"][k][0]
        cd = 24 / rei + 3 / math.sqrt(rei) + 0.42
        ref = 0.5 * cd * rho * area * u * u * eps ** (2 - chi)
        check(f"holzer sommerfeld force, sphere, at Re {re:g}", force, ref,
              1e-9 * ref)
        # Gidaspow above voidage 0.8: Wen & Yu.
        force = runs["gidaspow"][k][0]
        cd = 24 / rei * (1 + 0.15 * rei ** 0.687) if rei < 1000 else 0.44
        ref = 0.5 * cd * rho * area * u * u * eps ** -1.65
        check(f"gidaspow (Wen-Yu) force at Re {re:g}", force, ref, 1e-9 * ref)
    # Published implementation checks, 3 digits (coupling.md).
    for law, values in (("parmar", (0.435, 0.712, 0.941)),
                        ("loth", (0.419, 0.841, 1.018))):
        for mach, value in zip((0.3, 1.0, 2.0), values):
            check(f"{law} C_D at Re 1e4, M {mach}",
                  coefficient(law, 1e4, mach), value, 0.0006)
    # Over the range, against the independent Python implementation of
    # the shock-sphere check (tests/drag_laws.py): one run per law and
    # Mach number.
    for law, formula in (("parmar", drag_laws.parmar),
                         ("loth", drag_laws.loth)):
        for mach in (0.5, 0.8, 1.3, 2.5):
            res = (5000.0, 500.0, 50.0)
            for re, value in zip(res, coefficients(law, res, mach)):
                check(f"{law} C_D at Re {re:g}, M {mach} / tests/drag_laws.py",
                      value / formula(re, mach), 1, 1e-9)
    # A linear pressure field p = p0 (1 + x / L) at t = 0, gas and
    # particle at rest: F = -V grad p (the least-squares gradient is exact
    # for it in an interior cell).
    d, L = 2e-3, 1.0
    _, rows = run_study(EXE, STREAM, 1, {
        "Gas/Initial velocity": "0; 0; 0",
        "Gas/Initial pressure": f"1e5 * (1 + x / {L})"})
    check("pressure-gradient force / (-V dp/dx)",
          rows[0]["p0_gas_force_x"] / (-math.pi * d ** 3 / 6 * 1e5 / L), 1,
          1e-9)


def spheroid_reference(a, b, theta, re, rho, u, eps):
    """Hoelzer-Sommerfeld for a spheroid (semi-axes a along its axis, b = c;
    prolate or oblate) whose axis is at theta to the flow, evaluated
    independently of the
    code: closed-form surface, numerical mean of the projected area over
    the directions normal to the flow."""
    if a > b:  # prolate
        e = math.sqrt(1 - b * b / (a * a))
        surface = 2 * math.pi * b * b * (1 + a / (b * e) * math.asin(e))
    else:  # oblate
        e = math.sqrt(1 - a * a / (b * b))
        surface = 2 * math.pi * b * b + math.pi * a * a / e * math.log(
            (1 + e) / (1 - e))
    dv = 2 * (a * b * b) ** (1 / 3)
    cross = math.pi * dv * dv / 4

    def projected(angle):  # along a direction at `angle` to the axis
        return math.pi * b * math.sqrt(a * a * math.sin(angle) ** 2 +
                                       b * b * math.cos(angle) ** 2)
    along = projected(theta)
    # Directions normal to the flow: at angle acos(sin(theta) cos(psi)) to
    # the axis.
    n = 20000
    mean = sum(projected(math.acos(math.sin(theta) *
                                   math.cos(2 * math.pi * (k + 0.5) / n)))
               for k in range(n)) / n
    phi = math.pi * dv * dv / surface
    phi_perp, phi_par = cross / along, cross / (surface / 2 - mean)
    rei = eps * re
    cd = (8 / (rei * math.sqrt(phi_par)) + 16 / (rei * math.sqrt(phi)) +
          3 / (math.sqrt(rei) * phi ** 0.75) +
          0.42 * 10 ** (0.4 * (-math.log10(phi)) ** 0.2) / phi_perp)
    chi = 3.7 - 0.65 * math.exp(-(1.5 - math.log10(rei)) ** 2 / 2)
    return 0.5 * cd * rho * along * u * u * eps ** (2 - chi)


def spheroids_in_stream(bodies, re, extra=None):
    """Spheroids (semi-axes a along the axis, b = c = 1 mm) at rest in the
    stream (Mach 0.2), their axis (body x) turned by theta about z, one
    per cell (4, 4, 4), (2, 4, 4), (6, 4, 4), (0, 4, 4); the viscosity
    gives the first body's volume-equivalent diameter Reynolds number re.
    bodies: (a, theta) pairs. Returns the first row and per body (name,
    its Re, the law's force at an angle: f(angle))."""
    b, centres = 1e-3, (0.045, 0.025, 0.065, 0.005)
    rho, p, gamma, mach = 1.2, 1e5, 1.4, 0.2
    u = mach * math.sqrt(gamma * p / rho)
    dv = [2 * (a * b * b) ** (1 / 3) for a, _ in bodies]
    mu = rho * u * dv[0] / re
    entries = {"Drag law": "holzer sommerfeld",
               "Number of particles": len(bodies),
               "Gas/Initial velocity": f"{u}; 0; 0", "Gas/Viscosity": mu}
    for k, (a, theta) in enumerate(bodies):
        section = f"Particles/Particle {k}/"
        entries.update({
            section + "Shape": "ellipsoid",
            section + "Semi-axes": f"{a}, {b}, {b}",
            section + "Orientation axis": "0, 0, 1",
            section + "Orientation angle": theta,
            section + "Center": f"{centres[k]}, 0.045, 0.045",
            section + "Material": "grain"})
    entries.update(extra or {})
    _, rows = run_study(EXE, STREAM, 1, entries)
    out = []
    for k, (a, theta) in enumerate(bodies):
        eps = 1 - 4 / 3 * math.pi * a * b * b / CELL
        rek = rho * u * dv[k] / mu

        def law(angle, a=a, rek=rek, eps=eps):
            return spheroid_reference(a, b, math.radians(angle), rek, rho, u,
                                      eps)
        name = f"{'prolate 2:1' if a > b else 'oblate 1:2'} at {theta} " \
            f"deg, Re {rek:g}"
        out.append((name, law))
    return rows[0], out


def ellipsoid():
    """Hoelzer-Sommerfeld on a prolate 2:1 spheroid at 0, 30, 60, 90
    degrees (one run per Re), against spheroid_reference; with Lift force
    = none (the default) nothing across the flow at 45 degrees."""
    bodies = [(2e-3, theta) for theta in (0, 30, 60, 90)]
    for re in (10.0, 1000.0):
        r, laws_at = spheroids_in_stream(bodies, re)
        for k, ((_, theta), (name, law)) in enumerate(zip(bodies, laws_at)):
            check(f"holzer sommerfeld spheroid {name}",
                  r[f"p{k}_gas_force_x"] / law(theta), 1, 1e-6)
    r, _ = spheroids_in_stream([(2e-3, 45)], 10.0)
    check("holzer sommerfeld: no force across the flow at 45 deg",
          math.hypot(r["p0_gas_force_y"], r["p0_gas_force_z"]) /
          r["p0_gas_force_x"], 0, 1e-12)


def ellipsoid_lift():
    """Lift force = cross flow: prolate 2:1 spheroids at 30, 45 and 60
    degrees and an oblate 1:2 one at 45 in the stream (spheroids_in_stream,
    one run per Re). The force along the flow is Hoelzer-Sommerfeld's at
    theta (unchanged by the lift); across it, in the plane of flow and
    axis, -(F_90 - F_0) sin theta cos theta, F_0 and F_90 the law's forces
    with the axis along and across the flow, from the independent
    spheroid_reference: a prolate spheroid pushed away from the side its
    axis points to (-y), an oblate one towards it (+y); nothing along z."""
    bodies = [(2e-3, 30), (2e-3, 45), (2e-3, 60), (0.5e-3, 45)]
    for re in (10.0, 1000.0):
        r, laws_at = spheroids_in_stream(
            bodies, re, {"Point particles/Lift force": "cross flow"})
        for k, ((a, theta), (name, law)) in enumerate(zip(bodies, laws_at)):
            t = math.radians(theta)
            lift = -(law(90) - law(0)) * math.sin(t) * math.cos(t)
            check(f"cross-flow lift, {name}: drag along the flow / "
                  "Hoelzer-Sommerfeld's", r[f"p{k}_gas_force_x"] / law(theta),
                  1, 1e-6)
            check(f"cross-flow lift, {name}: force across the flow / "
                  "-(F_90 - F_0) sin cos", r[f"p{k}_gas_force_y"] / lift, 1,
                  1e-6)
            check(f"cross-flow lift, {name}: sign across the flow "
                  f"({'-1: away from' if a > 1e-3 else '+1: towards'} the "
                  "axis)", math.copysign(1, r[f"p{k}_gas_force_y"]),
                  -1 if a > 1e-3 else 1, 0)
            check(f"cross-flow lift, {name}: force along z / drag",
                  r[f"p{k}_gas_force_z"] / r[f"p{k}_gas_force_x"], 0, 1e-12)


def terminal_velocity(d, law, rho=1.2, mu=1.8e-5, g=9.81, rho_p=RHO_P):
    """The settling speed where m g = 1/2 C_D rho A v^2 f (bisection); a
    buoyant weight by g (1 - rho / rho_p)."""
    m, area = rho_p * math.pi * d ** 3 / 6, math.pi * d * d / 4

    def drag(v):
        re = rho * d * v / mu
        if law == "schiller naumann":
            cd, f = (24 / re * (1 + 0.15 * re ** 0.687) if re < 1000
                     else 0.44), 1
        else:  # di felice in a gas of voidage 1 - V / V_cell ~ 1
            cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
            f = 1
        return 0.5 * cd * rho * area * v * v * f
    lo, hi = 0.0, 100.0
    for _ in range(200):
        v = 0.5 * (lo + hi)
        lo, hi = (v, hi) if drag(v) < m * g else (lo, v)
    return v, rho * d * v / mu


def terminal():
    # A column of still air 40 m tall in cells of 0.5 x 0.5 x 2 m,
    # one-way: the gas stays uniform.
    diameters = (0.085e-3, 0.2e-3, 0.5e-3, 1.4e-3)
    for law in ("schiller naumann", "di felice"):
        entries = {"Particles/Number of particles": len(diameters),
                   "End time": 6.0, "Time series interval": 2000,
                   "Gas/Lower corner": "0, 0, -40",
                   "Gas/Upper corner": "2, 0.5, 0",
                   "Gas/Subdivisions": "4, 1, 20", "Coupling": "one-way",
                   "Gas/Viscosity": 1.8e-5, "Drag law": law,
                   "Rigid particles/Gravity": "0, 0, -9.81"}
        for i, d in enumerate(diameters):
            entries.update({f"Particles/Particle {i}/Shape": "sphere",
                            f"Particles/Particle {i}/Radius": d / 2,
                            f"Particles/Particle {i}/Center":
                                f"{0.25 + 0.5 * i}, 0.25, -1",
                            f"Particles/Particle {i}/Velocity": "0, 0, 0",
                            f"Particles/Particle {i}/Material": "grain"})
        summary, _ = run_study(EXE, BASE, 1, entries)
        for i, d in enumerate(diameters):
            v, re = terminal_velocity(d, law)
            check(f"{law}: settling speed / terminal, d = {d * 1e3:g} mm "
                  f"(Re {re:.3g})",
                  -summary_value(summary, f"p{i}_final_vz") / v, 1, 0.01)
    # (Measured: within 1e-7 of 1 at the end, 11 settling times.)


def glide():
    """Lift force = cross flow in motion: a prolate 2:1 spheroid (semi-axes
    0.1, 0.05, 0.05 mm, rho 1000) settling in still air with its axis tilted
    45 degrees in the x-z plane (upper end towards +x), one-way, in
    terminal()'s column. With no torque its orientation stays, and the
    drag along the slip plus the lift across it balance the weight
    at a slip tilted from the vertical: the particle glides towards its
    lower end (-x), as a tilted rod does in Stokes flow. The reference:
    that balance solved here (Newton on the slip's speed and tilt) with
    spheroid_reference's Hoelzer-Sommerfeld forces F_0, F_90 and F_phi,
    lift (F_90 - F_0) sin phi cos phi. Without the lift the slip is
    vertical."""
    a, b, rho, mu, g, rho_p = 0.1e-3, 0.05e-3, 1.2, 1.8e-5, 9.81, RHO_P
    volume = 4 / 3 * math.pi * a * b * b
    weight = rho_p * volume * g  # the gas has no weight: no buoyancy
    dv = 2 * (a * b * b) ** (1 / 3)
    eps = 1 - volume / (0.5 * 0.5 * 2)
    axis = (math.cos(math.pi / 4), math.sin(math.pi / 4))  # (x, z)

    def residual(speed, tilt):
        # The particle moves along (sin tilt, -cos tilt) in (x, z); the slip
        # w = -v / |v| points the other way.
        w = (-math.sin(tilt), math.cos(tilt))
        cos_phi = w[0] * axis[0] + w[1] * axis[1]
        phi = math.acos(max(-1.0, min(1.0, cos_phi)))
        re = rho * dv * speed / mu

        def force(angle):
            return spheroid_reference(a, b, angle, re, rho, speed, eps)
        f0, f90 = force(0.0), force(math.pi / 2)
        # The tensor's cross part: (K_axis - K_perp) (w.e) (e - (w.e) w).
        lift = [(f0 - f90) * cos_phi * (e - cos_phi * wk)
                for e, wk in zip(axis, w)]
        total = [force(phi) * wk + lk for wk, lk in zip(w, lift)]
        return total[0], total[1] - weight

    # Newton on (speed, tilt) with a finite-difference Jacobian.
    x = [0.5, 0.0]
    for _ in range(50):
        r0 = residual(*x)
        jac = []
        for k in range(2):
            h = 1e-7 * max(abs(x[k]), 1e-3)
            y = list(x)
            y[k] += h
            rk = residual(*y)
            jac.append([(rk[i] - r0[i]) / h for i in range(2)])
        det = jac[0][0] * jac[1][1] - jac[1][0] * jac[0][1]
        dx = [(-r0[0] * jac[1][1] + r0[1] * jac[1][0]) / det,
              (-r0[1] * jac[0][0] + r0[0] * jac[0][1]) / det]
        x = [x[0] + dx[0], x[1] + dx[1]]
        if abs(dx[0]) < 1e-14 * x[0] and abs(dx[1]) < 1e-14:
            break
    speed, tilt = x
    expected = (speed * math.sin(tilt), -speed * math.cos(tilt))
    for lift in ("cross flow", "none"):
        # box.prm's three particles, all the same spheroid.
        entries = {"Particles/Number of particles": 3,
                   "End time": 1.0, "Time series interval": 2000,
                   "Gas/Lower corner": "0, 0, -40",
                   "Gas/Upper corner": "2, 0.5, 0",
                   "Gas/Subdivisions": "4, 1, 20", "Coupling": "one-way",
                   "Gas/Viscosity": mu, "Drag law": "holzer sommerfeld",
                   "Point particles/Lift force": lift,
                   "Rigid particles/Gravity": "0, 0, -9.81"}
        for i in range(3):
            section = f"Particles/Particle {i}/"
            entries.update({section + "Shape": "ellipsoid",
                            section + "Semi-axes": f"{a}, {b}, {b}",
                            section + "Orientation axis": "0, 1, 0",
                            section + "Orientation angle": -45,
                            section + "Center": f"{0.5 + 0.5 * i}, 0.25, -1",
                            section + "Velocity": "0, 0, 0",
                            section + "Material": "grain"})
        summary, _ = run_study(EXE, BASE, 1, entries)
        vx = summary_value(summary, "p0_final_vx")
        vz = summary_value(summary, "p0_final_vz")
        if lift == "none":
            check("no lift: the slip stays vertical, v_x / v_z", vx / vz, 0,
                  1e-12)
            continue
        print(f"  terminal speed {speed:.6f} m/s, glide angle "
              f"{math.degrees(tilt):.4f} deg (Re "
              f"{rho * dv * speed / mu:.3g})")
        # (Measured: 1.5e-8, after 25 settling times.)
        check("glide: terminal v_x / the balance's", vx / expected[0], 1,
              1e-6)
        check("glide: terminal v_z / the balance's", vz / expected[1], 1,
              1e-6)
        check("glide: towards the lower end (sign of v_x)",
              math.copysign(1, vx), -1, 0)


BED = os.path.join(HERE, "bed.prm")


def cell_columns(path):
    """cells.csv averaged over the planes x = const: {x: (p, u_x, rho)}."""
    rows = read_numbers(path)
    planes = {}
    for r in rows:
        planes.setdefault(round(r["x"], 6), []).append(r)
    return {x: tuple(sum(r[k] for r in cells) / len(cells)
                     for k in ("p", "ux", "rho"))
            for x, cells in planes.items()}


def voidage_rest():
    """bed.prm at rest: the pressure on the particles' share of the faces
    balances the open area's pressure flux through the changes of
    voidage, so the gas stays at rest."""
    summary, _, folder = run_study(EXE, BED, 1, {}, keep=True)
    cells = read_numbers(os.path.join(folder, "cells.csv"))
    speed = max(abs(c[k]) for c in cells for k in ("ux", "uy", "uz"))
    check("voidage in the gas, at rest: largest gas speed after 2e-4 s [m/s]",
          speed, 0, 1e-10)
    pressures = [c["p"] for c in cells]
    check("pressure spread / p", (max(pressures) - min(pressures)) / 1e5, 0,
          1e-13)
    check("smallest voidage (the lattice's 1 - 8 pi d^3 / 6 / h^3)",
          summary_value(summary, "min_voidage"),
          1 - 8 * math.pi / 6 * 4.9e-3 ** 3 / 1e-6, 1e-9)


def voidage_smoothing():
    """stream.prm's particle (d = 2 mm, centre (0.045, 0.045, 0.045)) in
    a gas at rest, the box widened to 9^3 cells of 1 cm so that its cell is
    the middle one, with the voidage in the gas's equations. Smoothed with
    the Gaussian kernel of standard deviation L = 1 cm (Voidage smoothing
    length): the solid volume sum V (1 - eps) is the particle's to
    round-off (of 1 - eps), centred on its cell, and its variance along
    each axis is that of the explicit diffusion's walk, computed here in
    1D (the other directions' fluxes cancel in the marginal): 6 steps of
    h^2/12 (half the stable step of a cube cell), 2 tau = L^2 less 3.8e-4
    relative for the walls 4.5 cells away. Unsmoothed, the variance is
    0. With trilinear deposition (cloud in cell) and the particle at
    (0.0475, 0.0462, 0.045): its volume in the cells around it with the
    weights 1 - f, f per axis (f = 0.25, 0.12, 0), so that the solid's
    mean is the particle's centre and its variance f (1 - f) h^2, exactly
    (cell deposition: the cell's centre and 0), and the drag reads the
    field gathered at the centre with the same weights. Trilinear and
    smoothed on
    2 ranks: the same voidage in every cell as on 1 (the ghost cells'
    shares reach their owners)."""
    volume_p, h = math.pi / 6 * 2e-3 ** 3, 0.01

    def walk_variance(length):
        if length == 0:
            return 0
        tau = length ** 2 / 2
        steps = math.ceil(tau / (h * h / 12) - 1e-12)
        r = tau / steps / (h * h)
        phi = [0.0] * 9
        phi[4] = 1.0
        for _ in range(steps):
            flux = [r * (phi[i + 1] - phi[i]) for i in range(8)]
            for i in range(8):
                phi[i] += flux[i]
                phi[i + 1] -= flux[i]
        return sum(p * ((i - 4) * h) ** 2 for i, p in enumerate(phi))
    for length in (0.01, 0):
        variance = walk_variance(length)
        if length > 0:
            print(f"  L = {length:g}: the walk's variance / L^2 = "
                  f"{variance / length ** 2:.12g}")
        _, _, folder = run_study(EXE, STREAM, 1, {
            "Gas/Initial velocity": "0; 0; 0",
            "Point particles/Voidage in the gas": "true",
            "Point particles/Voidage smoothing length": length,
            "Gas/Upper corner": "0.09, 0.09, 0.09",
            "Gas/Subdivisions": "9, 9, 9",
            "End time": 1e-6}, keep=True)
        cells = read_numbers(os.path.join(folder, "cells.csv"))
        solid = [(1 - c["voidage"]) * CELL for c in cells]
        total = sum(solid)
        check(f"L = {length:g}: solid volume / the particle's", total /
              volume_p, 1, 1e-10)
        for axis in ("x", "y", "z"):
            mean = sum(v * c[axis] for v, c in zip(solid, cells)) / total
            second = sum(v * (c[axis] - mean) ** 2
                         for v, c in zip(solid, cells)) / total
            check(f"L = {length:g}: solid's mean {axis} [m]", mean, 0.045,
                  1e-12)
            check(f"L = {length:g}: solid's variance along {axis} [m^2]",
                  second, variance, 1e-9 * 1e-4)
    centre = (0.0475, 0.0462, 0.045)

    def trilinear(ranks, length, keep_summary=False):
        summary, _, folder = run_study(EXE, STREAM, ranks, {
            "Gas/Initial velocity": "0; 0; 0",
            "Point particles/Voidage in the gas": "true",
            "Point particles/Voidage deposition": "trilinear",
            "Point particles/Voidage smoothing length": length,
            "Particles/Particle 0/Center": ", ".join(map(str, centre)),
            "Gas/Upper corner": "0.09, 0.09, 0.09",
            "Gas/Subdivisions": "9, 9, 9",
            "End time": 1e-6}, keep=True)
        cells = read_numbers(os.path.join(folder, "cells.csv"))
        return (cells, summary) if keep_summary else cells
    one, two = ({(round(c["x"], 6), round(c["y"], 6), round(c["z"], 6)):
                 c["voidage"] for c in trilinear(ranks, h)}
                for ranks in (1, 2))
    check("trilinear, smoothed: cells on 2 ranks / 1", len(two) / len(one),
          1, 0)
    check("trilinear, smoothed: largest voidage difference 2 ranks - 1",
          max(abs(one[k] - two.get(k, math.inf)) for k in one), 0, 1e-15)
    cells, summary = trilinear(1, 0, keep_summary=True)
    # The particle's voidage, gathered with the same weights.
    by_position = {(round(c["x"], 6), round(c["y"], 6), round(c["z"], 6)):
                   c["voidage"] for c in cells}
    gathered = 0
    for corner in range(8):
        weight, key = 1, []
        for axis, x in enumerate(centre):
            s = x / h - 0.5
            base = math.floor(s)
            up = (corner >> axis) & 1
            weight *= (s - base) if up else 1 - (s - base)
            key.append(round((base + up + 0.5) * h, 6))
        gathered += weight * by_position[tuple(key)]
    check("trilinear: the particle's voidage (min_voidage) / the field "
          "gathered at its centre", summary_value(summary, "min_voidage") /
          gathered, 1, 1e-12)
    solid = [(1 - c["voidage"]) * CELL for c in cells]
    total = sum(solid)
    check("trilinear: solid volume / the particle's", total / volume_p, 1,
          1e-10)
    for axis, x in zip(("x", "y", "z"), centre):
        mean = sum(v * c[axis] for v, c in zip(solid, cells)) / total
        second = sum(v * (c[axis] - mean) ** 2
                     for v, c in zip(solid, cells)) / total
        f = (x / h - 0.5) % 1
        check(f"trilinear: solid's mean {axis} / the centre's", mean / x, 1,
              1e-10)
        check(f"trilinear: solid's variance along {axis} / f (1 - f) h^2",
              second / h ** 2, f * (1 - f), 1e-9)


def bed_flow(entries):
    """Air driven through bed.prm's bed: in its interior (cells x 0.065 -
    0.095 of the bed's 0.04 - 0.12), the pressure gradient -dp/dx, the
    superficial velocity eps u, the density and the voidage; and the
    upstream duct's plane (x 0.005)."""
    _, _, folder = run_study(EXE, BED, 1, dict({
        "End time": 6e-3,
        "Gas/Boundary right/Type": "subsonic outflow",
        "Gas/Boundary right/Pressure": 1e5,
        # Near the steady state from the start (the duct's acoustic modes
        # ring for long at this Mach number).
        "Gas/Initial velocity": "x > 0.04 && x < 0.12 ? 10.9 : 5.5; 0; 0"},
        **entries), keep=True)
    planes = cell_columns(os.path.join(folder, "cells.csv"))
    d = 4.9e-3
    eps = 1 - 8 * math.pi / 6 * d ** 3 / 1e-6
    (p1, u1, r1), (p2, u2, r2) = planes[0.065], planes[0.095]
    return (-(p2 - p1) / 0.03, eps * 0.5 * (u1 + u2), 0.5 * (r1 + r2), eps,
            planes[0.005])


def ergun(us, rho, eps, d=4.9e-3, mu=1.8e-5):
    """Ergun's (1952) pressure gradient of a packed bed [Pa/m]."""
    return (150 * mu * us * (1 - eps) ** 2 / (eps ** 3 * d * d) +
            1.75 * rho * us * us * (1 - eps) / (eps ** 3 * d))


def packed_bed():
    """Air driven through bed.prm's bed at a total pressure: in the bed's
    interior the gas's pressure gradient is the drag the law gives, -eps
    dp/dx = n F_d (the locally averaged momentum balance of the gas), and
    eps rho u is the mass flux of the open duct. Ergun's correlation is
    printed beside it: Di Felice's law, which the drag uses, lies 33 %
    below Ergun at this voidage (0.507) and Re (1800); packed_bed_ergun
    checks Ergun with the law built on it."""
    gradient, us, rho, eps, inlet = bed_flow({
        "Gas/Boundary left/Type": "subsonic inflow",
        "Gas/Boundary left/Total pressure": 103000,
        "Gas/Boundary left/Total temperature": 290.3,
        "Gas/Boundary left/Flow direction": "1, 0, 0",
        "Gas/Initial pressure": "x < 0.04 ? 102980 : (x > 0.12 ? 100000 : "
                                "102980 - (x - 0.04) * 37250)"})
    d, mu = 4.9e-3, 1.8e-5
    re = rho * d * us / mu
    chi = 3.7 - 0.65 * math.exp(-(1.5 - math.log10(re)) ** 2 / 2)
    cd = (0.63 + 4.8 / math.sqrt(re)) ** 2
    force = 0.5 * cd * rho * math.pi * d * d / 4 * us * us * eps ** -chi
    n = (1 - eps) / (math.pi * d ** 3 / 6)
    print(f"  bed interior: -dp/dx {gradient:.0f} Pa/m, superficial "
          f"{us:.3f} m/s, Re {re:.0f}; n F_d / eps {n * force / eps:.0f}, "
          f"Ergun {ergun(us, rho, eps):.0f} Pa/m")
    check("-dp/dx in the bed / (n F_d / eps) of the drag law", gradient /
          (n * force / eps), 1, 0.04)
    # (The duct's acoustic modes still ring at 6 ms: this ratio moves
    # between 1.015 and 1.031 from 5 to 7 ms, and a change of the
    # kernel's round-off, the vectorised characteristic limiter of issue
    # 34, took it from 1.023 to 1.031 at 6 ms; hence 4 %.)
    check("eps rho u in the bed / rho u upstream", us * rho /
          (inlet[2] * inlet[1]), 1, 0.04)


def packed_bed_ergun():
    """The bed with Gidaspow's law (Ergun's below voidage 0.8) and air
    entering at a superficial 5.5 m/s (velocity inflow): the pressure
    gradient in the bed's interior against Ergun's correlation within 10 %
    (the issue's bound), and the mass flux through the bed against the
    inflow's."""
    gradient, us, rho, eps, inlet = bed_flow({
        "Drag law": "gidaspow",
        "Gas/Boundary left/Type": "velocity inflow",
        "Gas/Boundary left/Density": 1.2,
        "Gas/Boundary left/Velocity": "5.5, 0, 0",
        "Gas/Initial pressure": "x < 0.04 ? 104020 : (x > 0.12 ? 100000 : "
                                "104020 - (x - 0.04) * 50250)"})
    reference = ergun(us, rho, eps)
    print(f"  bed interior: -dp/dx {gradient:.0f} Pa/m, superficial "
          f"{us:.3f} m/s, density {rho:.4f}; Ergun {reference:.0f} Pa/m")
    check("-dp/dx in the bed / Ergun's", gradient / reference, 1, 0.1)
    check("rho eps u in the bed / the inflow's 1.2 kg/m^3 * 5.5 m/s",
          rho * us / (1.2 * 5.5), 1, 0.03)


def shock():
    """tests/drag/shock.prm: velocity and path of the particle after the
    shock met it, against the integrated Parmar law in the exact
    post-shock state (the pressure-gradient force of the passing shock
    gives it (p2 - p1) / (rho_p W) at once)."""
    gamma, p1, r1, mach, mu = 1.4, 1e5, 1.2, 1.5, 1.8e-5
    c1 = math.sqrt(gamma * p1 / r1)
    w = mach * c1
    r2 = r1 * (gamma + 1) * mach ** 2 / ((gamma - 1) * mach ** 2 + 2)
    p2 = p1 * (1 + 2 * gamma / (gamma + 1) * (mach ** 2 - 1))
    u2, c2 = w * (1 - r1 / r2), math.sqrt(gamma * p2 / r2)
    d, rho_p, x0 = 2e-4, 2500.0, 0.4
    m, area = rho_p * math.pi * d ** 3 / 6, math.pi * d * d / 4
    t_s = (x0 - 0.2) / w

    def rate(v):
        slip = u2 - v
        cd = drag_laws.parmar(r2 * d * slip / mu, slip / c2)
        return 0.5 * cd * r2 * area * slip * slip / m
    _, rows = run_study(EXE, os.path.join(HERE, "shock.prm"), 1, {})
    # The reference by RK4 in steps of 1e-7 s from t_s.
    t, v, x, h = t_s, (p2 - p1) / (rho_p * w), x0, 1e-7
    reference = []
    while t < rows[-1]["time"]:
        k1 = rate(v)
        k2 = rate(v + 0.5 * h * k1)
        k3 = rate(v + 0.5 * h * k2)
        k4 = rate(v + h * k3)
        x += h * (v + h * (k1 + k2 + k3) / 6)
        v += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        t += h
        reference.append((t, v, x))
    def at(time):
        return min(reference, key=lambda r: abs(r[0] - time))
    # The particle sees its cell's mean state: the shock reaches it about
    # one cell transit h / W late (h = 5 mm: 9.8 us), which the raw
    # comparison feels early on; against the reference delayed by that
    # time the agreement is closer.
    lag = 0.005 / w
    for after in (0.5e-3, 1e-3, 2e-3):
        row = min(rows, key=lambda r: abs(r["time"] - (t_s + after)))
        ref, late = at(row["time"]), at(row["time"] - lag)
        print(f"  {after * 1e3:g} ms: v {row['p0_vx']:.6g}, law {ref[1]:.6g},"
              f" law one transit late {late[1]:.6g} m/s")
        if after >= 1e-3:
            check(f"velocity / integrated Parmar law, {after * 1e3:g} ms "
                  "after the shock", row["p0_vx"] / ref[1], 1, 0.01)
            check(f"displacement / integrated law, {after * 1e3:g} ms after",
                  (row["p0_x"] - x0) / (ref[2] - x0), 1, 0.02)
        check(f"velocity / the law one cell transit late, {after * 1e3:g} ms",
              row["p0_vx"] / late[1], 1, 0.005)
        check(f"displacement / the law one cell transit late, "
              f"{after * 1e3:g} ms", (row["p0_x"] - x0) / (late[2] - x0), 1,
              0.01)
    check("the gas at the particle was post-shock at the end (Mach of the "
          "slip)", rows[-1]["max_particle_mach"],
          (u2 - rows[-1]["p0_vx"]) / c2, 0.01)


FLUIDIZED = os.path.join(HERE, "..", "..", "parameter_files",
                         "fluidized-bed.prm")


def richardson_zaki_height(us, count, d, rho_p, area, rho=1000.0, mu=1e-3,
                           g=9.81):
    """The height of a homogeneous bed of `count` spheres at superficial
    velocity `us` by Richardson & Zaki (1954): us / u_t = eps^n, n = 4.4
    Re_t^-0.1 (1 < Re_t < 500; no wall correction: the column's walls
    are slip walls), u_t the terminal velocity of Di Felice's law in the
    unbounded fluid (the law the bed uses); also eps and Re_t."""
    volume = math.pi * d ** 3 / 6
    v, _ = terminal_velocity(d, "di felice", rho, mu, g * (1 - rho / rho_p),
                             rho_p)
    re_t = rho * d * v / mu
    if not 1 < re_t < 500:
        raise SystemExit(f"FAIL: Re_t = {re_t:.3g} is outside Richardson & "
                         "Zaki's 1 - 500 branch")
    eps = (us / v) ** (1 / (4.4 * re_t ** -0.1))
    return count * volume / (area * (1 - eps)), eps, re_t


def bed_height(folder, settle):
    """The mean bed height 2 z_mean over the field outputs at t >= settle
    (a homogeneous bed from z = 0 has its centres' mean at half its
    height), and its standard deviation. The time series and the fields
    are written at the same steps (the check sets both intervals)."""
    import glob
    rows = read_numbers(os.path.join(folder, "timeseries.csv"))
    files = sorted(glob.glob(os.path.join(folder, "particles-*.csv")))
    if len(files) != len(rows):
        raise SystemExit(f"FAIL: {len(files)} particle fields but "
                         f"{len(rows)} time-series rows in {folder}")
    heights = []
    for row, path in zip(rows, files):
        if row["time"] >= settle:
            z = [r["z"] for r in read_numbers(path)]
            heights.append(2 * sum(z) / len(z))
    if len(heights) < 10:
        raise SystemExit(f"FAIL: only {len(heights)} fields after "
                         f"t = {settle} s")
    mean = sum(heights) / len(heights)
    spread = math.sqrt(sum((h - mean) ** 2 for h in heights) / len(heights))
    return mean, spread


def fluidized_bed():
    """The shipped liquid-fluidized bed (1,452 glass beads, d = 2 mm, rho
    2500, in a 24 mm square column of water-like fluid, Di Felice's law,
    the voidage in the fluid's equations, trilinear deposition, the
    low-Mach correction) at superficial velocities 0.08, 0.1 and 0.133
    m/s: the mean height over 1.5 - 4 s against Richardson & Zaki within
    10 % (the issue's bound). Two runs at a time."""
    from concurrent.futures import ThreadPoolExecutor
    count, d, rho_p, area = 1452, 2e-3, 2500.0, 0.024 ** 2

    def run(us):
        _, _, folder = run_study(EXE, FLUIDIZED, 1, {
            "Gas/Boundary front/Velocity": f"0, 0, {us}",
            "Gas/Initial velocity": f"0; 0; {us}",
            "End time": 4.0, "Time series interval": 2000,
            "Field output interval": 2000}, name=f"bed at {us} m/s",
            keep=True)
        return bed_height(folder, 1.5)
    speeds = (0.08, 0.1, 0.133)
    with ThreadPoolExecutor(2) as pool:
        measured = list(pool.map(run, speeds))
    for us, (height, spread) in zip(speeds, measured):
        reference, eps, re_t = richardson_zaki_height(us, count, d, rho_p,
                                                      area)
        bed_eps = 1 - count * math.pi * d ** 3 / 6 / (area * height)
        print(f"  U = {us} m/s: bed height {height * 1e3:.2f} mm "
              f"(+-{spread * 1e3:.2f} over the outputs), voidage "
              f"{bed_eps:.4f}; Richardson-Zaki {reference * 1e3:.2f} mm, "
              f"voidage {eps:.4f} (Re_t {re_t:.0f})")
        check(f"bed height / Richardson-Zaki's at U = {us} m/s",
              height / reference, 1, 0.1)


def low_mach_warning():
    """The voidage in the gas without the gas's low-Mach correction: one
    start-up warning that names both entries; with the correction none."""
    import subprocess
    import tempfile
    text = "WARNING: Point particles/Voidage in the gas = true without " \
           "Gas/Low Mach correction"
    for correction, expected in (("false", 1), ("true", 0)):
        d = tempfile.mkdtemp()
        study = os.path.join(d, "study.prm")
        write_study(BED, study, {"End time": 1e-5,
                                 "Gas/Low Mach correction": correction,
                                 "Output directory": os.path.join(d, "out")})
        r = subprocess.run(command(EXE, study, 1), cwd=d, capture_output=True,
                           text=True)
        if r.returncode != 0:
            raise SystemExit(f"FAIL: the run failed:\n{r.stdout}\n{r.stderr}")
        check(f"warnings with Low Mach correction = {correction}",
              (r.stdout + r.stderr).count(text), expected, 0)


if __name__ == "__main__":
    EXE, chosen = named_check(__doc__, [conservation, conservation_ranks,
                                        conservation_voidage,
                                        laws, ellipsoid, ellipsoid_lift,
                                        glide,
                                        terminal, shock,
                                        voidage_rest, voidage_smoothing,
                                        packed_bed, packed_bed_ergun,
                                        fluidized_bed, low_mach_warning])
    chosen()
    finish(results)
