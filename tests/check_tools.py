"""Shared by the tests/check_*.py scripts: run (name, measured, reference,
tolerance) checks, print each, and exit non-zero if any fails."""
import sys


def run_checks(checks):
    failed = 0
    for name, measured, reference, tolerance in checks:
        ok = abs(measured - reference) <= tolerance
        failed += not ok
        print(f"{'PASS' if ok else 'FAIL'} {name}: measured {measured:.6g}, "
              f"reference {reference}, tolerance {tolerance}")
    sys.exit(1 if failed else 0)


def write_study(template, study, entries):
    """Copies the parameter file `template` to `study`, replacing the value
    of every `set NAME = ...` line whose NAME is a key of `entries` (None
    keeps the line)."""
    lines = []
    for line in open(template).read().splitlines():
        key = line.strip()
        if key.startswith("set ") and "=" in key:
            name = key[4:key.index("=")].strip()
            if entries.get(name) is not None:
                indent = line[:len(line) - len(line.lstrip())]
                line = f"{indent}set {name} = {entries[name]}"
        lines.append(line)
    with open(study, "w") as f:
        f.write("\n".join(lines) + "\n")
