#!/usr/bin/python3
"""check_conjugate.py RICOCHET  (tests/heat/conjugate_collision.prm)

The conjugate heat exchange between the gas and the particles (issue 34
item 4): two cold steel spheres (300 K) collide inside a closed box of hot
air (600 K), their surfaces no-slip walls at their own surface temperature
(Gas/Boundary hole/Wall temperature = particle). Asserts:
- the heat the gas conducted out through the holes equals the heat the
  particles booked from it to 1e-11 (interface_heat_error_max; round-off);
- the particles' heat balance to 1e-10 (heat_balance_error_max);
- heat flows into the particles (gas_heat_to_particles > 0, each
  particle's mean temperature rise = its gas heat / its heat capacity to
  1e-9);
- gas + particles keep their energy with the heat counted: the final
  total_energy_balance_error differs from the same scene's with adiabatic
  particle walls by less than 2 % of what the scene with isothermal 300 K
  walls (about the same heat, booked by nobody) differs by.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import finish, recorder, run_study, summary_value  # noqa: E402

STUDY = os.path.join(HERE, "conjugate_collision.prm")
results = []
check = recorder(results)


def final_balance(rows):
    return rows[-1]["total_energy_balance_error"]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    exe = sys.argv[1]
    summary, rows = run_study(exe, STUDY, 1, {}, "conjugate")
    given = summary_value(summary, "gas_heat_to_particles")
    check("heat from the gas into the particles > 0 (1: yes)",
          float(given > 0), 1.0, 0.0)
    check("interface heat error (largest, relative)",
          summary_value(summary, "interface_heat_error_max"), 0.0, 1e-11)
    check("particles' heat balance error (largest)",
          summary_value(summary, "heat_balance_error_max"), 0.0, 1e-10)
    for p in (0, 1):
        rise = summary_value(summary, f"p{p}_final_mean_temperature") - 300
        expected = (summary_value(summary, f"p{p}_gas_heat") /
                    summary_value(summary, f"p{p}_heat_capacity"))
        check(f"particle {p}: mean temperature rise / (gas heat / capacity)",
              rise / expected, 1.0, 1e-9)
    # The heat counted: the total balance moves with it only by the
    # scheme's own change of flow; isothermal 300 K walls take about the
    # same heat out of the gas with nobody booking it.
    _, adiabatic = run_study(
        exe, STUDY, 1, {"Gas/Boundary hole/Wall temperature": "adiabatic"},
        "adiabatic")
    _, isothermal = run_study(
        exe, STUDY, 1, {"Gas/Boundary hole/Wall temperature": "300"},
        "isothermal")
    shift = abs(final_balance(rows) - final_balance(adiabatic))
    unbooked = abs(final_balance(isothermal) - final_balance(adiabatic))
    print(f"final total energy balance error: conjugate "
          f"{final_balance(rows):.6e}, adiabatic {final_balance(adiabatic):.6e}, "
          f"isothermal {final_balance(isothermal):.6e}")
    if not unbooked > 0:
        sys.exit("FAIL: the isothermal walls changed nothing: no heat flows")
    check("|conjugate - adiabatic| / |isothermal - adiabatic| of the final "
          "total energy balance error", shift / unbooked, 0.0, 0.02)
    finish(results)


if __name__ == "__main__":
    main()
