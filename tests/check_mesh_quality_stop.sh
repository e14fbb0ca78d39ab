#!/usr/bin/env bash
# check_mesh_quality_stop.sh RICOCHET PRM
# The moving-mesh quality monitor (issue 14): PRM (the oscillating cylinder,
# parameter_files/gas-oscillating-cylinder.prm) with a translation of
# 2.5 cm, which squeezes the blend zone (1.5 to 4 cm) flat, must stop with a
# non-zero exit code and a message naming the cell, its scaled Jacobian,
# the time and the limits, after writing the last good state (failure.txt,
# cells.csv, gas fields). The same study with its own 2 mm completes (its
# worst scaled Jacobian is printed in summary.json).
set -u
exe=$1; prm=$2
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" study.prm \
  "s/set Translation = 0.002 \* sin/set Translation = 0.025 * sin/; s|set Output directory = .*|set Output directory = out|" || exit 1
mpirun -np 2 "$exe" study.prm > log 2>&1 && { cat log; echo "FAIL: the degenerating mesh did not stop the run"; exit 1; }
grep -q "moving gas mesh degenerates at t = .* the cell at (.*) would reach a scaled Jacobian of .*Minimum scaled Jacobian 0.1.*last good one" log ||
  { cat log; echo "FAIL: no clear message"; exit 1; }
for f in failure.txt cells.csv gas.pvd; do
  [ -s "out/$f" ] || { echo "FAIL: out/$f of the last good state missing"; exit 1; }
done
grep "degenerates" log | head -1
echo "PASS: the run stopped with exit code != 0, the message and the last good state"
