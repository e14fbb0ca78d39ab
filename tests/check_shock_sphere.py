#!/usr/bin/python3
"""check_shock_sphere.py [--axisymmetric] [--limiter L] RICOCHET NP REFINEMENT MACH
                        [MACH ...]
(issue 15)

A planar shock of each Mach number passes a fixed sphere
(parameter_files/gas-shock-sphere.prm with the Rankine-Hugoniot state
behind the shock, air at 1 bar and 300 K ahead, gas Global refinement
REFINEMENT, run on NP ranks). The unsteady drag coefficient C_D(t) =
F_x / (1/2 rho_2 u_2^2 pi R^2) (post-shock dynamic pressure) must peak
within 10 % of the inviscid value of Mehta et al. 2016
(shared/references/coupling.md: 7.49, 3.72, 2.34, 1.71, 1.44 at Mach 1.22,
1.5, 2, 3, 6), at t / tau within 0.1 of theirs (t = 0 when the shock meets
the nose, tau = D / W_s; their times are read from a figure). A failed
run, a missing column or a NaN fails.

--axisymmetric: the same study in the meridian plane (Dimension 2,
Two-dimensional model = axisymmetric, the sphere a half hole on the axis
y = 0, a symmetry boundary; the channel a cylinder of radius 4 R, whose
walls' reflections return after the peak). The force is the whole
sphere's (ring areas), so C_D is computed the same way.

--limiter L: Gas/Limiter (default: the input's, i.e. the code's default).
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

MEHTA = {1.22: (7.49, 0.36), 1.5: (3.72, 0.35), 2.0: (2.34, 0.34), 3.0: (1.71, 0.38),
         6.0: (1.44, 0.34)}
args = sys.argv[1:]
axisymmetric = args[:1] == ["--axisymmetric"]
if axisymmetric:
    args = args[1:]
limiter = None
if args[:1] == ["--limiter"]:
    limiter, args = args[1], args[2:]
exe, np, refinement = args[0], args[1], args[2]
machs = [float(m) for m in args[3:]]
if not machs:
    sys.exit("FAIL: no Mach number given")
GAMMA, GAS_CONSTANT, P1, T1 = 1.4, 287.05, 1e5, 300.
R, NOSE, START = 0.01, -0.01, -0.012  # sphere radius, nose, initial shock [m]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
bad = 0
for mach in machs:
    if mach not in MEHTA:
        sys.exit(f"FAIL: no reference at Mach {mach} (have {sorted(MEHTA)})")
    # Rankine-Hugoniot: the state behind a shock moving at W into rest.
    rho1 = P1 / (GAS_CONSTANT * T1)
    w = mach * math.sqrt(GAMMA * P1 / rho1)
    p2 = P1 * (1 + 2 * GAMMA / (GAMMA + 1) * (mach ** 2 - 1))
    rho2 = rho1 * (GAMMA + 1) * mach ** 2 / ((GAMMA - 1) * mach ** 2 + 2)
    u2 = w * (1 - rho1 / rho2)
    tau = 2 * R / w
    t_nose = (NOSE - START) / w
    with tempfile.TemporaryDirectory() as out:
        prm = os.path.join(out, "study.prm")
        entries = {
            "Gas/Global refinement": refinement,
            "Gas/Initial density": f"if(x < {START}, {rho2!r}, {rho1!r})",
            "Gas/Initial velocity": f"if(x < {START}, {u2!r}, 0); 0; 0",
            "Gas/Initial pressure": f"if(x < {START}, {p2!r}, {P1!r})",
            "Simulation/End time": t_nose + 1.2 * tau,
            "Simulation/Output directory": os.path.join(out, "output"),
            "Gas/Limiter": limiter,
        }
        if axisymmetric:
            entries.update({
                "Simulation/Dimension": 2,
                "Simulation/Two-dimensional model": "axisymmetric",
                "Gas/Hole centers": "0, 0",
                "Gas/Lower corner": "-0.06, 0",
                "Gas/Upper corner": "0.1, 0.02",
                "Gas/Initial velocity": f"if(x < {START}, {u2!r}, 0); 0",
                "Gas/Boundary bottom/Type": "symmetry",
            })
        write_study(os.path.join(top, "parameter_files", "gas-shock-sphere.prm"), prm,
                    entries)
        run = subprocess.run(["mpirun", "-np", np, exe, prm], capture_output=True,
                             text=True, env=env)
        if run.returncode != 0:
            sys.exit(f"FAIL: Mach {mach}: the run failed\n{run.stdout[-2000:]}{run.stderr[-2000:]}")
        rows = read_numbers(os.path.join(out, "output", "timeseries.csv"))
    if not rows or "force_hole1_x" not in rows[0]:
        sys.exit(f"FAIL: Mach {mach}: timeseries.csv has no column force_hole1_x")
    q = 0.5 * rho2 * u2 ** 2 * math.pi * R ** 2
    history = [((float(r["time"]) - t_nose) / tau, float(r["force_hole1_x"]) / q) for r in rows]
    if not all(math.isfinite(c) for _, c in history):
        sys.exit(f"FAIL: Mach {mach}: a drag value is not finite")
    t_peak, peak = max(history, key=lambda h: h[1])
    ref_peak, ref_time = MEHTA[mach]
    for name, value, ref, ok in (
            ("peak C_D", peak, ref_peak, abs(peak / ref_peak - 1) <= 0.1),
            ("time of the peak t/tau", t_peak, ref_time, abs(t_peak - ref_time) <= 0.1)):
        bad += not ok
        print(f"{'PASS' if ok else 'FAIL'} Mach {mach} {name}: {value:.4f} vs Mehta et al. "
              f"{ref} ({'10 %' if name == 'peak C_D' else '0.1'} tolerance)")
sys.exit(1 if bad else 0)
