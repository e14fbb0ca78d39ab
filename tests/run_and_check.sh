#!/usr/bin/env bash
# run_and_check.sh RICOCHET PRM NP CHECKER [SED_EDIT [CHECKER_ARGS...]]
# Runs the study on NP ranks in a scratch folder, then CHECKER (a Python
# script) on its output directory; passes when the checker does. SED_EDIT,
# when given, is applied to a copy of PRM first (a variant of a study);
# CHECKER_ARGS go to the checker after the output directory. Each command
# of SED_EDIT must change the file (tests/edit_prm.py).
set -u
exe=$1; prm=$2; np=$3; checker=$4; edit=${5:-}
shift 4; [ $# -gt 0 ] && shift
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" study.prm "$edit" || exit 1
mpirun -np "$np" "$exe" study.prm > log 2>&1 || { cat log; exit 1; }
grep -v "^  step" log
out=$(find "$dir" -name summary.json -printf '%h\n' | head -1)
RICOCHET_LOG="$dir/log" /usr/bin/python3 "$checker" "$out" "$@"
