#ifndef ricochet_geometry_particle_mesh_h
#define ricochet_geometry_particle_mesh_h

#include <deal.II/distributed/tria.h>

#include <ricochet/geometry/particle_description.h>

#include <cmath>
#include <vector>

namespace ricochet
{
/// An axisymmetric meridian's boundary face on the axis (y = 0): the cut
/// along the axis, not a surface of the body of revolution.
template <typename FaceIterator>
inline bool
on_symmetry_axis (const FaceIterator &face)
{
  for (const auto v : face->vertex_indices ())
    if (!(std::abs (face->vertex (v)[1]) < 1e-9 * face->diameter ()))
      return false;
  return true;
}

/// What a particle's local refinement gave: the levels (its Local
/// refinement levels, or with contact_element_size > 0 as many as that
/// size needed) and the length of the surface element nearest the expected
/// contact point [m].
struct LocalRefinement
{
  unsigned int levels          = 0;
  double       contact_element = 0;
};

/**
 * Builds all finite-element particles as disconnected pieces of one
 * distributed triangulation. Every cell's material id is its particle id.
 * Ball boundaries carry a SphericalManifold (manifold id = particle id), ball
 * interiors a shared TransfiniteInterpolationManifold, so that refinement
 * follows the curved surface. Cells near each particle's expected contact
 * point are refined further as the description asks.
 *
 * Axisymmetric (2D only): each body is its meridian half y >= 0 about the x
 * axis, a half disk for a ball (a sphere), the rectangle [x +- h_x] x
 * [0, h_y] for a box (a cylinder); a mesh file must lie in y >= 0.
 *
 * Returns per particle what its contact zone received.
 */
template <int dim>
std::vector<LocalRefinement>
create_particle_triangulation (
    const std::vector<ParticleDescription<dim>>       &particles,
    dealii::parallel::distributed::Triangulation<dim> &triangulation,
    bool                                               axisymmetric = false);

/**
 * Per particle p (material id), the length of the boundary face whose
 * centre is nearest points[p] [m] (a 3D face: its diameter / sqrt 2), over
 * all ranks (collective).
 */
template <int dim>
std::vector<double>
surface_elements_near (
    const dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const std::vector<dealii::Point<dim>>                   &points);

/**
 * Fails with ExcInputError when two particles overlap at t = 0. Two balls
 * are compared exactly; otherwise the axis-aligned bounding boxes of the
 * particles (of a ball: center +- radius; of a box or mesh: its vertices)
 * must not overlap.
 */
template <int dim>
void
check_no_initial_overlap (
    const std::vector<ParticleDescription<dim>> &particles);

/**
 * Signed distance of the particle's lowest point from the plane through
 * `point` with unit `normal`, measured along the normal (negative: part of
 * the particle is behind the plane). Exact for balls and for the vertices
 * of boxes and meshes.
 */
template <int dim>
double
distance_above_plane (const ParticleDescription<dim> &particle,
                      const dealii::Point<dim>       &point,
                      const dealii::Tensor<1, dim>   &normal);

} // namespace ricochet

#endif
