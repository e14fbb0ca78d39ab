#!/usr/bin/python3
"""check_solid_hdf5.py RICOCHET PRM RANKS [--set ENTRY=VALUE ...]

The particles' parallel HDF5/XDMF output (issue 35 item 4) read back and
checked against the run's in-memory state: the study PRM runs on RANKS
ranks with 'Field output format = vtu and hdf5' and a field output every
`Field output time interval` of simulated time (set by the caller).

- solid.xdmf lists as many output times as solid.pvd, one file for all
  ranks per time, the last at the end time, and the outputs by time
  follow the interval (consecutive times at least one interval apart but
  one step, none missing);
- the last HDF5 file has (degree + 1)^dim points per cell for every cell
  of the mesh (summary n_cells), each particle id present;
- every particle's extent along each axis from the file's points plus
  displacements (axisymmetric: across the axis, twice the largest
  radius) equals the in-memory final extents (summary
  p*_final_extent_*, from the nodes) to 1e-6 relative (deal.II stores
  single precision);
- with heat, each particle's largest temperature in the file equals the
  in-memory p*_final_max_temperature to 1e-6 relative.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import (boolean_checker, finish, mpi_environment,  # noqa: E402
                         read_entries, set_options, write_study)

exe, prm, ranks = sys.argv[1], sys.argv[2], sys.argv[3]
entries, _ = set_options(sys.argv[4:])
env = mpi_environment()
results = []
check = boolean_checker(results)


with tempfile.TemporaryDirectory() as tmp:
    study = os.path.join(tmp, "study.prm")
    write_study(prm, study, dict(entries, **{
        "Output directory": tmp, "Simulation/Field output interval": "0",
        "Simulation/Field output format": "vtu and hdf5"}))
    given = read_entries(study)
    period = float(given["Simulation/Field output time interval"])
    degree = int(given.get("Solid/Finite element degree", "1"))
    run = subprocess.run(["mpirun", "-np", ranks, exe, study],
                         capture_output=True, text=True, env=env)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        sys.exit("FAIL: ricochet failed")
    check("size estimate at start-up",
          re.search(r"field output: about [0-9.e+-]+ MB per output time",
                    run.stdout) is not None, "the log's line")
    summary = json.load(open(os.path.join(tmp, "summary.json")))
    xdmf = open(os.path.join(tmp, "solid.xdmf")).read()
    times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', xdmf)]
    files = re.findall(r"(solid_\d+\.h5):/nodes", xdmf)
    pvd = re.findall(r'timestep="([^"]+)"',
                     open(os.path.join(tmp, "solid.pvd")).read())
    end = summary["end_time"]
    h5_files = [f for f in os.listdir(tmp) if f.endswith(".h5")]
    check("output times", len(times) == len(pvd) == len(h5_files) and
          len(times) == len(set(files)) and len(times) >= 3,
          f"{len(times)} in solid.xdmf, {len(pvd)} in solid.pvd, "
          f"{len(h5_files)} .h5 files")
    check("last time", abs(times[-1] - end) <= 1e-12 * end,
          f"{times[-1]} vs end time {end}")
    # The start, one output after the first step reaching each multiple
    # k T <= end (k = 1..K), and the end unless it is one of those.
    K = int(end / period * (1 + 1e-12))
    multiple = abs(end / period - round(end / period)) < 1e-9
    expected = 1 + K + (0 if multiple else 1)
    late = [times[k] - k * period for k in range(1, min(K, len(times) - 1) + 1)]
    check("outputs by simulated time", len(times) == expected and
          all(0 <= s < 0.05 * period for s in late),
          f"{len(times)} outputs (expected {expected}), each after its "
          f"multiple of {period} by {max(late) if late else 0:.3g} s at most")
    h5 = h5py.File(os.path.join(tmp, files[-1]), "r")
    nodes = np.array(h5["nodes"])
    dim = int(summary["dimension"])
    u = np.array(h5["displacement"])[:, :dim]
    particle = np.array(h5["particle_id"])[:, 0]
    n_cells = int(summary["n_cells"])
    per_cell = (degree + 1) ** dim
    check("points", len(nodes) == n_cells * per_cell,
          f"{len(nodes)} in HDF5, {n_cells} cells x {per_cell}")
    n_particles = int(summary["n_particles"])
    present = sorted(set(int(round(p)) for p in particle))
    check("particle ids", present == list(range(n_particles)), f"{present}")
    x = nodes[:, :dim] + u
    worst = 0.0
    for p in range(n_particles):
        mine = x[np.abs(particle - p) < 0.5]
        for d, axis in enumerate("xyz"[:dim]):
            key = f"p{p}_final_extent_{axis}"
            if key not in summary:
                sys.exit(f"FAIL: summary.json has no {key}")
            extent = mine[:, d].max() - mine[:, d].min()
            if d == 1 and summary.get("axisymmetric") == 1:
                # A body of revolution: its diameter across the axis.
                extent = 2 * mine[:, d].max()
            worst = max(worst, abs(extent / summary[key] - 1))
    check("extents from the file vs in memory", worst <= 1e-6,
          f"largest relative difference {worst:.2e} (tolerance 1e-6)")
    if "temperature" in h5:
        temperature = np.array(h5["temperature"])[:, 0]
        worst = 0.0
        for p in range(n_particles):
            peak = temperature[np.abs(particle - p) < 0.5].max()
            worst = max(worst, abs(peak / summary[f"p{p}_final_max_temperature"]
                                   - 1))
        check("largest temperature from the file vs in memory", worst <= 1e-6,
              f"largest relative difference {worst:.2e} (tolerance 1e-6)")
finish(results)
