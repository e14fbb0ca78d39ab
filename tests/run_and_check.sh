#!/usr/bin/env bash
# run_and_check.sh RICOCHET PRM NP CHECKER
# Runs the study on NP ranks in a scratch folder, then CHECKER (a Python
# script) on its output directory; passes when the checker does.
set -u
exe=$1; prm=$2; np=$3; checker=$4
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
mpirun -np "$np" "$exe" "$prm" > log 2>&1 || { cat log; exit 1; }
grep -v "^  step" log
out=$(find "$dir" -name summary.json -printf '%h\n' | head -1)
/usr/bin/python3 "$checker" "$out"
