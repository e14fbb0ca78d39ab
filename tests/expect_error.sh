#!/usr/bin/env bash
# expect_error.sh RICOCHET BASE_PRM "sed expression" "expected regex"
# Makes a bad parameter file from BASE_PRM with the sed expression, runs
# `ricochet --check` on it and passes only when ricochet exits non-zero, the
# message matches the regex, and no output directory was created.
set -u
exe=$1; base=$2; edit=$3; expected=$4
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
sed -e "$edit" "$base" > "$dir/bad.prm"
cd "$dir"
out=$("$exe" --check bad.prm 2>&1); rc=$?
echo "$out"
[ $rc -ne 0 ] || { echo "FAIL: exit code 0 for bad input"; exit 1; }
echo "$out" | grep -E -q -- "$expected" || { echo "FAIL: message does not match <$expected>"; exit 1; }
[ ! -e output-base ] || { echo "FAIL: work was done (output directory created)"; exit 1; }
# The same file also fails without --check, before any work.
"$exe" bad.prm > /dev/null 2>&1 && { echo "FAIL: run accepted bad input"; exit 1; }
[ ! -e output-base ] || { echo "FAIL: work was done (output directory created)"; exit 1; }
echo "PASS: exit code $rc and the expected message"
