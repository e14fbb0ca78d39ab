#!/usr/bin/python3
"""check_hardening.py RICOCHET

Every hardening law in a full simulation: a 1 mm steel cube (J2, 64 Q1
cells) compressed by 10 % between two frictionless rigid walls, one moving
at 0.5 m/s (slow against the waves: quasi-static, a little mass damping).
The stress is uniaxial and uniform, so at the end the wall force over the
current cross-section must equal the flow curve at the equivalent plastic
strain the code reports, sigma_y(e_p), and e_p must equal the logarithmic
strain minus the elastic one, ln(L0 / L) - sigma / E. Asserted within 1 %
for the linear, Swift, Ludwik and table laws (measured below 2e-4 and
2e-3), and e_p >= 0.09 (the compression happened)."""
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_tools import read_numbers  # noqa: E402

E = 200e9
LAWS = {  # name: (.prm entries, flow stress of e)
    "linear": ("set Yield stress = 300e6\n    set Hardening modulus = 1e9",
               lambda e: 300e6 + 1e9 * e),
    "Swift": ("set Hardening coefficient = 800e6\n    set Reference strain = 0.01\n"
              "    set Hardening exponent = 0.2",
              lambda e: 800e6 * (0.01 + e) ** 0.2),
    "Ludwik": ("set Yield stress = 300e6\n    set Hardening coefficient = 500e6\n"
               "    set Hardening exponent = 0.4",
               lambda e: 300e6 + 500e6 * e ** 0.4),
    "table": ("set Flow table = 0:300e6, 0.05:400e6, 0.5:600e6",
              lambda e: (300e6 + 2e9 * e if e <= 0.05 else
                         400e6 + (e - 0.05) / 0.45 * 200e6)),
}


def study(law, entries):
    return f"""subsection Simulation
  set Dimension = 3
  set End time = 200e-6
  set Output directory = out
  set Time series interval = 100
end
subsection Solid
  set Finite element degree = 1
  set Time step safety factor = 0.8
  set Mass damping = 2e5
end
subsection Particles
  set Number of particles = 1
  subsection Particle 0
    set Shape = box
    set Half widths = 0.5e-3, 0.5e-3, 0.5e-3
    set Center = 0, 0, 0
    set Global refinement = 2
  end
end
subsection Materials
  set Names = steel
  subsection steel
    set Model = J2 plasticity
    set Density = 7850
    set Young's modulus = {E}
    set Poisson's ratio = 0.3
    set Hardening law = {law}
    {entries}
  end
end
subsection Contact
  set Number of walls = 2
  set Particle contact = false
  subsection Wall 0
    set Point = -0.5e-3, 0, 0
    set Normal = 1, 0, 0
  end
  subsection Wall 1
    set Point = 0.5e-3, 0, 0
    set Normal = -1, 0, 0
    set Velocity = -0.5, 0, 0
  end
end
"""


bad = 0
exe = os.path.abspath(sys.argv[1])
with tempfile.TemporaryDirectory() as tmp:
    for law, (entries, flow) in LAWS.items():
        open(os.path.join(tmp, "s.prm"), "w").write(study(law, entries))
        r = subprocess.run([exe, "s.prm"], cwd=tmp, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"FAIL: ricochet failed for the {law} law:\n{r.stdout}{r.stderr}")
        s = json.load(open(os.path.join(tmp, "out", "summary.json")))
        last = read_numbers(os.path.join(tmp, "out", "timeseries.csv"))[-1]
        force = float(last["wall1_p0_normal_force"])
        area = s["p0_final_extent_y"] * s["p0_final_extent_z"]
        sigma = force / area
        e_p = s["p0_max_equivalent_plastic_strain"]
        e_log = math.log(1e-3 / s["p0_final_extent_x"]) - sigma / E
        for name, value, reference, tolerance in (
                (f"{law}: wall force / area / sigma_y(e_p)", sigma / flow(e_p), 1.0, 0.01),
                (f"{law}: e_p / (ln(L0/L) - sigma/E)", e_p / e_log, 1.0, 0.01),
                (f"{law}: e_p >= 0.09", min(e_p, 0.09), 0.09, 0.0)):
            ok = math.isfinite(value) and abs(value - reference) <= tolerance
            bad += not ok
            print(f"{'PASS' if ok else 'FAIL'} {name}: {value:.6g} (reference "
                  f"{reference}, tolerance {tolerance}); sigma = {sigma / 1e6:.2f} MPa, "
                  f"e_p = {e_p:.5f}")
sys.exit(1 if bad else 0)
