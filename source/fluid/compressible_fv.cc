#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/fluid/k_epsilon_kernel.h>
#include <ricochet/fluid/laplacian_mesh_motion.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

// Cell blocks of `block` values on the cells' partitioner: owned indices
// [begin, end) * block, ghosts the blocks of the ghost cells.
template <int dim>
std::shared_ptr<const Utilities::MPI::Partitioner>
CompressibleFV<dim>::blocked (const Utilities::MPI::Partitioner &cells,
                              const unsigned int                 block,
                              MPI_Comm                           comm)
{
  const auto range = cells.local_range ();
  IndexSet   owned (cells.size () * block), ghosts (cells.size () * block);
  owned.add_range (range.first * block, range.second * block);
  for (const auto g : cells.ghost_indices ())
    ghosts.add_range (g * block, (g + 1) * block);
  return std::make_shared<Utilities::MPI::Partitioner> (owned, ghosts, comm);
}

template <int dim>
CompressibleFV<dim>::CompressibleFV (MPI_Comm          comm,
                                     const Parameters &parameters)
    : comm (comm), parameters (parameters), triangulation (comm)
{
  settings.flux                  = parameters.flux;
  settings.second_order          = parameters.order == 2;
  settings.limiter               = parameters.limiter;
  settings.gamma                 = parameters.gamma;
  settings.gas_constant          = parameters.gas_constant;
  settings.shock_switch_ratio    = parameters.shock_switch_ratio;
  settings.low_mach_correction   = parameters.low_mach_correction;
  settings.viscous               = parameters.viscosity > 0;
  settings.viscosity_law         = parameters.viscosity_law;
  settings.viscosity             = parameters.viscosity;
  settings.reference_temperature = parameters.reference_temperature;
  settings.sutherland_constant   = parameters.sutherland_constant;
  settings.prandtl               = parameters.prandtl;
  settings.turbulence            = parameters.turbulence;
  for (unsigned int d = 0; d < dim; ++d)
  {
    settings.body_acceleration[d] = parameters.body_acceleration[d];
    settings.body_force =
        settings.body_force || parameters.body_acceleration[d] != 0;
  }
  parameters.check_axisymmetric ();
}

template <int dim>
void
CompressibleFV<dim>::check_axisymmetric_mesh ()
{
  axis_vertex.clear ();
  if (!parameters.axisymmetric)
    return;
  // Vertices within a round-off of the axis are put on it.
  double extent = 0;
  for (const double x : mesh.vertex_position)
    extent = std::max (extent, std::abs (x));
  extent                 = Utilities::MPI::max (extent, comm);
  const double tolerance = 1e-12 * extent;
  double       lowest    = 0;
  for (unsigned int v = 0; v < mesh.vertex_position.size () / dim; ++v)
  {
    double &y = mesh.vertex_position[v * dim + 1];
    lowest    = std::min (lowest, y);
    if (std::abs (y) <= tolerance)
    {
      y = 0;
      axis_vertex.push_back (v);
    }
  }
  lowest = Utilities::MPI::min (lowest, comm);
  AssertThrow (lowest >= -tolerance,
               ExcInputError ("the axisymmetric gas mesh reaches y = " +
                              std::to_string (lowest) +
                              " < 0: y is the radius, the mesh must lie in "
                              "y >= 0 with the axis y = 0 as its boundary"));
  // A face on the axis carries no flux (no area), but its boundary must
  // say so: a symmetry plane.
  std::string bad;
  for (unsigned int f = 0; f < mesh.boundary_cell.size () && bad.empty (); ++f)
  {
    const unsigned int *v = &mesh.boundary_face_vertex[f * 2];
    if (mesh.vertex_position[v[0] * dim + 1] == 0 &&
        mesh.vertex_position[v[1] * dim + 1] == 0 &&
        mesh.conditions[mesh.boundary_condition[f]].type !=
            fv::Boundary::symmetry)
      bad = boundary_slot_names ()[boundary_slot[f]];
  }
  for (const auto &slot : Utilities::MPI::all_gather (comm, bad))
    AssertThrow (slot.empty (),
                 ExcBadParameter ("Gas/Boundary " + slot,
                                  "Type",
                                  "(not symmetry)",
                                  "symmetry: its faces lie on the axis y = 0 "
                                  "of the axisymmetric gas"));
}

