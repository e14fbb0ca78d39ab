#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/geometry/particle_description.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace ricochet
{
namespace
{
/// Particles/Particle N/Shape as written (sphere and disk are both a
/// ball, each valid in its dimension).
enum class ShapeName
{
  sphere,
  disk,
  box,
  mesh_file,
  ellipsoid
};
const Choice<ShapeName> &
shape_choice ()
{
  static const Choice<ShapeName> c{{"sphere", ShapeName::sphere},
                                   {"disk", ShapeName::disk},
                                   {"box", ShapeName::box},
                                   {"mesh file", ShapeName::mesh_file},
                                   {"ellipsoid", ShapeName::ellipsoid}};
  return c;
}
} // namespace

template <int dim>
void
ParticleDescription<dim>::declare_parameters (dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  shape_choice ().declare (
      prm,
      "Shape",
      ShapeName::sphere,
      "sphere (3D) or disk (2D) of the given radius, an "
      "axis-aligned box of the given half widths, a Gmsh "
      ".msh file whose coordinates are relative to the center, or (rigid "
      "particles, Particles/Model = rigid) an ellipsoid of the given "
      "semi-axes.");
  prm.declare_entry ("Semi-axes",
                     "1e-3, 1e-3, 1e-3",
                     List (Double (), 3, 3),
                     "Semi-axes a, b, c [m] of an ellipsoid along its body "
                     "axes x, y, z (before Orientation), each > 0.");
  prm.declare_entry ("Orientation axis",
                     "0, 0, 1",
                     List (Double (), 3, 3),
                     "Rigid particles: the body is turned from the axes x, y, "
                     "z by Orientation angle about this axis (any length "
                     "> 0).");
  prm.declare_entry ("Orientation angle",
                     "0",
                     Double (),
                     "Rigid particles: rotation [degrees] about Orientation "
                     "axis; finite element particles need 0.");
  prm.declare_entry ("Half widths",
                     dim == 2 ? "1e-3, 1e-3" : "1e-3, 1e-3, 1e-3",
                     parameters::vector_pattern (),
                     "Half widths [m] of a box along x, y (and z), each > 0.");
  prm.declare_entry ("Box subdivisions",
                     "",
                     List (Integer (1, 4096), 0, 3),
                     "Coarse cells of a box along x, y (and z) before "
                     "refinement; empty: cells as close to cubes as the half "
                     "widths allow.");
  prm.declare_entry (
      "Radius", "1e-3", Double (), "Radius [m] of a sphere or disk, > 0.");
  prm.declare_entry (
      "Mesh file", "", Anything (), "Gmsh .msh file for Shape = mesh file.");
  prm.declare_entry ("Center",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "Initial position of the particle center [m].");
  prm.declare_entry ("Velocity",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "Initial translational velocity [m/s].");
  prm.declare_entry ("Angular velocity",
                     "0, 0, 0",
                     List (Double (), 1, 3),
                     "Initial angular velocity [rad/s]: three components in "
                     "3D; in 2D one number (about z) or 0, 0, wz.");
  prm.declare_entry ("Material",
                     "steel",
                     Anything (),
                     "Name of a material declared in subsection Materials.");
  prm.declare_entry ("Global refinement",
                     "2",
                     Integer (0, 12),
                     "Number of uniform refinements of the coarse mesh.");
  prm.declare_entry (
      "Local refinement levels",
      "0",
      Anything (),
      "Extra refinements (an integer 0-12) of the cells near the point of "
      "the surface in the direction 'Local refinement direction' from the "
      "center (the expected contact zone), or 'auto': refine there until "
      "the surface elements are at most the predicted contact radius over "
      "'Elements per contact radius' (a sphere or disk; the prediction, "
      "from the particles' and walls' initial motion, is in the log; "
      "doc/contact-sizing.md).");
  prm.declare_entry (
      "Local refinement direction",
      "1, 0, 0",
      Anything (),
      "Direction from the center to the expected contact point, or 'auto': "
      "toward the predicted contact with the largest contact radius.");
  prm.declare_entry ("Local refinement radius",
                     "0.3",
                     Anything (),
                     "Cells that reach within this distance of the "
                     "contact point are refined, as a fraction of the particle "
                     "size, > 0; or 'auto': 3 predicted contact radii.");
  prm.declare_entry ("Elements per contact radius",
                     "6",
                     Double (),
                     "With 'Local refinement levels = auto': surface "
                     "elements across the predicted contact radius, > 0 "
                     "(6: the elastic peak force and contact time within "
                     "1 % of the converged mesh, doc/contact-sizing.md).");
  prm.declare_entry ("Local refinement grading",
                     "1",
                     Double (),
                     "The radius of local level k is 'Local refinement "
                     "radius' times this factor to the power k, in (0, 1]: "
                     "1 refines one zone ever finer (cells grow 2^dim-fold "
                     "per level), 0.5 gives a graded mesh with about the "
                     "same number of cells per level, for contact zones much "
                     "smaller than the particle.");
}

template <int dim>
void
ParticleDescription<dim>::parse_parameters (const dealii::ParameterHandler &prm,
                                            const std::string &where)
{
  const ShapeName shape_name = shape_choice ().get (prm, where, "Shape");
  if (shape_name == ShapeName::mesh_file)
  {
    shape     = Shape::mesh_file;
    mesh_file = prm.get ("Mesh file");
    std::ifstream file (mesh_file);
    AssertThrow (file.good (),
                 ExcBadParameter (where,
                                  "Mesh file",
                                  mesh_file,
                                  "the path of a readable Gmsh .msh file"));
  }
  else if (shape_name == ShapeName::box)
  {
    shape           = Shape::box;
    half_widths     = parameters::get_vector<dim> (prm, where, "Half widths");
    double smallest = std::numeric_limits<double>::max ();
    for (unsigned int d = 0; d < dim; ++d)
    {
      parameters::require (half_widths[d] > 0,
                           where,
                           "Half widths",
                           prm.get ("Half widths"),
                           std::to_string (dim) + " numbers > 0");
      smallest = std::min (smallest, half_widths[d]);
    }
    const auto given = dealii::Utilities::string_to_int (
        dealii::Utilities::split_string_list (prm.get ("Box subdivisions")));
    parameters::require (given.empty () || given.size () == dim,
                         where,
                         "Box subdivisions",
                         prm.get ("Box subdivisions"),
                         "empty or " + std::to_string (dim) + " integers >= 1");
    box_subdivisions.resize (dim);
    for (unsigned int d = 0; d < dim; ++d)
      box_subdivisions[d] =
          given.empty ()
              ? std::max (1L, std::lround (half_widths[d] / smallest))
              : given[d];
  }
  else if (shape_name == ShapeName::ellipsoid)
  {
    shape = Shape::ellipsoid;
    parameters::require (dim == 3,
                         where,
                         "Shape",
                         "ellipsoid",
                         "sphere, box or mesh file: ellipsoids are 3D");
    const auto a = parameters::get_triple (prm, "Semi-axes");
    for (unsigned int d = 0; d < 3; ++d)
    {
      parameters::require (a[d] > 0,
                           where,
                           "Semi-axes",
                           prm.get ("Semi-axes"),
                           "three numbers > 0");
      semi_axes[d] = a[d];
    }
  }
  else
  {
    shape = Shape::ball;
    parameters::require ((shape_name == ShapeName::sphere) == (dim == 3),
                         where,
                         "Shape",
                         shape_choice ().name (shape_name),
                         dim == 3 ? "sphere or mesh file in a 3D study"
                                  : "disk or mesh file in a 2D study");
  }
  radius = parameters::get_positive (prm, where, "Radius");
  if (shape == Shape::ellipsoid)
    radius = std::max ({semi_axes[0], semi_axes[1], semi_axes[2]});
  else if (shape == Shape::ball)
    for (unsigned int d = 0; d < 3; ++d)
      semi_axes[d] = radius;
  const auto axis = parameters::get_triple (prm, "Orientation axis");
  for (unsigned int d = 0; d < 3; ++d)
    orientation_axis[d] = axis[d];
  parameters::require (orientation_axis.norm () > 0,
                       where,
                       "Orientation axis",
                       prm.get ("Orientation axis"),
                       "a vector of length > 0");
  orientation_axis /= orientation_axis.norm ();
  orientation_angle = prm.get_double ("Orientation angle") * M_PI / 180.;
  center =
      dealii::Point<dim> (parameters::get_vector<dim> (prm, where, "Center"));
  velocity = parameters::get_vector<dim> (prm, where, "Velocity");

  const auto n_omega =
      dealii::Utilities::split_string_list (prm.get ("Angular velocity"))
          .size ();
  const auto w = parameters::get_triple (prm, "Angular velocity");
  if (dim == 2)
  {
    parameters::require (n_omega == 1 ||
                             (n_omega == 3 && w[0] == 0 && w[1] == 0),
                         where,
                         "Angular velocity",
                         prm.get ("Angular velocity"),
                         "one number (about z), or 0, 0, wz, in a 2D study");
    angular_velocity[2] = (n_omega == 1 ? w[0] : w[2]);
  }
  else
  {
    parameters::require (n_omega == 3,
                         where,
                         "Angular velocity",
                         prm.get ("Angular velocity"),
                         "three numbers in a 3D study");
    for (unsigned int d = 0; d < 3; ++d)
      angular_velocity[d] = w[d];
  }

  material                 = prm.get ("Material");
  global_refinement        = prm.get_integer ("Global refinement");
  const std::string levels = prm.get ("Local refinement levels");
  auto_levels              = levels == "auto";
  if (!auto_levels)
  {
    const bool integer =
        !levels.empty () &&
        levels.find_first_not_of ("0123456789") == std::string::npos &&
        levels.size () <= 2;
    parameters::require (integer && std::stoi (levels) <= 12,
                         where,
                         "Local refinement levels",
                         levels,
                         "an integer from 0 to 12, or auto");
    local_refinement_levels = std::stoi (levels);
  }
  auto_direction = prm.get ("Local refinement direction") == "auto";
  if (!auto_direction)
    local_refinement_direction = parameters::get_direction<dim> (
        prm, where, "Local refinement direction");
  auto_radius = prm.get ("Local refinement radius") == "auto";
  if (!auto_radius)
    local_refinement_radius =
        parameters::get_positive (prm, where, "Local refinement radius");
  elements_per_contact_radius =
      parameters::get_positive (prm, where, "Elements per contact radius");
  const std::string automatic = auto_levels      ? "Local refinement levels"
                                : auto_direction ? "Local refinement direction"
                                                 : "Local refinement radius";
  parameters::require (shape == Shape::ball ||
                           !(auto_levels || auto_direction || auto_radius),
                       where,
                       automatic,
                       "auto",
                       "numbers, not auto, for a box or mesh file (the "
                       "contact radius is predicted for spheres and disks)");
  local_refinement_grading = prm.get_double ("Local refinement grading");
  parameters::require (local_refinement_grading > 0 &&
                           local_refinement_grading <= 1,
                       where,
                       "Local refinement grading",
                       prm.get ("Local refinement grading"),
                       "a number in (0, 1]");
}

template <int dim>
dealii::Tensor<1, dim>
ParticleDescription<dim>::rigid_velocity (const dealii::Point<dim> &x) const
{
  dealii::Tensor<1, dim> v = velocity;
  const auto             r = x - center;
  if (dim == 2)
  {
    v[0] -= angular_velocity[2] * r[1];
    v[1] += angular_velocity[2] * r[0];
  }
  else
  {
    dealii::Tensor<1, 3> r3, w = angular_velocity;
    for (unsigned int d = 0; d < dim; ++d)
      r3[d] = r[d];
    const auto wxr = dealii::cross_product_3d (w, r3);
    for (unsigned int d = 0; d < dim; ++d)
      v[d] += wxr[d];
  }
  return v;
}

template <int dim>
double
ParticleDescription<dim>::body_volume (const bool axisymmetric) const
{
  const double pi = dealii::numbers::PI;
  if (shape == Shape::ball)
    return dim == 3 || axisymmetric ? 4. / 3 * pi * std::pow (radius, 3)
                                    : pi * radius * radius;
  if (shape == Shape::ellipsoid)
    return 4. / 3 * pi * semi_axes[0] * semi_axes[1] * semi_axes[2];
  if (shape == Shape::box && !axisymmetric)
  {
    double v = 1;
    for (unsigned int d = 0; d < dim; ++d)
      v *= 2 * half_widths[d];
    return v;
  }
  // A box about the axis: the cylinder of radius half_widths[1].
  if (shape == Shape::box)
    return pi * half_widths[1] * half_widths[1] * 2 * half_widths[0];
  return 0;
}

template struct ParticleDescription<2>;
template struct ParticleDescription<3>;
} // namespace ricochet
