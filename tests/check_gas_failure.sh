#!/usr/bin/env bash
# check_gas_failure.sh RICOCHET PRM
# The gas's failure report (issue 16 item 5): PRM (the piston,
# parameter_files/gas-piston.prm) as a one-row channel whose mesh is
# stretched at up to 40,000 m/s (x / 0.1 * 20000 t, ramped over 10 us: the
# gas, 347 m/s sound speed, cannot follow and thins to near vacuum) must
# stop with a non-zero exit code and a message that names the step, the
# cell, its state, the boundaries it touches and how fast its faces move,
# after writing the failed state (failure.txt with the message, cells.csv,
# the fields), with Gas/Positivity retries = 0 and the Barth–Jespersen
# limiter. With the default retries (the troubled cells of a failed step
# at first order) the same case must complete, report the retried steps
# and keep the gas mass to 1e-12 (a closed, stretched box). (Without
# retries order 2 with Barth–Jespersen fails here at CFL 0.5 and 0.25;
# Order 1 completes: doc/validation.md.) With the default limiter
# (characteristic) the case must complete with the mass kept to 1e-12:
# it needs no retry (measured: 0 retried steps; superbee on the entropy
# wave of the expansion collapsed the step before the contact switch).
set -u
exe=$1; prm=$2
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" study.prm \
  "s/^subsection Gas$/subsection Gas\n  set Positivity retries = 0\n  set Limiter = barth-jespersen/; s/set Subdivisions = 200, 4/set Subdivisions = 200, 1/; s/set Upper corner = 0.1, 0.002/set Upper corner = 0.1, 0.0005/; s|set Displacement = .*|set Displacement = x / 0.1 * 20000 * t * (t < 1e-5 ? t / 1e-5 : 1); 0|; s/set End time = 2e-4/set End time = 2e-5/; s|set Output directory = .*|set Output directory = out|" || exit 1
"$exe" study.prm > log 2>&1 && { cat log; echo "FAIL: the run did not stop"; exit 1; }
grep -E -q "lost positivity at step [0-9]+, t = [0-9.e+-]+ s: cell at \(.*\) has rho = [0-9.e+-]+, p = -[0-9.e+-]+; it touches the boundary bottom \(slip wall\), top \(slip wall\); its faces move at up to [0-9.e+]+ m/s.*The mesh moves" log ||
  { cat log; echo "FAIL: the message does not name the step, cell, state, boundaries and face speed"; exit 1; }
grep -q "lost positivity" out/failure.txt || { echo "FAIL: failure.txt lacks the message"; exit 1; }
for f in failure.txt cells.csv gas.pvd; do
  [ -s "out/$f" ] || { echo "FAIL: out/$f of the failed state missing"; exit 1; }
done
grep -o "lost positivity.*m/s" log | head -1
sed -i '/set Positivity retries = 0/d' study.prm; rm -rf out
"$exe" study.prm > log 2>&1 || { cat log; echo "FAIL: with positivity retries the run did not complete"; exit 1; }
grep -E -q "[1-9][0-9]* step.s. lost positivity and were taken again with [1-9][0-9]* cell.s. at first order" log ||
  { cat log; echo "FAIL: the retried steps are not reported"; exit 1; }
/usr/bin/python3 - out/summary.json <<'PY' || exit 1
import json, math, sys
s = json.load(open(sys.argv[1]))
m, r = s["max_relative_mass_change"], s["first_order_retries"]
ok = math.isfinite(m) and m <= 1e-12 and r >= 1
print(f"{'PASS' if ok else 'FAIL'} with retries: {r:.0f} steps retried, mass change {m:.2e} (<= 1e-12)")
sys.exit(0 if ok else 1)
PY
sed -i '/set Limiter = barth-jespersen/d' study.prm; rm -rf out
"$exe" study.prm > log 2>&1 || { cat log; echo "FAIL: with the characteristic limiter the run did not complete"; exit 1; }
/usr/bin/python3 - out/summary.json <<'PY' || exit 1
import json, math, sys
s = json.load(open(sys.argv[1]))
m, r = s["max_relative_mass_change"], s["first_order_retries"]
ok = math.isfinite(m) and m <= 1e-12
print(f"{'PASS' if ok else 'FAIL'} characteristic limiter: {r:.0f} steps retried, mass change {m:.2e} (<= 1e-12)")
sys.exit(0 if ok else 1)
PY
echo "PASS: the run stopped with exit code != 0, the message and the failed state; with retries it completed, and with the default limiter"
