#include <ricochet/base/choice.h>
#include <ricochet/base/parameters.h>
#include <ricochet/material/solid_material.h>

#include <cmath>

namespace ricochet
{
namespace
{
/// Materials/<name>/Model: J2 plasticity (true) or elastic.
const Choice<bool> &
model_choice ()
{
  static const Choice<bool> c{{"elastic", false}, {"J2 plasticity", true}};
  return c;
}
} // namespace

void
SolidMaterial::declare_parameters (dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  model_choice ().declare (
      prm,
      "Model",
      false,
      "Constitutive model. elastic: isotropic hypoelastic "
      "with the Jaumann stress rate. J2 plasticity: the same "
      "elastic response with a von Mises yield surface, "
      "radial return and isotropic hardening (entries Yield "
      "stress, Hardening law, ...).");
  prm.declare_entry (
      "Density", "7850", Double (), "Mass density [kg/m^3], > 0.");
  prm.declare_entry (
      "Young's modulus", "200e9", Double (), "Young's modulus E [Pa], > 0.");
  prm.declare_entry ("Poisson's ratio",
                     "0.3",
                     Double (),
                     "Poisson's ratio nu, in the open interval (-1, 0.5).");
  J2Plasticity::declare_parameters (prm);
  ThermalProperties::declare_parameters (prm);
}

void
SolidMaterial::parse_parameters (const dealii::ParameterHandler &prm,
                                 const std::string              &where)
{
  density        = parameters::get_positive (prm, where, "Density");
  youngs_modulus = parameters::get_positive (prm, where, "Young's modulus");
  poissons_ratio = parameters::get_in_open_interval (
      prm, where, "Poisson's ratio", -1., 0.5);
  plastic = model_choice ().get (prm, where, "Model");
  if (plastic)
    plasticity.parse_parameters (prm, where);
  thermal.parse_parameters (prm, where);
}

double
SolidMaterial::p_wave_speed () const
{
  return std::sqrt ((lame_lambda () + 2. * shear_modulus ()) / density);
}
} // namespace ricochet
