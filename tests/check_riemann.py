#!/usr/bin/python3
"""check_riemann.py RICOCHET PRM CASE N1,N2,N3 [--max-error E] [--min-order P]
                    [--order-from N] [--reference E1,E2,E3]
                    [--np N] [--flux F] [--order 1|2] [--limiter L]

Runs the 1D Riemann problem PRM (a gas channel one cell high) at the given
numbers of cells along x, compares the density of cells.csv with the exact
solution (Toro, Riemann Solvers and Numerical Methods, ch. 4; the exact
solver below, checked against shared/references/formulas.md) and prints the
L1 error, the observed order between successive meshes, the smallest
density and pressure and the positivity fallbacks. CASE: sod or 123 (the
states of PRM), or toro1 ... toro5, toro3-exit (Toro's Table 4.1: the initial states,
the interface position and the end time are written into a copy of PRM;
PRM's left and right boundaries must be transmissive), reflect-mach20 (a
Mach 20 stream against the slip wall at x = 1) and vacuum (two
rarefactions that open a vacuum; Toro 4.6), or piston-push /
piston-pull (the right wall moves at -0.5 / +0.5 into / away from gas at
rest on a moving mesh; issue 14).

Fails when the L1 error of the finest mesh exceeds E, when the observed
order between the two finest meshes (or from mesh N to the finest) is
below P, when an error exceeds the reference scheme's on the same mesh
(E1, E2, ...: one per mesh), or when a density or pressure is not
positive.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import command, read_numbers, write_study  # noqa: E402

CASES = {  # (rho, u, p) left, right; gamma; x0; t
    "sod": ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4, 0.5, 0.2),
    "123": ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 1.4, 0.5, 0.15),
    # Toro's five tests (Riemann Solvers and Numerical Methods, 3rd ed.,
    # Table 4.1): modified Sod with a sonic point, the 123 problem, the left
    # and right halves of the blast wave problem, two colliding shocks.
    "toro1": ((1.0, 0.75, 1.0), (0.125, 0.0, 0.1), 1.4, 0.3, 0.2),
    "toro2": ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 1.4, 0.5, 0.15),
    "toro3": ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 1.4, 0.5, 0.012),
    # Test 3 run on until its shock and contact have left through the
    # right boundary (from t = 0.0206 and 0.0255): the boundary cells see a
    # shock of pressure ratio 46,000 pass (issue 16 item 5).
    "toro3-exit": ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 1.4, 0.5, 0.03),
    "toro4": ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 1.4, 0.4, 0.035),
    # Test 5 with the interface at x0 = 0.4, where all three waves are
    # still inside [0, 1] at t = 0.035 (from 0.8 the contact and the right
    # shock have left through the boundary by then).
    "toro5": ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 1.4, 0.4, 0.035),
    # The gas extremes (issue 16 item 5). Gas at Mach 20 (u = 20 c) runs
    # into the slip wall at x = 1: in the wall's frame it meets its mirror
    # image, so the reflected shock (pressure ratio 674) is the Riemann
    # problem (rho, u, p) | (rho, -u, p) at x0 = 1.
    "reflect-mach20": ((1.0, 20 * math.sqrt(1.4), 1.0), (1.0, -20 * math.sqrt(1.4), 1.0),
                       1.4, 1.0, 0.1),
    # Two rarefactions that open a vacuum (u = -+10 at c = 0.75: five times
    # the 123 problem's speeds; the vacuum spans [0.25, 0.75] at t = 0.04).
    "vacuum": ((1.0, -10.0, 0.4), (1.0, 10.0, 0.4), 1.4, 0.5, 0.04),
    # Twenty times the 123 problem's speeds (Mach 53 each side): the
    # kinetic energy dwarfs the internal, and the second-order update of
    # the cells next to the vacuum loses positivity unless retried at first
    # order (Gas/Positivity retries); the heads leave [0, 1] at t = 0.0122.
    "vacuum-strong": ((1.0, -40.0, 0.4), (1.0, 40.0, 0.4), 1.4, 0.5, 0.01),
    # A piston (the right end wall, x = 1 + V t) pushed into gas at rest
    # (V < 0: a shock runs ahead of it) or withdrawn (V > 0: a
    # rarefaction). In the frame of the wall the gas meets its mirror image,
    # so for x < 1 + V t the solution is the Riemann problem (rho, 0, p) |
    # (rho, 2 V, p) at x0 = 1. The channel stretches with the wall (moving
    # mesh, Gas/Mesh motion/Displacement = x V t).
    "piston-push": ((1.0, 0.0, 1.0), (1.0, -1.0, 1.0), 1.4, 1.0, 0.3),
    "piston-pull": ((1.0, 0.0, 1.0), (1.0, 1.0, 1.0), 1.4, 1.0, 0.3),
}
PISTON_SPEED = {"piston-push": -0.5, "piston-pull": 0.5}


def exact_solver(left, right, gamma):
    """Star pressure and velocity by Newton iteration on p (Toro 4.5); p* =
    0 and u* = None when the two rarefactions open a vacuum between them
    (Toro 4.6: pressure positivity condition violated)."""
    rl, ul, pl = left
    rr, ur, pr = right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    if 2 * (cl + cr) / (gamma - 1) <= ur - ul:
        return 0.0, None

    def f(p, rk, pk, ck):
        if p > pk:  # shock
            a, b = 2 / ((gamma + 1) * rk), (gamma - 1) / (gamma + 1) * pk
            q = math.sqrt(a / (p + b))
            return (p - pk) * q, q * (1 - (p - pk) / (2 * (p + b)))
        value = 2 * ck / (gamma - 1) * ((p / pk) ** ((gamma - 1) / (2 * gamma)) - 1)
        return value, (p / pk) ** (-(gamma + 1) / (2 * gamma)) / (rk * ck)

    p = max(1e-8, 0.5 * (pl + pr))  # then two-rarefaction guess
    p = max(1e-10, ((cl + cr - 0.5 * (gamma - 1) * (ur - ul)) /
                    (cl / pl ** ((gamma - 1) / (2 * gamma)) +
                     cr / pr ** ((gamma - 1) / (2 * gamma)))) ** (2 * gamma / (gamma - 1)))
    for _ in range(100):
        fl, dl = f(p, rl, pl, cl)
        fr, dr = f(p, rr, pr, cr)
        step = (fl + fr + ur - ul) / (dl + dr)
        p_new = max(1e-12, p - step)
        if abs(p_new - p) < 1e-14 * (p_new + p):
            p = p_new
            break
        p = p_new
    fl, _ = f(p, rl, pl, cl)
    fr, _ = f(p, rr, pr, cr)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def sample(left, right, gamma, p_star, u_star, s):
    """Density at x/t = s (Toro 4.5.1; with u_star None the vacuum of
    Toro 4.6.3 between the two rarefactions)."""
    g = gamma
    if u_star is None:
        rows = ((left, 1), (right, -1))
        for (rk, uk, pk), sign in rows:
            ck = math.sqrt(g * pk / rk)
            head, tail = uk - sign * ck, uk + sign * 2 * ck / (g - 1)
            if sign * (s - head) <= 0:
                return rk
            if sign * (s - tail) < 0:
                return rk * (2 / (g + 1) + sign * (g - 1) / ((g + 1) * ck) * (uk - s)) \
                    ** (2 / (g - 1))
        return 0.0
    if s <= u_star:
        rk, uk, pk = left
        sign = 1
    else:
        rk, uk, pk = right
        sign = -1
    ck = math.sqrt(g * pk / rk)
    if p_star > pk:  # shock
        speed = uk - sign * ck * math.sqrt((g + 1) / (2 * g) * p_star / pk + (g - 1) / (2 * g))
        star = rk * (p_star / pk + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p_star / pk + 1)
        return star if sign * (s - speed) >= 0 else rk
    head = uk - sign * ck
    c_star = ck * (p_star / pk) ** ((g - 1) / (2 * g))
    tail = u_star - sign * c_star
    star = rk * (p_star / pk) ** (1 / g)
    if sign * (s - head) <= 0:
        return rk
    if sign * (s - tail) >= 0:
        return star
    return rk * (2 / (g + 1) + sign * (g - 1) / ((g + 1) * ck) * (uk - s)) ** (2 / (g - 1))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("exe")
    parser.add_argument("prm")
    parser.add_argument("case", choices=CASES)
    parser.add_argument("cells")
    parser.add_argument("--max-error", type=float)
    parser.add_argument("--min-order", type=float)
    parser.add_argument("--order-from", type=int,
                        help="the observed order from this mesh to the finest "
                             "(default: between the two finest)")
    parser.add_argument("--reference",
                        help="L1 errors of a reference scheme, one per mesh: "
                             "fails where ours is larger")
    parser.add_argument("--np", type=int, default=1)
    parser.add_argument("--flux", help="override Gas/Flux (hllc, hlle, rusanov)")
    parser.add_argument("--order", help="override Gas/Order (1 or 2)")
    parser.add_argument("--limiter", help="override Gas/Limiter")
    parser.add_argument("--dimension", type=int, default=2,
                        help="3: the same tube as a 3D box of N x 2 x 2 cells "
                             "(slip walls; every cross-section must carry the 1D "
                             "solution)")
    args = parser.parse_args()
    left, right, gamma, x0, t = CASES[args.case]
    p_star, u_star = exact_solver(left, right, gamma)
    print(f"{args.case}: exact p* = {p_star:.6g}, u* = "
          + ("(vacuum)" if u_star is None else f"{u_star:.6g}"))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    errors, bad = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(x) for x in args.cells.split(",")):
            directory = os.path.join(tmp, str(n))
            os.makedirs(directory)
            prm = os.path.join(directory, "study.prm")
            tube = {"Subdivisions": f"{n}, 1", "Upper corner": f"1, {1.0 / n}"}
            if args.dimension == 3:
                tube = {"Dimension": "3", "Subdivisions": f"{n}, 2, 2",
                        "Lower corner": "0, 0, 0",
                        "Upper corner": f"1, {2.0 / n}, {2.0 / n}",
                        "Initial velocity": "0; 0; 0"}
            if args.case.startswith("piston"):
                speed = PISTON_SPEED[args.case]
                tube.update({"Initial density": "1", "Initial pressure": "1",
                             "Initial velocity": "0; 0" if args.dimension == 2 else "0; 0; 0",
                             "End time": str(t),
                             "Gas/Boundary right/Type": "slip wall",
                             "Gas/Mesh motion/Type": "function",
                             "Gas/Mesh motion/Displacement":
                                 f"x * ({speed}) * t; 0" + ("; 0" if args.dimension == 3 else "")})
            if args.case.startswith("reflect"):
                tube["Gas/Boundary right/Type"] = "slip wall"
            if args.case.startswith(("toro", "reflect", "vacuum")):
                state = [f"x < {x0} ? {a} : {b}" for a, b in zip(left, right)]
                tube.update({"Initial density": state[0], "Initial pressure": state[2],
                             "Initial velocity": state[1] + ("; 0" if args.dimension == 2
                                                              else "; 0; 0"),
                             "End time": str(t)})
            write_study(args.prm, prm, dict(tube, **{
                "Output directory": directory, "Flux": args.flux, "Order": args.order,
                "Limiter": args.limiter}))
            run = subprocess.run(command(args.exe, prm, args.np),
                                 capture_output=True, text=True, env=env)
            if run.returncode != 0:
                print(run.stdout, run.stderr)
                sys.exit(f"FAIL: ricochet failed at {n} cells")
            rows = read_numbers(os.path.join(directory, "cells.csv"))
            s = json.load(open(os.path.join(directory, "summary.json")))
            if len(rows) % n:
                sys.exit(f"FAIL: {len(rows)} cells for {n} along the tube")
            # The weight of a cell: its length along the tube (its volume
            # over the cross-section; cells stretch on a moving mesh).
            section = 1.0 / n if args.dimension == 2 else (2.0 / n) ** 2
            error = sum(abs(float(r["rho"]) - sample(left, right, gamma, p_star, u_star,
                                                   (float(r["x"]) - x0) / t))
                        * float(r["volume"]) / section for r in rows)
            rho_min = min(float(r["rho"]) for r in rows)
            p_min = min(float(r["p"]) for r in rows)
            errors.append((n, error))
            order = ""
            if len(errors) > 1:
                (n0, e0), (n1, e1) = errors[-2], errors[-1]
                order = f", observed order {math.log(e0 / e1) / math.log(n1 / n0):.3f}"
            print(f"{n:5d} cells: L1(rho) = {error:.4e}{order}; min rho {rho_min:.4g}, "
                  f"min p {p_min:.4g}; fallback faces {s['fallback_faces']:.0f}; "
                  f"mass change {s['max_relative_mass_change']:.1e}")
            if not (rho_min > 0 and p_min > 0):
                print("FAIL: density or pressure not positive")
                bad += 1
    (n0, e0), (n1, e1) = errors[-2], errors[-1]
    if args.order_from is not None:
        coarse = [row for row in errors if row[0] == args.order_from]
        if not coarse:
            sys.exit(f"FAIL: --order-from {args.order_from} is not one of the meshes")
        (n0, e0), = coarse
    order = math.log(e0 / e1) / math.log(n1 / n0)
    if args.order_from is not None:
        print(f"observed order from {n0} to {n1} cells: {order:.3f}")
    if args.reference is not None:
        reference = [float(e) for e in args.reference.split(",")]
        if len(reference) != len(errors):
            sys.exit(f"FAIL: {len(reference)} reference errors for {len(errors)} meshes")
        for (n, e), r in zip(errors, reference):
            verdict = "FAIL: " if e > r else ""
            print(f"{verdict}{n:5d} cells: L1(rho) {e:.4e} = {e / r:.3f} x the reference's {r:.4e}")
            bad += e > r
    if args.max_error is not None and e1 > args.max_error:
        print(f"FAIL: L1 error {e1:.4e} at {n1} cells > {args.max_error:.4e}")
        bad += 1
    if args.min_order is not None and order < args.min_order:
        print(f"FAIL: observed order {order:.3f} < {args.min_order}")
        bad += 1
    print("PASS" if bad == 0 else "FAILED")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
