#ifndef ricochet_base_units_h
#define ricochet_base_units_h

#include <string>

namespace ricochet
{
/**
 * Units of the totals a run prints. A plane (2D, not axisymmetric) scene
 * is a slice of unit depth: its forces, energies and masses are per metre
 * of depth. An axisymmetric scene's totals are those of the revolved
 * body, as in 3D.
 */
namespace units
{
inline std::string
per_depth (const int dim, const bool axisymmetric, const std::string &unit)
{
  return dim == 2 && !axisymmetric ? unit + "/m" : unit;
}
} // namespace units
} // namespace ricochet

#endif
