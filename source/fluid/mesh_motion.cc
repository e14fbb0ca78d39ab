#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/mesh_motion.h>

#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

namespace
{
template <int dim>
const Choice<typename GasMeshMotion<dim>::Type> &
type_choice ()
{
  using Type = typename GasMeshMotion<dim>::Type;
  static const Choice<Type> c{{"none", Type::none},
                              {"function", Type::function},
                              {"random", Type::random},
                              {"rigid body", Type::rigid_body}};
  return c;
}
/// Interior motion: Laplace solve (true) or blend.
const Choice<bool> &
interior_motion_choice ()
{
  static const Choice<bool> c{{"blend", false}, {"laplacian", true}};
  return c;
}
/// Blend profile: linear (true) or smoothstep.
const Choice<bool> &
blend_profile_choice ()
{
  static const Choice<bool> c{{"smoothstep", false}, {"linear", true}};
  return c;
}
} // namespace

template <int dim>
void
GasMeshMotion<dim>::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Mesh motion");
  type_choice<dim> ().declare (
      prm,
      "Type",
      GasMeshMotion<dim>::Type::none,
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
                     Patterns::Anything (),
                     "Type = rigid body: the centre of each moving body at "
                     "t = 0 [m] (a hole's centre), points separated by ';' "
                     "(e.g. '-2e-3, 0; 2e-3, 0' for two bodies); the "
                     "rotation turns about it as it translates.");
  prm.declare_entry ("Translation",
                     "0; 0; 0",
                     Patterns::Anything (),
                     "Type = rigid body: displacement d(t) [m] of each body, "
                     "one expression of t per component separated by ';' "
                     "(2D: two, or a third that is 0), the bodies separated "
                     "by '|' (one entry for all bodies, or one per body); "
                     "d(0) must be 0.");
  prm.declare_entry ("Rotation angle",
                     "0",
                     Patterns::Anything (),
                     "Type = rigid body: angle theta(t) [rad] each body has "
                     "turned by, an expression of t (2D: about z; 3D: about "
                     "'Rotation axis'), separated by '|' as 'Translation'; "
                     "theta(0) must be 0.");
  prm.declare_entry ("Rotation axis",
                     "0, 0, 1",
                     Patterns::Anything (),
                     "Type = rigid body, 3D: the axis of the rotation (one "
                     "for all bodies, or one per body separated by ';').");
  prm.declare_entry ("Rigid radius",
                     "1",
                     Patterns::Anything (),
                     "Type = rigid body: vertices within this distance of "
                     "a body's centre move rigidly with it [m]; > 0, at "
                     "least the body's radius (one value for all bodies or "
                     "one per body, separated by ',').");
  prm.declare_entry ("Blend radius",
                     "2",
                     Patterns::Anything (),
                     "Type = rigid body: vertices beyond this distance of "
                     "every body stay fixed [m]; > Rigid radius (one value "
                     "or one per body, separated by ','). Between the two "
                     "the rigid displacement fades out smoothly; where the "
                     "blend zones of several bodies overlap, their "
                     "displacements are averaged with their weights.");
  interior_motion_choice ().declare (
      prm,
      "Interior motion",
      false,
      "Type = rigid body: how the vertices between the rigid "
      "zones and the fixed boundary move. blend: the bodies' "
      "rigid displacements faded out to the Blend radius "
      "(explicit, cheap). laplacian: a Laplace solve for the "
      "displacement with the boundary and the rigid zones "
      "given, the diffusivity (V_min / V)^chi stiffening "
      "small cells ('Laplacian stiffening' chi), CG with "
      "Trilinos AMG every step (for large motions; its cost "
      "is in summary.json). The Blend radius still marks "
      "where boundary vertices must not lie.");
  prm.declare_entry ("Laplacian stiffening",
                     "1",
                     Patterns::Double (0),
                     "Interior motion = laplacian: the exponent chi of the "
                     "diffusivity (V_min / V)^chi (0: plain Laplacian).");
  prm.declare_entry ("Laplacian tolerance",
                     "1e-8",
                     Patterns::Double (0),
                     "Interior motion = laplacian: the CG tolerance relative "
                     "to the right-hand side's norm, in (0, 1e-3].");
  blend_profile_choice ().declare (
      prm,
      "Blend profile",
      false,
      "Type = rigid body: how a body's weight falls from 1 at "
      "the Rigid radius to 0 at the Blend radius: smoothstep "
      "(C1, the smoother mesh at the zone edges) or linear "
      "(the weights of two bodies then sum to a constant on "
      "the line between them, so the gap between them "
      "compresses uniformly: needed for gap closure).");
  prm.declare_entry ("Minimum gap",
                     "0",
                     Patterns::Double (0),
                     "Type = rigid body, gap closure: the gas never sees two "
                     "bodies closer than this [m] (0: off). When the "
                     "prescribed motion brings two bodies closer, the gas "
                     "mesh holds them this far apart along the line of their "
                     "centres (the gas surfaces stop following the bodies) "
                     "until they separate again. The bodies must be the "
                     "holes of the gas mesh (a hole at each 'Body center').");
  prm.declare_entry ("Closed gap",
                     "0",
                     Patterns::Double (0),
                     "Gap closure: the gas cells where the gap between the "
                     "two nearest bodies' gas surfaces (the sum of the "
                     "distances of the cell's centre to them) is below this "
                     "[m] are closed: they keep their mass, momentum and "
                     "energy, and their faces are walls for the open cells "
                     "beside them, until the gap opens again; > Minimum "
                     "gap.");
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
parse_function_of_t (const std::string &given,
                     const std::string &where,
                     const std::string &entry,
                     const unsigned int components)
{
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
typename GasMeshMotion<dim>::Pose
GasMeshMotion<dim>::Body::pose (const double t) const
{
  Pose p;
  for (unsigned int k = 0; k < 3; ++k)
    p.d[k] = k < dim ? translation->value (Point<1> (t), k) : 0.;
  const double theta = rotation->value (Point<1> (t));
  // Rodrigues' rotation about the unit axis n (2D: about z).
  const double  c = std::cos (theta), s = std::sin (theta);
  const double *n = axis;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      p.R[i][j] = (i == j ? c : 0.) + (1 - c) * n[i] * n[j];
  p.R[0][1] -= s * n[2];
  p.R[0][2] += s * n[1];
  p.R[1][0] += s * n[2];
  p.R[1][2] -= s * n[0];
  p.R[2][0] -= s * n[1];
  p.R[2][1] += s * n[0];
  return p;
}

template <int dim>
void
GasMeshMotion<dim>::Body::map (const Pose   &p,
                               const double *r,
                               double       *moved) const
{
  for (unsigned int k = 0; k < dim; ++k)
  {
    moved[k] = center[k] + p.d[k];
    for (unsigned int j = 0; j < dim; ++j)
      moved[k] += p.R[k][j] * (r[j] - center[j]);
  }
}

template <int dim>
double
GasMeshMotion<dim>::Body::weight (const double *r) const
{
  double r2 = 0;
  for (unsigned int d = 0; d < dim; ++d)
    r2 += (r[d] - center[d]) * (r[d] - center[d]);
  const double s = std::clamp (
      (blend_radius - std::sqrt (r2)) / (blend_radius - rigid_radius), 0., 1.);
  return linear ? s : s * s * (3 - 2 * s);
}

template <int dim>
void
GasMeshMotion<dim>::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection section (prm, "Mesh motion", "Gas");
  const std::string           &where = section.path ();
  type                    = type_choice<dim> ().get (prm, where, "Type");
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
  laplacian_law = interior_motion_choice ().get (prm, where, "Interior motion");
  laplacian_stiffening = prm.get_double ("Laplacian stiffening");
  laplacian_tolerance  = prm.get_double ("Laplacian tolerance");
  parameters::require (!laplacian_law || type == Type::rigid_body,
                       where,
                       "Interior motion",
                       prm.get ("Interior motion"),
                       "blend unless Type = rigid body (the other types move "
                       "every vertex themselves)");
  parameters::require (laplacian_tolerance > 0 && laplacian_tolerance <= 1e-3,
                       where,
                       "Laplacian tolerance",
                       prm.get ("Laplacian tolerance"),
                       "a number in (0, 1e-3]");
  linear_blend = blend_profile_choice ().get (prm, where, "Blend profile");
  minimum_gap  = prm.get_double ("Minimum gap");
  parameters::require (minimum_gap == 0 || linear_blend,
                       where,
                       "Blend profile",
                       prm.get ("Blend profile"),
                       "linear when Minimum gap > 0 (a smoothstep blend "
                       "squeezes the middle of a closing gap first and folds "
                       "its cells before the gap closes)");
  closed_gap = prm.get_double ("Closed gap");
  parameters::require (minimum_gap == 0 || type == Type::rigid_body,
                       where,
                       "Minimum gap",
                       prm.get ("Minimum gap"),
                       "0 unless Type = rigid body");
  parameters::require (minimum_gap == 0 || closed_gap > minimum_gap,
                       where,
                       "Closed gap",
                       prm.get ("Closed gap"),
                       "a gap > Minimum gap (" + prm.get ("Minimum gap") + ")");
  bodies.clear ();
  if (type == Type::rigid_body)
  {
    const auto centers = parameters::points_of (
        prm.get ("Body center"), where, "Body center", dim);
    const unsigned int n = centers.size ();
    bodies.resize (n);
    const auto per_body = [&] (const std::string &entry, const char separator)
    {
      const auto parts =
          Utilities::split_string_list (prm.get (entry), separator);
      parameters::require (parts.size () == 1 || parts.size () == n,
                           where,
                           entry,
                           prm.get (entry),
                           "one entry for all bodies or one per body (" +
                               std::to_string (n) + " in 'Body center')");
      std::vector<std::string> all (n);
      for (unsigned int b = 0; b < n; ++b)
        all[b] = parts[parts.size () == 1 ? 0 : b];
      return all;
    };
    const auto translations = per_body ("Translation", '|');
    const auto rotations    = per_body ("Rotation angle", '|');
    const auto rigid        = per_body ("Rigid radius", ',');
    const auto blend        = per_body ("Blend radius", ',');
    std::vector<std::vector<double>> axes (n, {0, 0, 1});
    if constexpr (dim == 3)
    {
      const auto given = parameters::points_of (
          prm.get ("Rotation axis"), where, "Rotation axis", 3);
      parameters::require (given.size () == 1 || given.size () == n,
                           where,
                           "Rotation axis",
                           prm.get ("Rotation axis"),
                           "one axis for all bodies or one per body");
      for (unsigned int b = 0; b < n; ++b)
        axes[b] = given[given.size () == 1 ? 0 : b];
    }
    const auto number = [&] (const std::string &entry, const std::string &v)
    {
      double value = 0;
      try
      {
        value = std::stod (v);
      }
      catch (...)
      {
        parameters::require (false, where, entry, prm.get (entry), "numbers");
      }
      return value;
    };
    for (unsigned int b = 0; b < n; ++b)
    {
      Body &body = bodies[b];
      for (unsigned int d = 0; d < dim; ++d)
        body.center[d] = centers[b][d];
      const double norm =
          std::sqrt (axes[b][0] * axes[b][0] + axes[b][1] * axes[b][1] +
                     axes[b][2] * axes[b][2]);
      parameters::require (norm > 0,
                           where,
                           "Rotation axis",
                           prm.get ("Rotation axis"),
                           "non-zero vectors");
      for (unsigned int d = 0; d < 3; ++d)
        body.axis[d] = axes[b][d] / norm;
      body.linear       = linear_blend;
      body.rigid_radius = number ("Rigid radius", rigid[b]);
      body.blend_radius = number ("Blend radius", blend[b]);
      parameters::require (body.rigid_radius > 0,
                           where,
                           "Rigid radius",
                           prm.get ("Rigid radius"),
                           "distances > 0");
      parameters::require (body.blend_radius > body.rigid_radius,
                           where,
                           "Blend radius",
                           prm.get ("Blend radius"),
                           "distances > Rigid radius");
      body.translation =
          parse_function_of_t (translations[b], where, "Translation", dim);
      body.rotation =
          parse_function_of_t (rotations[b], where, "Rotation angle", 1);
    }
  }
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
    const std::size_t  nv = reference.size () / dim;
    const unsigned int nb = bodies.size ();
    weight.assign (nb * nv, 0.);
    poses.resize (nb);
    for (std::size_t v = 0; v < nv; ++v)
    {
      const double *X     = &reference[v * dim];
      unsigned int  rigid = 0, partial = 0;
      for (unsigned int b = 0; b < nb; ++b)
      {
        const double w     = bodies[b].weight (X);
        weight[b * nv + v] = w;
        rigid += w == 1;
        partial += w > 0 && w < 1;
      }
      const bool dragged = boundary[v] && (partial > 0 || rigid > 1);
      if (rigid > 1 || dragged)
      {
        std::ostringstream where;
        where << "the " << (boundary[v] ? "boundary " : "") << "vertex at (";
        for (unsigned int d = 0; d < dim; ++d)
          where << X[d] << (d + 1 < dim ? ", " : ")");
        AssertThrow (
            false,
            ExcInputError (
                where.str () +
                (rigid > 1 ? " lies within the Rigid radius of two moving "
                             "bodies (subsection Gas/Mesh motion): make "
                             "the rigid zones smaller than half the "
                             "bodies' distance"
                           : " lies between the Rigid radius and the "
                             "Blend radius of a moving body (subsection "
                             "Gas/Mesh motion): it would be dragged along; "
                             "make each rigid zone cover its body and keep "
                             "the blend zones off the other boundaries")));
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
    const unsigned int nb = bodies.size ();
    for (unsigned int b = 0; b < nb; ++b)
      poses[b] = bodies[b].pose (t);
    hold_apart (poses);
    for (std::size_t v = 0; v < nv; ++v)
    {
      const double *X       = &reference[v * dim];
      double        sum[3]  = {0, 0, 0};
      double        total_w = 0;
      for (unsigned int b = 0; b < nb; ++b)
      {
        const double w = weight[b * nv + v];
        if (w == 0)
          continue;
        double moved[3];
        bodies[b].map (poses[b], X, moved);
        for (unsigned int k = 0; k < dim; ++k)
          sum[k] += w * (moved[k] - X[k]);
        total_w += w;
      }
      const double scale = 1 / std::max (1., total_w);
      for (unsigned int k = 0; k < dim; ++k)
        x[v * dim + k] = X[k] + scale * sum[k];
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

template <int dim>
void
GasMeshMotion<dim>::set_body_radii (const std::vector<double> &radii)
{
  AssertThrow (minimum_gap == 0 || radii.size () == bodies.size (),
               ExcInputError ("gap closure (Gas/Mesh motion/Minimum gap) needs "
                              "a hole of the gas mesh at every Body center"));
  for (unsigned int b = 0; b < bodies.size () && b < radii.size (); ++b)
    bodies[b].radius = radii[b];
}

template <int dim>
void
GasMeshMotion<dim>::hold_apart (std::vector<Pose> &gas_poses) const
{
  if (minimum_gap <= 0)
    return;
  const unsigned int nb = bodies.size ();
  hold_centers.resize (nb);
  hold_radii.resize (nb);
  hold_offsets.assign (nb, Tensor<1, dim> ());
  for (unsigned int b = 0; b < nb; ++b)
  {
    for (unsigned int k = 0; k < dim; ++k)
      hold_centers[b][k] = bodies[b].center[k] + gas_poses[b].d[k];
    hold_radii[b] = bodies[b].radius;
  }
  hold_spheres_apart (hold_centers, hold_radii, minimum_gap, hold_offsets);
  for (unsigned int b = 0; b < nb; ++b)
    for (unsigned int k = 0; k < dim; ++k)
      gas_poses[b].d[k] += hold_offsets[b][k];
}

template <int dim>
double
GasMeshMotion<dim>::gap (const double *x) const
{
  // The two smallest distances to the bodies' gas surfaces.
  if (minimum_gap <= 0)
    return std::numeric_limits<double>::infinity ();
  return two_nearest_gap (bodies.size (),
                          [&] (const unsigned int b)
                          {
                            double r2 = 0;
                            for (unsigned int k = 0; k < dim; ++k)
                            {
                              const double dx =
                                  x[k] - bodies[b].center[k] - poses[b].d[k];
                              r2 += dx * dx;
                            }
                            return std::sqrt (r2) - bodies[b].radius;
                          });
}

template <int dim>
std::vector<unsigned char>
GasMeshMotion<dim>::fixed_vertices () const
{
  const std::size_t          nv = reference.size () / dim;
  std::vector<unsigned char> fixed (boundary.begin (), boundary.end ());
  for (std::size_t b = 0; b < bodies.size (); ++b)
    for (std::size_t v = 0; v < nv; ++v)
      fixed[v] |= weight[b * nv + v] == 1;
  return fixed;
}

template <int dim>
std::vector<unsigned char>
GasMeshMotion<dim>::moving_vertices () const
{
  const std::size_t          nv = reference.size () / dim;
  std::vector<unsigned char> moves (nv,
                                    type == Type::function || laplacian_law);
  if (type == Type::random)
    for (std::size_t v = 0; v < nv; ++v)
      moves[v] = !boundary[v];
  if (type == Type::rigid_body)
    for (std::size_t b = 0; b < bodies.size (); ++b)
      for (std::size_t v = 0; v < nv; ++v)
        moves[v] |= weight[b * nv + v] > 0;
  return moves;
}

template <int dim>
Point<dim>
GasMeshMotion<dim>::position_of (const Point<dim> &X, const double t) const
{
  Point<dim> x = X;
  if (type == Type::function)
  {
    displacement->set_time (t);
    for (unsigned int d = 0; d < dim; ++d)
      x[d] += displacement->value (X, d);
  }
  else if (type == Type::rigid_body)
  {
    double r[dim], sum[3] = {0, 0, 0}, total_w = 0;
    for (unsigned int d = 0; d < dim; ++d)
      r[d] = X[d];
    // The gas's poses (held apart with gap closure).
    std::vector<Pose> at_t (bodies.size ());
    for (unsigned int b = 0; b < bodies.size (); ++b)
      at_t[b] = bodies[b].pose (t);
    hold_apart (at_t);
    for (unsigned int b = 0; b < bodies.size (); ++b)
    {
      const Body  &body = bodies[b];
      const double w    = body.weight (r);
      if (w == 0)
        continue;
      double moved[3];
      body.map (at_t[b], r, moved);
      for (unsigned int k = 0; k < dim; ++k)
        sum[k] += w * (moved[k] - r[k]);
      total_w += w;
    }
    for (unsigned int d = 0; d < dim; ++d)
      x[d] += sum[d] / std::max (1., total_w);
  }
  return x;
}

template class GasMeshMotion<2>;
template class GasMeshMotion<3>;
} // namespace ricochet
