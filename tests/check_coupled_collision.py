#!/usr/bin/python3
"""check_coupled_collision.py RICOCHET PRM RANKS [--turbulence] [--coupling-defaults]

Two elastic particles collide head-on inside the gas (issue 15, item 5):
PRM is a coupled study with Coupling/Minimum gap and Closed gap (the gas
closes the cells between the touching surfaces and reopens them). It runs
on RANKS ranks, and once more without the gas (Gas/Model = none), and
checks:

  1. the collision in air at 1 bar is the collision in vacuum: the pair's
     normal rebound ratio within 0.01 and its filtered peak force within 2 %
     (the gas's impulse over the run is below 1e-3 of the particles'
     momentum);
  2. gap closure happened and undid itself: some gas cells were closed
     (gas_max_closed_area > 0) and none is at the end (the last row's
     gas_closed_area is 0);
  3. the gas keeps its mass to 1e-12 through closing and reopening, and the
     total energy (gas + particles + contact) balances within 1e-3 of the
     particles' initial kinetic energy.

  4. the gas's effect itself, with its sign and size: the kinetic energy
     the pair keeps after the collision is less than in vacuum by the
     energy the gas received (its energy change over the run: it is a
     closed box with slip walls), within 10 % of that energy (the rest is
     the particles' vibration energy, which the gas changes too); and the
     total x momentum (particles + gas) stays zero by symmetry, within
     1e-11 of one particle's impact momentum (1e-7 with --turbulence).

With --coupling-defaults the study runs without its subsection Coupling
(every coupling entry at its default: a head-on collision must run with
them) and the checks above hold.

With --turbulence the gas is viscous air (1.8e-5 Pa s) with the k-epsilon
model and no-slip particle surfaces (wall functions), and also:

  5. k stays positive and finite through closing and reopening (every row's
     gas_turbulent_kinetic_energy > 0), and the checks above hold as they
     are: the model changes neither the collision nor the gas's mass and
     energy bookkeeping.

A failed run, a missing key or column or a NaN fails."""
import os
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from check_tools import run_checks, run_study, summary_value  # noqa: E402

exe, prm, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
options = sys.argv[4:]
if any(o not in ("--turbulence", "--coupling-defaults") for o in options):
    sys.exit(f"FAIL: unknown arguments {options} (expected --turbulence, "
             "--coupling-defaults)")
turbulence = "--turbulence" in options
if "--coupling-defaults" in options:
    # The study without its subsection Coupling: every entry at its default.
    lines, kept, depth = open(prm).read().splitlines(), [], 0
    for line in lines:
        words = line.split()
        if depth == 0 and words == ["subsection", "Coupling"]:
            depth = 1
        elif depth > 0:
            depth += (words[:1] == ["subsection"]) - (words == ["end"])
        else:
            kept.append(line)
    if len(kept) == len(lines):
        sys.exit(f"FAIL: {prm} has no subsection Coupling to drop")
    prm = os.path.join(tempfile.mkdtemp(), "defaults.prm")
    open(prm, "w").write("\n".join(kept) + "\n")
gas_model = ({"Gas/Viscosity": 1.8e-5, "Gas/Turbulence/Model": "k-epsilon",
              "Gas/Boundary hole/Type": "no-slip wall"} if turbulence else {})
def run(name, entries):
    return run_study(exe, prm, ranks, entries, name)


key = summary_value


def col(r, name):
    if name not in r:
        sys.exit(f"FAIL: timeseries.csv has no column '{name}'")
    return float(r[name])


gas, rows = run("coupled", gas_model)
vacuum, _ = run("vacuum", {"Gas/Model": "none"})
pair = "pair0_1_"
checks = [
    ("rebound ratio in gas - in vacuum",
     key(gas, pair + "normal_rebound_ratio") -
     key(vacuum, pair + "normal_rebound_ratio"), 0.0, 0.01),
    ("filtered peak force in gas / in vacuum",
     key(gas, pair + "peak_normal_force_filtered") /
     key(vacuum, pair + "peak_normal_force_filtered"), 1.0, 0.02),
    ("gas cells closed during the contact (1: max closed area > 0)",
     1.0 if key(gas, "gas_max_closed_area") > 0 else 0.0, 1.0, 0.0),
    ("closed area at the end", col(rows[-1], "gas_closed_area"), 0.0, 0.0),
    ("gas mass change", key(gas, "gas_max_relative_mass_change"), 0.0, 1e-12),
]
ke0 = col(rows[0], "total_kinetic_energy")
total0 = col(rows[0], "total_energy") + col(rows[0], "gas_energy")
balance = max(abs(col(r, "total_energy_balance_error")) for r in rows)
checks.append(("total energy balance error / initial kinetic energy",
               balance * total0 / ke0, 0.0, 1e-3))
# The rebound's energy deficit against what the gas received.
ke_gas = key(gas, "p0_final_kinetic_energy") + key(gas, "p1_final_kinetic_energy")
ke_vacuum = (key(vacuum, "p0_final_kinetic_energy") +
             key(vacuum, "p1_final_kinetic_energy"))
gas_gain = col(rows[-1], "gas_energy") - col(rows[0], "gas_energy")
deficit = ke_vacuum - ke_gas
print(f"kinetic energy after the collision: {ke_gas:.6g} J/m in gas, "
      f"{ke_vacuum:.6g} in vacuum (deficit {deficit:.4g}); the gas received "
      f"{gas_gain:.4g}")
if not gas_gain > 0:
    sys.exit(f"FAIL: the gas received {gas_gain} J/m (must be > 0)")
checks.append(("rebound energy deficit / energy the gas received",
               deficit / gas_gain, 1.0, 0.1))
p_impact = key(gas, "p0_mass") * key(gas, "p0_initial_vx")
drift = max(abs(col(r, "momentum_x") + col(r, "gas_momentum_x")) for r in rows)
# k-epsilon keeps the mirror symmetry less well (measured 1.4e-8; 6.6e-13
# without it).
checks.append(("total x momentum (particles + gas) / impact momentum, head-on",
               drift / abs(p_impact), 0.0, 1e-7 if turbulence else 1e-11))
if turbulence:
    k = [col(r, "gas_turbulent_kinetic_energy") for r in rows]
    checks.append(("rows with int rho k dV <= 0", sum(v <= 0 for v in k), 0, 0))
    print(f"int rho k dV from {k[0]:.4g} to {k[-1]:.4g} J/m (largest {max(k):.4g}); "
          f"wall y* {key(gas, 'gas_min_wall_y_plus'):.3g} to "
          f"{key(gas, 'gas_max_wall_y_plus'):.3g}")
print(f"rebound ratio {key(gas, pair + 'normal_rebound_ratio'):.6g} in gas, "
      f"{key(vacuum, pair + 'normal_rebound_ratio'):.6g} in vacuum; contact "
      f"{1e6 * key(gas, pair + 'contact_duration'):.4g} us; gas steps "
      f"{key(gas, 'gas_n_steps'):.0f}, solid steps {key(gas, 'n_steps'):.0f}")
run_checks(checks)
