#!/usr/bin/python3
"""make_ogrid_msh.py OUT.msh [--radius R] [--half-width L] [--angular N]
                   [--radial M] [--first-cell D]

Writes a Gmsh 2.2 mesh of the square [-L, L]^2 with a circular hole of
radius R at the origin: an O-grid of N cells around (N divisible by 8, so
the square's corners are nodes) and M cells from the circle to the square,
the first of size D (radially stretched geometrically), each node
p = (1 - s) R e(theta) + s S(theta) between the circle and the square
along the ray of angle theta. Physical ids: 1 left, 2 right, 3 bottom,
4 top (square sides), 5 the hole; cells carry id 1. Used by the gas tests
of Domain = gmsh (a polar mesh, the classic blunt-body mesh).
"""
import argparse
import math

parser = argparse.ArgumentParser()
parser.add_argument("out")
parser.add_argument("--radius", type=float, default=0.01)
parser.add_argument("--half-width", type=float, default=0.08)
parser.add_argument("--angular", type=int, default=160)
parser.add_argument("--radial", type=int, default=80)
parser.add_argument("--first-cell", type=float, default=2e-4)
args = parser.parse_args()
R, L, N, M = args.radius, args.half_width, args.angular, args.radial
assert N % 8 == 0, "the angular cell count must be divisible by 8"

# Stretching ratio q: D (q^M - 1) / (q - 1) = L - R along the axes (bisection).
lo, hi = 1.0 + 1e-12, 2.0
for _ in range(200):
    q = 0.5 * (lo + hi)
    if args.first_cell * (q ** M - 1) / (q - 1) > L - R:
        hi = q
    else:
        lo = q
s = [0.0]
for k in range(M):
    s.append(s[-1] + args.first_cell * q ** k)
s = [v / s[-1] for v in s]

nodes = []
for i in range(N):
    t = 2 * math.pi * i / N
    c, si = math.cos(t), math.sin(t)
    outer = L / max(abs(c), abs(si))
    for k in range(M + 1):
        r = (1 - s[k]) * R + s[k] * outer
        nodes.append((r * c, r * si))


def node(i, k):
    return (i % N) * (M + 1) + k + 1


elements = []
for i in range(N):
    a, b = node(i, M), node(i + 1, M)
    xm = 0.5 * (nodes[a - 1][0] + nodes[b - 1][0])
    ym = 0.5 * (nodes[a - 1][1] + nodes[b - 1][1])
    side = (1 if abs(xm + L) < 1e-9 * L else 2 if abs(xm - L) < 1e-9 * L
            else 3 if abs(ym + L) < 1e-9 * L else 4)
    elements.append((1, side, [a, b]))
    elements.append((1, 5, [node(i, 0), node(i + 1, 0)]))
for i in range(N):
    for k in range(M):
        # Counter-clockwise: outward along theta_i, then back at theta_i+1.
        elements.append((3, 1, [node(i, k), node(i, k + 1), node(i + 1, k + 1),
                                node(i + 1, k)]))

with open(args.out, "w") as f:
    f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n")
    f.write(f"{len(nodes)}\n")
    for n, (x, y) in enumerate(nodes, 1):
        f.write(f"{n} {x!r} {y!r} 0\n")
    f.write(f"$EndNodes\n$Elements\n{len(elements)}\n")
    for e, (kind, tag, ids) in enumerate(elements, 1):
        f.write(f"{e} {kind} 2 {tag} {tag} " + " ".join(map(str, ids)) + "\n")
    f.write("$EndElements\n")
print(f"{args.out}: {N * M} cells, radial stretching {q:.5f}")
