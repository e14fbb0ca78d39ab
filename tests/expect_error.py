#!/usr/bin/python3
"""expect_error.py [--run-only] RICOCHET BASE_PRM REGEX [ENTRY=VALUE ...]

Makes a bad parameter file from BASE_PRM with the entries changed
(check_tools.write_study: a plain NAME replaces every `set NAME`, which the
file must have; 'Section/Sub/NAME' replaces or inserts that one entry), runs
`ricochet --check` on it and then a plain run, and passes only when both
exit non-zero with a message that matches REGEX and no work was done: the
file's Output directory (`output` when it sets none) does not exist and
nothing but the parameter file is in the working folder. --run-only: the
error is one that only a run can find (mesh building), so only the run must
fail with the message; the no-work check is the same.

The tests of this kind register from a parameter file's header
(`# Test: NAME error REGEX ENTRY=VALUE ...`, tests/CMakeLists.txt)."""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import write_study  # noqa: E402


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def main():
    args = sys.argv[1:]
    run_only = bool(args) and args[0] == "--run-only"
    if run_only:
        args = args[1:]
    if len(args) < 3:
        sys.exit(__doc__)
    exe, base, expected, *edits = args
    entries = {}
    for edit in edits:
        if "=" not in edit:
            fail(f"entry <{edit}> is not ENTRY=VALUE")
        key, value = edit.split("=", 1)
        entries[key.strip()] = value.strip()
    with tempfile.TemporaryDirectory() as folder:
        study = os.path.join(folder, "bad.prm")
        write_study(base, study, entries)
        output = "output"
        for line in open(study):
            match = re.match(r"\s*set Output directory\s*=\s*(.*\S)\s*$", line)
            if match:
                output = match.group(1)

        def no_work(after):
            if os.path.exists(os.path.join(folder, output)):
                fail(f"work was done: '{output}' exists after {after}")
            extra = [f for f in os.listdir(folder) if f != "bad.prm"]
            if extra:
                fail(f"work was done: {after} wrote {extra}")

        def expect(command, which):
            result = subprocess.run(command, cwd=folder, capture_output=True,
                                    text=True)
            text = result.stdout + result.stderr
            print(text)
            if result.returncode == 0:
                fail(f"exit code 0 for bad input ({which})")
            if not re.search(expected, text):
                fail(f"the message of {which} does not match <{expected}>")
            return result.returncode

        if not run_only:
            expect([exe, "--check", "bad.prm"], "ricochet --check")
            no_work("ricochet --check")
        code = expect([exe, "bad.prm"], "ricochet")
        no_work("ricochet")
        print(f"PASS: exit code {code}, the expected message, output "
              f"directory '{output}' not created")


if __name__ == "__main__":
    main()
