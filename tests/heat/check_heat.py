#!/usr/bin/python3
"""check_heat.py RICOCHET CHECK  (tests/heat/heat.test)

The particles' temperature (issue 34 item 4, heat/particle_heat.h), one
named check per test:

adiabatic            parameter_files/plastic-heating.prm with Thermal
                     conductivity = 0: the block's mean temperature rise
                     equals (beta W_p + Q_friction) / (rho c V) (V = the
                     block's exact volume; Q_friction, 1e-9 of beta W_p, is
                     the sticking walls' friction heat) to 1e-11, the heat
                     balance to 1e-10.
insulated            the same study with conduction (k = 45): the mean rise
                     is the same formula to 1e-11 (conduction conserves the
                     heat content, the surface is insulated), the heat
                     balance to 1e-10, and the peak temperature is below
                     the adiabatic run's (conduction spreads the heat).
johnson_cook         the same study at a uniform 1050 K with Johnson-Cook
                     softening (T_r 300 K, T_m 1800 K, m = 2: factor 0.75)
                     and no heating (beta = 0): the largest von Mises stress
                     of the perfectly plastic block is 0.75 sigma_y to
                     1e-9 (the kernel's radial return uses the softened
                     curve), and sigma_y without softening.
friction_wall        parameter_files/sliding-block.prm with heat: the
                     friction heat the contact points put into the block
                     (-dt/2 (tau^{n+1} + tau^n) . v_rel - the stick spring's
                     energy change, per point) equals the friction work
                     the contact books from its energy residual within
                     1e-5 (measured 8e-8), the heat balance to 1e-10.
friction_pair        parameter_files/oblique-pair.prm as disks (2D): the
                     sliding pair's friction heat equals their friction work
                     within 1e-4 (measured 1.4e-5), the equal particles get
                     half each to 1e-9, and with particle 1's conductivity
                     4 times particle 0's (effusivity ratio 2) particle 1
                     gets 2/3 of it to 1e-9 (Blok's partition).
sphere_series        parameter_files/sphere-conduction.prm (axisymmetric
                     ball, surface held at T_s) at 3 and 4 global
                     refinements: the mean and centre temperatures against
                     the series solution at every row with Fo >= FO_MIN;
                     the finer mesh within the stated bounds, and the error
                     falling by at least 2.5 from one mesh to the next
                     (second order: 4).
cylinder_series      the same scene in plane strain: an infinite cylinder,
                     the J0 series.
ball_3d              the 3D ball at 2 and 3 global refinements against the
                     sphere series, as sphere_series (its cube-sphere cells
                     are coarser and distorted: larger bounds).
two_ranks            on 2 ranks: the plastic heating's mean rise formula and
                     heat balance as in adiabatic; the conducting sphere's
                     final mean and centre temperature rises equal 1 rank's
                     within 1e-10 (conduction sums in another order); the
                     conjugate collision's interface heat within 1e-11 and
                     heat balance within 1e-10 (the 2-rank collision itself
                     differs from 1 rank by the 2D contact's round-off).
"""
import math
import os
import sys

import numpy as np
from scipy.special import j1, jn_zeros

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from check_tools import (finish, named_check, read_entries,  # noqa: E402
                         recorder, run_study, summary_value)

TOP = os.path.dirname(os.path.dirname(HERE))
HEATING = os.path.join(TOP, "parameter_files", "plastic-heating.prm")
SPHERE = os.path.join(TOP, "parameter_files", "sphere-conduction.prm")
FO_MIN = 0.03
# Round-off of the heat balance: each update adds about 1e-16 C T_0 to the
# heat content's error; over a run's ~1000 updates that is ~1e-11 of the
# heat put in here.
BALANCE = 1e-10
results = []
check = recorder(results)


def number(entries, key):
    if key not in entries:
        sys.exit(f"FAIL: the study does not set {key}")
    return float(entries[key])


def heating_reference(summary, entries):
    """(beta W_p + Q_friction) / (rho c V) of the block, V its exact
    (straight-sided) volume per unit depth; the friction heat of the rough
    walls, where the block sticks, is 1e-9 of the plastic heat."""
    m = "Materials/steel/"
    rho, c = number(entries, m + "Density"), number(entries, m + "Specific heat")
    beta = number(entries, m + "Taylor-Quinney factor")
    hw = [float(x) for x in
          entries["Particles/Particle 0/Half widths"].split(",")]
    volume = 4 * hw[0] * hw[1]
    work = summary_value(summary, "p0_plastic_work")
    if not work > 0:
        sys.exit("FAIL: no plastic work: the study does not test heating")
    friction = summary_value(summary, "p0_friction_heat")
    return (beta * work + friction) / (rho * c * volume)


