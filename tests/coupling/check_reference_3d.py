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

check_reference_3d.py convergence: the same case (gas only) on the study's
mesh and one global level finer (gas and particles), both rezoned at 0.3.
Asserts that the collision's outcome is converged on the study's mesh:
rebound and peak force within 0.5 % of the finer mesh's (measured +0.17 %
and 0.0 %), contact duration within 2 % (-1.0 %), flattening within 3 %
(+1.9 %). Printed, not asserted: what is not converged (plastic strain
0.434 / 0.471, peak temperature 444 / 456 K, the push across the path
0.081 / 0.061 m/s, the air's heat 6.4 / 8.0 uJ: the coarse gas mesh
overstates a held sphere's drag about 3x). About 10 min on 2 cores.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import finish, recorder, reference_study  # noqa: E402

results = []
check = recorder(results)


def convergence():
    """The case on the study's mesh (global level 2) and one level finer
    (3: 38 696 solid and 23 552 gas cells, 9 min on one core), both with
    the gas mesh rezoned below a scaled Jacobian of 0.3 (level 3 needs it:
    without, a gas cell beside the contact stops the run at 10.9 us)."""
    import concurrent.futures
    arguments = ["--gas", "--3d", "--materials", "elastic-plastic", "--speeds", "100",
                 "--drivers", "moderate", "--no-vacuum", "--np", "1",
                 "--set", "Gas/Rezone/Rezone below scaled Jacobian=0.3"]
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        coarse, fine = pool.map(
            lambda levels: reference_study(arguments + ["--global-levels", levels],
                                           ("moderate",)), ("2", "3"))
    for key, bound in (("rebound_ratio", 0.005), ("peak_force_N", 0.005),
                       ("contact_duration_us", 0.02), ("flattening_um", 0.03)):
        a, b = coarse("moderate", key), fine("moderate", key)
        print(f"  {key}: {a:.6g} (level 2), {b:.6g} (level 3)")
        check(f"{key}: level 2 / level 3 - 1", a / b - 1, 0.0, bound)
    for key in ("max_plastic_strain", "peak_temperature_K", "vy_at_separation_m_per_s",
                "gas_heat_J"):
        print(f"  (not asserted) {key}: {coarse('moderate', key):.6g} (level 2), "
              f"{fine('moderate', key):.6g} (level 3)")
    finish(results)


def main():
    if len(sys.argv) == 2 and sys.argv[1] == "convergence":
        return convergence()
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
