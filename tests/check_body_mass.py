#!/usr/bin/python3
"""check_body_mass.py RICOCHET

A meshed particle has the mass of the body it models. Runs a zero-length
study of one steel particle (R = 1 mm) for several meshes and asserts:
  - FE mass within 1e-3 of the body's (3D sphere, plane-strain disk per
    metre, axisymmetric sphere, boxes, an axisymmetric cylinder; Q1 and Q2; global and local
    refinement); measured <= 4e-6 (masses integrated over the curved
    reference geometry; straight-sided Q1 cells alone lose 4.4 % of a
    sphere at two global refinements);
  - the moment of inertia of a Q2 sphere within 1e-3 (measured 4e-5);
  - Q1 moments of inertia converge at second order in the cell size
    (observed order >= 1.8; measured 1.96 in 3D, 2.0 in 2D): the lumped
    masses sit at the nodes, which puts +4.7 % too much inertia into a
    sphere at two global refinements;
  - summary.json's p0_mass_error and p0_inertia_error say the same.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

R, RHO = 1e-3, 7850.0
exe = os.path.abspath(sys.argv[1])


def study(dim, shape, axisymmetric=False, refinement=2, local=0, degree=1):
    vec = ", ".join(["0"] * dim)
    body = (f"    set Half widths = {', '.join(['1e-3'] * dim)}\n" if shape == "box"
            else f"    set Radius = {R}\n")
    return f"""subsection Simulation
  set Dimension = {dim}
  set Two-dimensional model = {"axisymmetric" if axisymmetric else "plane strain"}
  set End time = 1e-12
  set Output directory = out
end
subsection Solid
  set Finite element degree = {degree}
end
subsection Particles
  set Number of particles = 1
  subsection Particle 0
    set Shape = {shape}
{body}    set Center = {vec}
    set Velocity = {vec}
    set Global refinement = {refinement}
    set Local refinement levels = {local}
    set Local refinement direction = {", ".join(["1"] + ["0"] * (dim - 1))}
  end
end
subsection Materials
  set Names = steel
  subsection steel
    set Density = {RHO}
  end
end
"""


def run(tmp, **kw):
    path = os.path.join(tmp, "s.prm")
    open(path, "w").write(study(**kw))
    r = subprocess.run([exe, "s.prm"], cwd=tmp, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: ricochet failed for {kw}:\n{r.stdout}{r.stderr}")
    s = json.load(open(os.path.join(tmp, "out", "summary.json")))
    dim, shape = kw["dim"], kw["shape"]
    axi = kw.get("axisymmetric", False)
    if shape == "box":  # about the axis: the cylinder of radius and half length 1 mm
        volume = math.pi * 1e-6 * 2e-3 if axi else (2e-3) ** dim
        return s, s["p0_mass"] / (RHO * volume) - 1, None
    sphere = dim == 3 or axi
    mass = RHO * (4 / 3 * math.pi * R ** 3 if sphere else math.pi * R * R)
    exact = (0.4 if sphere else 0.5) * mass * R * R
    inertia = (s["p0_inertia_zz"] if dim == 2 else
               (s["p0_inertia_xx"] + s["p0_inertia_yy"] + s["p0_inertia_zz"]) / 3)
    return s, s["p0_mass"] / mass - 1, inertia / exact - 1


bad = 0


def check(name, value, limit, reported=None):
    global bad
    ok = math.isfinite(value) and abs(value) <= limit
    if reported is not None and not (math.isfinite(reported) and
                                     abs(reported - value) <= 1e-9):
        ok = False
        name += f" (summary says {reported:.3e})"
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {value:+.3e} (tolerance {limit:g})")


with tempfile.TemporaryDirectory() as tmp:
    cases = [("3D sphere, 2 global refinements", dict(dim=3, shape="sphere")),
             ("3D sphere, 2 global + 2 local", dict(dim=3, shape="sphere", local=2)),
             ("3D sphere, Q2", dict(dim=3, shape="sphere", degree=2)),
             ("plane-strain disk", dict(dim=2, shape="disk")),
             ("axisymmetric sphere", dict(dim=2, shape="disk", axisymmetric=True)),
             ("axisymmetric sphere, 2 local", dict(dim=2, shape="disk", axisymmetric=True,
                                                   local=2)),
             ("3D box", dict(dim=3, shape="box")),
             ("plane-strain box", dict(dim=2, shape="box")),
             ("axisymmetric box (a cylinder)", dict(dim=2, shape="box", axisymmetric=True))]
    for name, kw in cases:
        s, mass_error, inertia_error = run(tmp, **kw)
        check(f"mass of the {name} / the body's - 1", mass_error, 1e-3,
              s["p0_mass_error"])
        if inertia_error is not None and kw.get("degree", 1) == 2:
            check(f"moment of inertia of the {name} / the body's - 1", inertia_error,
                  1e-3, s["p0_inertia_error"])
    for name, kw, levels in (("3D sphere", dict(dim=3, shape="sphere"), (2, 3)),
                             ("plane-strain disk", dict(dim=2, shape="disk"), (3, 4)),
                             ("axisymmetric sphere",
                              dict(dim=2, shape="disk", axisymmetric=True), (3, 4))):
        errors = []
        for level in levels:
            s, _, inertia_error = run(tmp, refinement=level, **kw)
            errors.append(inertia_error)
            print(f"     Q1 {name}, {level} global refinements: moment of inertia "
                  f"{inertia_error:+.3e} of the body's")
        order = math.log(errors[0] / errors[1]) / math.log(2)
        ok = math.isfinite(order) and order >= 1.8
        bad += not ok
        print(f"{'PASS' if ok else 'FAIL'} Q1 {name}: observed order of the inertia "
              f"error {order:.3f} (>= 1.8)")
sys.exit(1 if bad else 0)
