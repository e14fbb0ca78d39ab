#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/mesh_motion.h>

#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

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
                     Patterns::Selection ("none|function|random|rigid body"),
                     "Prescribed motion of the gas mesh (arbitrary "
                     "Lagrangian-Eulerian, fixed topology). none: fixed. "
                     "function: every vertex moves by 'Displacement'. "
                     "random: a verification motion of the vertices off "
                     "the boundary ('Random amplitude', 'Random frequency'). "
                     "rigid body: the body around 'Body center' (a hole) "
                     "moves rigidly by 'Translation' and 'Rotation angle', "
                     "the mesh within 'Rigid radius' with it, blended out "
                     "to 'Blend radius'.");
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
  prm.declare_entry ("Body center",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "Type = rigid body: the body's centre at t = 0 [m] "
                     "(the hole's centre); the rotation turns about it as "
                     "it translates.");
  prm.declare_entry ("Translation",
                     "0; 0; 0",
                     Patterns::Anything (),
                     "Type = rigid body: displacement d(t) [m] of the body, "
                     "one expression of t per component separated by ';' "
                     "(2D: two, or a third that is 0); d(0) must be 0.");
  prm.declare_entry ("Rotation angle",
                     "0",
                     Patterns::Anything (),
                     "Type = rigid body: angle theta(t) [rad] the body has "
                     "turned by, an expression of t (2D: about z; 3D: about "
                     "'Rotation axis'); theta(0) must be 0.");
  prm.declare_entry ("Rotation axis",
                     "0, 0, 1",
                     parameters::vector_pattern (),
                     "Type = rigid body, 3D: the axis of the rotation.");
  prm.declare_entry ("Rigid radius",
                     "1",
                     Patterns::Double (),
                     "Type = rigid body: vertices within this distance of "
                     "the body's centre move rigidly with it [m]; > 0, at "
                     "least the body's radius.");
  prm.declare_entry ("Blend radius",
                     "2",
                     Patterns::Double (),
                     "Type = rigid body: vertices beyond this distance stay "
                     "fixed [m]; > Rigid radius. Between the two the rigid "
                     "displacement fades out smoothly.");
  prm.declare_entry ("Minimum scaled Jacobian",
                     "0.1",
                     Patterns::Double (),
                     "A step that would take a moving cell's smallest "
                     "scaled Jacobian (corner determinant over the product "
                     "of its edge lengths: 1 for right angles, 0 folded "
                     "flat) below this stops the run, naming the cell, "
                     "after writing the last good state; in (0, 1).");
  prm.declare_entry ("Maximum aspect ratio",
                     "100",
                     Patterns::Double (),
                     "The same for a cell's longest over shortest edge; "
                     "> 1.");
  prm.declare_entry ("Random frequency",
                     "1e5",
                     Patterns::Double (),
                     "Type = random: angular frequency omega [rad/s], >= 0.");
  prm.leave_subsection ();
}

namespace
{
// Drops a third component "0" of a 2D vector expression (so that a 3D
// style entry "a; b; 0" is accepted); fails on a non-zero one.
std::string
two_components (const std::string &expression,
                const std::string &where,
                const std::string &entry)
{
  const auto first  = expression.find (';');
  const auto second = first == std::string::npos
                          ? std::string::npos
                          : expression.find (';', first + 1);
  if (second == std::string::npos)
    return expression;
  std::string last = expression.substr (second + 1);
  last.erase (0, last.find_first_not_of (" \t"));
  last.erase (last.find_last_not_of (" \t") + 1);
  parameters::require (last == "0",
                       where,
                       entry,
                       expression,
                       "2 components in 2D (a third one must be 0)");
  return expression.substr (0, second);
}

// A vector function of t from an entry, checked to parse and to vanish at
// t = 0.
std::shared_ptr<FunctionParser<1>>
parse_function_of_t (const ParameterHandler &prm,
                     const std::string      &where,
                     const std::string      &entry,
                     const unsigned int      components)
{
  const std::string given = prm.get (entry);
  const std::string expression =
      components == 2 ? two_components (given, where, entry) : given;
  auto   f       = std::make_shared<FunctionParser<1>> (components);
  double at_zero = 0;
  try
  {
    f->initialize ("t", expression, {{"pi", numbers::PI}});
    for (unsigned int k = 0; k < components; ++k)
      at_zero = std::max (at_zero, std::abs (f->value (Point<1> (), k)));
  }
  catch (...)
  {
    AssertThrow (false,
                 ExcBadParameter (where,
                                  entry,
                                  given,
                                  std::to_string (components) +
                                      " expression(s) of t separated by ';'"));
  }
  parameters::require (at_zero == 0,
                       where,
                       entry,
                       given,
                       "expressions that vanish at t = 0 (the mesh starts "
                       "where it was made)");
  return f;
}
} // namespace

