#!/usr/bin/env bash
# check_extreme_impact.sh RICOCHET TEMPLATE
# Stability at the extremes (issue 5): the coarse elastic-plastic head-on
# collision (tests/inputs/rebound_3d_j2.prm) at 500 m/s per particle.
#  1. Default settings (the time step follows the crushed cells of the
#     contact zone down to 0.72 of the initial one): completes; energy
#     balance error below 1e-3 (measured 6.1e-4), momentum conserved, no
#     instability flagged, rebound ratio below the 150 m/s value (measured
#     0.0775; 0.0774 with half the step: converged).
#  2. Time step update interval = 0 (the step of the undeformed mesh
#     throughout) and no normal contact damping (whose step bound, 0.64 of
#     the undamped one, leaves enough margin for the crushed cells): unstable,
#     the scheme creates 12.5 % of the initial energy by t = 1.9 us. The run must stop with a non-zero exit code and a
#     message that says what happened, when and what to change, after
#     writing the failed state (failure.txt, timeseries.csv, solid_*.vtu).
#  3. Poisson's ratio 0.49 (nearly incompressible; mean dilatation): completes,
#     energy balance error below 1e-3 (measured 4.8e-4), rebound 0.072.
#  4. No hardening (elastic-perfectly plastic): an element of the contact
#     zone inverts at t = 0.83 us; the run stops naming the element, its
#     particle, reference position, det F and the time.
#  5. Very high hardening (H = 200 GPa = E): completes, no instability
#     flagged, energy balance error below 2e-3 (measured 1.27e-3, rebound
#     ratio 0.665). Until the stable step was found on the globally stiffest
#     cells (session 6) the step here was too large and the run created 6 %
#     of the initial energy by t = 1.06 us.
set -u
exe=$1; template=$2
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/stable" "$dir/unstable"
/usr/bin/python3 "$top/tests/edit_prm.py" "$template" "$dir/stable/study.prm" "s/SPEED/500/g" || exit 1
/usr/bin/python3 "$top/tests/edit_prm.py" "$template" "$dir/unstable/study.prm" "s/SPEED/500/g; s/  set Time step safety factor = 0.8/  set Time step safety factor = 0.8\n  set Time step update interval = 0/; s/subsection Contact/subsection Contact\n  set Normal damping ratio = 0/" || exit 1
(cd "$dir/stable" && mpirun -np 2 "$exe" study.prm > log 2>&1) || { cat "$dir/stable/log"; echo "FAIL: the stable run failed"; exit 1; }
grep -v "^  step" "$dir/stable/log" | tail -4
/usr/bin/python3 - "$dir/stable/output/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
m = (s["p0_mass"] * (s["p0_final_vx"] - s["p0_initial_vx"]) +
     s["p1_mass"] * (s["p1_final_vx"] - s["p1_initial_vx"]))
checks = [("energy balance error (< 1e-3)", s["energy_balance_error_max"] < 1e-3, s["energy_balance_error_max"]),
          ("no instability flagged", s["instability_detected"] == 0, s["instability_detected"]),
          ("momentum / (m v) < 1e-12", abs(m) / (s["p0_mass"] * 500) < 1e-12, abs(m) / (s["p0_mass"] * 500)),
          ("rebound ratio < 0.1647 (the 150 m/s value)", s["pair0_1_normal_rebound_ratio"] < 0.1647, s["pair0_1_normal_rebound_ratio"])]
bad = 0
for name, ok, value in checks:
    print(("PASS " if ok else "FAIL ") + f"{name}: measured {value:.4g}")
    bad += not ok
sys.exit(bad)
PY
(cd "$dir/unstable" && mpirun -np 2 "$exe" study.prm > log 2>&1) && { echo "FAIL: the unstable run did not stop"; exit 1; }
grep -q "became unstable at step .*created.*Reduce 'Time step safety factor'.*Time step update interval" "$dir/unstable/log" ||
  { cat "$dir/unstable/log"; echo "FAIL: no clear message"; exit 1; }
for f in failure.txt timeseries.csv solid_0000.pvtu; do
  [ -s "$dir/unstable/output/$f" ] || { echo "FAIL: $f of the failed state missing"; exit 1; }
done
grep "became unstable" "$dir/unstable/log"
echo "PASS: the unstable run stopped with exit code != 0, the message and the failed state"

# 3.-5.: Poisson's ratio 0.49, no hardening, very high hardening.
run_variant () { # name sed-edit
  mkdir -p "$dir/$1"
  /usr/bin/python3 "$top/tests/edit_prm.py" "$template" "$dir/$1/study.prm" "s/SPEED/500/g" "$2" || exit 1
  (cd "$dir/$1" && mpirun -np 2 "$exe" study.prm > log 2>&1)
}
run_variant nu049 "s/Poisson's ratio = 0.3/Poisson's ratio = 0.49/" ||
  { cat "$dir/nu049/log"; echo "FAIL: the nu = 0.49 run failed"; exit 1; }
/usr/bin/python3 - "$dir/nu049/output/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
error = s["energy_balance_error_max"]
print(("PASS" if error < 1e-3 else "FAIL") + f" nu = 0.49: energy balance error {error:.3g} (< 1e-3), "
      f"rebound ratio {s['pair0_1_normal_rebound_ratio']:.4f}")
sys.exit(error >= 1e-3 or s["instability_detected"] != 0)
PY
run_variant perfectly_plastic "s/Hardening modulus = 2e9/Hardening modulus = 0/" &&
  { echo "FAIL: the perfectly plastic run at 500 m/s was expected to stop (inverted element)"; exit 1; }
grep -q "lost stability at step .*t = .*element .* of particle .* at reference position .*has det F = .*(inverted)" "$dir/perfectly_plastic/log" ||
  { cat "$dir/perfectly_plastic/log"; echo "FAIL: no message naming the inverted element"; exit 1; }
[ -s "$dir/perfectly_plastic/output/failure.txt" ] || { echo "FAIL: failure.txt missing"; exit 1; }
grep -m1 "lost stability" "$dir/perfectly_plastic/log"
run_variant stiff_hardening "s/Hardening modulus = 2e9/Hardening modulus = 200e9/" ||
  { cat "$dir/stiff_hardening/log"; echo "FAIL: the H = 200 GPa run failed"; exit 1; }
/usr/bin/python3 - "$dir/stiff_hardening/output/summary.json" <<'PY' || exit 1
import json, sys
s = json.load(open(sys.argv[1]))
error = s["energy_balance_error_max"]
ok = error < 2e-3 and s["instability_detected"] == 0
print(("PASS" if ok else "FAIL") + f" H = 200 GPa: energy balance error {error:.3g} (< 2e-3), "
      f"no instability flagged, rebound ratio {s['pair0_1_normal_rebound_ratio']:.4f}")
sys.exit(not ok)
PY
echo "PASS: nu = 0.49 and H = 200 GPa complete; no hardening stops with its message and failed state"
