#include <ricochet/base/parameters.h>
#include <ricochet/material/elastic_material.h>

#include <cmath>

namespace ricochet
{
void
ElasticMaterial::declare_parameters (dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  using dealii::Patterns::Selection;
  prm.declare_entry ("Model",
                     "elastic",
                     Selection ("elastic"),
                     "Constitutive model. elastic: isotropic hypoelastic "
                     "with the Jaumann stress rate.");
  prm.declare_entry (
      "Density", "7850", Double (), "Mass density [kg/m^3], > 0.");
  prm.declare_entry (
      "Young's modulus", "200e9", Double (), "Young's modulus E [Pa], > 0.");
  prm.declare_entry ("Poisson's ratio",
                     "0.3",
                     Double (),
                     "Poisson's ratio nu, in the open interval (-1, 0.5).");
}

void
ElasticMaterial::parse_parameters (const dealii::ParameterHandler &prm,
                                   const std::string              &where)
{
  density        = parameters::get_positive (prm, where, "Density");
  youngs_modulus = parameters::get_positive (prm, where, "Young's modulus");
  poissons_ratio = parameters::get_in_open_interval (
      prm, where, "Poisson's ratio", -1., 0.5);
}

double
ElasticMaterial::p_wave_speed () const
{
  return std::sqrt ((lame_lambda () + 2. * shear_modulus ()) / density);
}
} // namespace ricochet
