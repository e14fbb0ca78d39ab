#ifndef ricochet_fluid_ssp_runge_kutta_h
#define ricochet_fluid_ssp_runge_kutta_h

#include <ricochet/base/exceptions.h>

#include <array>

namespace ricochet
{
/**
 * The strong-stability-preserving Runge–Kutta schemes of the gas (Shu &
 * Osher 1988; Gottlieb, Shu & Tadmor 2001), one table for the fixed and
 * the moving-mesh advance and for the loads:
 *
 *   Shu–Osher form  U^(k) = a_k U^n + (1 - a_k) (U^(k-1) + dt L(U^(k-1))),
 *   stage k evaluated at t + tau_k dt,
 *   Butcher weights b_k: the step's update is dt sum_k b_k L(U^(k-1)), so
 *   sum_k b_k F_k is the load whose impulse the cells received exactly.
 *
 *   SSP-RK2 (Heun):   a = (0, 1/2),      tau = (0, 1),      b = (1/2, 1/2)
 *   SSP-RK3:          a = (0, 3/4, 1/3), tau = (0, 1, 1/2), b = (1/6, 1/6,
 *   2/3)
 */
struct SSPRungeKutta
{
  unsigned int          stages;
  std::array<double, 3> a, tau, b;

  /// The scheme of order 2 or 3 (Gas/Runge-Kutta stages).
  static const SSPRungeKutta &
  of_order (const unsigned int order)
  {
    static const SSPRungeKutta rk2{
        2, {{0., 0.5, 0.}}, {{0., 1., 0.}}, {{0.5, 0.5, 0.}}};
    static const SSPRungeKutta rk3{
        3, {{0., 0.75, 1. / 3.}}, {{0., 1., 0.5}}, {{1. / 6, 1. / 6, 2. / 3}}};
    AssertThrow (order == 2 || order == 3,
                 dealii::ExcMessage ("SSP Runge-Kutta of order 2 or 3 only"));
    return order == 2 ? rk2 : rk3;
  }
};
} // namespace ricochet

#endif
