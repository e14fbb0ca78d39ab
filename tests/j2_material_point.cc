// J2 plasticity at a material point: the Jaumann update
// (material/jaumann_update.h) followed by the radial return
// (material/flow_curve.h), the same code the solid kernel runs, against
// analytic answers for every hardening law (linear, perfectly plastic,
// Swift, Ludwik, table):
//  - uniaxial strain (3D and 2D plane strain): the deviatoric strain splits
//    additively, so q + 3 G e_p = 2 G eps; with q = sigma_y(e_p) this fixes
//    e_p(eps), and sigma_xx = K eps + 2/3 q;
//  - uniaxial stress (lateral strain found at every step so that
//    sigma_yy = sigma_zz = 0): eps = sigma_y(e_p)/E + e_p, sigma = sigma_y;
//  - during plastic flow the stress stays on the yield surface;
//  - large simple shear of an elastic-perfectly plastic material saturates
//    at sigma_xy = sigma_y / sqrt(3);
//  - a superposed rigid spin rotates the stress and changes nothing else.
#include <ricochet/material/flow_curve.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/material/thermal_properties.h>

#include "test_tools.h"

#include <cmath>
#include <functional>
#include <string>

using namespace ricochet;
using ricochet_test::check_below;
using ricochet_test::check_close;