template <int dim>
double
CompressibleFV<dim>::cell_size (const unsigned int i) const
{
  return std::pow (parameters.axisymmetric
                       ? mesh.meridian_area[i] / (2 * numbers::PI)
                   : base_volume.empty () ? mesh.volume[i]
                                          : base_volume[i],
                   1. / dim);
}

template <int dim>
void
CompressibleFV<dim>::setup ()
{
  if (parameters.plate_with_hole)
  {
    // Boundary ids (colorize): 0-3 the box sides, 4 the hole.
    const double r = parameters.hole_radii[0], outer = 2 * r;
    const auto  &c = parameters.hole_center;
    GridGenerator::plate_with_a_hole (triangulation,
                                      r,
                                      outer,
                                      c[1] - outer - parameters.lower[1],
                                      parameters.upper[1] - c[1] - outer,
                                      c[0] - outer - parameters.lower[0],
                                      parameters.upper[0] - c[0] - outer,
                                      c,
                                      0,
                                      1,
                                      1.,
                                      2,
                                      true);
    triangulation.refine_global (parameters.global_refinement);
  }
  else if (parameters.channel_with_holes)
  {
    make_channel_with_holes (triangulation,
                             parameters.lower,
                             parameters.upper,
                             parameters.block_size,
                             parameters.hole_centers,
                             parameters.hole_radii);
    triangulation.refine_global (parameters.global_refinement);
    grade_hole_blocks (triangulation,
                       parameters.block_size,
                       parameters.hole_centers,
                       parameters.hole_radii,
                       parameters.hole_grading);
  }
  else if (parameters.gmsh)
  {
    GridIn<dim> grid_in;
    grid_in.attach_triangulation (triangulation);
    std::ifstream file (parameters.mesh_file);
    AssertThrow (file.good (),
                 ExcInputError ("cannot open the gas mesh file <" +
                                parameters.mesh_file +
                                "> (subsection Gas, Mesh file)"));
    grid_in.read_msh (file);
    triangulation.set_all_manifold_ids (numbers::flat_manifold_id);
    // Holes around particles: refined on the particles' spheres.
    if (parameters.holes_from_particles)
      fit_holes_to_spheres (triangulation,
                            parameters.hole_ids,
                            parameters.hole_centers,
                            parameters.hole_radii,
                            "Gas/Mesh file " + parameters.mesh_file);
    triangulation.refine_global (parameters.global_refinement);
  }
  else
    GridGenerator::subdivided_hyper_rectangle (triangulation,
                                               parameters.subdivisions,
                                               parameters.lower,
                                               parameters.upper,
                                               true);
  partition_by_cost ();
  build_geometry ();
  setup_motion ();

  // Initial state from the expressions.
  constexpr unsigned int        nc        = dim + 2;
  const std::string             variables = dim == 2 ? "x,y" : "x,y,z";
  std::map<std::string, double> constants{{"pi", numbers::PI}};
  FunctionParser<dim>           density (1), velocity (dim), pressure (1);
  auto                          parse = [&] (FunctionParser<dim> &function,
                    const std::string   &expression,
                    const std::string   &entry)
  {
    try
    {
      function.initialize (variables, expression, constants);
    }
    catch (...)
    {
      AssertThrow (false,
                   ExcBadParameter ("Gas",
                                    entry,
                                    expression,
                                    "an expression in " + variables +
                                        " (muparser syntax; vector "
                                        "components separated by ';')"));
    }
  };
  parse (density, parameters.density, "Initial density");
  parse (velocity, parameters.velocity, "Initial velocity");
  parse (pressure, parameters.pressure, "Initial pressure");
  U.assign (std::size_t (mesh.n_owned) * nc, 0.);
  // The first bad cell of this rank, named by its entry; all ranks stop
  // together (a throw on one rank alone would leave the others waiting).
  std::string bad;
  for (unsigned int i = 0; i < mesh.n_owned && bad.empty (); ++i)
  {
    Point<dim> x;
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = mesh.centroid[i * dim + d];
    euler::Primitive<dim> w;
    w.rho = density.value (x);
    for (unsigned int d = 0; d < dim; ++d)
      w.u[d] = velocity.value (x, d);
    w.p = pressure.value (x);
    std::ostringstream where;
    where << " at x = (" << x << ")";
    bool finite_velocity = true;
    for (unsigned int d = 0; d < dim; ++d)
      finite_velocity = finite_velocity && std::isfinite (w.u[d]);
    if (!std::isfinite (w.rho))
      bad = "Initial density = " + parameters.density + " is " +
            std::to_string (w.rho) + where.str () +
            ": the initial state must be finite";
    else if (!finite_velocity)
      bad = "Initial velocity = " + parameters.velocity + " is not finite" +
            where.str ();
    else if (!std::isfinite (w.p))
      bad = "Initial pressure = " + parameters.pressure + " is " +
            std::to_string (w.p) + where.str () +
            ": the initial state must be finite";
    else if (!(w.rho > 0 && w.p > 0))
    {
      std::ostringstream state;
      state << "the initial state must have positive density and "
               "pressure;"
            << where.str () << ": rho = " << w.rho << ", p = " << w.p;
      bad = state.str ();
    }
    else
      euler::conserved<dim> (w, parameters.gamma, &U[i * nc]);
  }
  for (const auto &message : Utilities::MPI::all_gather (comm, bad))
    AssertThrow (message.empty (),
                 ExcInputError ("subsection Gas: " + message));
  U0           = U;
  residual     = U;
  current_time = 0;
  step_count   = 0;
  if (settings.turbulence.active)
    initialise_turbulence ();
  if (point_particles)
  {
    AssertThrow (!mesh.moving,
                 ExcInputError ("point particles need a gas mesh that does "
                                "not move (subsection Gas, Mesh motion = "
                                "none)"));
    fv::compute_primitive (mesh, settings, U.data (), W.begin ());
    W.update_ghost_values ();
  }
}

