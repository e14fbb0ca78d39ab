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
