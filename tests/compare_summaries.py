#!/usr/bin/python3
"""compare_summaries.py RICOCHET PRM NP TOLERANCE [--set ENTRY=VALUE ...] KEY [KEY ...]

Runs the study PRM (its entries changed by the --set options) on 1 and on
NP MPI ranks and asserts that every KEY of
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import mpi_environment, write_study  # noqa: E402

if len(sys.argv) < 6:
    sys.exit(__doc__)
exe, prm, np, tolerance = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
rest, entries, keys = sys.argv[5:], {}, []
while rest:
    word = rest.pop(0)
    if word == "--set":
        key, value = rest.pop(0).split("=", 1)
        entries[key] = value
    else:
        keys.append(word)
if not keys:
    sys.exit("FAIL: no summary key to compare")
# (yield when idle: more ranks than cores wait without spinning.)
env = mpi_environment(OMPI_MCA_mpi_yield_when_idle="1")
summaries = {}
with tempfile.TemporaryDirectory() as tmp:
    if entries:
        study = os.path.join(tmp, "study.prm")
        write_study(prm, study, entries)
        prm = study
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