template <int dim>
void
CompressibleFV<dim>::partition_by_cost ()
{
  if (!source_moves || Utilities::MPI::n_mpi_processes (comm) == 1)
    return;
  // A cell's weight: Moving cell weight if the particles' motion moves one
  // of its vertices (the rule of setup_motion), else 1; in thousandths
  // (p4est balances integer weights).
  const unsigned int moving_weight =
      std::lround (1000 * parameters.moving_cell_weight);
  auto weight = [&] (const auto &cell) -> unsigned int
  {
    for (const unsigned int v : cell->vertex_indices ())
      if (source_moves (cell->vertex (v)))
        return moving_weight;
    return 1000;
  };
  auto imbalance = [&] ()
  {
    double mine = 0;
    for (const auto &cell : triangulation.active_cell_iterators ())
      if (cell->is_locally_owned ())
        mine += weight (cell);
    const double largest = Utilities::MPI::max (mine, comm);
    const double mean    = Utilities::MPI::sum (mine, comm) /
                        Utilities::MPI::n_mpi_processes (comm);
    return largest / mean;
  };
  imbalance_by_count = imbalance_used = imbalance ();
  if (imbalance_by_count <= parameters.imbalance_threshold)
    return;
  const auto connection = triangulation.signals.weight.connect (
      [&] (const typename Triangulation<dim>::cell_iterator &cell,
           const typename Triangulation<dim>::CellStatus)
      { return weight (cell); });
  triangulation.repartition ();
  connection.disconnect ();
  imbalance_used = imbalance ();
}

template <int dim>
void
CompressibleFV<dim>::restart_clock ()
{
  Assert (!parameters.motion.moving (), ExcInternalError ());
  current_time   = 0;
  step_count     = 0;
  fallback_count = 0;
  retried_steps = retried_cells = 0;
  stage_count                   = 0;
  step_seconds = motion_seconds = 0;
  std::fill (boundary_work_done.begin (), boundary_work_done.end (), 0.);
  std::fill (boundary_heat_done.begin (), boundary_heat_done.end (), 0.);
  mass_outflow = 0;
  momentum_outflow.fill (0.);
  closed_wall_work = 0;
  impulse_received.fill (0.);
  voidage_work_done = 0;
}

