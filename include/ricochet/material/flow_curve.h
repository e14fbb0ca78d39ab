#ifndef ricochet_material_flow_curve_h
#define ricochet_material_flow_curve_h

/**
 * @file
 * Isotropic hardening of J2 (von Mises) plasticity and the radial return
 * that keeps the Cauchy stress on the yield surface. deal.II-free and
 * header-only, so that the material-point tests and the solid kernel run the
 * same code (as material/jaumann_update.h).
 *
 * Stress storage as in jaumann_update.h: 3D [xx, yy, zz, xy, yz, xz]; 2D
 * plane strain [xx, yy, zz, xy].
 */

#include <algorithm>
#include <cmath>
#include <vector>

namespace ricochet
{
/**
 * Flow stress sigma_y as a function of the equivalent plastic strain e:
 *  - linear: sigma_y = sigma_0 + H e
 *  - Swift:  sigma_y = K (e_0 + e)^n      (initial yield K e_0^n)
 *  - Ludwik: sigma_y = sigma_0 + K e^n
 *  - table:  piecewise linear through (e_i, sigma_i), e_0 = 0; beyond the
 *            last point the last segment's slope continues.
 * All are non-decreasing in e (no softening), so the radial return has one
 * solution.
 */
struct FlowCurve
{
  enum class Law
  {
    linear,
    swift,
    ludwik,
    table
  };
  Law                 law     = Law::linear;
  double              sigma_0 = 0; ///< initial yield stress (linear, Ludwik)
  double              H       = 0; ///< linear hardening modulus
  double              K       = 0; ///< Swift / Ludwik coefficient
  double              e_0     = 0; ///< Swift reference strain
  double              n       = 1; ///< Swift / Ludwik exponent
  std::vector<double> strains, stresses; ///< table

  double
  flow_stress (const double e) const
  {
    switch (law)
    {
    case Law::linear:
      return sigma_0 + H * e;
    case Law::swift:
      return K * std::pow (e_0 + e, n);
    case Law::ludwik:
      return sigma_0 + (e > 0 ? K * std::pow (e, n) : 0.);
    case Law::table:
    default:
    {
      const std::size_t i = segment (e);
      return stresses[i] + table_slope (i) * (e - strains[i]);
    }
    }
  }

  /// d sigma_y / d e (right derivative; Ludwik's is capped at e = 0).
  double
  slope (const double e) const
  {
    switch (law)
    {
    case Law::linear:
      return H;
    case Law::swift:
      return K * n * std::pow (e_0 + e, n - 1);
    case Law::ludwik:
      return K * n * std::pow (std::max (e, 1e-12), n - 1);
    case Law::table:
    default:
      return table_slope (segment (e));
    }
  }

  double
  initial_yield_stress () const
  {
    return flow_stress (0.);
  }

private:
  std::size_t
  segment (const double e) const
  {
    // Last i with strains[i] <= e (tables are short; linear search).
    std::size_t i = 0;
    while (i + 2 < strains.size () && strains[i + 1] <= e)
      ++i;
    return i;
  }

  double
  table_slope (const std::size_t i) const
  {
    return strains.size () < 2 ? 0.
                               : (stresses[i + 1] - stresses[i]) /
                                     (strains[i + 1] - strains[i]);
  }
};

namespace j2
{
/// Von Mises equivalent stress sqrt(3/2 s:s) and the deviator s.
template <int ns>
inline double
deviator (const double (&sigma)[ns], double (&s)[ns])
{
  const double p  = (sigma[0] + sigma[1] + sigma[2]) / 3.;
  double       ss = 0;
  for (int i = 0; i < ns; ++i)
  {
    s[i] = sigma[i] - (i < 3 ? p : 0.);
    ss += (i < 3 ? 1. : 2.) * s[i] * s[i];
  }
  return std::sqrt (1.5 * ss);
}

/**
 * Radial return (Wilkins 1964; Simo & Hughes 1998, box 3.2) of a trial
 * Cauchy stress: when q = sqrt(3/2 s:s) exceeds sigma_y(e), solve
 * q - 3 G de - sigma_y(e + de) = 0 for the increment de of equivalent
 * plastic strain (Newton, safeguarded by bisection on [0, (q - sigma_y)/3G],
 * which brackets the root for any non-decreasing flow curve), scale the
 * deviator by (1 - 3 G de / q) and keep the pressure. Updates e and returns
 * the plastic work per unit volume, sigma_y(e_{n+1}) de (= s : d eps_p).
 * `scale` multiplies the flow curve (thermal softening, held over the
 * step: ThermalProperties::softening_factor).
 */
template <int ns>
inline double
radial_return (double (&sigma)[ns],
               double          &e,
               const double     shear_modulus,
               const FlowCurve &curve,
               const double     scale = 1.)
{
  double       s[ns];
  const double q = deviator (sigma, s);
  const double f = q - scale * curve.flow_stress (e);
  if (!(f > 0))
    return 0.;
  const double G3 = 3. * shear_modulus;
  double       lo = 0, hi = f / G3;
  double       de = f / (G3 + scale * curve.slope (e));
  for (int it = 0; it < 60; ++it)
  {
    if (!(de > lo && de < hi))
      de = 0.5 * (lo + hi);
    const double g = q - G3 * de - scale * curve.flow_stress (e + de);
    if (g > 0)
      lo = de;
    else
      hi = de;
    const double step = g / (G3 + scale * curve.slope (e + de));
    de += step;
    if (std::abs (step) <= 1e-15 * de || hi - lo <= 1e-15 * hi)
      break;
  }
  de               = std::clamp (de, lo, hi);
  const double fac = 1. - G3 * de / q;
  const double p   = (sigma[0] + sigma[1] + sigma[2]) / 3.;
  for (int i = 0; i < ns; ++i)
    sigma[i] = fac * s[i] + (i < 3 ? p : 0.);
  e += de;
  return scale * curve.flow_stress (e) * de;
}
} // namespace j2
} // namespace ricochet

#endif
