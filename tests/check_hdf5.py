#!/usr/bin/python3
"""check_hdf5.py RICOCHET PRM

Runs the gas study PRM on 2 ranks with 'Field output format = vtu and
hdf5' and checks the parallel HDF5/XDMF output against the run's other
outputs: gas.xdmf lists as many times as gas.pvd, the last at the end time;
in the last HDF5 file every cell's density, pressure and velocity (cell
data: the same at each of its vertices) equal those of cells.csv at the
cell's centroid to 1e-6 of the field's scale, for every cell of the mesh
(deal.II stores patch data in single precision: measured 5e-8).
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
from check_tools import read_numbers, write_study  # noqa: E402

exe, prm = sys.argv[1:3]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
failed = 0


def check(name, ok, detail):
    global failed
    failed += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {detail}")


with tempfile.TemporaryDirectory() as tmp:
    study = os.path.join(tmp, "study.prm")
    write_study(prm, study, {"Output directory": tmp, "Field output interval": "25",
                             "Field output format": "vtu and hdf5"})
    run = subprocess.run(["mpirun", "-np", "2", exe, study], capture_output=True,
                         text=True, env=env)
    if run.returncode != 0:
        print(run.stdout, run.stderr)
        sys.exit("FAIL: ricochet failed")
    xdmf = open(os.path.join(tmp, "gas.xdmf")).read()
    times = [float(t) for t in re.findall(r'<Time Value="([^"]+)"', xdmf)]
    files = re.findall(r"(gas_\d+\.h5):/nodes", xdmf)
    pvd = re.findall(r'timestep="([^"]+)"', open(os.path.join(tmp, "gas.pvd")).read())
    end = json.load(open(os.path.join(tmp, "summary.json")))["end_time"]
    check("time steps", len(times) == len(pvd) and len(times) > 2,
          f"{len(times)} in gas.xdmf, {len(pvd)} in gas.pvd")
    check("last time", abs(times[-1] - end) <= 1e-12 * end,
          f"{times[-1]} vs end time {end}")
    h5 = h5py.File(os.path.join(tmp, files[-1]), "r")
    nodes, cells = np.array(h5["nodes"]), np.array(h5["cells"], dtype=int)
    rows = read_numbers(os.path.join(tmp, "cells.csv"))
    dim = nodes.shape[1]
    axes = "xyz"[:dim]
    reference = {tuple(round(float(r[a]), 9) for a in axes): r for r in rows}
    check("cells", len(cells) == len(rows), f"{len(cells)} in HDF5, {len(rows)} in cells.csv")
    for field, column in [("density", "rho"), ("pressure", "p")] + \
            [(f"velocity_{a}", f"u{a}") for a in axes]:
        values = np.array(h5[field])[:, 0]
        scale = max(abs(float(r[column])) for r in rows) or 1.0
        worst = 0.0
        for cell in cells:
            centre = tuple(round(v, 9) for v in nodes[cell].mean(axis=0))
            own = values[cell]
            worst = max(worst, (own.max() - own.min()) / scale,
                        abs(own[0] - float(reference[centre][column])) / scale)
        check(field, worst <= 1e-6,
              f"largest difference to cells.csv {worst:.2e} of its scale (tolerance 1e-6)")
sys.exit(1 if failed else 0)
