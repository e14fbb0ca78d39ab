#!/usr/bin/python3
"""edit_prm.py SOURCE DESTINATION [SED_SCRIPT ...]

Writes SOURCE to DESTINATION edited by the sed scripts, and fails when one
of their commands changes nothing: a variant whose edit did not apply would
silently run the unedited study and test the wrong thing. A script may hold
several commands separated by ';' (each 's/../../', '0,/../s//../', '$ a
...'); each is applied and checked on its own. An empty script copies."""
import re
import subprocess
import sys

# A ';' that starts a new sed command (not one inside a value such as
# "x, y; x, y"): followed by a substitution, an address range or an append.
COMMAND_START = re.compile(r";\s*(?=s([/#|])|0,/|\$ a|/)")


def commands(script):
    return [c.strip() for c in COMMAND_START.split(script)[::2] if c and c.strip()]


def apply(text, command):
    result = subprocess.run(["sed", "-e", command], input=text, text=True,
                            capture_output=True)
    if result.returncode != 0:
        sys.exit(f"edit_prm.py: sed rejected <{command}>: {result.stderr.strip()}")
    if result.stdout == text:
        sys.exit(f"edit_prm.py: FAIL: the edit <{command}> changes nothing in "
                 f"{sys.argv[1]} (its pattern is not in the file)")
    return result.stdout


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    text = open(sys.argv[1]).read()
    for script in sys.argv[3:]:
        for command in commands(script):
            text = apply(text, command)
    with open(sys.argv[2], "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
