#ifndef ricochet_base_parameters_h
#define ricochet_base_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <array>
#include <string>
#include <utility>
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

/// Points (or vectors) of `dim` comma-separated coordinates separated by
/// ';' (e.g. "0, 0; 1e-3, 0"); in 2D a third coordinate must be 0. Each
/// is padded with zeros to 3 entries; ExcBadParameter (where, entry, given,
/// ...) when a point is malformed or there is none.
std::vector<std::vector<double>>
points_of (const std::string &given,
           const std::string &where,
           const std::string &entry,
           unsigned int       dim);

/// The pattern for a point or vector entry: 2 or 3 comma-separated numbers.
const dealii::Patterns::List &
vector_pattern ();

/**
 * One entry of the current subsection, named once where it is read: its
 * text, its number, and the error that names the subsection, the entry,
 * the value and what is allowed. Read an entry that several checks refer
 * to through one Entry, so that its name is typed once in the parse.
 */
class Entry
{
public:
  Entry (const ParameterHandler &prm, std::string where, std::string name)
      : where (std::move (where)), name (std::move (name)),
        value (prm.get (this->name)), prm (prm)
  {
  }
  const std::string &
  text () const
  {
    return value;
  }
  double
  number () const
  {
    return prm.get_double (name);
  }
  /// ExcBadParameter (where, name, text, allowed) unless ok.
  void
  require (const bool ok, const std::string &allowed) const
  {
    parameters::require (ok, where, name, value, allowed);
  }
  /// The same with `shown` in place of the entry's text (a part of it).
  void
  require (const bool         ok,
           const std::string &shown,
           const std::string &allowed) const
  {
    parameters::require (ok, where, name, shown, allowed);
  }

  const std::string where, name;

private:
  const std::string       value;
  const ParameterHandler &prm;
};

/**
 * Enters a subsection for the guard's lifetime (also when a parse throws)
 * and carries its path for the messages: Subsection gas (prm, "Gas");
 * Subsection turbulence (prm, "Turbulence", gas); turbulence.path () is
 * "Gas/Turbulence".
 */
class Subsection
{
public:
  Subsection (ParameterHandler &prm, const std::string &name)
      : prm (prm), full_path (name)
  {
    prm.enter_subsection (name);
  }
  Subsection (ParameterHandler  &prm,
              const std::string &name,
              const Subsection  &parent)
      : prm (prm), full_path (parent.path () + "/" + name)
  {
    prm.enter_subsection (name);
  }
  /// Inside a subsection entered elsewhere, whose path is parent_path.
  Subsection (ParameterHandler  &prm,
              const std::string &name,
              const std::string &parent_path)
      : prm (prm), full_path (parent_path + "/" + name)
  {
    prm.enter_subsection (name);
  }
  ~Subsection () { prm.leave_subsection (); }
  Subsection (const Subsection &) = delete;
  Subsection &
  operator= (const Subsection &) = delete;

  const std::string &
  path () const
  {
    return full_path;
  }
  /// Entry `name` of this subsection.
  Entry
  entry (const std::string &name) const
  {
    return Entry (prm, full_path, name);
  }

private:
  ParameterHandler &prm;
  const std::string full_path;
};
} // namespace parameters
} // namespace ricochet

#endif
