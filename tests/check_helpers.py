#!/usr/bin/python3
"""check_helpers.py: the comparison helpers of the test suite fail on what
they must fail on. Each case runs a helper on made-up input and asserts its
verdict: compare_csv.py on NaN, inf, a missing column and a missing row (and
passes on equal files); edit_prm.py on an edit that changes nothing;
check_tools.write_study on an entry the file does not set; run_checks on a
NaN measurement; check_coupled.py on a NaN after the first row; numdiff (the goldens) through rebound_regression.sh's table
check is covered by its own finiteness test there."""
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
import check_tools  # noqa: E402

GOOD = "t,force_x,force_y,energy_error\n0,1,2,0\n1,1.5,2.5,1e-12\n"
CASES = [  # name, content of the second file, compare_csv must pass
    ("equal files", GOOD, True),
    ("a NaN", GOOD.replace("1.5", "nan"), False),
    ("an inf", GOOD.replace("2.5", "inf"), False),
    ("a missing column", "t,force_x,force_y\n0,1,2\n1,1.5,2.5\n", False),
    ("a missing row", "t,force_x,force_y,energy_error\n0,1,2,0\n", False),
    ("an empty cell", GOOD.replace("2.5", ""), False),
]
bad = 0


def verdict(name, passed, expected):
    global bad
    ok = passed == expected
    bad += not ok
    print(f"{'PASS' if ok else 'FAIL'} {name}: the helper "
          f"{'passed' if passed else 'failed'} (must {'pass' if expected else 'fail'})")


with tempfile.TemporaryDirectory() as tmp:
    a = os.path.join(tmp, "a.csv")
    open(a, "w").write(GOOD)
    for name, content, expected in CASES:
        b = os.path.join(tmp, "b.csv")
        open(b, "w").write(content)
        for first, second in ((a, b), (b, a)):
            r = subprocess.run(["/usr/bin/python3", os.path.join(here, "compare_csv.py"),
                                first, second, "1e-9"], capture_output=True, text=True)
            verdict(f"compare_csv.py, {name} ({os.path.basename(second)} second)",
                    r.returncode == 0, expected)

    prm = os.path.join(tmp, "study.prm")
    open(prm, "w").write("subsection Gas\n  set Flux = hllc\nend\n")
    out = os.path.join(tmp, "out.prm")
    for edit, expected in (("s/set Flux = hllc/set Flux = hlle/", True),
                           ("s/set Viscosity = 0/set Viscosity = 1/", False),
                           ("s/Flux = hllc/Flux = hlle/; s/Limiter = x/Limiter = y/", False)):
        r = subprocess.run(["/usr/bin/python3", os.path.join(here, "edit_prm.py"), prm, out,
                            edit], capture_output=True, text=True)
        verdict(f"edit_prm.py <{edit}>", r.returncode == 0, expected)

    for entries, expected in (({"Flux": "hlle"}, True), ({"Gas/Viscosity": "1"}, True),
                              ({"Viscosity": "1"}, False)):
        try:
            check_tools.write_study(prm, out, entries)
            passed = True
        except SystemExit:
            passed = False
        verdict(f"write_study {entries}", passed, expected)
    if "set Viscosity = 1" not in open(out).read().split("subsection Gas")[1]:
        bad += 1
        print("FAIL write_study did not insert Gas/Viscosity into subsection Gas")

    r = subprocess.run(["/usr/bin/python3", "-c",
                        "import sys; sys.path.insert(0, sys.argv[1]); import check_tools; "
                        "check_tools.run_checks([('x', float('nan'), 1.0, 0.1)])", here],
                       capture_output=True, text=True)
    verdict("run_checks on a NaN measurement", r.returncode == 0, False)

    # check_coupled.py reads every value strictly: a NaN after the first
    # row of timeseries.csv, or in summary.json, fails its check (plain
    # float() and max() passed the first; max() skips a NaN).
    series = ("time,momentum_x,momentum_y,gas_momentum_x,gas_momentum_y,"
              "total_kinetic_energy,total_energy,gas_energy,"
              "transfer_energy_error\n"
              "0,1,0,0,0,0.5,0.5,10,0\n1e-6,0.999,0,0.001,0,0.499,0.499,10.001,0\n"
              "2e-6,0.998,0,0.002,0,0.498,0.498,10.002,0\n")
    summary = {"dimension": 2, "gas_max_relative_mass_change": 0,
               "p0_initial_vx": 1, "p0_initial_vy": 0, "p0_final_speed": 0.998}
    for name, rows, values, expected in (
            ("good data", series, summary, True),
            ("a NaN in the second row", series.replace("0.999,0", "nan,0"),
             summary, False),
            ("a NaN in the last row's transfer energy error",
             series[:-2] + "nan\n", summary, False)):
        out = os.path.join(tmp, "coupled")
        os.makedirs(out, exist_ok=True)
        open(os.path.join(out, "timeseries.csv"), "w").write(rows)
        json.dump(values, open(os.path.join(out, "summary.json"), "w"))
        r = subprocess.run(["/usr/bin/python3", os.path.join(here, "check_coupled.py"),
                            out, "conservation", "1e-12"], capture_output=True, text=True)
        verdict(f"check_coupled.py conservation, {name}", r.returncode == 0, expected)
sys.exit(1 if bad else 0)
