#include <ricochet/base/exceptions.h>
#include <ricochet/geometry/particle_mesh.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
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
                        dealii::Triangulation<dim>     &coarse,
                        const bool                      axisymmetric)
{
  if (axisymmetric && particle.shape == ParticleDescription<dim>::Shape::ball)
  {
    // The meridian half disk y >= 0: deal.II's half ball (x >= 0, curved
    // boundary id 0, cut id 1) turned by +90 degrees exactly, (x, y) ->
    // (-y, x), so the cut lies on the axis y = 0 to the last bit.
    dealii::GridGenerator::half_hyper_ball (
        coarse, dealii::Point<dim> (), particle.radius);
    dealii::GridTools::transform (
        [] (const dealii::Point<dim> &p)
        {
          dealii::Point<dim> q = p;
          q[0]                 = -p[1];
          q[1]                 = p[0];
          return q;
        },
        coarse);
    dealii::GridTools::shift (particle.center, coarse);
    coarse.set_all_manifold_ids (interior_manifold_id);
    for (const auto &cell : coarse.active_cell_iterators ())
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
          cell->face (f)->set_manifold_id (
              cell->face (f)->boundary_id () == 0
                  ? dealii::types::manifold_id (id)
                  : dealii::numbers::flat_manifold_id);
  }
  else if (axisymmetric &&
           particle.shape == ParticleDescription<dim>::Shape::box)
  {
    dealii::Point<dim> low  = particle.center - particle.half_widths,
                       high = particle.center + particle.half_widths;
    low[1]                  = 0; // the subdivisions in y then span the radius
    dealii::GridGenerator::subdivided_hyper_rectangle (
        coarse, particle.box_subdivisions, low, high);
    coarse.set_all_manifold_ids (dealii::numbers::flat_manifold_id);
  }
  else if (particle.shape == ParticleDescription<dim>::Shape::ball)
  {
    dealii::GridGenerator::hyper_ball (
        coarse, particle.center, particle.radius);
    // hyper_ball uses manifold 0 on the boundary and 1 inside; give
    // every particle its own spherical boundary manifold.
    coarse.set_all_manifold_ids (interior_manifold_id);
    coarse.set_all_manifold_ids_on_boundary (id);
  }
  else if (particle.shape == ParticleDescription<dim>::Shape::box)
  {
    dealii::GridGenerator::subdivided_hyper_rectangle (
        coarse,
        particle.box_subdivisions,
        particle.center - particle.half_widths,
        particle.center + particle.half_widths);
    coarse.set_all_manifold_ids (dealii::numbers::flat_manifold_id);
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
    if (axisymmetric)
      for (const auto &v : coarse.get_vertices ())
        AssertThrow (v[1] >= 0,
                     ExcInputError ("the mesh file <" + particle.mesh_file +
                                    "> has a vertex at y < 0; an "
                                    "axisymmetric body is its meridian half "
                                    "y >= 0 (y is the radius)"));
  }
  for (const auto &cell : coarse.active_cell_iterators ())
    cell->set_material_id (id);
}
// The coarse vertices of a box or mesh particle in global coordinates.
template <int dim>
std::vector<dealii::Point<dim>>
coarse_vertices (const ParticleDescription<dim> &particle)
{
  dealii::Triangulation<dim> coarse;
  create_coarse_particle (particle, 0, coarse, false);
  return coarse.get_vertices ();
}

// Axis-aligned bounding box [low, high] of a particle at t = 0.
template <int dim>
std::pair<dealii::Point<dim>, dealii::Point<dim>>
initial_bounding_box (const ParticleDescription<dim> &particle)
{
  dealii::Point<dim> low = particle.center, high = particle.center;
  if (particle.shape == ParticleDescription<dim>::Shape::ball)
    for (unsigned int d = 0; d < dim; ++d)
    {
      low[d] -= particle.radius;
      high[d] += particle.radius;
    }
  else
    for (const auto &v : coarse_vertices (particle))
      for (unsigned int d = 0; d < dim; ++d)
      {
        low[d]  = std::min (low[d], v[d]);
        high[d] = std::max (high[d], v[d]);
      }
  return {low, high};
}
} // namespace

