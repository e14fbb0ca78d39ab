#include <ricochet/base/choice.h>
#include <ricochet/base/parameters.h>
#include <ricochet/material/thermal_properties.h>

namespace ricochet
{
namespace
{
const Choice<ThermalProperties::Softening> &
softening_choice ()
{
  using S = ThermalProperties::Softening;
  static const Choice<S> c{{"none", S::none},
                           {"Johnson-Cook", S::johnson_cook}};
  return c;
}
} // namespace

void
ThermalProperties::declare_parameters (dealii::ParameterHandler &prm)
{
  using dealii::Patterns::Double;
  prm.declare_entry ("Thermal conductivity",
                     "45",
                     Double (),
                     "k [W/(m K)], >= 0 (0: no conduction, adiabatic "
                     "heating). Used where Heat/Enabled = true.");
  prm.declare_entry ("Specific heat",
                     "470",
                     Double (),
                     "c [J/(kg K)], > 0: the heat capacity per unit mass.");
  prm.declare_entry ("Taylor-Quinney factor",
                     "0.9",
                     Double (),
                     "beta in [0, 1]: the fraction of the plastic work that "
                     "becomes heat (the rest is stored in the "
                     "microstructure); about 0.9 for metals (Taylor and "
                     "Quinney 1934).");
  softening_choice ().declare (
      prm,
      "Thermal softening",
      Softening::none,
      "The flow stress's dependence on temperature (Model = J2 "
      "plasticity, Heat/Enabled = true). none; Johnson-Cook: sigma_y(e) "
      "(1 - T*^m), T* = (T - T_r)/(T_m - T_r) in [0, 1] (Johnson and "
      "Cook 1983), T the cell's mean temperature, updated with the heat.");
  prm.declare_entry ("Reference temperature",
                     "293.15",
                     Double (),
                     "T_r [K] of Johnson-Cook softening: no softening "
                     "below it, > 0.");
  prm.declare_entry ("Melting temperature",
                     "1793",
                     Double (),
                     "T_m [K] of Johnson-Cook softening, > Reference "
                     "temperature: no strength at and above it.");
  prm.declare_entry ("Thermal softening exponent",
                     "1",
                     Double (),
                     "m of Johnson-Cook softening, > 0.");
}

void
ThermalProperties::parse_parameters (const dealii::ParameterHandler &prm,
                                     const std::string              &where)
{
  conductivity = prm.get_double ("Thermal conductivity");
  parameters::require (conductivity >= 0,
                       where,
                       "Thermal conductivity",
                       prm.get ("Thermal conductivity"),
                       "a number >= 0");
  specific_heat  = parameters::get_positive (prm, where, "Specific heat");
  taylor_quinney = prm.get_double ("Taylor-Quinney factor");
  parameters::require (taylor_quinney >= 0 && taylor_quinney <= 1,
                       where,
                       "Taylor-Quinney factor",
                       prm.get ("Taylor-Quinney factor"),
                       "a number in [0, 1]");
  softening = softening_choice ().get (prm, where, "Thermal softening");
  reference_temperature =
      parameters::get_positive (prm, where, "Reference temperature");
  melting_temperature = prm.get_double ("Melting temperature");
  parameters::require (melting_temperature > reference_temperature,
                       where,
                       "Melting temperature",
                       prm.get ("Melting temperature"),
                       "a temperature above Reference temperature (" +
                           prm.get ("Reference temperature") + " K)");
  softening_exponent =
      parameters::get_positive (prm, where, "Thermal softening exponent");
}
} // namespace ricochet
