#!/usr/bin/python3
"""check_partition.py RICOCHET STUDY RANKS   (coupled-collision-3d.prm)

The gas mesh split by cost (Gas/Partition, issue 35 item 5) on RANKS ranks,
the study run to 1 us:
- with Moving cell weight = 1 every cell weighs the same: the summed
  weights' imbalance must equal the cell counts' (gas_cells_per_rank_max /
  mean, 1e-12), and no second split happens (1e-12);
- with the default weight and Imbalance threshold = 1 (always split again):
  the split by count must be imbalanced (above 1.02: the particles' moving
  cells crowd the middle ranks; measured 1.047 on 4 ranks) and the split by
  weight below it and within 2 % of perfect (measured 1.010 on 8 ranks);
- the results do not depend on the split: the particles' velocities and
  the gas force on them equal the 1-rank run's within 1e-9 (relative)."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import finish, mpi_environment, recorder, write_study  # noqa: E402

if len(sys.argv) != 4:
    sys.exit(__doc__)
exe, study, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
results = []
check = recorder(results)
env = mpi_environment(OMPI_MCA_mpi_yield_when_idle="1")
KEYS = ("p0_final_vx", "p1_final_vx", "p0_final_vy",
        "gas_final_force_hole1_x", "gas_final_force_hole1_y")


def run(work, np, entries):
    prm = os.path.join(work, "study.prm")
    out = os.path.join(work, "out")
    write_study(study, prm, dict({"End time": "1e-6", "Output directory": out},
                                 **entries))
    r = subprocess.run(["mpirun", "-np", str(np), exe, prm], env=env,
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: the run on {np} rank(s) failed:\n{r.stdout[-3000:]}"
                 f"{r.stderr[-3000:]}")
    return json.load(open(os.path.join(out, "summary.json")))


with tempfile.TemporaryDirectory() as work:
    even = run(work, ranks, {"Gas/Partition/Moving cell weight": "1"})
    counts = even["gas_cells_per_rank_max"] / even["gas_cells_per_rank_mean"]
    check("weight 1: imbalance equals the cell counts'",
          even["gas_partition_imbalance_by_count"], counts, 1e-12)
    check("weight 1: no second split",
          even["gas_partition_imbalance"],
          even["gas_partition_imbalance_by_count"], 1e-12)
    weighted = run(work, ranks, {"Gas/Partition/Imbalance threshold": "1"})
    before = weighted["gas_partition_imbalance_by_count"]
    after = weighted["gas_partition_imbalance"]
    check("split by count is imbalanced (above 1.02)", float(before > 1.02),
          1, 0)
    check("split by weight: imbalance - 1 below 0.02", after - 1, 0, 0.02)
    check("split by weight improves on the count's", float(after < before),
          1, 0)
    one = run(work, 1, {})
    for key in KEYS:
        missing = [s for s in (one, weighted) if key not in s]
        if missing:
            print(f"FAIL {key}: not in summary.json")
            results.append(False)
            continue
        check(f"{key}: {ranks} ranks split by weight vs 1 rank, relative "
              "difference", abs(weighted[key] - one[key]) /
              max(abs(one[key]), 1e-300), 0, 1e-9)
finish(results)
