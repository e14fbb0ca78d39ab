#!/usr/bin/python3
"""check_sphere_drag.py RICOCHET NP MACH TOLERANCE [--window-du=W] [--series=CSV]
                     [--axisymmetric] [NAME=VALUE ...]   (issue 15)

Steady drag of a fixed sphere at Re = 300 against the DNS of Nagata et al.
2020 (J. Fluid Mech. 904, Table 3, fine grid: C_D = 1.458 at M = 2, 0.6644
at M = 0.3; shared/references/coupling.md). Runs
parameter_files/gas-sphere-drag.prm (M = 2) on NP ranks; MACH 0.3 turns it
into the subsonic case (subsonic inflow and outflow at the free-stream
total and static pressure, slip side walls 10 D apart, 2 blocks ahead, the
viscosity rescaled to Re = 300, 150 us = 16 D/U, Gas/Low Mach correction
on). C_D = force_hole1_x /
(1/2 rho U^2 pi R^2), averaged over the last 20 % of the run, must lie
within TOLERANCE (relative) of Nagata's, and the run must have settled:
the mean over the last 10 % within 1 % of the mean over the 10 % before.
--window-du=W: average instead over the last W convective times D/U of
the run, and call it settled when the means over the two halves of that
window agree within 1 % (for an unsteady wake: at Re 300 the sphere sheds
at St ~0.137, a period of ~7.3 D/U, so W = 14.6 holds two periods, and
windows shorter than a period measure the shedding, not the drift).
--series=CSV: check that time series (e.g. of a long run watched while it
went, kept with Simulation/Output directory) instead of running the study.
--axisymmetric: the same study in the meridian plane (Dimension 2,
Two-dimensional model = axisymmetric; the sphere a half hole on the axis,
a symmetry boundary; the box's sides become a tube of the same half
width). At M = 0.3 the 3D wake at Re 300 is unsteady and not axisymmetric
(Johnson & Patel 1999: steady axisymmetric up to Re ~ 210), so the
axisymmetric run measures the drag of the axisymmetric solution (steady).
A failed run, a missing column or a NaN fails.
"""
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
top = os.path.dirname(here)
sys.path.insert(0, here)
from check_tools import read_numbers, write_study  # noqa: E402

NAGATA = {2.0: 1.458, 0.3: 0.6644}
exe, np, mach, tolerance = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
axisymmetric = "--axisymmetric" in sys.argv[5:]
options = {a.split("=", 1)[0]: a.split("=", 1)[-1] for a in sys.argv[5:]
           if a.startswith("--") and a != "--axisymmetric"}
unknown = set(options) - {"--window-du", "--series"}
if unknown:
    sys.exit(f"FAIL: unknown option(s) {sorted(unknown)}")
window_du = float(options["--window-du"]) if "--window-du" in options else None
# Further entries NAME=VALUE (e.g. 'Gas/Low Mach correction=true').
settings = dict(a.split("=", 1) for a in sys.argv[5:] if not a.startswith("--"))
if mach not in NAGATA:
    sys.exit(f"FAIL: no reference at M = {mach} (have {sorted(NAGATA)})")
GAMMA, GAS_CONSTANT, P, T, D = 1.4, 287.05, 1e5, 300., 1e-3
rho = P / (GAS_CONSTANT * T)
u = mach * math.sqrt(GAMMA * P / rho)
# Sutherland: mu(T) = Viscosity (T / 273.15)^1.5 (273.15 + 110.4) / (T + 110.4).
mu_ref = rho * u * D / 300 / ((T / 273.15) ** 1.5 * (273.15 + 110.4) / (T + 110.4))
edits = {"Gas/Viscosity": mu_ref}
if mach < 1:
    ratio = 1 + (GAMMA - 1) / 2 * mach ** 2
    edits.update({
        "Gas/Lower corner": "-0.005, -0.005, -0.005",
        "Gas/Upper corner": "0.009, 0.005, 0.005",
        "Gas/Initial velocity": f"{u!r}; 0; 0",
        "Gas/Boundary left/Type": "subsonic inflow",
        "Gas/Boundary left/Total pressure": P * ratio ** (GAMMA / (GAMMA - 1)),
        "Gas/Boundary left/Total temperature": T * ratio,
        "Gas/Boundary left/Flow direction": "1, 0, 0",
        "Gas/Boundary right/Type": "subsonic outflow",
        "Gas/Boundary right/Pressure": P,
        "Simulation/End time": 1.5e-4,
        # Without it the upwind flux's O(1/M) dissipation adds to the
        # viscosity: C_D 0.851 instead of 0.750 (doc/validation.md).
        "Gas/Low Mach correction": "true",
    })
    for side in ("bottom", "top", "front", "back"):
        edits[f"Gas/Boundary {side}/Type"] = "slip wall"
