#!/usr/bin/python3
"""check_reference_3d.py  (scripts/reference-study --gas --3d; issue 34 item 1)

Runs the reference study in the gas in 3D for one case, J2 spheres at 100
m/s each with the moderate driver, and the same collision in vacuum
(parameter_files/coupled-collision-3d.prm: Navier-Stokes with k-epsilon and
wall functions, the particles' temperature conducted and exchanged with
the 350 K air; its coarse mesh, not converged). Asserts the physics the
scene is for:
- the gas changes the collision by little: rebound ratio and filtered
  peak force within 2e-3 of vacuum (measured -5.6e-4 and -1.8e-4);
- the scene is mirror symmetric about the plane between the spheres: the
  peak force lies on the line of centres within 1e-6 degrees (3e-9);
- the flow pushes the spheres along it: vy at separation > 0.01 m/s in the
  gas (0.081) and below 1e-9 in vacuum;
- the warmer air heats the particles (their gas heat > 0: 6.4e-6 J), by far
  less than the plastic work does (peak temperature within 0.1 % of
  vacuum's: 443.90 against 443.97 K);
- energy: the gas + particles balance below 1e-4 (3.3e-5).
A missing column, a NaN or a failed run fails. About 75 s on 2 cores.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import finish, recorder, reference_study  # noqa: E402

results = []
check = recorder(results)


def main():
    value = reference_study(["--gas", "--3d", "--materials", "elastic-plastic", "--speeds",
                             "100", "--drivers", "moderate"], ("vacuum", "moderate"))
    check("rebound ratio in the gas / vacuum - 1",
          value("moderate", "rebound_change_vs_vacuum"), 0.0, 2e-3)
    check("peak force in the gas / vacuum - 1",
          value("moderate", "peak_force_change_vs_vacuum"), 0.0, 2e-3)
    check("peak force angle to the line of centres [deg]",
          value("moderate", "peak_force_angle_deg"), 0.0, 1e-6)
    check("vy at separation in the gas > 0.01 m/s (1: yes)",
          float(value("moderate", "vy_at_separation_m_per_s") > 0.01), 1.0, 0.0)
    check("vy at separation in vacuum [m/s]",
          value("vacuum", "vy_at_separation_m_per_s"), 0.0, 1e-9)
    check("heat from the 350 K air into particle 0 > 0 (1: yes)",
          float(value("moderate", "gas_heat_J") > 0), 1.0, 0.0)
    check("peak temperature in the gas / vacuum - 1",
          value("moderate", "peak_temperature_K") / value("vacuum", "peak_temperature_K") - 1,
          0.0, 1e-3)
    check("energy balance of gas + particles (largest)",
          value("moderate", "energy_balance_error"), 0.0, 1e-4)
    finish(results)


if __name__ == "__main__":
    main()
