#!/usr/bin/env bash
# rebound_regression.sh RICOCHET TEMPLATE REFERENCE NP [TOLERANCES|update]
# Runs the head-on collision TEMPLATE (a .prm with the placeholder SPEED) at
# 50, 100 and 150 m/s per particle on NP ranks, writes a table of the
# collision results (normal and speed rebound ratios, filtered peak force,
# contact duration) and compares it with REFERENCE: every number within its
# relative tolerance, one for all columns or one per column, e.g.
# 1e-4,1e-4,1e-3,5e-3 (default 1e-6: in 3D, round-off differences between
# rank counts stay ~1e-12, and any change of the physics moves these
# numbers by far more). A NaN, a missing row or number fails. With "update"
# it rewrites REFERENCE (after a deliberate change), headed by the command,
# commit and rank count that wrote it.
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
if [ "$mode" = update ]; then
  { echo "# written by: tests/rebound_regression.sh RICOCHET $(basename "$template") REFERENCE $np update"
    echo "# at commit $(git -C "$top" describe --always --dirty 2>/dev/null || echo unknown), on $np MPI rank(s)"
    cat "$table"; } > "$reference"
  echo "updated $reference"; exit 0
fi
/usr/bin/python3 - "$table" "$reference" "$mode" <<'PY'
import math, sys
def rows(path):
    return [[float(x) for x in line.split()] for line in open(path)
            if line.strip() and not line.startswith("#")]
table, reference = rows(sys.argv[1]), rows(sys.argv[2])
names = ["normal rebound ratio", "speed rebound ratio", "filtered peak force",
         "contact duration"]
tolerances = [float(t) for t in sys.argv[3].split(",")]
if len(tolerances) == 1:
    tolerances *= len(names)
if len(table) != len(reference) or any(len(r) != len(names) + 1 for r in table + reference):
    sys.exit(f"FAIL: {len(table)} rows against {len(reference)} in the reference, "
             f"or rows without {len(names) + 1} numbers")
bad = 0
for mine, ref in zip(table, reference):
    for k, name in enumerate(names):
        a, b = mine[k + 1], ref[k + 1]
        deviation = abs(a / b - 1) if b != 0 else abs(a)
        ok = math.isfinite(a) and math.isfinite(b) and mine[0] == ref[0] and \
            deviation <= tolerances[k]
        bad += not ok
        print(f"{'PASS' if ok else 'FAIL'} {mine[0]:g} m/s {name}: {a:.9e} vs reference "
              f"{b:.9e}, relative {deviation:.2e} (tolerance {tolerances[k]:g})")
sys.exit(1 if bad else 0)
PY