template <int dim>
std::vector<LocalRefinement>
create_particle_triangulation (
    const std::vector<ParticleDescription<dim>>       &particles,
    dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const bool                                         axisymmetric)
{
  AssertThrow (!particles.empty (), ExcInputError ("no particles to mesh"));
  AssertThrow (!axisymmetric || dim == 2,
               ExcInputError ("axisymmetric bodies need Dimension = 2"));
  std::vector<dealii::Triangulation<dim>>         pieces (particles.size ());
  std::vector<const dealii::Triangulation<dim> *> pointers;
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    create_coarse_particle (particles[p], p, pieces[p], axisymmetric);
    pointers.push_back (&pieces[p]);
  }

  // Concatenate the coarse meshes without merging any vertices: particles
  // that touch at t = 0 (stacked blocks) must stay separate bodies, which
  // GridGenerator::merge_triangulations would glue together.
  std::vector<dealii::Point<dim>>    vertices;
  std::vector<dealii::CellData<dim>> cells;
  dealii::SubCellData                faces;
  for (const auto *piece : pointers)
  {
    auto [piece_vertices, piece_cells, piece_faces] =
        dealii::GridTools::get_coarse_mesh_description (*piece);
    const unsigned int offset = vertices.size ();
    vertices.insert (
        vertices.end (), piece_vertices.begin (), piece_vertices.end ());
    for (auto &cell : piece_cells)
    {
      for (auto &v : cell.vertices)
        v += offset;
      cells.push_back (cell);
    }
    for (auto &line : piece_faces.boundary_lines)
    {
      for (auto &v : line.vertices)
        v += offset;
      faces.boundary_lines.push_back (line);
    }
    for (auto &quad : piece_faces.boundary_quads)
    {
      for (auto &v : quad.vertices)
        v += offset;
      faces.boundary_quads.push_back (quad);
    }
  }
  triangulation.create_triangulation (vertices, cells, faces);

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

  unsigned int max_global = 0;
  for (const auto &p : particles)
    max_global = std::max (max_global, p.global_refinement);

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
  // Local levels: as many as given, or ('auto') until the surface
  // elements (interior cells: their edge) in the zone are at most
  // contact_element_size long.
  const auto element_length = [] (const auto &cell)
  {
    double length = cell->diameter () / std::sqrt (double (dim));
    if (cell->at_boundary ())
    {
      length = 0;
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
          length = std::max (length,
                             cell->face (f)->diameter () /
                                 std::sqrt (double (dim - 1)));
    }
    return length;
  };
  std::vector<unsigned int> levels (particles.size (), 0);
  for (unsigned int level = 0;; ++level)
  {
    std::vector<unsigned int> refined (particles.size (), 0);
    for (const auto &cell : triangulation.active_cell_iterators ())
    {
      if (!cell->is_locally_owned ())
        continue;
      const auto &p = particles[cell->material_id ()];
      // Cells that reach into the ball of the given radius about the
      // contact point (center distance less than radius + half diameter).
      const bool wanted = p.contact_element_size > 0
                              ? element_length (cell) > p.contact_element_size
                              : level < p.local_refinement_levels;
      if (wanted && cell->center ().distance (targets[cell->material_id ()]) <
                        p.local_refinement_radius *
                                std::pow (p.local_refinement_grading, level) *
                                extents[cell->material_id ()] +
                            0.5 * cell->diameter ())
      {
        cell->set_refine_flag ();
        refined[cell->material_id ()] = 1;
      }
    }
    {
      const std::vector<unsigned int> here = refined;
      dealii::Utilities::MPI::max (dealii::make_array_view (here),
                                   triangulation.get_communicator (),
                                   dealii::make_array_view (refined));
    }
    if (std::none_of (refined.begin (),
                      refined.end (),
                      [] (const unsigned int r) { return r > 0; }))
      break;
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      levels[p] += refined[p];
      AssertThrow (
          levels[p] <= 12,
          ExcInputError ("Particles/Particle " + std::to_string (p) +
                         ": 'Local refinement levels = auto' needs more than "
                         "12 levels to reach surface elements of " +
                         std::to_string (particles[p].contact_element_size) +
                         " m (a tiny predicted contact radius: a slow "
                         "collision); give the levels as a number"));
    }
    triangulation.execute_coarsening_and_refinement ();
  }

  const auto elements = surface_elements_near (triangulation, targets);
  std::vector<LocalRefinement> result (particles.size ());
  for (unsigned int p = 0; p < particles.size (); ++p)
    result[p] = {levels[p], elements[p]};
  return result;
}

