#ifndef ricochet_base_parameters_h
#define ricochet_base_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <array>
#include <string>
#include <vector>

namespace ricochet
{
using dealii::ParameterHandler;

/**
 * Helpers for reading checked values. Every reader takes the subsection
 * path `where` so that an error message can name the subsection, the entry,
 * the value given and what is allowed.
 */
namespace parameters
{
/// A double that must be strictly greater than zero.
double
get_positive (const ParameterHandler &prm,
              const std::string      &where,
              const std::string      &entry);

/// A double in the open interval (low, high).
double
get_in_open_interval (const ParameterHandler &prm,
                      const std::string      &where,
                      const std::string      &entry,
                      double                  low,
                      double                  high);

/// A list of 1 to 3 doubles, returned padded with zeros to 3 entries.
std::array<double, 3>
get_triple (const ParameterHandler &prm, const std::string &entry);

/**
 * A point or vector in `dim` dimensions from a list of 2 or 3 numbers; in
 * 2D a third number must be zero.
 */
template <int dim>
dealii::Tensor<1, dim>
get_vector (const ParameterHandler &prm,
            const std::string      &where,
            const std::string      &entry);

/// A non-zero vector entry, normalised to unit length.
template <int dim>
dealii::Tensor<1, dim>
get_direction (const ParameterHandler &prm,
               const std::string      &where,
               const std::string      &entry);

/// Fail with ExcBadParameter when `ok` is false.
void
require (bool               ok,
         const std::string &where,
         const std::string &entry,
         const std::string &value,
         const std::string &allowed);

/// The pattern for a point or vector entry: 2 or 3 comma-separated numbers.
const dealii::Patterns::List &
vector_pattern ();
} // namespace parameters
} // namespace ricochet

#endif
