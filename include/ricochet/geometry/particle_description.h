#ifndef ricochet_geometry_particle_description_h
#define ricochet_geometry_particle_description_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace ricochet
{
/**
 * What the .prm says about one particle: its shape and mesh, where it is,
 * how it moves at t = 0 and which material it is made of.
 */
template <int dim> struct ParticleDescription
{
  enum class Shape
  {
    ball,      ///< disk in 2D, sphere in 3D
    box,       ///< axis-aligned rectangle (2D) or brick (3D)
    mesh_file, ///< a Gmsh .msh file in the particle's own frame
    ellipsoid  ///< semi-axes a, b, c (3D, rigid particles only)
  };

  Shape                     shape  = Shape::ball;
  double                    radius = 1e-3;
  std::string               mesh_file;
  dealii::Tensor<1, dim>    half_widths;      ///< of a box
  std::vector<unsigned int> box_subdivisions; ///< coarse cells of a box
  dealii::Tensor<1, 3>      semi_axes;        ///< of an ellipsoid
  /// The body's axes turned by this angle [rad] about this unit axis
  /// (rigid particles; the semi-axes lie along x, y, z before).
  dealii::Tensor<1, 3>   orientation_axis;
  double                 orientation_angle = 0;
  dealii::Point<dim>     center;
  dealii::Tensor<1, dim> velocity;
  /// Angular velocity; in 2D only the z component is used.
  dealii::Tensor<1, 3>   angular_velocity;
  std::string            material;
  unsigned int           global_refinement       = 2;
  unsigned int           local_refinement_levels = 0;
  dealii::Tensor<1, dim> local_refinement_direction;
  double                 local_refinement_radius = 0.3;
  /// Radius of local level k: local_refinement_radius * grading^k.
  double local_refinement_grading = 1;
  /// Entries given as 'auto': contact_sizing.h sets the direction and the
  /// radius, and the element size below, before the mesh is built.
  bool   auto_levels = false, auto_direction = false, auto_radius = false;
  double elements_per_contact_radius = 6;
  /// > 0: local levels are added until the surface elements in the zone
  /// are at most this long [m] (instead of local_refinement_levels).
  double contact_element_size = 0;

  static void
  declare_parameters (dealii::ParameterHandler &prm);

  /// Reads the current subsection; `where` names it in error messages.
  void
  parse_parameters (const dealii::ParameterHandler &prm,
                    const std::string              &where);

  /// Volume of the body the mesh models (a ball: the sphere, or the disk
  /// per metre in plane strain; a box; axisymmetric: the body of
  /// revolution), 0 for a mesh file (no exact value known).
  double
  body_volume (bool axisymmetric) const;

  /// Rigid-body velocity v0 + omega x (x - center) at a point.
  dealii::Tensor<1, dim>
  rigid_velocity (const dealii::Point<dim> &x) const;
};
} // namespace ricochet

#endif
