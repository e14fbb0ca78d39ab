#!/usr/bin/env bash
# compare_ranks.sh RICOCHET PRM NP [TOLERANCE [--scale PREFIX=VALUE ...]]
# Runs the study on 1 and on NP MPI ranks and compares timeseries.csv: every
# column within TOLERANCE (default 1e-9) of its largest magnitude
# (tests/compare_csv.py; NaN, a missing column or row fail).
set -u
exe=$1; prm=$2; np=$3; tolerance=${4:-1e-9}
shift $(( $# < 4 ? $# : 4 ))
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/one" "$dir/many"
(cd "$dir/one" && mpirun -np 1 "$exe" "$prm" > log 2>&1) || { cat "$dir/one/log"; exit 1; }
(cd "$dir/many" && mpirun -np "$np" "$exe" "$prm" > log 2>&1) || { cat "$dir/many/log"; exit 1; }
cat "$dir/many/log"
one=$(find "$dir/one" -name timeseries.csv | head -1)
many=$(find "$dir/many" -name timeseries.csv | head -1)
rows=$(wc -l < "$one")
[ "$rows" -gt 5 ] || { echo "FAIL: only $rows rows in the time series"; exit 1; }
/usr/bin/python3 "$top/tests/compare_csv.py" "$one" "$many" "$tolerance" "$@"