namespace
{
const double E = 200e9, nu = 0.3;
const double G      = E / (2 * (1 + nu)),
             lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
const double bulk   = lambda + 2 * G / 3;

// Root of a monotone increasing function on [lo, hi] by bisection.
double
solve (const std::function<double (double)> &f, double lo, double hi)
{
  for (int i = 0; i < 200 && hi - lo > 1e-17 * (1 + hi); ++i)
  {
    const double mid        = 0.5 * (lo + hi);
    (f (mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Law
{
  std::string name;
  FlowCurve   curve;
};

std::vector<Law>
laws ()
{
  std::vector<Law> all;
  FlowCurve        c;
  c.law     = FlowCurve::Law::linear;
  c.sigma_0 = 400e6;
  c.H       = 2e9;
  all.push_back ({"linear", c});
  c.H = 0;
  all.push_back ({"perfectly plastic", c});
  c     = FlowCurve ();
  c.law = FlowCurve::Law::swift;
  c.K   = 900e6;
  c.e_0 = 0.01;
  c.n   = 0.2;
  all.push_back ({"Swift", c});
  c         = FlowCurve ();
  c.law     = FlowCurve::Law::ludwik;
  c.sigma_0 = 300e6;
  c.K       = 500e6;
  c.n       = 0.4;
  all.push_back ({"Ludwik", c});
  c          = FlowCurve ();
  c.law      = FlowCurve::Law::table;
  c.strains  = {0, 0.002, 0.01, 0.05};
  c.stresses = {350e6, 380e6, 420e6, 450e6};
  all.push_back ({"table", c});
  return all;
}

// q - sigma_y(e_p) after a step; 0 on the yield surface.
template <int ns>
double
yield_residual (const double (&s)[ns], const double e, const FlowCurve &curve)
{
  double dev[ns];
  return j2::deviator (s, dev) - curve.flow_stress (e);
}

template <int dim>
void
uniaxial_strain (const Law &law)
{
  constexpr int ns    = jaumann::n_stress_components<dim>;
  double        s[ns] = {}, e = 0, L[dim][dim] = {};
  const double  eps_end = 0.05, dt = 1e-6;
  const int     n = 2000;
  L[0][0]         = eps_end / (n * dt);
  double worst    = 0;
  for (int i = 0; i < n; ++i)
  {
    jaumann::update_elastic<double, dim> (s, L, dt, lambda, 2 * G);
    if (j2::radial_return<ns> (s, e, G, law.curve) > 0)
      worst = std::max (worst,
                        std::abs (yield_residual (s, e, law.curve)) /
                            law.curve.flow_stress (e));
  }
  // Analytic: q + 3 G e_p = 2 G eps with q = sigma_y(e_p).
  const double eps = eps_end;
  const double ep =
      solve ([&] (double x)
             { return law.curve.flow_stress (x) + 3 * G * x - 2 * G * eps; },
             0.,
             eps);
  const double      q   = law.curve.flow_stress (ep);
  const double      sxx = bulk * eps + 2. / 3. * q;
  const double      syy = bulk * eps - 1. / 3. * q;
  const std::string tag =
      " (" + law.name + ", uniaxial strain " + std::to_string (dim) + "D)";
  check_close ("sigma_xx / analytic - 1" + tag, s[0] / sxx - 1, 0, 1e-8);
  check_close ("sigma_yy / analytic - 1" + tag, s[1] / syy - 1, 0, 1e-8);
  check_close ("e_p / analytic - 1" + tag, e / ep - 1, 0, 1e-8);
  check_below (
      "max |q - sigma_y| / sigma_y in plastic steps" + tag, worst, 1e-12);
}

// scale: a factor on the flow curve (thermal softening), the same in the
// radial return and in the analytic answer.
void
uniaxial_stress (const Law &law, const double scale = 1.)
{
  double       s[6] = {}, e = 0;
  const double eps_end = 0.05, dt = 1e-6;
  const int    n     = 2000;
  const double rate  = eps_end / (n * dt);
  double       worst = 0;
  for (int i = 0; i < n; ++i)
  {
    // Lateral strain rate x such that sigma_yy(x) = 0 after the step.
    double trial[6], trial_e = 0;
    auto   lateral = [&] (const double x)
    {
      std::copy (s, s + 6, trial);
      trial_e        = e;
      double L[3][3] = {};
      L[0][0]        = rate;
      L[1][1] = L[2][2] = x;
      jaumann::update_elastic<double, 3> (trial, L, dt, lambda, 2 * G);
      j2::radial_return<6> (trial, trial_e, G, law.curve, scale);
      return trial[1];
    };
    const double x = solve (lateral, -rate, 0.);
    lateral (x);
    const bool plastic = trial_e > e;
    std::copy (trial, trial + 6, s);
    e = trial_e;
    if (plastic)
    {
      double dev[6];
      worst = std::max (
          worst,
          std::abs (j2::deviator (s, dev) - scale * law.curve.flow_stress (e)) /
              (scale * law.curve.flow_stress (e)));
    }
  }
  // Analytic: eps = scale sigma_y(e_p)/E + e_p.
  const double ep =
      solve ([&] (double y)
             { return scale * law.curve.flow_stress (y) / E + y - eps_end; },
             0.,
             eps_end);
  const std::string tag =
      " (" + law.name + ", uniaxial stress" +
      (scale != 1. ? ", softened by " + std::to_string (scale) + ")" : ")");
  check_close ("sigma_xx / sigma_y(e_p) - 1" + tag,
               s[0] / (scale * law.curve.flow_stress (ep)) - 1,
               0,
               1e-8);
  check_close ("e_p / analytic - 1" + tag, e / ep - 1, 0, 1e-8);
  check_below ("|sigma_yy| / sigma_xx" + tag, std::abs (s[1] / s[0]), 1e-10);
  check_below (
      "max |q - sigma_y| / sigma_y in plastic steps" + tag, worst, 1e-12);
}
} // namespace

int
main ()
{
  for (const auto &law : laws ())
  {
    uniaxial_strain<3> (law);
    uniaxial_strain<2> (law);
    uniaxial_stress (law);
  }

  // Johnson–Cook thermal softening: the factor (1 - T*^m) at T_r, halfway
  // and at T_m, and the radial return with the softened curve under
  // uniaxial stress (sigma = factor sigma_y(e_p), eps = sigma / E + e_p).
  {
    ThermalProperties jc;
    jc.softening             = ThermalProperties::Softening::johnson_cook;
    jc.reference_temperature = 300;
    jc.melting_temperature   = 1800;
    jc.softening_exponent    = 2;
    check_close ("Johnson-Cook factor at T_r", jc.softening_factor (300), 1, 0);
    check_close (
        "Johnson-Cook factor below T_r", jc.softening_factor (200), 1, 0);
    check_close ("Johnson-Cook factor halfway, m = 2",
                 jc.softening_factor (1050),
                 0.75,
                 1e-15);
    check_close (
        "Johnson-Cook factor at T_m", jc.softening_factor (1800), 0, 0);
    check_close (
        "Johnson-Cook factor above T_m", jc.softening_factor (2500), 0, 0);
    ThermalProperties none = jc;
    none.softening         = ThermalProperties::Softening::none;
    check_close ("no softening at 1050 K", none.softening_factor (1050), 1, 0);
    for (const auto &law : laws ())
      uniaxial_stress (law, jc.softening_factor (1050));
  }

  // Large simple shear, elastic-perfectly plastic. With the Jaumann rate
  // the steady state is s11 = -s22 = k^2/G, s12 = k sqrt(1 - (k/G)^2),
  // k = sigma_y/sqrt 3 (from 0 = 2G(D - lambda s) + W s - s W on the yield
  // surface): s12 saturates at sigma_y/sqrt 3 to 5e-6. The discrete steady
  // state approaches it to first order in gamma_dot dt (s11: +4 % at
  // 20000 steps, +1 % at 80000).
  {
    FlowCurve perfect;
    perfect.sigma_0 = 400e6;
    const double k  = 400e6 / std::sqrt (3.);
    for (const int dim : {3, 2})
    {
      double       s3[6] = {}, s2[4] = {}, e = 0;
      const double gamma = 5, dt = 1e-6;
      const int    n        = 80000;
      double       L3[3][3] = {}, L2[2][2] = {};
      L3[0][1] = L2[0][1] = gamma / (n * dt);
      for (int i = 0; i < n; ++i)
        if (dim == 3)
        {
          jaumann::update_elastic<double, 3> (s3, L3, dt, lambda, 2 * G);
          j2::radial_return<6> (s3, e, G, perfect);
        }
        else
        {
          jaumann::update_elastic<double, 2> (s2, L2, dt, lambda, 2 * G);
          j2::radial_return<4> (s2, e, G, perfect);
        }
      const double      sxy = dim == 3 ? s3[3] : s2[3];
      const double      sxx = dim == 3 ? s3[0] : s2[0];
      const std::string tag =
          " (simple shear to gamma 5, " + std::to_string (dim) + "D)";
      check_close ("sigma_xy / (sigma_y/sqrt 3)" + tag, sxy / k, 1, 1e-5);
      check_close ("sigma_xy / (k sqrt(1 - (k/G)^2))" + tag,
                   sxy / (k * std::sqrt (1 - (k / G) * (k / G))),
                   1,
                   1e-6);
      check_close ("sigma_xx / (k^2/G)" + tag, sxx / (k * k / G), 1, 0.02);
    }
  }

  // A plastic state, then a rigid spin: the stress rotates by the
  // accumulated Hughes-Winget angle, invariants and e_p stay.
  {
    const FlowCurve curve = laws ()[0].curve;
    double          s[6] = {}, e = 0, L[3][3] = {};
    const double    dt = 1e-6;
    L[0][0]            = 0.01 / (1000 * dt);
    L[1][2]            = 0.004 / (1000 * dt);
    L[2][1]            = 0.004 / (1000 * dt);
    for (int i = 0; i < 1000; ++i)
    {
      jaumann::update_elastic<double, 3> (s, L, dt, lambda, 2 * G);
      j2::radial_return<6> (s, e, G, curve);
    }
    const double before[6] = {s[0], s[1], s[2], s[3], s[4], s[5]};
    const double e_before  = e;
    double       dev[6];
    const double q_before = j2::deviator (s, dev);
    // Spin about z at omega: W = omega (e2 (x) e1 - e1 (x) e2).
    const double omega   = 1e5;
    double       W[3][3] = {};
    W[1][0]              = omega;
    W[0][1]              = -omega;
    const int n          = 5000;
    for (int i = 0; i < n; ++i)
    {
      jaumann::update_elastic<double, 3> (s, W, dt, lambda, 2 * G);
      j2::radial_return<6> (s, e, G, curve);
    }
    // Each step rotates by 2 atan(omega dt / 2) (Cayley transform).
    const double angle = n * 2 * std::atan (0.5 * omega * dt);
    const double c = std::cos (angle), sn = std::sin (angle);
    const double Rxx =
        c * c * before[0] - 2 * c * sn * before[3] + sn * sn * before[1];
    const double Rxy =
        c * sn * (before[0] - before[1]) + (c * c - sn * sn) * before[3];
    const double Rxz = c * before[5] - sn * before[4];
    check_close ("spin: sigma_xx / rotated", s[0] / Rxx, 1, 1e-10);
    check_close ("spin: sigma_xy / scale", (s[3] - Rxy) / q_before, 0, 1e-10);
    check_close ("spin: sigma_xz / scale", (s[5] - Rxz) / q_before, 0, 1e-10);
    check_close ("spin: sigma_zz unchanged / scale",
                 (s[2] - before[2]) / q_before,
                 0,
                 1e-10);
    check_close (
        "spin: q / q before", j2::deviator (s, dev) / q_before, 1, 1e-11);
    check_close ("spin: e_p unchanged", e - e_before, 0, 1e-15);
  }
  return ricochet_test::result ();
}
