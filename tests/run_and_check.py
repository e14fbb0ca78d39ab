#!/usr/bin/python3
"""run_and_check.py RICOCHET PRM NP CHECKER [--set ENTRY=VALUE ...] [ARGS ...]

Runs the study PRM on NP ranks in a scratch folder, then CHECKER (a Python
script) on its output directory with ARGS; passes when the checker does.
Each --set changes an entry of a copy of PRM first (check_tools.write_study:
a plain NAME replaces every `set NAME`, which the file must have;
'Section/Sub/NAME' replaces or inserts that one entry), so a variant of a
study is named by its entries, and an entry that does not apply is an error.

The tests of this kind register from a parameter file's header
(`# Test: NAME check CHECKER [--set ENTRY=VALUE ...] [ARGS]`,
tests/CMakeLists.txt)."""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import write_study  # noqa: E402

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    if len(sys.argv) < 5:
        sys.exit(__doc__)
    exe, prm, ranks, checker, *rest = sys.argv[1:]
    entries, args = {}, []
    while rest:
        word = rest.pop(0)
        if word == "--set":
            if not rest or "=" not in rest[0]:
                sys.exit("FAIL: --set needs ENTRY=VALUE")
            key, value = rest.pop(0).split("=", 1)
            entries[key.strip()] = value.strip()
        else:
            args.append(word)
    environment = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                       OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    with tempfile.TemporaryDirectory() as folder:
        study = os.path.join(folder, "study.prm")
        write_study(prm, study, entries)
        # The study's relative paths (mesh files) are meant from its folder.
        log = os.path.join(folder, "log")
        with open(log, "w") as out:
            code = subprocess.call(
                ["bash", "-c", f'source "{TOP}/scripts/mpi-env" && '
                 f'mpirun -np {int(ranks)} "{exe}" "{study}"'],
                cwd=folder, stdout=out, stderr=subprocess.STDOUT,
                env=environment)
        text = open(log).read()
        print("\n".join(line for line in text.splitlines()
                        if not line.startswith("  step")))
        if code != 0:
            sys.exit(f"FAIL: the study exited with {code}")
        output = None
        for root, _, files in os.walk(folder):
            if "summary.json" in files:
                output = root
                break
        if output is None:
            sys.exit("FAIL: the study wrote no summary.json")
        environment["RICOCHET_LOG"] = log
        sys.exit(subprocess.call(["/usr/bin/python3", checker, output] + args,
                                 env=environment))


if __name__ == "__main__":
    main()