template <int dim>
void
CompressibleFV<dim>::build_geometry ()
{
  constexpr unsigned int nc = dim + 2;
  const auto             cells =
      triangulation.global_active_cell_index_partitioner ().lock ();
  W.reinit (blocked (*cells, nc, comm));
  gradient.reinit (blocked (*cells, nc * dim, comm));
  if (settings.stores_limiter_factors ())
    limiter_factor.reinit (
        blocked (*cells, settings.limiter_values (nc), comm));
  if (uses_shock_switch ())
    shock_flags.reinit (cells);
  if (uses_shock_switch () && parameters.shock_switch_layers > 0)
    wide_flags.reinit (cells);

  mesh = fv::Mesh ();
  boundary_slot.clear ();
  boundary_hole.clear ();
  mesh.dim     = dim;
  mesh.n_owned = cells->locally_owned_size ();
  mesh.n_local = mesh.n_owned + cells->n_ghost_indices ();
  local_cells.assign (mesh.n_local,
                      typename Triangulation<dim>::active_cell_iterator ());
  auto local = [&] (const typename Triangulation<dim>::active_cell_iterator &c)
  { return cells->global_to_local (c->global_active_cell_index ()); };
  for (const auto &cell : triangulation.active_cell_iterators ())
    if (cell->is_locally_owned () || cell->is_ghost ())
      local_cells[local (cell)] = cell;

  // Topology of the geometry: the local vertices of the owned and ghost
  // cells, each cell's and each face's vertices; the metrics follow from
  // the positions (fv_geometry.h), so that a moving mesh can recompute them.
  constexpr unsigned int    nfv = GeometryInfo<dim>::vertices_per_face;
  std::vector<unsigned int> local_vertex (triangulation.n_vertices (),
                                          numbers::invalid_unsigned_int);
  mesh.vertex_position.clear ();
  mesh.cell_vertex.clear ();
  for (unsigned int i = 0; i < mesh.n_local; ++i)
    for (const auto v : local_cells[i]->vertex_indices ())
    {
      const unsigned int global = local_cells[i]->vertex_index (v);
      if (local_vertex[global] == numbers::invalid_unsigned_int)
      {
        local_vertex[global] = mesh.vertex_position.size () / dim;
        for (unsigned int d = 0; d < dim; ++d)
          mesh.vertex_position.push_back (local_cells[i]->vertex (v)[d]);
      }
      mesh.cell_vertex.push_back (local_vertex[global]);
    }
  auto face_vertices = [&] (const auto &face, std::vector<unsigned int> &out)
  {
    for (unsigned int k = 0; k < nfv; ++k)
      out.push_back (local_vertex[face->vertex_index (k)]);
  };
  mesh.volume.assign (mesh.n_owned, 0.);
  mesh.centroid.assign (std::size_t (mesh.n_local) * dim, 0.);
  for (unsigned int i = 0; i < mesh.n_local; ++i)
  {
    const Point<dim> x = local_cells[i]->center ();
    for (unsigned int d = 0; d < dim; ++d)
      mesh.centroid[i * dim + d] = x[d];
  }

  // Faces: each interior face once per rank that owns one of its cells,
  // oriented from the smaller CellId, so that every rank computes
  // bit-identical fluxes.
  mesh.neighbour_start.assign (1, 0);
  mesh.boundary_start.assign (1, 0);
  int                                    unnamed_id = -1;
  std::vector<std::vector<unsigned int>> neighbours (mesh.n_owned);
  auto face_geometry = [] (const auto &face, Tensor<1, dim> &area_normal)
  {
    // Area-weighted normal of a straight edge (2D) or of the bilinear quad
    // through its diagonals (3D), in the face's vertex order (as
    // fv_geometry.cc); orientation fixed by the caller.
    if constexpr (dim == 2)
    {
      const Tensor<1, dim> t = face->vertex (1) - face->vertex (0);
      area_normal[0]         = t[1];
      area_normal[1]         = -t[0];
    }
    else
    {
      const Tensor<1, 3> a = face->vertex (3) - face->vertex (0);
      const Tensor<1, 3> b = face->vertex (2) - face->vertex (1);
      area_normal          = 0.5 * cross_product_3d (a, b);
    }
  };
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const auto cell = local_cells[i];
    for (const auto f : cell->face_indices ())
    {
      const auto     face = cell->face (f);
      Tensor<1, dim> an;
      face_geometry (face, an);
      const Point<dim> xf = face->center ();
      // +1 when the raw normal points out of this cell.
      const double outward = (xf - cell->center ()) * an < 0 ? -1. : 1.;
      if (face->at_boundary ())
      {
        mesh.boundary_cell.push_back (i);
        face_vertices (face, mesh.boundary_face_vertex);
        mesh.boundary_face_sign.push_back (outward);
        mesh.boundary_of_cell.push_back (mesh.boundary_cell.size () - 1);
        for (unsigned int d = 0; d < dim; ++d)
        {
          mesh.boundary_normal.push_back (0);
          mesh.boundary_face_centroid.push_back (0);
        }
        mesh.boundary_area.push_back (0);
        // deal.II ids: 0-3 x/y sides, 4 the hole of a plate (else
        // front), 5, 6 the z sides of a plate.
        const unsigned int     id   = face->boundary_id ();
        constexpr unsigned int hole = slot_index (BoundarySlot::hole);
        unsigned int           slot;
        if (parameters.gmsh)
        {
          // Unnamed ids are reported after the loop, on all ranks.
          const auto it = parameters.boundary_ids.find (id);
          slot          = it != parameters.boundary_ids.end () ? it->second : 0;
          if (it == parameters.boundary_ids.end ())
            unnamed_id = id;
        }
        else if (parameters.plate_with_hole)
          slot = id == 4 ? hole : id > 4 ? id - 1 : id;
        else
          slot = std::min (id, hole);
        // Hole h of a channel with holes has the id hole_boundary_id (h);
        // of a Gmsh mesh the h-th id named hole.
        unsigned int nearest = 0;
        if (parameters.channel_with_holes && id >= hole_boundary_id (0))
          nearest = id - hole_boundary_id (0);
        else if (parameters.gmsh && slot == hole)
          nearest = std::find (parameters.hole_ids.begin (),
                               parameters.hole_ids.end (),
                               id) -
                    parameters.hole_ids.begin ();
        boundary_hole.push_back (nearest);
        mesh.boundary_condition.push_back (slot);
        boundary_slot.push_back (slot);
        continue;
      }
      AssertThrow (!cell->neighbor (f)->has_children (),
                   ExcNotImplemented ("hanging faces in the gas mesh"));
      const auto         other = cell->neighbor (f);
      const unsigned int j     = local (other);
      neighbours[i].push_back (j);
      // Oriented by CellId (coarse cell, then child indices): the same on
      // every partition, unlike the global active cell index, which
      // numbers each rank's cells in turn.
      const bool i_left = cell->id () < other->id ();
      // Each face once per rank: from its left cell, or from the right one
      // when the left is a ghost.
      if (!i_left && j < mesh.n_owned)
        continue;
      mesh.left.push_back (i_left ? i : j);
      mesh.right.push_back (i_left ? j : i);
      mesh.left_owned.push_back (i_left ? 1 : (j < mesh.n_owned));
      mesh.right_owned.push_back (i_left ? (j < mesh.n_owned) : 1);
      // The normal points from the left cell to the right one.
      face_vertices (face, mesh.face_vertex);
      mesh.face_sign.push_back (i_left ? outward : -outward);
      for (unsigned int d = 0; d < dim; ++d)
      {
        mesh.normal.push_back (0);
        mesh.face_centroid.push_back (0);
      }
      mesh.area.push_back (0);
    }
    mesh.boundary_start.push_back (mesh.boundary_cell.size ());
  }
  sort_faces_globally ();
  unnamed_id = Utilities::MPI::max (unnamed_id, comm);
  AssertThrow (unnamed_id < 0,
               ExcInputError ("the gas mesh <" + parameters.mesh_file +
                              "> has boundary faces of id " +
                              std::to_string (unnamed_id) +
                              ", which 'Boundary ids' (subsection Gas) does "
                              "not name"));
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    for (const auto j : neighbours[i])
      mesh.neighbour.push_back (j);
    mesh.neighbour_start.push_back (mesh.neighbour.size ());
  }
  mesh.lsq_inverse.assign (std::size_t (mesh.n_owned) * dim * dim, 0.);
  mesh.venkatakrishnan_threshold.assign (mesh.n_owned, 0.);
  mesh.conditions   = parameters.boundaries;
  mesh.axisymmetric = parameters.axisymmetric;
  check_axisymmetric_mesh ();
  fv::compute_metrics (mesh, true, settings.venkat_k);
  mesh.boundary_traction.assign (mesh.boundary_cell.size () * dim, 0.);
  mesh.boundary_energy_flux.assign (mesh.boundary_cell.size (), 0.);
  mesh.boundary_heat_flux.assign (mesh.boundary_cell.size (), 0.);
  // A conjugate wall starts at its condition's temperature until the
  // coupling sets the particles' (set_wall_temperature).
  mesh.boundary_wall_temperature.assign (mesh.boundary_cell.size (), 0.);
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
    mesh.boundary_wall_temperature[f] =
        mesh.conditions[mesh.boundary_condition[f]].wall_temperature;
  mesh.boundary_mass_flux.assign (mesh.boundary_cell.size (), 0.);
  step_boundary_flux.assign (mesh.boundary_cell.size (), 0.);
  step_force.assign (mesh.boundary_cell.size () * dim, 0.);
  step_power.assign (mesh.boundary_cell.size (), 0.);
  step_normal_stress.assign (mesh.boundary_cell.size (), 0.);
  step_tangential_force.assign (mesh.boundary_cell.size () * dim, 0.);
  boundary_work_done.assign (mesh.boundary_cell.size (), 0.);
  step_heat.assign (mesh.boundary_cell.size (), 0.);
  boundary_heat_done.assign (mesh.boundary_cell.size (), 0.);
  mesh.rate.assign (mesh.n_owned, 0.);
}

