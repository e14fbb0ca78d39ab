#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/material/j2_plasticity.h>

#include <deal.II/base/utilities.h>

#include <sstream>

namespace ricochet
{
namespace
{
const Choice<FlowCurve::Law> &
hardening_law_choice ()
{
  static const Choice<FlowCurve::Law> c{{"linear", FlowCurve::Law::linear},
                                        {"Swift", FlowCurve::Law::swift},
                                        {"Ludwik", FlowCurve::Law::ludwik},
                                        {"table", FlowCurve::Law::table}};
  return c;
}
} // namespace

void
J2Plasticity::declare_parameters (dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.declare_entry ("Yield stress",
                     "500e6",
                     Double (),
                     "Initial yield stress sigma_0 [Pa] of the linear and "
                     "Ludwik flow curves, > 0 (Model = J2 plasticity).");
  hardening_law_choice ().declare (
      prm,
      "Hardening law",
      FlowCurve::Law::linear,
      "Flow stress against equivalent plastic strain e: "
      "linear sigma_0 + H e; Swift K (e_0 + e)^n; Ludwik "
      "sigma_0 + K e^n; table: piecewise linear through "
      "'Flow table' (the last slope continues beyond it).");
  prm.declare_entry ("Hardening modulus",
                     "0",
                     Double (),
                     "H [Pa] of the linear law, >= 0 (0: perfectly plastic).");
  prm.declare_entry ("Hardening coefficient",
                     "0",
                     Double (),
                     "K [Pa] of the Swift and Ludwik laws, > 0 for Swift, "
                     ">= 0 for Ludwik.");
  prm.declare_entry ("Hardening exponent",
                     "0.2",
                     Double (),
                     "n of the Swift and Ludwik laws, in (0, 1].");
  prm.declare_entry ("Reference strain",
                     "0.002",
                     Double (),
                     "e_0 of the Swift law, > 0; the initial yield stress "
                     "is K e_0^n.");
  prm.declare_entry ("Flow table",
                     "",
                     Anything (),
                     "Pairs 'e:sigma_y' separated by commas, for example "
                     "'0:350e6, 0.05:420e6, 0.5:600e6': the first strain 0, "
                     "strains increasing, stresses > 0 and non-decreasing.");
}

void
J2Plasticity::parse_parameters (const dealii::ParameterHandler &prm,
                                const std::string              &where)
{
  using Law      = FlowCurve::Law;
  const Law law  = hardening_law_choice ().get (prm, where, "Hardening law");
  flow_curve     = FlowCurve ();
  flow_curve.law = law;
  if (law == Law::linear)
  {
    flow_curve.sigma_0 = parameters::get_positive (prm, where, "Yield stress");
    flow_curve.H       = prm.get_double ("Hardening modulus");
    parameters::require (flow_curve.H >= 0,
                         where,
                         "Hardening modulus",
                         prm.get ("Hardening modulus"),
                         "a number >= 0 (no softening)");
  }
  else if (law == Law::swift || law == Law::ludwik)
  {
    flow_curve.n = prm.get_double ("Hardening exponent");
    parameters::require (flow_curve.n > 0 && flow_curve.n <= 1,
                         where,
                         "Hardening exponent",
                         prm.get ("Hardening exponent"),
                         "a number in (0, 1]");
    flow_curve.K = prm.get_double ("Hardening coefficient");
    if (law == Law::swift)
    {
      parameters::require (flow_curve.K > 0,
                           where,
                           "Hardening coefficient",
                           prm.get ("Hardening coefficient"),
                           "a number > 0 for the Swift law");
      flow_curve.e_0 =
          parameters::get_positive (prm, where, "Reference strain");
    }
    else
    {
      parameters::require (flow_curve.K >= 0,
                           where,
                           "Hardening coefficient",
                           prm.get ("Hardening coefficient"),
                           "a number >= 0 for the Ludwik law");
      flow_curve.sigma_0 =
          parameters::get_positive (prm, where, "Yield stress");
    }
  }
  else
  {
    const std::string text  = prm.get ("Flow table");
    const auto        pairs = dealii::Utilities::split_string_list (text, ',');
    bool              ok    = pairs.size () >= 2;
    for (const auto &pair : pairs)
    {
      const auto parts = dealii::Utilities::split_string_list (pair, ':');
      double     e = -1, s = -1;
      try
      {
        if (parts.size () == 2)
        {
          e = std::stod (parts[0]);
          s = std::stod (parts[1]);
        }
      }
      catch (...)
      {
        e = s = -1;
      }
      ok = ok && parts.size () == 2 && s > 0 &&
           (flow_curve.strains.empty () ? e == 0
                                        : e > flow_curve.strains.back () &&
                                              s >= flow_curve.stresses.back ());
      flow_curve.strains.push_back (e);
      flow_curve.stresses.push_back (s);
    }
    parameters::require (ok,
                         where,
                         "Flow table",
                         text,
                         "at least two pairs 'e:sigma_y', the first e = 0, "
                         "e increasing, sigma_y > 0 and non-decreasing");
  }
}
} // namespace ricochet
