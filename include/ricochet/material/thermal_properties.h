#ifndef ricochet_material_thermal_properties_h
#define ricochet_material_thermal_properties_h

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <string>

namespace ricochet
{
/**
 * A particle material's thermal data (entries of its Materials/<name>
 * subsection, used where Heat/Enabled = true): conductivity, specific heat,
 * the Taylor–Quinney fraction of plastic work that becomes heat, and the
 * optional thermal softening of the flow stress.
 */
struct ThermalProperties
{
  double conductivity  = 45.;  ///< k [W/(m K)]
  double specific_heat = 470.; ///< c [J/(kg K)]
  /// beta: heat / plastic work (Taylor & Quinney 1934: about 0.9 for
  /// metals).
  double taylor_quinney = 0.9;
  enum class Softening
  {
    none,
    johnson_cook
  };
  Softening softening = Softening::none;
  /// Johnson & Cook (1983): sigma_y(e, T) = sigma_y(e) (1 - T*^m), T* =
  /// (T - T_r) / (T_m - T_r), clipped to [0, 1].
  double reference_temperature = 293.15; ///< T_r [K]
  double melting_temperature   = 1793.;  ///< T_m [K]
  double softening_exponent    = 1.;     ///< m

  /// The factor on the flow stress at temperature T.
  double
  softening_factor (const double T) const
  {
    if (softening == Softening::none || !(T > reference_temperature))
      return 1.;
    const double star = (T - reference_temperature) /
                        (melting_temperature - reference_temperature);
    return star >= 1. ? 0. : 1. - std::pow (star, softening_exponent);
  }

  static void
  declare_parameters (dealii::ParameterHandler &prm);

  /// Reads the entries of the current (material) subsection; `where`
  /// names it.
  void
  parse_parameters (const dealii::ParameterHandler &prm,
                    const std::string              &where);
};
} // namespace ricochet

#endif