template <int dim>
void
GasMeshMotion<dim>::parse_parameters (ParameterHandler &prm)
{
  const std::string where = "Gas/Mesh motion";
  prm.enter_subsection ("Mesh motion");
  const std::string t     = prm.get ("Type");
  type                    = t == "function"     ? Type::function
                            : t == "random"     ? Type::random
                            : t == "rigid body" ? Type::rigid_body
                                                : Type::none;
  displacement_expression = prm.get ("Displacement");
  amplitude               = prm.get_double ("Random amplitude");
  frequency               = prm.get_double ("Random frequency");
  parameters::require (amplitude >= 0 && amplitude <= 0.25,
                       where,
                       "Random amplitude",
                       prm.get ("Random amplitude"),
                       "a number in [0, 0.25]");
  min_jacobian = prm.get_double ("Minimum scaled Jacobian");
  max_aspect   = prm.get_double ("Maximum aspect ratio");
  parameters::require (min_jacobian > 0 && min_jacobian < 1,
                       where,
                       "Minimum scaled Jacobian",
                       prm.get ("Minimum scaled Jacobian"),
                       "a number in (0, 1)");
  parameters::require (max_aspect > 1,
                       where,
                       "Maximum aspect ratio",
                       prm.get ("Maximum aspect ratio"),
                       "a number > 1");
  parameters::require (frequency >= 0,
                       where,
                       "Random frequency",
                       prm.get ("Random frequency"),
                       "a number >= 0");
  if (type == Type::function)
  {
    const std::string expression =
        dim == 2
            ? two_components (displacement_expression, where, "Displacement")
            : displacement_expression;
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
  if (type == Type::rigid_body)
  {
    const auto c = parameters::get_vector<dim> (prm, where, "Body center");
    for (unsigned int d = 0; d < dim; ++d)
      body_center[d] = c[d];
    // 2D: about z; 3D: the given axis.
    if constexpr (dim == 3)
    {
      const auto a =
          parameters::get_direction<dim> (prm, where, "Rotation axis");
      for (unsigned int d = 0; d < dim; ++d)
        axis[d] = a[d];
    }
    rigid_radius = parameters::get_positive (prm, where, "Rigid radius");
    blend_radius = prm.get_double ("Blend radius");
    parameters::require (blend_radius > rigid_radius,
                         where,
                         "Blend radius",
                         prm.get ("Blend radius"),
                         "a distance > Rigid radius");
    translation = parse_function_of_t (prm, where, "Translation", dim);
    rotation    = parse_function_of_t (prm, where, "Rotation angle", 1);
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
  if (type == Type::rigid_body)
  {
    // Weights: 1 within the rigid radius, 0 beyond the blend radius, a C1
    // smoothstep of the distance between.
    const std::size_t nv = reference.size () / dim;
    weight.assign (nv, 0.);
    for (std::size_t v = 0; v < nv; ++v)
    {
      double r2 = 0;
      for (unsigned int d = 0; d < dim; ++d)
        r2 += (reference[v * dim + d] - body_center[d]) *
              (reference[v * dim + d] - body_center[d]);
      const double r = std::sqrt (r2);
      const double s = std::clamp (
          (blend_radius - r) / (blend_radius - rigid_radius), 0., 1.);
      weight[v] = s * s * (3 - 2 * s);
      if (boundary[v] && weight[v] > 0 && weight[v] < 1)
      {
        std::ostringstream where;
        where << "the boundary vertex at (";
        for (unsigned int d = 0; d < dim; ++d)
          where << reference[v * dim + d] << (d + 1 < dim ? ", " : ")");
        AssertThrow (false,
                     ExcInputError (
                         where.str () +
                         " lies between the Rigid radius and the Blend radius "
                         "of the moving body (subsection Gas/Mesh motion): it "
                         "would be dragged along; make the rigid zone cover "
                         "the body and keep the blend zone off the other "
                         "boundaries"));
      }
    }
  }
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
  case Type::rigid_body:
  {
    double d[3] = {0, 0, 0};
    for (unsigned int k = 0; k < dim; ++k)
      d[k] = translation->value (Point<1> (t), k);
    const double theta = rotation->value (Point<1> (t));
    // Rodrigues' rotation about the unit axis n (2D: about z).
    const double  c = std::cos (theta), s = std::sin (theta);
    const double *n = axis;
    double        R[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        R[i][j] = (i == j ? c : 0.) + (1 - c) * n[i] * n[j];
    R[0][1] -= s * n[2];
    R[0][2] += s * n[1];
    R[1][0] += s * n[2];
    R[1][2] -= s * n[0];
    R[2][0] -= s * n[1];
    R[2][1] += s * n[0];
    for (std::size_t v = 0; v < nv; ++v)
    {
      double r[3] = {0, 0, 0};
      for (unsigned int k = 0; k < dim; ++k)
        r[k] = reference[v * dim + k] - body_center[k];
      for (unsigned int k = 0; k < dim; ++k)
      {
        double moved = body_center[k] + d[k];
        for (unsigned int j = 0; j < dim; ++j)
          moved += R[k][j] * r[j];
        x[v * dim + k] = reference[v * dim + k] +
                         weight[v] * (moved - reference[v * dim + k]);
      }
    }
    break;
  }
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
