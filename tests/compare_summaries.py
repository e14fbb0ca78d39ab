#!/usr/bin/python3
"""compare_summaries.py RICOCHET PRM NP TOLERANCE KEY [KEY ...]

Runs the study PRM on 1 and on NP MPI ranks and asserts that every KEY of
summary.json agrees within the relative TOLERANCE (a missing key or a value
that is not finite fails). For results that are not bit-identical across
partitions (sums over ranks in another order), this states what does
hold."""
import json
import math
import os
import subprocess
import sys
import tempfile

exe, prm, np, tolerance = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
keys = sys.argv[5:]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
summaries = {}
with tempfile.TemporaryDirectory() as tmp:
    for n in ("1", np):
        directory = os.path.join(tmp, n)
        os.makedirs(directory)
        r = subprocess.run(["mpirun", "-np", n, exe, prm], cwd=directory, env=env,
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL: ricochet failed on {n} rank(s):\n{r.stdout}{r.stderr}")
        found = [os.path.join(d, "summary.json") for d, _, f in os.walk(directory)
                 if "summary.json" in f]
        if len(found) != 1:
            sys.exit(f"FAIL: {len(found)} summary.json files on {n} rank(s)")
        summaries[n] = json.load(open(found[0]))
bad = 0
for key in keys:
    a, b = summaries["1"].get(key), summaries[np].get(key)
    if a is None or b is None or not (math.isfinite(a) and math.isfinite(b)):
        bad += 1
        print(f"FAIL {key}: {a} on 1 rank, {b} on {np}")
        continue
    deviation = abs(b / a - 1) if a != 0 else abs(b)
    ok = deviation <= tolerance
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {key}: {a:.9g} on 1 rank, {b:.9g} on {np}, "
          f"relative {deviation:.2e} (tolerance {tolerance:g})")
sys.exit(1 if bad else 0)
