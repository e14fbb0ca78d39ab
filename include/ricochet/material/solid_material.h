#ifndef ricochet_material_solid_material_h
#define ricochet_material_solid_material_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/material/j2_plasticity.h>
#include <ricochet/material/thermal_properties.h>

#include <string>

namespace ricochet
{
/**
 * A particle's material: isotropic (hypo)elastic data — density, Young's
 * modulus and Poisson's ratio, with the derived Lamé constants and wave
 * speeds — and, for Model = J2 plasticity, the von Mises flow curve.
 */
struct SolidMaterial
{
  std::string name;
  double      density        = 7850.;
  double      youngs_modulus = 200e9;
  double      poissons_ratio = 0.3;
  /// Model = J2 plasticity (else elastic).
  bool         plastic = false;
  J2Plasticity plasticity;
  /// Conductivity, heat capacity, Taylor–Quinney factor, softening (used
  /// with Heat/Enabled = true).
  ThermalProperties thermal;

  static void
  declare_parameters (dealii::ParameterHandler &prm);

  /// Reads the entries of the current subsection; `where` names it.
  void
  parse_parameters (const dealii::ParameterHandler &prm,
                    const std::string              &where);

  double
  lame_lambda () const
  {
    return youngs_modulus * poissons_ratio /
           ((1. + poissons_ratio) * (1. - 2. * poissons_ratio));
  }

  double
  shear_modulus () const
  {
    return youngs_modulus / (2. * (1. + poissons_ratio));
  }

  /// Dilatational (P) wave speed sqrt((lambda + 2 mu) / rho).
  double
  p_wave_speed () const;
};
} // namespace ricochet

#endif
