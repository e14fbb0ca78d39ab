#!/usr/bin/env bash
# check_locking.sh RICOCHET PRM  (parameter_files/plastic-upsetting.prm)
# Plane-strain upsetting of a perfectly plastic block between rough walls,
# three times: Q1 with mean dilatation (the default for plastic Q1), Q1
# without it, and Q2 (the reference, no treatment). Passes when the Q1 force
# with mean dilatation is within 2 % of Q2 at the end (measured -1.3 %) and
# the Q1 force without it is at least 10 % too high (measured +20.5 %:
# locking).
set -u
exe=$1; prm=$2
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
run () { # name degree mean-dilatation
  mkdir -p "$dir/$1"
  /usr/bin/python3 "$top/tests/edit_prm.py" "$prm" "$dir/$1/study.prm" \
      "$([ "$2" = 1 ] || echo "s/Finite element degree = 1/Finite element degree = $2/")" \
      "s/  set Mass damping = 2e6/  set Mass damping = 2e6\n  set Mean dilatation = $3/" \
      "s|Output directory = output/plastic-upsetting|Output directory = $dir/$1/out|" || exit 1
  mpirun -np 1 "$exe" "$dir/$1/study.prm" > "$dir/$1/log" 2>&1 || { cat "$dir/$1/log"; exit 1; }
}
run q1_md 1 auto; run q1_plain 1 off; run q2 2 off
/usr/bin/python3 - "$dir" <<'PY'
import csv, os, sys
d = sys.argv[1]
def force(name):
    rows = list(csv.DictReader(open(f"{d}/{name}/out/timeseries.csv")))
    return float(rows[-1]["wall0_p0_normal_force"])
q1_md, q1_plain, q2 = force("q1_md"), force("q1_plain"), force("q2")
print(f"wall force at 4 % compression [kN/m]: Q1+MD {q1_md/1e3:.2f}, Q1 {q1_plain/1e3:.2f}, Q2 {q2/1e3:.2f}")
failed = 0
ok = abs(q1_md / q2 - 1) <= 0.02
failed += not ok
print(f"{'PASS' if ok else 'FAIL'} Q1 with mean dilatation / Q2 - 1: measured {q1_md / q2 - 1:.4g}, tolerance 0.02")
ok = q1_plain / q2 - 1 >= 0.1
failed += not ok
print(f"{'PASS' if ok else 'FAIL'} Q1 without mean dilatation / Q2 - 1 (locking): measured {q1_plain / q2 - 1:.4g}, must be >= 0.1")
sys.exit(1 if failed else 0)
PY
