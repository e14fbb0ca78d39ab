// The tier advice of ricochet --check for the gas family of
// scripts/trade-study (issue 33 item 3; doc/trade-study.md).
#include <ricochet/scene/tier_accuracy.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace ricochet
{
namespace
{
using tier_accuracy::near;
using tier_accuracy::numbers;
using tier_accuracy::percent;

/// One tier and material of the gas family: the largest error over 50,
/// 100 and 150 m/s and the moderate and strong drivers of each quantity
/// (relative; the force direction's: the angle to the reference's in
/// radians; < 0: not modelled) and the mean core-seconds of one collision.
struct StudiedGasTier
{
  const char           *tier;
  bool                  plastic;
  std::array<double, 7> errors;
  double                core_seconds;
};

constexpr double not_modelled = -1;

const char *const quantity_names[] = {"rebound ratio",
                                      "peak force",
                                      "peak force direction (angle, rad)",
                                      "contact duration",
                                      "flattening",
                                      "largest plastic strain",
                                      "push across the path"};

// scripts/trade-study --family gas (the full study of the commit that
// added this table, doc/trade-study.md; rows by scripts/trade-table), against
// gas-G3-L3; tiers.csv turned into rows (core-seconds: the mean of the tier's
// runs, two runs at once on 2 cores).
const std::vector<StudiedGasTier> &
studied_gas_tiers ()
{
  static const std::vector<StudiedGasTier> table = {
      {"gas-G3-L2",
       false,
       {{0.001179,
         0.03251,
         1.016e-12,
         0.008171,
         not_modelled,
         not_modelled,
         0.002136}},
       13.3},
      {"gas-G3-L2",
       true,
       {{0.008067, 0.04443, 3.767e-12, 0.002736, 0.006077, 0.07509, 0.0007829}},
       16},
      {"gas-G3-L2-one-way",
       false,
       {{0.001177,
         0.03251,
         3.496e-12,
         0.007927,
         not_modelled,
         not_modelled,
         0.002936}},
       14.9},
      {"gas-G3-L2-one-way",
       true,
       {{0.008414, 0.04443, 7.083e-12, 0.002808, 0.006101, 0.07542, 0.006252}},
       19.4},
      {"gas-G3-L2-every-gas-step",
       false,
       {{0.001179,
         0.03251,
         1.006e-12,
         0.008171,
         not_modelled,
         not_modelled,
         0.002136}},
       15.4},
      {"gas-G3-L2-every-gas-step",
       true,
       {{0.008067, 0.04443, 3.762e-12, 0.002736, 0.006077, 0.07509, 0.000783}},
       19.6},
      {"gas-G3-L2-first-order",
       false,
       {{0.001376,
         0.03252,
         1.719e-13,
         0.008149,
         not_modelled,
         not_modelled,
         0.1597}},
       12.3},
      {"gas-G3-L2-first-order",
       true,
       {{0.008243, 0.04442, 5.655e-12, 0.002602, 0.006078, 0.07492, 0.1592}},
       14.9},
      {"gas-G2-L2",
       false,
       {{0.001315,
         0.03253,
         6.554e-13,
         0.007869,
         not_modelled,
         not_modelled,
         0.09416}},
       13.1},
      {"gas-G2-L2",
       true,
       {{0.008587, 0.04443, 5.688e-12, 0.002506, 0.006071, 0.07487, 0.09366}},
       16.6},
      {"gas-G3-L1",
       false,
       {{0.004204,
         0.08671,
         4.182e-12,
         0.02583,
         not_modelled,
         not_modelled,
         0.003829}},
       10},
      {"gas-G3-L1",
       true,
       {{0.05901, 0.08937, 1.444e-11, 0.01737, 0.01262, 0.257, 0.004318}},
       9.72},
      {"gas-G2-L3",
       false,
       {{0.0001414,
         7.08e-05,
         5.65e-13,
         0.0001702,
         not_modelled,
         not_modelled,
         0.09416}},
       57.2},
      {"gas-G2-L3",
       true,
       {{0.0005429,
         3.382e-05,
         5.641e-12,
         0.0001616,
         0.0003439,
         0.0006967,
         0.0937}},
       62.5},
      {"gas-off-L2",
       false,
       {{0.0004723,
         0.03223,
         1.024e-13,
         0.007971,
         not_modelled,
         not_modelled,
         1}},
       9.69},
      {"gas-off-L2",
       true,
       {{0.008016, 0.04437, 5.661e-12, 0.00274, 0.005996, 0.07595, 1}},
       10.5},
  };
  return table;
}

/// The largest error over the quantities the tier models.
double
worst_error (const StudiedGasTier &t)
{
  double worst = 0;
  for (const double e : t.errors)
    worst = std::max (worst, e);
  return worst;
}
} // namespace

void
print_gas_tier_accuracy (dealii::ParameterHandler &prm,
                         const InputLayout        &layout,
                         std::ostream             &out)
{
  const std::string header =
      "tier accuracy (scripts/trade-study --family gas, doc/trade-study.md): ";
  if (layout.rigid || layout.dimension != 2 || layout.n_particles != 2 ||
      layout.n_walls != 0)
  {
    out << header
        << "not a studied scene (two finite-element disks in plane strain "
           "head-on across the driven flow of "
           "parameter_files/coupled-collision.prm)\n";
    return;
  }
  tier_accuracy::StudiedPair pair;
  try
  {
    pair = tier_accuracy::read_pair (prm, 0);
  }
  catch (const dealii::ExceptionBase &)
  {
    return; // an entry this layout does not declare: not a studied scene
  }
  const auto &x = pair.x, &v = pair.v;
  const auto &shape = pair.shape, &model = pair.model;
  const auto &radius           = pair.radius;
  const int   levels           = pair.levels;
  const int   solid_global     = pair.global;
  const bool  studied_material = pair.studied_material;
  prm.enter_subsection ("Simulation");
  const bool plane_strain = prm.get ("Two-dimensional model") == "plane strain";
  prm.leave_subsection ();
  prm.enter_subsection ("Gas");
  const std::string   domain      = prm.get ("Domain");
  const int           gas_global  = prm.get_integer ("Global refinement");
  const int           order       = prm.get_integer ("Order");
  std::string         inflow_type = "";
  double              driver      = 0;
  std::vector<double> flow_direction;
  prm.enter_subsection ("Boundary bottom");
  inflow_type    = prm.get ("Type");
  driver         = prm.get_double ("Total pressure");
  flow_direction = numbers (prm.get ("Flow direction"));
  prm.leave_subsection ();
  prm.leave_subsection ();
  prm.enter_subsection ("Coupling");
  const bool one_way        = prm.get ("Mode") == "one-way";
  const bool every_gas_step = prm.get ("Load exchange") == "every gas step";
  prm.leave_subsection ();

  // The studied scene: equal disks of one elastic or J2 material closing
  // along x, the flow driven through the bottom boundary along y.
  const bool closing_along_x =
      std::abs (x[0][1] - x[1][1]) < 1e-12 * radius[0] &&
      std::abs (v[0][1]) + std::abs (v[1][1]) == 0 &&
      (x[1][0] - x[0][0]) * (v[1][0] - v[0][0]) < 0;
  if (!plane_strain || shape[0] != "disk" || shape[1] != "disk" ||
      radius[0] != radius[1] || model[0] != model[1] ||
      (model[0] != "elastic" && model[0] != "J2 plasticity") ||
      domain != "channel with holes" || inflow_type != "subsonic inflow" ||
      !closing_along_x || flow_direction[0] != 0 || flow_direction[1] <= 0)
  {
    out << header
        << "not a studied scene (two equal disks of one elastic or J2 "
           "material in plane strain, head-on across the flow driven "
           "through the bottom boundary of a channel with holes, as "
           "parameter_files/coupled-collision.prm)\n";
    return;
  }
  const bool   plastic  = model[0] == "J2 plasticity";
  const double speed    = 0.5 * std::abs (v[1][0] - v[0][0]);
  const int    variants = int (one_way) + int (every_gas_step) + (order == 1);
  std::string  tier     = "gas-G" + std::to_string (gas_global) + "-L" +
                     std::to_string (levels) +
                     (one_way          ? "-one-way"
                      : every_gas_step ? "-every-gas-step"
                      : order == 1     ? "-first-order"
                                       : "");
  const StudiedGasTier *row = nullptr;
  for (const auto &t : studied_gas_tiers ())
    if (variants <= 1 && tier == t.tier && plastic == t.plastic)
      row = &t;
  out << header << "this file selects tier "
      << (variants > 1 ? tier + " (with " + std::to_string (variants) +
                             " model choices changed at once)"
                       : tier)
      << " (" << (plastic ? "elastic-plastic" : "elastic") << ", " << speed
      << " m/s each, inflow total pressure " << driver << " Pa)\n";
  if (solid_global != 3)
    out << "  the study used the particles' Global refinement = 3 (this "
           "file: "
        << solid_global << "): the numbers below are indicative\n";
  tier_accuracy::print_conditions (studied_material, radius[0], speed, out);
  if (driver < 1.3e5 * 0.99 || driver > 1.8e5 * 1.01)
    out << "  the study's drivers were 1.3e5 and 1.8e5 Pa (inflow total "
           "pressure; outflow 1 bar): outside them the numbers below are "
           "indicative\n";
  out << "  studied: two steel disks (R = 1 mm, E = 200 GPa, nu = 0.3; J2: "
         "yield 1.2 GPa, linear hardening 2 GPa) head-on at 50-150 m/s each "
         "across the moderate and strong flows, errors against two-way "
         "coupling on gas level 3 and 3 local solid levels (gas-G3-L3)\n";
  if (tier == "gas-G3-L3" && variants == 0)
    out << "  this is the study's reference; its own uncertainty is its "
           "difference to gas-G2-L3 and gas-G3-L2 (doc/trade-study.md)\n";
  else if (row == nullptr)
  {
    out << "  this tier was not studied; studied tiers:";
    for (const auto &t : studied_gas_tiers ())
      if (t.plastic == plastic)
        out << ' ' << t.tier;
    out << '\n';
  }
  else
  {
    out << "  largest error over the speeds and drivers:\n";
    for (unsigned int q = 0; q < row->errors.size (); ++q)
      out << "  " << quantity_names[q] << ": " << percent (row->errors[q])
          << '\n';
    out << "  cost: about " << row->core_seconds
        << " core-seconds per collision (measured on the study's machine)\n";
  }
  // (10 % too: on this scene no tier but the reference's neighbours
  // meets 3 % on every quantity.)
  tier_accuracy::print_cheapest (studied_gas_tiers (),
                                 plastic,
                                 {0.01, 0.03, 0.1},
                                 worst_error,
                                 "every modelled quantity",
                                 out);
}
} // namespace ricochet
