#ifndef ricochet_scene_tier_accuracy_h
#define ricochet_scene_tier_accuracy_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/scene/input.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * Know the error before running (issue 33 item 3): for each pair of
 * particles (0 and 1, 2 and 3, ...) of a study that is a scene
 * of the family scripts/trade-study measured -- two equal spheres (or
 * disks of revolution) head-on in vacuum, elastic or J2 -- prints the
 * errors that study measured for the tier this file selects (rigid,
 * axisymmetric or 3D finite elements, element degree, local refinement
 * levels, contact damping), the conditions they hold under (speeds 50-150
 * m/s each, the seed's steel), and the cheapest studied tier meeting 1 %
 * and 3 % on every quantity; or why the table does not apply. Prints
 * nothing for other scenes (walls, an odd number of particles). A study
 * with a gas gets the gas family's advice (print_gas_tier_accuracy). The
 * numbers are doc/trade-study.md's.
 */
void
print_tier_accuracy (dealii::ParameterHandler &prm,
                     const InputLayout        &layout,
                     std::ostream             &out);

/**
 * The same for the gas family of scripts/trade-study (--family gas): two
 * equal disks (plane strain) head-on across the pressure-driven flow of
 * parameter_files/coupled-collision.prm. The tier is the gas mesh level
 * (Gas/Global refinement), the solid's local levels, and one of the
 * model choices one-way coupling, load exchange every gas step or
 * first-order gas. Prints nothing for other gas scenes but a line that
 * says why.
 */
void
print_gas_tier_accuracy (dealii::ParameterHandler &prm,
                         const InputLayout        &layout,
                         std::ostream             &out);

namespace tier_accuracy
{
/// Up to three numbers of a comma-separated list (missing ones 0).
std::vector<double>
numbers (const std::string &list);
/// Within 1 % of the studied value.
bool
near (double value, double studied);
/// A relative error as "x %" (< 0: not modelled; infinite: stopped).
std::string
percent (double error);
/// The warnings that the scene's material, radius or speed lie outside
/// the study's (the seed's steel, R = 1 mm, 50-150 m/s each).
void
print_conditions (bool          studied_material,
                  double        radius,
                  double        speed,
                  std::ostream &out);
/// What the advice reads of particles `first` and `first + 1`.
struct StudiedPair
{
  std::array<std::vector<double>, 2> x, v;
  std::array<std::string, 2>         shape, material, model;
  std::array<double, 2>              radius{};
  /// Of the first particle.
  int global = 0, levels = 0; ///< levels -1: Local refinement levels = auto
  /// Both materials are the study's: E, nu, rho (and for J2 the yield
  /// stress and a linear hardening modulus) within 1 %.
  bool studied_material = false;
};
/// Reads the pair (throws dealii::ExceptionBase where the layout declares
/// no such particle).
StudiedPair
read_pair (dealii::ParameterHandler &prm, unsigned int first);
/// For each bound, the cheapest row of the table (rows with .tier,
/// .plastic and .core_seconds) of the material whose worst(row) is
/// within it.
template <typename Row, typename Worst>
void
print_cheapest (const std::vector<Row>    &table,
                const bool                 plastic,
                const std::vector<double> &bounds,
                const Worst               &worst,
                const std::string         &which_quantities,
                std::ostream              &out)
{
  for (const double bound : bounds)
  {
    const Row *cheapest = nullptr;
    for (const auto &t : table)
      if (t.plastic == plastic && worst (t) <= bound &&
          (cheapest == nullptr || t.core_seconds < cheapest->core_seconds))
        cheapest = &t;
    out << "  cheapest studied tier within " << 100 * bound << " % on "
        << which_quantities << ": "
        << (cheapest ? std::string (cheapest->tier) : std::string ("none"))
        << '\n';
  }
}
} // namespace tier_accuracy
} // namespace ricochet

#endif