template <int dim>
std::vector<double>
surface_elements_near (
    const dealii::parallel::distributed::Triangulation<dim> &triangulation,
    const std::vector<dealii::Point<dim>>                   &points)
{
  // Per particle (material id): distance to the nearest boundary face
  // centre and that face's length, then the nearest over all ranks.
  std::vector<std::pair<double, double>> nearest (
      points.size (), {std::numeric_limits<double>::max (), 0.});
  for (const auto &cell : triangulation.active_cell_iterators ())
    if (cell->is_locally_owned () && cell->at_boundary ())
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
        {
          const unsigned int p = cell->material_id ();
          const double       d = cell->face (f)->center ().distance (points[p]);
          if (d < nearest[p].first)
            nearest[p] = {
                d, cell->face (f)->diameter () / std::sqrt (double (dim - 1))};
        }
  const auto all = dealii::Utilities::MPI::all_gather (
      triangulation.get_communicator (), nearest);
  std::vector<double> result (points.size (), 0.);
  for (unsigned int p = 0; p < points.size (); ++p)
  {
    double best = std::numeric_limits<double>::max ();
    for (const auto &rank : all)
      if (rank[p].first < best)
      {
        best      = rank[p].first;
        result[p] = rank[p].second;
      }
  }
  return result;
}

template <int dim>
void
check_no_initial_overlap (
    const std::vector<ParticleDescription<dim>> &particles)
{
  using Shape = typename ParticleDescription<dim>::Shape;
  std::vector<std::pair<dealii::Point<dim>, dealii::Point<dim>>> boxes;
  for (const auto &p : particles)
    boxes.push_back (initial_bounding_box (p));
  for (unsigned int i = 0; i < particles.size (); ++i)
    for (unsigned int j = i + 1; j < particles.size (); ++j)
    {
      std::ostringstream message;
      message << "particles " << i << " and " << j << " overlap at t = 0: ";
      if (particles[i].shape == Shape::ball &&
          particles[j].shape == Shape::ball)
      {
        const double distance =
            particles[i].center.distance (particles[j].center);
        const double reach = particles[i].radius + particles[j].radius;
        message << "their centers are " << distance
                << " m apart, less than the sum of their radii " << reach
                << " m.";
        AssertThrow (distance >= reach, ExcInputError (message.str ()));
      }
      else
      {
        bool apart = false;
        for (unsigned int d = 0; d < dim; ++d)
          apart = apart || boxes[i].second[d] <= boxes[j].first[d] ||
                  boxes[j].second[d] <= boxes[i].first[d];
        message << "their bounding boxes [" << boxes[i].first << "; "
                << boxes[i].second << "] and [" << boxes[j].first << "; "
                << boxes[j].second << "] intersect.";
        AssertThrow (apart, ExcInputError (message.str ()));
      }
    }
}

template <int dim>
double
distance_above_plane (const ParticleDescription<dim> &particle,
                      const dealii::Point<dim>       &point,
                      const dealii::Tensor<1, dim>   &normal)
{
  if (particle.shape == ParticleDescription<dim>::Shape::ball)
    return (particle.center - point) * normal - particle.radius;
  double lowest = std::numeric_limits<double>::max ();
  for (const auto &v : coarse_vertices (particle))
    lowest = std::min (lowest, (v - point) * normal);
  return lowest;
}

template std::vector<LocalRefinement>
create_particle_triangulation<2> (
    const std::vector<ParticleDescription<2>> &,
    dealii::parallel::distributed::Triangulation<2> &,
    bool);
template std::vector<LocalRefinement>
create_particle_triangulation<3> (
    const std::vector<ParticleDescription<3>> &,
    dealii::parallel::distributed::Triangulation<3> &,
    bool);
template std::vector<double>
surface_elements_near<2> (
    const dealii::parallel::distributed::Triangulation<2> &,
    const std::vector<dealii::Point<2>> &);
template std::vector<double>
surface_elements_near<3> (
    const dealii::parallel::distributed::Triangulation<3> &,
    const std::vector<dealii::Point<3>> &);
template void
check_no_initial_overlap<2> (const std::vector<ParticleDescription<2>> &);
template void
check_no_initial_overlap<3> (const std::vector<ParticleDescription<3>> &);
template double
distance_above_plane<2> (const ParticleDescription<2> &,
                         const dealii::Point<2> &,
                         const dealii::Tensor<1, 2> &);
template double
distance_above_plane<3> (const ParticleDescription<3> &,
                         const dealii::Point<3> &,
                         const dealii::Tensor<1, 3> &);
} // namespace ricochet