def heating_run(exe, conductivity, ranks=1):
    entries = read_entries(HEATING)
    summary, _ = run_study(
        exe, HEATING, ranks,
        {"Materials/steel/Thermal conductivity": conductivity},
        "plastic heating")
    T0 = number(entries, "Heat/Initial temperature")
    rise = summary_value(summary, "p0_final_mean_temperature") - T0
    reference = heating_reference(summary, entries)
    print(f"k = {conductivity}: mean rise {rise:.12g} K, beta W_p/(rho c V) "
          f"{reference:.12g} K, peak {summary_value(summary, 'p0_peak_temperature'):.6g} K")
    check(f"k = {conductivity}, {ranks} rank(s): mean temperature rise / "
          "(beta W_p / (rho c V))",
          rise / reference, 1.0, 1e-11)
    check(f"k = {conductivity}: heat balance error (largest)",
          summary_value(summary, "heat_balance_error_max"), 0.0, BALANCE)
    return summary


def adiabatic(exe):
    heating_run(exe, "0")
    finish(results)


def insulated(exe):
    cold = heating_run(exe, "0")
    warm = heating_run(exe, "45")
    peak_cold = summary_value(cold, "p0_peak_temperature")
    peak_warm = summary_value(warm, "p0_peak_temperature")
    check("peak temperature with conduction below the adiabatic one (1: yes)",
          float(peak_warm < peak_cold), 1.0, 0.0)
    finish(results)


def johnson_cook(exe):
    entries = read_entries(HEATING)
    sigma_y = number(entries, "Materials/steel/Yield stress")
    m = "Materials/steel/"
    for softening, factor in (("none", 1.0), ("Johnson-Cook", 0.75)):
        summary, rows = run_study(exe, HEATING, 1, {
            "Heat/Initial temperature": "1050",
            m + "Taylor-Quinney factor": "0",
            m + "Thermal conductivity": "0",
            m + "Thermal softening": softening,
            m + "Reference temperature": "300",
            m + "Melting temperature": "1800",
            m + "Thermal softening exponent": "2"}, "softening")
        peak = max(r["max_von_mises_stress"] for r in rows)
        check(f"{softening}: largest von Mises stress / ({factor} sigma_y)",
              peak / (factor * sigma_y), 1.0, 1e-9)
    finish(results)


SLIDING = os.path.join(TOP, "parameter_files", "sliding-block.prm")
PAIR = os.path.join(TOP, "parameter_files", "oblique-pair.prm")


def friction_wall(exe):
    summary, _ = run_study(exe, SLIDING, 1, {"Heat/Enabled": "true"}, "sliding")
    heat = summary_value(summary, "p0_friction_heat")
    work = summary_value(summary, "p0_friction_work")
    if not work > 0:
        sys.exit("FAIL: no friction work: the study does not test friction heat")
    check("sliding block: friction heat / friction work", heat / work, 1.0, 1e-5)
    check("sliding block: heat balance error (largest)",
          summary_value(summary, "heat_balance_error_max"), 0.0, BALANCE)
    finish(results)


def friction_pair(exe):
    disks = {"Heat/Enabled": "true", "Dimension": "2", "Shape": "disk",
             "Global refinement": "3"}
    for p, sign in ((0, -1), (1, 1)):
        pre = f"Particles/Particle {p}/"
        disks.update({pre + "Center": f"{sign * 1.002e-3}, 0",
                      pre + "Velocity": f"{-sign * 5}, {-sign * 10}",
                      pre + "Local refinement direction": f"{-sign}, 0"})
    copper = {"Materials/Names": "steel, copper",
              "Particles/Particle 1/Material": "copper",
              "Materials/copper/Density": "7850",
              "Materials/copper/Young's modulus": "200e9",
              "Materials/copper/Poisson's ratio": "0.3",
              "Materials/copper/Thermal conductivity": "180"}
    for label, entries, share in (("equal", {}, 0.5),
                                  ("effusivity ratio 2", copper, 2 / 3)):
        summary, _ = run_study(exe, PAIR, 1, dict(disks, **entries), "pair")
        heat = [summary_value(summary, f"p{p}_friction_heat") for p in (0, 1)]
        work = sum(summary_value(summary, f"p{p}_friction_work") for p in (0, 1))
        if not work > 0:
            sys.exit("FAIL: no friction work: the study does not test friction heat")
        check(f"{label}: friction heat / friction work", sum(heat) / work,
              1.0, 1e-4)
        check(f"{label}: particle 1's share of the friction heat",
              heat[1] / sum(heat), share, 1e-9)
        check(f"{label}: heat balance error (largest)",
              summary_value(summary, "heat_balance_error_max"), 0.0, BALANCE)
    finish(results)


CONJUGATE = os.path.join(HERE, "conjugate_collision.prm")


