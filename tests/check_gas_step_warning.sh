#!/usr/bin/env bash
# check_gas_step_warning.sh RICOCHET PRM
# The warning of a collapsing gas step (issue 16 item 5): PRM (Toro's 123
# problem, parameter_files/gas-123.prm) with the two halves pulled apart at
# +-40 (sound speed 0.75: a near vacuum at x = 0.5) and a viscosity of
# 1e-2 (Navier-Stokes, whose step limit h^2 / (2 dim nu), nu ~ mu / rho,
# shrinks with the density) must finish, having warned once that the step
# fell below 1e-2 of the first, naming the limiting cell near x = 0.5, its
# density (below 0.05) and the viscous limit as the cause. The vacuum of
# the extremes set (+-10, inviscid: the acoustic limit only, the step
# changes but does not collapse) must give no warning. (Inviscid at +-40
# the second-order update loses positivity at step 27: doc/validation.md.)
set -u
exe=$1; prm=$2
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
cd "$dir"
edit="s/set Initial velocity = x < 0.5 ? -2 : 2; 0/set Initial velocity = x < 0.5 ? -40 : 40; 0/; s/set End time = 0.15/set End time = 0.025/; s|set Output directory = .*|set Output directory = out|"
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" inviscid.prm \
  "${edit//-40 : 40/-10 : 10}" || exit 1
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" viscous.prm \
  "$edit; s/set Initial pressure = 0.4/set Initial pressure = 0.4\\n  set Viscosity = 1e-2/" || exit 1
"$exe" viscous.prm > log 2>&1 || { cat log; echo "FAIL: the viscous run did not finish"; exit 1; }
line=$(grep "WARNING: the gas step fell" log)
[ "$(grep -c "WARNING: the gas step fell" log)" = 1 ] || { cat log; echo "FAIL: not exactly one step warning"; exit 1; }
echo "$line"
echo "$line" | grep -E -q "below 1e-2 of the first step .* the step is set at \(0\.(4[5-9]|5[0-4])[0-9]*, [0-9.e-]+\): rho = [0-9.e+-]+,.*viscous step h\^2/\(2 dim nu\) = .*: the viscous limit, which grows as 1/rho" ||
  { echo "FAIL: the warning does not name the cell near x = 0.5 and the viscous limit"; exit 1; }
rho=$(echo "$line" | sed -n 's/.*: rho = \([0-9.e+-]*\),.*/\1/p')
/usr/bin/python3 -c "import sys; r = float('$rho'); sys.exit(0 if 0 < r < 0.05 else 1)" ||
  { echo "FAIL: the limiting cell's density $rho is not a near vacuum (< 0.05)"; exit 1; }
rm -rf out
"$exe" inviscid.prm > log 2>&1 || { cat log; echo "FAIL: the inviscid run did not finish"; exit 1; }
grep -q "WARNING: the gas step fell" log && { grep WARNING log; echo "FAIL: the inviscid run warned"; exit 1; }
echo "PASS: one warning naming the near-vacuum cell (rho = $rho) and the viscous limit; none inviscid"
