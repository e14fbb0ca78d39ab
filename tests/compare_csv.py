#!/usr/bin/python3
"""compare_csv.py A.csv B.csv TOLERANCE [--scale PREFIX=VALUE ...]

Compares two CSV files with the same header column by column: every value
must agree within TOLERANCE times the scale of its quantity, the largest
magnitude over the column and, for vector components (names ending in x, y
or z), over the sibling components. A component that is zero up to round-off
is then judged against the size of its vector. Columns that are relative
errors (names containing "error") have the natural scale 1. Prints the worst
column. --scale PREFIX=VALUE sets the scale of the columns whose names start
with PREFIX where their own values are round-off (e.g. the total momentum of
a head-on pair, zero by symmetry: its natural scale is m v). Fails on a
missing column or row and on any value that is not
finite (NaN or inf) in either file: a comparison that skipped them would
pass a broken run."""
import sys
import numpy as np

a_file, b_file, tolerance = sys.argv[1], sys.argv[2], float(sys.argv[3])
given_scales = {}
for arg in sys.argv[4:]:
    if arg == "--scale":
        continue
    prefix, value = arg.split("=", 1)
    given_scales[prefix] = float(value)
header_a = open(a_file).readline().strip().split(",")
header_b = open(b_file).readline().strip().split(",")
if header_a != header_b:
    sys.exit("FAIL: the headers differ")
a = np.loadtxt(a_file, delimiter=",", skiprows=1, ndmin=2)
b = np.loadtxt(b_file, delimiter=",", skiprows=1, ndmin=2)
if a.shape != b.shape:
    sys.exit(f"FAIL: shapes differ {a.shape} vs {b.shape}")
if a.shape[0] == 0 or a.shape[1] != len(header_a):
    sys.exit(f"FAIL: {a.shape[0]} rows of {a.shape[1]} values for {len(header_a)} columns")
for name, data in ((a_file, a), (b_file, b)):
    bad = ~np.isfinite(data)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        sys.exit(f"FAIL: {name} holds {data[row, col]} in column <{header_a[col]}>, "
                 f"row {row + 1} ({bad.sum()} values not finite)")
def group(name):
    return name[:-1] if name[-1] in "xyz" else name

scales = {}
for j, name in enumerate(header_a):
    m = max(np.abs(a[:, j]).max(), np.abs(b[:, j]).max())
    scales[group(name)] = max(scales.get(group(name), 0.0), m)
worst, worst_name = 0.0, ""
for prefix in given_scales:
    if not any(name.startswith(prefix) for name in header_a):
        sys.exit(f"FAIL: --scale {prefix}=...: no column starts with {prefix}")
for j, name in enumerate(header_a):
    scale = max(scales[group(name)], 1.0) if "error" in name else scales[group(name)]
    for prefix, value in given_scales.items():
        if name.startswith(prefix):
            scale = max(scale, value)
    if scale == 0:
        continue
    error = np.abs(a[:, j] - b[:, j]).max() / scale
    if error > worst:
        worst, worst_name = error, name
status = "PASS" if worst <= tolerance else "FAIL"
print(f"{status}: largest difference {worst:.3e} of the column scale in <{worst_name}> "
      f"({a.shape[0]} rows, tolerance {tolerance})")
sys.exit(0 if status == "PASS" else 1)
