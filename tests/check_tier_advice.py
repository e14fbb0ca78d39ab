#!/usr/bin/python3
"""check_tier_advice.py RICOCHET  (issue 33 item 3)

`ricochet --check` names the tier a study selects and prints what
scripts/trade-study measured for it. Checked on two studies of the
studied family: parameter_files/rigid-collision.prm (rigid, elastic and
J2 pairs) and scripts/reference-study's axisymmetric study at 2 local
levels (axi-q1-L2), and on a study outside it (a wall: nothing printed):
 - the tier and material of each pair are named as selected;
 - the tier named cheapest within 1 % has every printed error <= 1 %
   (the plastic strain aside: the reference does not converge it).
At 400 m/s each the J2 pair is warned that no finite-element tier of the
stability study finished at 500 m/s (doc/trade-study.md); at 100 m/s not.
The gas family (scripts/trade-study --family gas) on
parameter_files/coupled-collision.prm (tier gas-G3-L2, J2) and on it with
one-way coupling (gas-G3-L2-one-way): the tier is named, and the tier
named cheapest within the smallest bound (1, 3 or 10 %) that one meets
has all seven printed errors within it.
"""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import run_checks, write_study  # noqa: E402

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
exe = sys.argv[1]


def advice(prm):
    r = subprocess.run([exe, "--check", prm], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: ricochet --check {prm}: {r.stdout}{r.stderr}")
    return r.stdout


checks = []
rigid = advice(os.path.join(top, "parameter_files", "rigid-collision.prm"))
print(rigid)
for pair, material in (("0 and 1", "elastic"), ("2 and 3", "elastic-plastic")):
    found = re.search(rf"particles {pair} .*selects tier rigid \({material},",
                      rigid)
    checks.append((f"rigid-collision.prm, particles {pair}: tier rigid, "
                   f"{material}", 1.0 if found else 0.0, 1, 0))
folder = tempfile.mkdtemp(prefix="advice-")
study = os.path.join(folder, "study.prm")
subprocess.run([os.path.join(top, "scripts", "reference-study"),
                "--axisymmetric", "--local-levels", "2", "--speeds", "100",
                "--materials", "elastic-plastic", "--np", "1", "--out",
                folder, "--set", "Simulation/End time=1e-9"],
               check=True, capture_output=True)
generated = os.path.join(folder, "elastic-plastic-100", "study.prm")
axi = advice(generated)
print(axi)
checks.append(("reference-study --axisymmetric --local-levels 2: tier "
               "axi-q1-L2, elastic-plastic",
               1.0 if "selects tier axi-q1-L2 (elastic-plastic, 100 m/s"
               in axi else 0.0, 1, 0))
cheapest = re.search(r"within 1 % on every modelled quantity but the "
                     r"plastic strain: (\S+)", axi)
if not cheapest:
    sys.exit("FAIL: no cheapest tier within 1 % printed")
print(f"cheapest within 1 %: {cheapest.group(1)}")
if cheapest.group(1) != "none":
    name = cheapest.group(1)
    m = re.match(r"axi-q(\d)-L(\d)(-undamped)?$", name)
    if not m:
        sys.exit(f"FAIL: cannot build the study of tier {name}")
    write_study(generated, study, {
        "Local refinement levels": m.group(2),
        "Solid/Finite element degree": m.group(1),
        "Contact/Normal damping ratio": 0 if m.group(3) else 0.5})
    text = advice(study)
    errors = [float(x) for name, x in re.findall(
        r"\n  ([a-z ]+): ([0-9.]+) %", text) if name != "largest plastic strain"]
    checks.append((f"{name}: its largest printed error <= 1 %",
                   max(errors) if errors else 1e9, 0, 1.0))
# Beyond the study's speeds, the stability study's finding (doc/trade-
# study.md): a J2 pair at 400 m/s each is warned, the one at 100 m/s not.
fast = os.path.join(folder, "fast.prm")
write_study(generated, fast, {"Particles/Particle 0/Velocity": "400, 0",
                              "Particles/Particle 1/Velocity": "-400, 0"})
warning = "WARNING: above 300 m/s each expect this J2 pair to stop"
fast_advice = advice(fast)
checks.append(("axi-q1-L2 J2 at 400 m/s each: named, and warned that it "
               "is likely to stop",
               1.0 if warning in fast_advice and "selects tier axi-q1-L2 "
               "(elastic-plastic, 400 m/s" in fast_advice else 0.0, 1, 0))
checks.append(("axi-q1-L2 J2 at 100 m/s each: no such warning",
               1.0 if warning in axi else 0.0, 0, 0))
coupled = os.path.join(top, "parameter_files", "coupled-collision.prm")
text = advice(coupled)
print(text)
checks.append(("coupled-collision.prm: tier gas-G3-L2, elastic-plastic",
               1.0 if "selects tier gas-G3-L2 (elastic-plastic, 100 m/s"
               in text else 0.0, 1, 0))
one_way = os.path.join(folder, "one-way.prm")
write_study(coupled, one_way, {"Coupling/Mode": "one-way"})
checks.append(("coupled-collision.prm with one-way coupling: tier "
               "gas-G3-L2-one-way",
               1.0 if "selects tier gas-G3-L2-one-way (elastic-plastic"
               in advice(one_way) else 0.0, 1, 0))
# The smallest bound a studied tier meets: build that tier's study and
# check what it prints against the bound.
named = [(float(b), t) for b, t in re.findall(
    r"cheapest studied tier within ([0-9.]+) % on every modelled quantity: "
    r"(\S+)", text) if t != "none"]
if len(re.findall(r"cheapest studied tier within", text)) != 3 or not named:
    sys.exit("FAIL: the gas advice names no cheapest tier within 1, 3 or "
             "10 %")
bound, name = min(named)
print(f"cheapest gas tier within {bound:g} %: {name}")
m = re.match(r"gas-G(\d)-L(\d)(-one-way|-every-gas-step|-first-order)?$",
             name)
if not m:
    sys.exit(f"FAIL: cannot build the study of gas tier {name}")
edits = {"Gas/Global refinement": m.group(1),
         "Local refinement levels": m.group(2)}
edits.update({None: {}, "-one-way": {"Coupling/Mode": "one-way"},
              "-every-gas-step": {"Coupling/Load exchange":
                                  "every gas step"},
              "-first-order": {"Gas/Order": 1}}[m.group(3)])
write_study(coupled, study, edits)
printed = advice(study)
errors = [float(x) for x in re.findall(r"\n  [a-z ,()]+: ([0-9.e+-]+) %",
                                       printed)]
checks.append((f"{name}: its largest printed error <= {bound:g} % "
               f"({len(errors)} printed)",
               max(errors) if len(errors) == 7 else 1e9, 0, bound))
wall = advice(os.path.join(top, "parameter_files", "hertz-sphere-wall.prm"))
checks.append(("a sphere on a wall: no tier advice printed",
               1.0 if "tier accuracy" in wall else 0.0, 0, 0))
run_checks(checks)