if axisymmetric:
    # The meridian plane: drop the z components, start the box at the axis.
    for name in ("Gas/Lower corner", "Gas/Upper corner"):
        default = {"Gas/Lower corner": "-0.003, -0.003, -0.003",
                   "Gas/Upper corner": "0.007, 0.003, 0.003"}[name]
        x, y, _ = edits.get(name, default).split(",")
        edits[name] = f"{x.strip()}, {0 if name == 'Gas/Lower corner' else y.strip()}"
    edits.update({
        "Simulation/Dimension": 2,
        "Simulation/Two-dimensional model": "axisymmetric",
        "Gas/Hole centers": "0, 0",
        "Gas/Initial velocity": f"{u!r}; 0",
        "Gas/Boundary bottom/Type": "symmetry",
    })
    if mach < 1:
        edits["Gas/Boundary left/Flow direction"] = "1, 0"
    else:
        edits["Gas/Boundary left/Velocity"] = f"{u!r}, 0"
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
def run_study(out):
    """Runs the study in OUT; returns its time series' rows."""
    # An 'Simulation/Output directory' given on the command line keeps the
    # run's output (for long runs watched while they go).
    edits["Simulation/Output directory"] = os.path.join(out, "output")
    edits.update(settings)
    prm = os.path.join(out, "study.prm")
    write_study(os.path.join(top, "parameter_files", "gas-sphere-drag.prm"), prm, edits)
    run = subprocess.run(["mpirun", "-np", np, exe, prm], capture_output=True, text=True,
                         env=env)
    if run.returncode != 0:
        sys.exit(f"FAIL: the run failed\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
    series = os.path.join(edits["Simulation/Output directory"], "timeseries.csv")
    return read_numbers(series)


if "--series" in options:
    rows = read_numbers(options["--series"])
else:
    with tempfile.TemporaryDirectory() as out:
        rows = run_study(out)
if len(rows) < 20 or "force_hole1_x" not in rows[0]:
    sys.exit("FAIL: timeseries.csv has too few rows or no column force_hole1_x")
q = 0.5 * rho * u * u * math.pi * (D / 2) ** 2
t = [float(r["time"]) for r in rows]
cd = [float(r["force_hole1_x"]) / q for r in rows]
if not all(math.isfinite(c) for c in cd):
    sys.exit("FAIL: a drag value is not finite")


def mean(start, end):
    """Time average of C_D over [start, end] of the run (fractions)."""
    a, b = start * t[-1], end * t[-1]
    pts = [(x, c) for x, c in zip(t, cd) if a <= x <= b]
    area = sum((pts[i][0] - pts[i - 1][0]) * (pts[i][1] + pts[i - 1][1]) / 2
               for i in range(1, len(pts)))
    return area / (pts[-1][0] - pts[0][0])


if window_du is None:
    value, last, before = mean(0.8, 1.0), mean(0.9, 1.0), mean(0.8, 0.9)
    over, halves = "the last 20 %", "last 10 % against the 10 % before"
else:
    w = window_du * D / u / t[-1]  # the window as a fraction of the run
    if not 0 < w < 1:
        sys.exit(f"FAIL: the run ({t[-1] * u / D:.1f} D/U) is not longer than the "
                 f"window of {window_du} D/U")
    value, last, before = mean(1 - w, 1.0), mean(1 - w / 2, 1.0), mean(1 - w, 1 - w / 2)
    over = f"the last {window_du:g} D/U of {t[-1] * u / D:.1f}"
    halves = f"last {window_du / 2:g} D/U against the {window_du / 2:g} before"
bad = 0
for name, measured, reference, tol in (
        (f"C_D at M {mach}, Re 300 (mean over {over})", value, NAGATA[mach], tolerance),
        (f"settled: {halves}", last, before, 0.01)):
    deviation = measured / reference - 1
    ok = abs(deviation) <= tol
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {measured:.4f} vs {reference:.4f}, "
          f"relative {deviation:+.4f} (tolerance {tol:g})")
sys.exit(1 if bad else 0)