template <int dim>
void
CompressibleFV<dim>::sort_faces_globally ()
{
  // A cell's residual is the sum of its faces' fluxes in the order of the
  // face list. Built per rank, that order depends on the partition (a face
  // with a ghost left cell comes at its right cell); sorted by the CellIds
  // of its two cells it is the same on every partition, so 1 and N ranks
  // add the same numbers in the same order: bit-identical results even
  // where limiters amplify round-off. (Not by global active cell index:
  // deal.II numbers each rank's cells in turn, so on 3 ranks two faces of
  // a cell can swap places against 1 rank.)
  const unsigned int                     nf = mesh.left.size ();
  std::vector<std::pair<CellId, CellId>> key;
  key.reserve (nf);
  std::vector<unsigned int> order (nf);
  for (unsigned int f = 0; f < nf; ++f)
  {
    key.emplace_back (local_cells[mesh.left[f]]->id (),
                      local_cells[mesh.right[f]]->id ());
    order[f] = f;
  }
  std::sort (order.begin (),
             order.end (),
             [&] (const unsigned int a, const unsigned int b)
             { return key[a] < key[b]; });
  auto permute = [&] (auto &values, const unsigned int per_face)
  {
    auto sorted = values;
    for (unsigned int f = 0; f < nf; ++f)
      for (unsigned int k = 0; k < per_face; ++k)
        sorted[f * per_face + k] = values[order[f] * per_face + k];
    values.swap (sorted);
  };
  permute (mesh.left, 1);
  permute (mesh.right, 1);
  permute (mesh.left_owned, 1);
  permute (mesh.right_owned, 1);
  permute (mesh.area, 1);
  permute (mesh.normal, dim);
  permute (mesh.face_centroid, dim);
  permute (mesh.face_vertex, GeometryInfo<dim>::vertices_per_face);
  permute (mesh.face_sign, 1);
}

template <int dim> CompressibleFV<dim>::~CompressibleFV () = default;

template <int dim>
void
CompressibleFV<dim>::set_gap_source (GapSource source, const double closed_gap)
{
  AssertThrow (mesh.vertex_position.empty (),
               ExcInternalError ("set_gap_source() must come before "
                                 "setup()"));
  gap_source        = std::move (source);
  source_closed_gap = closed_gap;
}

template <int dim>
void
CompressibleFV<dim>::set_position_source (PositionSource   source,
                                          MovingVertexTest moves)
{
  AssertThrow (mesh.vertex_position.empty (),
               ExcInternalError ("set_position_source() must come before "
                                 "setup()"));
  position_source = std::move (source);
  source_moves    = std::move (moves);
}
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
