#include <deal.II/base/utilities.h>

#include <ricochet/scene/tier_accuracy.h>

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace ricochet
{
namespace tier_accuracy
{
std::vector<double>
numbers (const std::string &list)
{
  std::vector<double> v;
  for (const auto &s : dealii::Utilities::split_string_list (list))
    v.push_back (dealii::Utilities::string_to_double (s));
  v.resize (3, 0.);
  return v;
}

bool
near (const double value, const double studied)
{
  return std::abs (value - studied) <= 0.01 * std::abs (studied);
}

std::string
percent (const double e)
{
  if (e < 0)
    return "not modelled";
  if (std::isinf (e))
    return "a run stopped (unstable)";
  std::ostringstream s;
  s.precision (e < 0.01 ? 1 : 2);
  s << 100 * e << " %";
  return s.str ();
}

void
print_conditions (const bool    studied_material,
                  const double  radius,
                  const double  speed,
                  std::ostream &out)
{
  if (!studied_material || !near (radius, 1e-3))
    out << "  the study used R = 1 mm and the material below (this file: "
           "another): the numbers below are indicative\n";
  if (speed < 50 || speed > 150)
    out << "  the study covered 50-150 m/s each: outside it the numbers "
           "below are indicative\n";
}
StudiedPair
read_pair (dealii::ParameterHandler &prm, const unsigned int first)
{
  StudiedPair p;
  prm.enter_subsection ("Particles");
  for (unsigned int i = 0; i < 2; ++i)
  {
    prm.enter_subsection ("Particle " + std::to_string (first + i));
    p.x[i]        = numbers (prm.get ("Center"));
    p.v[i]        = numbers (prm.get ("Velocity"));
    p.shape[i]    = prm.get ("Shape");
    p.radius[i]   = prm.get_double ("Radius");
    p.material[i] = prm.get ("Material");
    if (i == 0)
    {
      p.global                 = prm.get_integer ("Global refinement");
      const std::string levels = prm.get ("Local refinement levels");
      p.levels                 = levels == "auto" ? -1 : std::stoi (levels);
    }
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
  prm.enter_subsection ("Materials");
  p.studied_material = true;
  for (unsigned int i = 0; i < 2; ++i)
  {
    prm.enter_subsection (p.material[i]);
    p.model[i]         = prm.get ("Model");
    p.studied_material = p.studied_material &&
                         near (prm.get_double ("Young's modulus"), 200e9) &&
                         near (prm.get_double ("Poisson's ratio"), 0.3) &&
                         near (prm.get_double ("Density"), 7850);
    if (p.model[i] == "J2 plasticity")
      p.studied_material = p.studied_material &&
                           near (prm.get_double ("Yield stress"), 1.2e9) &&
                           prm.get ("Hardening law") == "linear" &&
                           near (prm.get_double ("Hardening modulus"), 2e9);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
  return p;
}
} // namespace tier_accuracy

namespace
{
using tier_accuracy::near;
using tier_accuracy::numbers;
using tier_accuracy::percent;

/// One tier and material of the trade study: the largest relative error
/// over 50, 100 and 150 m/s of each quantity (< 0: not modelled; infinity:
/// a run stopped) and the mean core-seconds of one collision.
struct StudiedTier
{
  const char *tier;
  bool        plastic;
  double      rebound, peak_force, duration, flattening, plastic_strain;
  double      core_seconds;
};

constexpr double not_modelled = -1;
constexpr double stopped      = HUGE_VAL;

// scripts/trade-study (the full study of commit 2fbe8fa, doc/trade-study.md),
// against axi-q1-L5; tiers.csv turned into rows (core-seconds: the mean
// of the tier's finished runs, two runs at once on 2 cores).
const std::vector<StudiedTier> &
studied_tiers ()
{
  static const std::vector<StudiedTier> table = {
      {"rigid",
       false,
       0.003814,
       0.1215,
       0.08257,
       not_modelled,
       not_modelled,
       0.000831},
      {"rigid", true, 0.2947, 0.4619, 0.7604, 0.9499, not_modelled, 0.00368},
      {"axi-q1-L1",
       false,
       0.0008502,
       0.04313,
       0.006208,
       not_modelled,
       not_modelled,
       0.543},
      {"axi-q1-L1", true, 0.01637, 0.007704, 0.01505, 0.006757, 0.2501, 0.669},
      {"axi-q1-L2",
       false,
       0.0001496,
       0.01331,
       0.003,
       not_modelled,
       not_modelled,
       1.3},
      {"axi-q1-L2", true, 0.008116, 0.008098, 0.004606, 0.002739, 0.2441, 2.23},
      {"axi-q1-L3",
       false,
       3.453e-05,
       0.004518,
       0.001051,
       not_modelled,
       not_modelled,
       9.2},
      {"axi-q1-L3", true, 0.006856, 0.01188, 0.002127, 0.0006971, 0.1854, 18},
      {"axi-q2-L1",
       false,
       0.0004434,
       0.01338,
       0.002961,
       not_modelled,
       not_modelled,
       2.53},
      {"axi-q2-L1", true, 0.004754, 0.006039, 0.004894, 0.0101, 0.224, 3.33},
      {"axi-q2-L2",
       false,
       0.0005084,
       0.006501,
       0.003106,
       not_modelled,
       not_modelled,
       9.86},
      {"axi-q2-L2", true, 0.006261, 0.009634, 0.0009041, 0.009827, 0.1552, 16},
      {"axi-q1-L2-undamped",
       false,
       stopped,
       stopped,
       stopped,
       not_modelled,
       not_modelled,
       0.939},
      {"axi-q1-L2-undamped",
       true,
       0.01118,
       0.01036,
       0.007587,
       0.003491,
       1.913,
       1.38},
      {"3d-q1-L1",
       false,
       0.001918,
       0.08125,
       0.01736,
       not_modelled,
       not_modelled,
       19.4},
      {"3d-q1-L1", true, 0.01746, 0.03383, 0.01242, 0.02669, 0.2123, 38.9},
      {"3d-q1-L2",
       false,
       0.0003947,
       0.02658,
       0.004398,
       not_modelled,
       not_modelled,
       121},
      {"3d-q1-L2", true, 0.005641, 0.0121, 0.008434, 0.006081, 0.2247, 221},
      {"axi-q1-L4",
       false,
       9.197e-06,
       0.001118,
       0.0009396,
       not_modelled,
       not_modelled,
       67.3},
      {"axi-q1-L4", true, 0.00121, 0.004394, 0.0002089, 0.0002442, 0.1084, 128},
      // Local refinement levels and radius = auto (doc/contact-sizing.md):
      // `scripts/trade-study --tiers axi-q1-auto`, elastic against L5, J2
      // against L4 (within 0.44 % of L5).
      {"axi-q1-auto",
       false,
       0.0004,
       0.0225,
       0.0040,
       not_modelled,
       not_modelled,
       2.0},
      {"axi-q1-auto", true, 0.0183, 0.0155, 0.0133, 0.0057, 0.2307, 1.67},
  };
  return table;
}

const char *const quantity_names[] = {"rebound ratio",
                                      "peak force",
                                      "contact duration",
                                      "flattening",
                                      "largest plastic strain"};

std::array<double, 5>
errors_of (const StudiedTier &t)
{
  return {
      {t.rebound, t.peak_force, t.duration, t.flattening, t.plastic_strain}};
}

/// The largest error over the quantities the tier models, but the
/// largest plastic strain: the reference does not converge it (11 %
/// between its two finest levels).
double
worst_error (const StudiedTier &t)
{
  const auto e     = errors_of (t);
  double     worst = 0;
  for (unsigned int q = 0; q + 1 < e.size (); ++q)
    if (e[q] >= 0)
      worst = std::max (worst, e[q]);
  return worst;
}

/// What the tier advice reads of a two-particle study.
struct StudyScene
{
  tier_accuracy::StudiedPair particles;
  int                        dimension = 3, degree = 1;
  bool                       axisymmetric = false;
  double                     damping      = 0;
};

/// Particles `first` and `first + 1` and the study's controls.
StudyScene
read_scene (dealii::ParameterHandler &prm, const unsigned int first)
{
  StudyScene s;
  s.particles = tier_accuracy::read_pair (prm, first);
  prm.enter_subsection ("Simulation");
  s.dimension = prm.get_integer ("Dimension");
  s.axisymmetric =
      s.dimension == 2 && prm.get ("Two-dimensional model") == "axisymmetric";
  prm.leave_subsection ();
  prm.enter_subsection ("Solid");
  s.degree = prm.get_integer ("Finite element degree");
  prm.leave_subsection ();
  prm.enter_subsection ("Contact");
  s.damping = prm.get_double ("Normal damping ratio");
  prm.leave_subsection ();
  return s;
}

} // namespace

namespace
{
/// The advice for the pair of particles first, first + 1.
void
print_pair (dealii::ParameterHandler &prm,
            const InputLayout        &layout,
            const unsigned int        first,
            std::ostream             &out)
{
  StudyScene scene;
  try
  {
    scene = read_scene (prm, first);
  }
  catch (const dealii::ExceptionBase &)
  {
    return; // an entry this layout does not declare: not a studied scene
  }
  const auto  &pair = scene.particles;
  const auto  &x = pair.x, &v = pair.v;
  const auto  &shape = pair.shape, &model = pair.model;
  const auto  &radius    = pair.radius;
  const int    dimension = scene.dimension, degree = scene.degree;
  const int    global = pair.global, levels = pair.levels;
  const bool   axisymmetric = scene.axisymmetric;
  const double damping      = scene.damping;

  const std::string header = "tier accuracy of particles " +
                             std::to_string (first) + " and " +
                             std::to_string (first + 1) +
                             " (scripts/trade-study, doc/trade-study.md): ";
  const bool round =
      (dimension == 3 && shape[0] == "sphere" && shape[1] == "sphere") ||
      (axisymmetric && shape[0] == "disk" && shape[1] == "disk");
  if (!round || radius[0] != radius[1] || model[0] != model[1] ||
      (model[0] != "elastic" && model[0] != "J2 plasticity"))
  {
    out << header
        << "not a studied scene (two equal spheres of one elastic or J2 "
           "material, head-on in vacuum)\n";
    return;
  }
  // Head-on: the relative velocity along the line of centres, closing.
  std::array<double, 3> d, u;
  double                dd = 0, uu = 0, du = 0;
  for (unsigned int k = 0; k < 3; ++k)
  {
    d[k] = x[1][k] - x[0][k];
    u[k] = v[1][k] - v[0][k];
    dd += d[k] * d[k];
    uu += u[k] * u[k];
    du += d[k] * u[k];
  }
  if (uu == 0 || du >= 0 || du * du < (1 - 1e-6) * dd * uu)
  {
    out << header
        << "not a studied scene (the particles do not close head-on)\n";
    return;
  }
  const double speed   = 0.5 * std::sqrt (uu);
  const bool   plastic = model[0] == "J2 plasticity";
  std::string  tier;
  if (layout.rigid)
    tier = "rigid";
  else if (dimension == 2 && !axisymmetric)
  {
    out << header
        << "plane strain models disks, not spheres: not in the table\n";
    return;
  }
  else
    tier = std::string (axisymmetric ? "axi" : "3d") + "-q" +
           std::to_string (degree) +
           (levels < 0 ? "-auto" : "-L" + std::to_string (levels)) +
           (damping == 0 ? "-undamped" : "");
  const StudiedTier *row = nullptr;
  for (const auto &t : studied_tiers ())
    if (tier == t.tier && plastic == t.plastic)
      row = &t;
  out << header << "this file selects tier " << tier << " ("
      << (plastic ? "elastic-plastic" : "elastic") << ", " << speed
      << " m/s each)\n";
  if (!layout.rigid && global != 3)
    out << "  the study used Global refinement = 3 (this file: " << global
        << "): the numbers below are indicative\n";
  tier_accuracy::print_conditions (
      pair.studied_material, radius[0], speed, out);
  if (speed > 150)
  {
    // The stability study beyond the speeds (doc/trade-study.md, issue 33
    // item 5; measured only).
    out << "  measured at 300 and 500 m/s each (doc/trade-study.md): ";
    if (plastic)
      out << "the J2 finite-element tiers ran at 300 m/s and none finished "
             "at 500 m/s (energy created, or cells crushed); rigid "
             "particles (Thornton) ran, 40 % off in rebound at 300 m/s\n";
    else
      out << "the elastic finite-element tiers ran at both speeds with the "
             "contact damping; without it (Contact/Normal damping ratio = "
             "0) they created energy\n";
    if (plastic && speed > 300 && tier != "rigid")
      out << "WARNING: above 300 m/s each expect this J2 pair to stop: no "
             "finite-element tier of that study finished at 500 m/s\n";
    if (!plastic && damping == 0 && tier != "rigid")
      out << "WARNING: undamped contact created energy at 300 and 500 m/s "
             "each in that study: keep Contact/Normal damping ratio > 0\n";
  }
  out << "  studied: two steel spheres (R = 1 mm, E = 200 GPa, nu = 0.3; J2: "
         "yield 1.2 GPa, linear hardening 2 GPa) head-on at 50-150 m/s each, "
         "errors against axisymmetric Q1 at 5 local levels\n";
  if (tier == "axi-q1-L5" && !layout.rigid)
    out << "  this is the study's reference; its own uncertainty is its "
           "difference to 4 local levels (doc/trade-study.md)\n";
  else if (row == nullptr)
  {
    out << "  this tier was not studied; studied tiers:";
    for (const auto &t : studied_tiers ())
      if (t.plastic == plastic)
        out << ' ' << t.tier;
    out << '\n';
  }
  else
  {
    const auto e = errors_of (*row);
    out << "  largest relative error over the speeds:\n";
    for (unsigned int q = 0; q < e.size (); ++q)
      out << "  " << quantity_names[q] << ": " << percent (e[q])
          << (q + 1 == e.size () && e[q] >= 0
                  ? " (the reference itself is uncertain by 11 %)"
                  : "")
          << '\n';
    out << "  cost: about " << row->core_seconds
        << " core-seconds per collision (measured on the study's machine)\n";
  }
  tier_accuracy::print_cheapest (
      studied_tiers (),
      plastic,
      {0.01, 0.03},
      worst_error,
      "every modelled quantity but the plastic strain",
      out);
}
} // namespace

void
print_tier_accuracy (dealii::ParameterHandler &prm,
                     const InputLayout        &layout,
                     std::ostream             &out)
{
  // Pairs (0, 1), (2, 3), ... as the default study and
  // scripts/reference-study set them up.
  if (layout.gas)
  {
    print_gas_tier_accuracy (prm, layout, out);
    return;
  }
  if (layout.n_walls != 0 || layout.n_particles % 2 != 0)
    return;
  for (unsigned int first = 0; first < layout.n_particles; first += 2)
    print_pair (prm, layout, first, out);
}
} // namespace ricochet
