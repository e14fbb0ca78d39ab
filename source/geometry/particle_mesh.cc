#include <ricochet/base/exceptions.h>
#include <ricochet/geometry/particle_mesh.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <fstream>
#include <memory>
#include <sstream>

namespace ricochet
{
namespace
{
// Manifold id of the interiors of all balls (one transfinite manifold).
constexpr dealii::types::manifold_id interior_manifold_id = 1000000;

template <int dim>
void
create_coarse_particle (const ParticleDescription<dim> &particle,
                        const unsigned int              id,
                        dealii::Triangulation<dim>     &coarse)
{
  if (particle.shape == ParticleDescription<dim>::Shape::ball)
  {
    dealii::GridGenerator::hyper_ball (
        coarse, particle.center, particle.radius);
    // hyper_ball uses manifold 0 on the boundary and 1 inside; give
    // every particle its own spherical boundary manifold.
    coarse.set_all_manifold_ids (interior_manifold_id);
    coarse.set_all_manifold_ids_on_boundary (id);
  }
  else
  {
    dealii::GridIn<dim> grid_in;
    grid_in.attach_triangulation (coarse);
    std::ifstream file (particle.mesh_file);
    AssertThrow (file.good (),
                 ExcInputError ("cannot open the mesh file <" +
                                particle.mesh_file + ">"));
    grid_in.read_msh (file);
    dealii::GridTools::shift (particle.center, coarse);
    coarse.set_all_manifold_ids (dealii::numbers::flat_manifold_id);
  }
  for (const auto &cell : coarse.active_cell_iterators ())
    cell->set_material_id (id);
}
} // namespace

template <int dim>
void
create_particle_triangulation (
    const std::vector<ParticleDescription<dim>>       &particles,
    dealii::parallel::distributed::Triangulation<dim> &triangulation)
{
  AssertThrow (!particles.empty (), ExcInputError ("no particles to mesh"));
  std::vector<dealii::Triangulation<dim>>         pieces (particles.size ());
  std::vector<const dealii::Triangulation<dim> *> pointers;
  double smallest_size = std::numeric_limits<double>::max ();
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    create_coarse_particle (particles[p], p, pieces[p]);
    pointers.push_back (&pieces[p]);
    smallest_size = std::min (
        smallest_size, dealii::GridTools::minimal_cell_diameter (pieces[p]));
  }

  dealii::Triangulation<dim> merged;
  if (pieces.size () == 1)
    merged.copy_triangulation (pieces[0]);
  else
    // Tiny tolerance: vertices of different particles must never merge.
    dealii::GridGenerator::merge_triangulations (
        pointers, merged, 1e-12 * smallest_size, true);
  triangulation.copy_triangulation (merged);

  bool any_ball = false;
  for (unsigned int p = 0; p < particles.size (); ++p)
    if (particles[p].shape == ParticleDescription<dim>::Shape::ball)
    {
      triangulation.set_manifold (
          p, dealii::SphericalManifold<dim> (particles[p].center));
      any_ball = true;
    }
  if (any_ball)
  {
    dealii::TransfiniteInterpolationManifold<dim> interior;
    interior.initialize (triangulation);
    triangulation.set_manifold (interior_manifold_id, interior);
  }

  unsigned int max_global = 0, max_local = 0;
  for (const auto &p : particles)
  {
    max_global = std::max (max_global, p.global_refinement);
    max_local  = std::max (max_local, p.local_refinement_levels);
  }

  // Uniform refinement per particle, then local refinement toward the
  // expected contact point of each particle.
  for (unsigned int level = 0; level < max_global; ++level)
  {
    for (const auto &cell : triangulation.active_cell_iterators ())
      if (cell->is_locally_owned () &&
          level < particles[cell->material_id ()].global_refinement)
        cell->set_refine_flag ();
    triangulation.execute_coarsening_and_refinement ();
  }

  std::vector<dealii::Point<dim>> targets (particles.size ());
  std::vector<double>             extents (particles.size ());
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    // The surface point farthest along the direction, from the vertices.
    double reach = 0, size = 0;
    for (const auto &v : pieces[p].get_vertices ())
    {
      reach = std::max (reach,
                        (v - particles[p].center) *
                            particles[p].local_refinement_direction);
      size  = std::max (size, (v - particles[p].center).norm ());
    }
    if (particles[p].shape == ParticleDescription<dim>::Shape::ball)
      reach = size = particles[p].radius;
    targets[p] =
        particles[p].center + reach * particles[p].local_refinement_direction;
    extents[p] = size;
  }
  for (unsigned int level = 0; level < max_local; ++level)
  {
    for (const auto &cell : triangulation.active_cell_iterators ())
    {
      if (!cell->is_locally_owned ())
        continue;
      const auto &p = particles[cell->material_id ()];
      // Cells that reach into the ball of the given radius about the
      // contact point (center distance less than radius + half diameter).
      if (level < p.local_refinement_levels &&
          cell->center ().distance (targets[cell->material_id ()]) <
              p.local_refinement_radius * extents[cell->material_id ()] +
                  0.5 * cell->diameter ())
        cell->set_refine_flag ();
    }
    triangulation.execute_coarsening_and_refinement ();
  }
}

template <int dim>
void
check_no_initial_overlap (
    const std::vector<ParticleDescription<dim>> &particles,
    const std::vector<double>                   &bounding_radii)
{
  for (unsigned int i = 0; i < particles.size (); ++i)
    for (unsigned int j = i + 1; j < particles.size (); ++j)
    {
      const double distance =
          particles[i].center.distance (particles[j].center);
      const double reach = bounding_radii[i] + bounding_radii[j];
      if (distance < reach)
      {
        std::ostringstream message;
        message << "particles " << i << " and " << j
                << " overlap at t = 0: their centers are " << distance
                << " m apart, less than the sum of their radii " << reach
                << " m. Move them apart (subsection Particles, entry Center).";
        AssertThrow (false, ExcInputError (message.str ()));
      }
    }
}

template void
create_particle_triangulation<2> (
    const std::vector<ParticleDescription<2>> &,
    dealii::parallel::distributed::Triangulation<2> &);
template void
create_particle_triangulation<3> (
    const std::vector<ParticleDescription<3>> &,
    dealii::parallel::distributed::Triangulation<3> &);
template void
check_no_initial_overlap<2> (const std::vector<ParticleDescription<2>> &,
                             const std::vector<double> &);
template void
check_no_initial_overlap<3> (const std::vector<ParticleDescription<3>> &,
                             const std::vector<double> &);
} // namespace ricochet
