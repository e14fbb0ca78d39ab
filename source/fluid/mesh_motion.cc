#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/mesh_motion.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
GasMeshMotion<dim>::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Mesh motion");
  prm.declare_entry ("Type",
                     "none",
                     Patterns::Selection ("none|function|random"),
                     "Prescribed motion of the gas mesh (arbitrary "
                     "Lagrangian-Eulerian, fixed topology). none: fixed. "
                     "function: every vertex moves by 'Displacement'. "
                     "random: a verification motion of the vertices off "
                     "the boundary ('Random amplitude', 'Random frequency').");
  prm.declare_entry ("Displacement",
                     "0; 0; 0",
                     Patterns::Anything (),
                     "Type = function: the displacement d(x, y, z, t) [m] of "
                     "a vertex from its position x, y (, z) at t = 0, one "
                     "expression per component separated by ';' (muparser; "
                     "2D: two components). Boundary vertices move too.");
  prm.declare_entry ("Random amplitude",
                     "0.1",
                     Patterns::Double (),
                     "Type = random: amplitude a of each vertex's motion "
                     "a h (sin(omega t + phi) - sin(phi)) per component, as "
                     "a fraction of the smallest cell size h at the vertex; "
                     "in [0, 0.25] (larger ones may invert cells).");
  prm.declare_entry ("Random frequency",
                     "1e5",
                     Patterns::Double (),
                     "Type = random: angular frequency omega [rad/s], >= 0.");
  prm.leave_subsection ();
}

template <int dim>
void
GasMeshMotion<dim>::parse_parameters (ParameterHandler &prm)
{
  const std::string where = "Gas/Mesh motion";
  prm.enter_subsection ("Mesh motion");
  const std::string t     = prm.get ("Type");
  type                    = t == "function" ? Type::function
                            : t == "random" ? Type::random
                                            : Type::none;
  displacement_expression = prm.get ("Displacement");
  amplitude               = prm.get_double ("Random amplitude");
  frequency               = prm.get_double ("Random frequency");
  parameters::require (amplitude >= 0 && amplitude <= 0.25,
                       where,
                       "Random amplitude",
                       prm.get ("Random amplitude"),
                       "a number in [0, 0.25]");
  parameters::require (frequency >= 0,
                       where,
                       "Random frequency",
                       prm.get ("Random frequency"),
                       "a number >= 0");
  if (type == Type::function)
  {
    // The expression may have 3 components in 2D only if the last is 0.
    std::string expression = displacement_expression;
    if (dim == 2)
    {
      const auto first  = expression.find (';');
      const auto second = first == std::string::npos
                              ? std::string::npos
                              : expression.find (';', first + 1);
      if (second != std::string::npos)
      {
        std::string last = expression.substr (second + 1);
        last.erase (0, last.find_first_not_of (" \t"));
        last.erase (last.find_last_not_of (" \t") + 1);
        parameters::require (last == "0",
                             where,
                             "Displacement",
                             displacement_expression,
                             "2 components in 2D (a third one must be 0)");
        expression = expression.substr (0, second);
      }
    }
    displacement = std::make_shared<FunctionParser<dim>> (dim);
    try
    {
      displacement->initialize (dim == 2 ? "x,y,t" : "x,y,z,t",
                                expression,
                                {{"pi", numbers::PI}},
                                true);
      // muparser parses at the first evaluation: do it here.
      for (unsigned int d = 0; d < dim; ++d)
        displacement->value (Point<dim> (), d);
    }
    catch (...)
    {
      AssertThrow (false,
                   ExcBadParameter (
                       where,
                       "Displacement",
                       displacement_expression,
                       std::to_string (dim) + " expressions in x, y" +
                           (dim == 3 ? ", z" : "") + ", t separated by ';'"));
    }
  }
  prm.leave_subsection ();
}

template <int dim>
void
GasMeshMotion<dim>::initialize (const std::vector<double>        &reference_,
                                const std::vector<unsigned char> &on_boundary,
                                const std::vector<double>        &cell_size)
{
  reference = reference_;
  boundary  = on_boundary;
  size      = cell_size;
  // Phases from the bits of the reference coordinates (splitmix64): the
  // same on every rank for the same vertex.
  phase.resize (reference.size ());
  for (std::size_t k = 0; k < reference.size (); ++k)
  {
    std::uint64_t bits;
    std::memcpy (&bits, &reference[k], sizeof bits);
    bits += 0x9e3779b97f4a7c15ull * (k % dim + 1);
    bits = (bits ^ (bits >> 30)) * 0xbf58476d1ce4e5b9ull;
    bits = (bits ^ (bits >> 27)) * 0x94d049bb133111ebull;
    bits ^= bits >> 31;
    phase[k] = 2 * numbers::PI * double (bits >> 11) * 0x1.0p-53;
  }
}

template <int dim>
void
GasMeshMotion<dim>::positions (const double t, std::vector<double> &x) const
{
  const std::size_t nv = reference.size () / dim;
  switch (type)
  {
  case Type::none:
    std::copy (reference.begin (), reference.end (), x.begin ());
    break;
  case Type::function:
    displacement->set_time (t);
    for (std::size_t v = 0; v < nv; ++v)
    {
      Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = reference[v * dim + d];
      for (unsigned int d = 0; d < dim; ++d)
        x[v * dim + d] = reference[v * dim + d] + displacement->value (p, d);
    }
    break;
  case Type::random:
    for (std::size_t v = 0; v < nv; ++v)
      for (unsigned int d = 0; d < dim; ++d)
      {
        const std::size_t k = v * dim + d;
        x[k]                = reference[k] + (boundary[v]
                                                  ? 0.
                                                  : amplitude * size[v] *
                                         (std::sin (frequency * t + phase[k]) -
                                          std::sin (phase[k])));
      }
    break;
  }
}

template class GasMeshMotion<2>;
template class GasMeshMotion<3>;
} // namespace ricochet
