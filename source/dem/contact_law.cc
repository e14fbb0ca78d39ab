#include <ricochet/dem/contact_law.h>

#include <algorithm>
#include <cmath>

namespace ricochet::dem
{
namespace
{
/// Thornton's yield overlap: the Hertz peak pressure (2 E* / pi)
/// sqrt(delta / R) reaches p_y.
double
yield_overlap (const PairProperties &pair)
{
  const double r = M_PI * pair.yield_pressure / (2. * pair.E_star);
  return pair.R_star * r * r;
}
} // namespace

double
normal_force (const NormalLaw       law,
              const PairProperties &pair,
              const double          delta,
              const double          delta_dot,
              NormalHistory        &history,
              double               &stiffness,
              double               &elastic)
{
  if (law == NormalLaw::hertz)
    return hertz_normal_force (pair, delta, delta_dot, stiffness, elastic);
  elastic = 0;
  if (delta <= 0)
  {
    stiffness = 0;
    return 0;
  }
  const double E = pair.E_star, R = pair.R_star;
  stiffness = 2. * E * std::sqrt (R * delta);
  // Thornton's law.
  {
    const double delta_y = yield_overlap (pair);
    if (delta >= history.delta_max)
    {
      // Loading beyond every earlier load: Hertz, then the plastic line.
      if (delta <= delta_y)
        elastic = hertz_force (E, R, delta);
      else
      {
        const double F_y = hertz_force (E, R, delta_y);
        elastic   = F_y + M_PI * pair.yield_pressure * R * (delta - delta_y);
        stiffness = M_PI * pair.yield_pressure * R;
        history.plastic = true;
        // Thornton (1997), eqs. (12)-(13): the unloading curve is Hertz's
        // with the radius R_p and the permanent overlap delta_p.
        history.R_p =
            4. * E / (3. * elastic) *
            std::pow ((2. * elastic + F_y) / (2. * M_PI * pair.yield_pressure),
                      1.5);
        history.delta_p =
            delta - std::pow (3. * elastic / (4. * E * std::sqrt (history.R_p)),
                              2. / 3.);
      }
      history.delta_max = delta;
      history.force_max = elastic;
    }
    else if (history.plastic)
    {
      const double d = delta - history.delta_p;
      elastic        = hertz_force (E, history.R_p, d);
      stiffness      = d > 0 ? 2. * E * std::sqrt (history.R_p * d) : 0.;
    }
    else
      elastic = hertz_force (E, R, delta);
  }
  const double damping =
      normal_damping_force (pair, std::sqrt (R * delta), delta_dot);
  return std::max (0., elastic + damping);
}

double
normal_stored_energy (const NormalLaw       law,
                      const PairProperties &pair,
                      const double          delta,
                      const NormalHistory  &history)
{
  if (law == NormalLaw::thornton && history.plastic)
    return hertz_energy (pair.E_star, history.R_p, delta - history.delta_p);
  return hertz_energy (pair.E_star, pair.R_star, delta);
}

double
restitution_for_damping (const double c_n)
{
  // RK4 of the self-similar impact (contact_law.h); the contact lasts about
  // 2.94 time units without damping, less with it.
  const double ds           = 2e-4;
  const double c            = 2. * std::sqrt (15. / 8.) * c_n;
  auto         acceleration = [c] (const double x, const double v)
  {
    if (x <= 0)
      return 0.;
    const double force =
        1.25 * x * std::sqrt (x) + c * std::sqrt (std::sqrt (x)) * v;
    return -std::max (0., force);
  };
  double x = 0, v = 1;
  for (unsigned int step = 0; step < 1000000; ++step)
  {
    const double k1x = v, k1v = acceleration (x, v);
    const double k2x = v + 0.5 * ds * k1v,
                 k2v = acceleration (x + 0.5 * ds * k1x, k2x);
    const double k3x = v + 0.5 * ds * k2v,
                 k3v = acceleration (x + 0.5 * ds * k2x, k3x);
    const double k4x = v + ds * k3v, k4v = acceleration (x + ds * k3x, k4x);
    const double x_new = x + ds / 6. * (k1x + 2. * k2x + 2. * k3x + k4x);
    const double v_new = v + ds / 6. * (k1v + 2. * k2v + 2. * k3v + k4v);
    if (step > 0 && x_new <= 0)
    {
      // Separation inside this step: the speed where x crosses zero
      // (linear in the step).
      const double w = x / (x - x_new);
      return -(v + w * (v_new - v));
    }
    x = x_new;
    v = v_new;
  }
  return 0.; // never separates: fully damped
}

double
damping_for_restitution (const double e)
{
  if (e >= 1)
    return 0.;
  // e(c_n) falls monotonically from 1 at c_n = 0; bracket, then bisect.
  double low = 0, high = 1;
  while (restitution_for_damping (high) > e && high < 1e3)
    high *= 2;
  for (unsigned int i = 0; i < 60 && high - low > 1e-12; ++i)
  {
    const double mid                                 = 0.5 * (low + high);
    (restitution_for_damping (mid) > e ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double
thornton_yield_speed (const PairProperties &pair)
{
  const double E = pair.E_star, R = pair.R_star, p = pair.yield_pressure;
  const double f = M_PI / (2. * E);
  return f * f *
         std::sqrt (8. * M_PI * R * R * R * std::pow (p, 5) /
                    (15. * pair.m_star));
}

double
thornton_restitution (const PairProperties &pair, const double v)
{
  const double Vy = thornton_yield_speed (pair);
  if (v <= Vy)
    return 1.;
  const double r = Vy / v;
  return std::sqrt (6. * std::sqrt (3.) / 5.) * std::sqrt (1. - r * r / 6.) *
         std::pow (r / (r + 2. * std::sqrt (6. / 5. - r * r / 5.)), 0.25);
}
} // namespace ricochet::dem
