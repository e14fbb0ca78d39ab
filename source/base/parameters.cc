#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>

#include <deal.II/base/utilities.h>

#include <sstream>

namespace ricochet
{
namespace parameters
{
namespace
{
std::string
number (const double x)
{
  std::ostringstream s;
  s << x;
  return s.str ();
}
} // namespace

void
require (const bool         ok,
         const std::string &where,
         const std::string &entry,
         const std::string &value,
         const std::string &allowed)
{
  AssertThrow (ok, ExcBadParameter (where, entry, value, allowed));
}

double
get_positive (const ParameterHandler &prm,
              const std::string      &where,
              const std::string      &entry)
{
  const double value = prm.get_double (entry);
  require (value > 0, where, entry, prm.get (entry), "a number > 0");
  return value;
}

double
get_in_open_interval (const ParameterHandler &prm,
                      const std::string      &where,
                      const std::string      &entry,
                      const double            low,
                      const double            high)
{
  const double value = prm.get_double (entry);
  require (value > low && value < high,
           where,
           entry,
           prm.get (entry),
           "a number in the open interval (" + number (low) + ", " +
               number (high) + ")");
  return value;
}

std::array<double, 3>
get_triple (const ParameterHandler &prm, const std::string &entry)
{
  const auto values = dealii::Utilities::string_to_double (
      dealii::Utilities::split_string_list (prm.get (entry)));
  std::array<double, 3> result{{0., 0., 0.}};
  for (unsigned int i = 0; i < values.size () && i < 3; ++i)
    result[i] = values[i];
  return result;
}

template <int dim>
dealii::Tensor<1, dim>
get_vector (const ParameterHandler &prm,
            const std::string      &where,
            const std::string      &entry)
{
  const auto n = dealii::Utilities::split_string_list (prm.get (entry)).size ();
  const auto v = get_triple (prm, entry);
  require (n == 3 || (dim == 2 && n == 2),
           where,
           entry,
           prm.get (entry),
           std::to_string (dim) + " comma-separated numbers");
  require (dim == 3 || v[2] == 0.,
           where,
           entry,
           prm.get (entry),
           "a third component of zero in a 2D (plane strain) study");
  dealii::Tensor<1, dim> result;
  for (unsigned int d = 0; d < dim; ++d)
    result[d] = v[d];
  return result;
}

template <int dim>
dealii::Tensor<1, dim>
get_direction (const ParameterHandler &prm,
               const std::string      &where,
               const std::string      &entry)
{
  const auto v = get_vector<dim> (prm, where, entry);
  require (v.norm () > 0, where, entry, prm.get (entry), "a non-zero vector");
  return v / v.norm ();
}

const dealii::Patterns::List &
vector_pattern ()
{
  static const dealii::Patterns::List pattern (
      dealii::Patterns::Double (), 2, 3);
  return pattern;
}

template dealii::Tensor<1, 2>
get_vector<2> (const ParameterHandler &,
               const std::string &,
               const std::string &);
template dealii::Tensor<1, 3>
get_vector<3> (const ParameterHandler &,
               const std::string &,
               const std::string &);
template dealii::Tensor<1, 2>
get_direction<2> (const ParameterHandler &,
                  const std::string &,
                  const std::string &);
template dealii::Tensor<1, 3>
get_direction<3> (const ParameterHandler &,
                  const std::string &,
                  const std::string &);
std::vector<std::vector<double>>
points_of (const std::string &given,
           const std::string &where,
           const std::string &entry,
           const unsigned int dim)
{
  std::vector<std::vector<double>> points;
  for (const auto &text : dealii::Utilities::split_string_list (given, ';'))
  {
    const auto          values = dealii::Utilities::split_string_list (text);
    std::vector<double> x (3, 0.);
    bool ok = values.size () == dim || (dim == 2 && values.size () == 3);
    for (unsigned int d = 0; d < values.size () && ok; ++d)
      try
      {
        x[d] = std::stod (values[d]);
      }
      catch (...)
      {
        ok = false;
      }
    ok = ok && (dim == 3 || x[2] == 0);
    parameters::require (ok,
                         where,
                         entry,
                         given,
                         "points of " + std::to_string (dim) +
                             " comma-separated coordinates, separated by ';'");
    points.push_back (x);
  }
  parameters::require (!points.empty (), where, entry, given, "a point");
  return points;
}

} // namespace parameters
} // namespace ricochet
