#!/usr/bin/env bash
# rebound_regression.sh RICOCHET TEMPLATE REFERENCE NP [TOLERANCE|update]
# Runs the head-on collision TEMPLATE (a .prm with the placeholder SPEED) at
# 50, 100 and 150 m/s per particle on NP ranks, writes a table of the
# collision results and compares it with REFERENCE by numdiff: every number
# within the relative TOLERANCE (default 1e-6: in 3D, round-off differences
# between rank counts stay ~1e-12, and any change of the physics moves these
# numbers by far more). With "update" it rewrites REFERENCE instead (after a
# deliberate change).
set -u
exe=$1; template=$2; reference=$3; np=$4; mode=${5:-1e-6}
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
table="$dir/table.txt"
echo "# speed[m/s] normal_rebound_ratio speed_rebound_ratio peak_force_filtered[N] contact_duration[s]" > "$table"
for speed in 50 100 150; do
  mkdir -p "$dir/$speed"
  /usr/bin/python3 "$top/tests/edit_prm.py" "$template" "$dir/$speed/study.prm" "s/SPEED/$speed/g" || exit 1
  (cd "$dir/$speed" && mpirun -np "$np" "$exe" study.prm > log 2>&1) ||
    { cat "$dir/$speed/log"; exit 1; }
  /usr/bin/python3 - "$dir/$speed/output/summary.json" "$speed" >> "$table" <<'PY' || exit 1
import json, math, sys
s = json.load(open(sys.argv[1]))
keys = ("pair0_1_normal_rebound_ratio", "p0_rebound_ratio",
        "pair0_1_peak_normal_force_filtered", "pair0_1_contact_duration")
if not all(math.isfinite(s[k]) for k in keys):
    sys.exit("FAIL: not finite: " + ", ".join(f"{k} = {s[k]}" for k in keys))
if s["pair0_1_in_contact_at_end"]:
    sys.exit("FAIL: the particles still touch at the end time at %s m/s" % sys.argv[2])
print(sys.argv[2], *("%.9e" % s[k] for k in keys))
PY
done
cat "$table"
if [ "$mode" = update ]; then cp "$table" "$reference"; echo "updated $reference"; exit 0; fi
numdiff -q -r "$mode" "$table" "$reference" && echo "PASS: all within a relative $mode of $reference" ||
  { numdiff -r "$mode" "$table" "$reference"; echo "FAIL: differs from $reference"; exit 1; }
