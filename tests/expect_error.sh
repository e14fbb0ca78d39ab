#!/usr/bin/env bash
# expect_error.sh [--run-only] RICOCHET BASE_PRM "sed script" "expected regex"
# Makes a bad parameter file from BASE_PRM with the sed script (each of its
# commands must change the file: tests/edit_prm.py), runs `ricochet --check`
# on it and then a plain run, and passes only when both exit non-zero with a
# message that matches the regex and no work was done: the file's Output
# directory (read from it; 'output' when it sets none) does not exist and
# nothing but the parameter file is in the working folder. --run-only: the
# error is one that only a run can find (mesh building), so only the run is
# required to fail; the no-work check is the same.
set -u
run_only=0
if [ "${1:-}" = --run-only ]; then run_only=1; shift; fi
exe=$1; base=$2; edit=$3; expected=$4
top=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
/usr/bin/python3 "$top/tests/edit_prm.py" "$base" "$dir/bad.prm" "$edit" || exit 1
cd "$dir"
output=$(sed -n 's/^ *set Output directory *= *\(.*[^ ]\) *$/\1/p' bad.prm | tail -1)
output=${output:-output}
no_work () { # after which call
  [ ! -e "$output" ] || { echo "FAIL: work was done: '$output' exists after $1"; exit 1; }
  extra=$(ls -A | grep -v -x bad.prm)
  [ -z "$extra" ] || { echo "FAIL: work was done: $1 wrote <$extra>"; exit 1; }
}
expect () { # rc output which-call
  echo "$2"
  [ "$1" -ne 0 ] || { echo "FAIL: exit code 0 for bad input ($3)"; exit 1; }
  echo "$2" | grep -E -q -- "$expected" ||
    { echo "FAIL: the message of $3 does not match <$expected>"; exit 1; }
}
if [ $run_only -eq 0 ]; then
  out=$("$exe" --check bad.prm 2>&1); rc=$?
  expect $rc "$out" "ricochet --check"
  no_work "ricochet --check"
fi
# The same file also fails without --check, before any work.
out=$("$exe" bad.prm 2>&1); rc=$?
if [ $run_only -eq 1 ]; then
  expect $rc "$out" "ricochet"
elif [ $rc -eq 0 ]; then
  echo "FAIL: the run accepted bad input"; exit 1
fi
no_work "ricochet"
echo "PASS: exit code $rc, the expected message, output directory '$output' not created"