def two_ranks(exe):
    heating_run(exe, "45", ranks=2)
    T0 = number(read_entries(SPHERE), "Heat/Initial temperature")
    one, _ = run_study(exe, SPHERE, 1, {}, "conduction, 1 rank")
    two, _ = run_study(exe, SPHERE, 2, {}, "conduction, 2 ranks")
    for key in ("p0_final_mean_temperature", "p0_final_max_temperature"):
        rise = summary_value(one, key) - T0
        check(f"conducting sphere: {key} rise, 2 ranks / 1 rank",
              (summary_value(two, key) - T0) / rise, 1.0, 1e-10)
    conjugate, _ = run_study(exe, CONJUGATE, 2, {}, "conjugate, 2 ranks")
    check("conjugate collision, 2 ranks: interface heat error (largest)",
          summary_value(conjugate, "interface_heat_error_max"), 0.0, 1e-11)
    check("conjugate collision, 2 ranks: heat balance error (largest)",
          summary_value(conjugate, "heat_balance_error_max"), 0.0, BALANCE)
    finish(results)


def sphere_theta(fo, centre):
    n = np.arange(1, 400)
    if centre:
        return float(np.sum(2 * (-1.0) ** (n + 1) * np.exp(-(n * math.pi) ** 2 * fo)))
    return float(np.sum(6 / (n * math.pi) ** 2 * np.exp(-(n * math.pi) ** 2 * fo)))


def cylinder_theta(fo, centre):
    lam = jn_zeros(0, 200)
    if centre:
        return float(np.sum(2 / (lam * j1(lam)) * np.exp(-lam ** 2 * fo)))
    return float(np.sum(4 / lam ** 2 * np.exp(-lam ** 2 * fo)))


def series_errors(exe, entries_changed, theta):
    """The largest |theta_FE - theta_series| of the mean and the centre over
    the rows with Fo >= FO_MIN."""
    entries = read_entries(SPHERE)
    m = "Materials/conductor/"
    alpha = number(entries, m + "Thermal conductivity") / (
        number(entries, m + "Density") * number(entries, m + "Specific heat"))
    R = number(entries, "Particles/Particle 0/Radius")
    T0 = number(entries, "Heat/Initial temperature")
    Ts = number(entries, "Heat/Surface temperature")
    summary, rows = run_study(exe, SPHERE, 1, entries_changed, "conduction")
    errors = {"mean": 0.0, "centre": 0.0}
    used = 0
    for r in rows:
        fo = alpha * r["time"] / R ** 2
        if fo < FO_MIN:
            continue
        used += 1
        for key, column in (("mean", "p0_mean_temperature"),
                            ("centre", "p0_max_temperature")):
            measured = (r[column] - Ts) / (T0 - Ts)
            errors[key] = max(errors[key],
                              abs(measured - theta(fo, key == "centre")))
    if used < 10:
        sys.exit(f"FAIL: only {used} rows with Fo >= {FO_MIN}")
    print(f"{entries_changed}: largest errors in theta over {used} rows: "
          f"mean {errors['mean']:.3e}, centre {errors['centre']:.3e}; "
          f"{summary_value(summary, 'n_conduction_steps'):.0f} conduction steps")
    return errors


def convergence(exe, label, base, levels, theta, bounds):
    errors = [series_errors(exe, dict(base, **{"Global refinement": str(n)}),
                            theta) for n in levels]
    for key in ("mean", "centre"):
        check(f"{label}: largest error of the {key} temperature "
              f"({levels[1]} levels)", errors[1][key], 0.0, bounds[key])
        ratio = errors[0][key] / errors[1][key]
        check(f"{label}: {key} error ratio {levels[0]} / {levels[1]} levels "
              f"= {ratio:.3g} >= 2.5 (1: yes)", float(ratio >= 2.5), 1.0, 0.0)
    finish(results)


def sphere_series(exe):
    convergence(exe, "axisymmetric",
                {"Simulation/Two-dimensional model": "axisymmetric"}, (3, 4),
                sphere_theta, {"mean": 2e-3, "centre": 2e-3})


def cylinder_series(exe):
    convergence(exe, "plane strain",
                {"Simulation/Two-dimensional model": "plane strain"}, (3, 4),
                cylinder_theta, {"mean": 2.5e-3, "centre": 2.5e-3})


def ball_3d(exe):
    convergence(exe, "3D ball",
                {"Dimension": "3", "Center": "0, 0, 0", "Shape": "sphere",
                 "Simulation/Two-dimensional model": "plane strain"}, (2, 3),
                sphere_theta, {"mean": 1.5e-2, "centre": 2.5e-2})


if __name__ == "__main__":
    exe, run = named_check(__doc__, [adiabatic, insulated, johnson_cook,
                                     friction_wall, friction_pair, two_ranks,
                                     sphere_series,
                                     cylinder_series, ball_3d])
    run(exe)
