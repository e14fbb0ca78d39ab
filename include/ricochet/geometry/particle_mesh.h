#ifndef ricochet_geometry_particle_mesh_h
#define ricochet_geometry_particle_mesh_h

#include <deal.II/distributed/tria.h>

#include <ricochet/geometry/particle_description.h>

#include <vector>

namespace ricochet
{
/**
 * Builds all finite-element particles as disconnected pieces of one
 * distributed triangulation. Every cell's material id is its particle id.
 * Ball boundaries carry a SphericalManifold (manifold id = particle id), ball
 * interiors a shared TransfiniteInterpolationManifold, so that refinement
 * follows the curved surface. Cells near each particle's expected contact
 * point are refined further as the description asks.
 */
template <int dim>
void
create_particle_triangulation (
    const std::vector<ParticleDescription<dim>>       &particles,
    dealii::parallel::distributed::Triangulation<dim> &triangulation);

/**
 * Fails with ExcInputError when two particles overlap at t = 0. Balls are
 * compared exactly; a particle read from a mesh file is represented by the
 * bounding sphere of its vertices about its center.
 */
template <int dim>
void
check_no_initial_overlap (
    const std::vector<ParticleDescription<dim>> &particles,
    const std::vector<double>                   &bounding_radii);
} // namespace ricochet

#endif
