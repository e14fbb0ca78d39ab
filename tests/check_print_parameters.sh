#!/usr/bin/env bash
# check_print_parameters.sh RICOCHET
# The round trip a new user makes: `ricochet --print-parameters > all.prm`,
# edit, run. Passes when the printout passes --check as it stands, and when
# a copy with a short End time runs and reports a sphere at rest that stays
# at rest (kinetic energy 0, energy balance error 0).
set -u
exe=$1
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
"$exe" --print-parameters > all.prm || { echo "FAIL: --print-parameters exit code"; exit 1; }
"$exe" --check all.prm || { echo "FAIL: the printout is not a valid study"; exit 1; }
/usr/bin/python3 "$top/tests/edit_prm.py" all.prm run.prm \
  "s/set End time = 1e-6/set End time = 2e-8/; s#set Output directory = output#set Output directory = out#" || exit 1
"$exe" run.prm > log 2>&1 || { cat log; echo "FAIL: the edited printout does not run"; exit 1; }
/usr/bin/python3 - out/summary.json <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
checks = [("final kinetic energy [J]", s["p0_final_kinetic_energy"], 0.0),
          ("energy balance error", s["energy_balance_error_max"], 0.0)]
bad = 0
for name, value, limit in checks:
    ok = math.isfinite(value) and abs(value) <= limit
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: {value:.3g} (must be {limit})")
sys.exit(bad)
PY
