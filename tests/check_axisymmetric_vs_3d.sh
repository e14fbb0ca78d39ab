#!/usr/bin/env bash
# check_axisymmetric_vs_3d.sh RICOCHET PRM3D PAIR TOLERANCE [AXI_EDIT]
# Runs a 3D head-on study of one sphere (PRM3D) and the same study as a body
# of revolution (Dimension 2, Two-dimensional model = axisymmetric: sphere ->
# disk, 3-vectors "x, 0, 0" -> "x, 0", same mesh parameters, then the sed
# expression AXI_EDIT, e.g. more local levels: the cost of a level is small
# in 2D), then compares
# the collision of PAIR (e.g. wall0_p0) between the two: normal rebound
# ratio, filtered peak normal force and contact duration, each within the
# relative TOLERANCE.
set -u
exe=$1; prm=$2; pair=$3; tolerance=$4; axi_edit=${5:-}
top=$(cd "$(dirname "$0")/.." && pwd)
source "$top/scripts/mpi-env"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
mkdir -p "$dir/3d" "$dir/axisymmetric"
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" "$dir/3d/study.prm" "s#set Output directory = .*#set Output directory = output#" || exit 1
/usr/bin/python3 "$top/tests/edit_prm.py" "$prm" "$dir/axisymmetric/study.prm" \
    "s#set Output directory = .*#set Output directory = output#" \
    "s/set Dimension = 3/set Dimension = 2\n  set Two-dimensional model = axisymmetric/" \
    "s/set Shape = sphere/set Shape = disk/" "s/, 0, 0$/, 0/" "$axi_edit" || exit 1
for case in 3d axisymmetric; do
  (cd "$dir/$case" && mpirun -np 2 "$exe" study.prm > log 2>&1) ||
    { cat "$dir/$case/log"; echo "FAIL: the $case run failed"; exit 1; }
  grep "^Ricochet:" "$dir/$case/log"
done
/usr/bin/python3 - "$dir/3d/output/summary.json" "$dir/axisymmetric/output/summary.json" "$pair" "$tolerance" <<'PY'
import json, sys
three, axi = (json.load(open(f)) for f in sys.argv[1:3])
pair, tolerance = sys.argv[3], float(sys.argv[4])
bad = 0
for key in ("normal_rebound_ratio", "peak_normal_force_filtered", "contact_duration"):
    a, b = three[pair + "_" + key], axi[pair + "_" + key]
    deviation = abs(b / a - 1)
    ok = deviation <= tolerance
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {key}: 3D {a:.6g}, axisymmetric {b:.6g}, "
          f"deviation {deviation:.3%} (tolerance {tolerance:.1%})")
print(f"cells: 3D {three['n_cells']:.0f}, axisymmetric {axi['n_cells']:.0f}; wall time "
      f"{three['wall_time']:.1f} s vs {axi['wall_time']:.1f} s")
sys.exit(bad)
PY
