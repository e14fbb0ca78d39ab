#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/laplacian_mesh_motion.h>

#include <deal.II/base/mpi.h>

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

template <int dim>
void
CompressibleFV<dim>::place_vertices (const double tau)
{
  // The vertices the motion moves: x = (1 - tau) x_old + tau x_new (the
  // others never leave their place).
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      mesh.vertex_position[v * dim + d] =
          (1 - tau) * old_position[v * dim + d] +
          tau * new_position[v * dim + d];
}

template <int dim>
void
CompressibleFV<dim>::estimate_first_rate (const double max_dt)
{
  // The rate of the mesh at rest gives a trial step, the rate with the
  // faces moving over it the estimate (a body that starts impulsively
  // sweeps the gas at its full speed in the first step). The geometry
  // stays at the start.
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      old_position[v * dim + d] = mesh.vertex_position[v * dim + d];
  std::fill (mesh.face_speed.begin (), mesh.face_speed.end (), 0.);
  std::fill (mesh.boundary_speed.begin (), mesh.boundary_speed.end (), 0.);
  const double at_rest = Utilities::MPI::max (evaluate_residual (), comm);
  const double trial   = std::min (max_dt, parameters.cfl / at_rest);
  mesh_positions (current_time + trial, new_position);
  place_vertices (1);
  fv::compute_swept_volumes (mesh, old_position.data ());
  place_vertices (0);
  set_face_speeds (trial);
  rate_estimate =
      std::max (at_rest, Utilities::MPI::max (evaluate_residual (), comm));
}

template <int dim>
std::array<double, 3>
CompressibleFV<dim>::mesh_motion_solver_cost () const
{
  if (!laplacian)
    return {{0, 0, 0}};
  return {{double (laplacian->n_solves),
           double (laplacian->n_iterations),
           laplacian->seconds}};
}

template <int dim>
void
CompressibleFV<dim>::mesh_positions (const double t, std::vector<double> &x)
{
  if (position_source)
    position_source (t, x);
  else
  {
    parameters.motion.positions (t, x);
    if (laplacian)
      laplacian->solve (x);
  }
  // Where the rezones have relaxed the mesh (Gas/Rezone).
  if (!rezone_offset.empty ())
    for (const unsigned int v : mesh.moving_vertex)
      for (unsigned int d = 0; d < dim; ++d)
        x[v * dim + d] += rezone_offset[v * dim + d];
  // Axisymmetric: the axis stays the axis (a vertex on it slides along x).
  for (const unsigned int v : axis_vertex)
    x[v * dim + 1] = 0;
}

template <int dim>
void
CompressibleFV<dim>::close_cells (const std::vector<double> &position)
{
  if (mesh.closed.empty ())
    return;
  // A cell is closed for the step when the gap at its centre at the end
  // of the step is below the closing gap; the same on every rank that
  // holds it (the positions are).
  constexpr unsigned int nv = GeometryInfo<dim>::vertices_per_cell;
  const double           gap =
      gap_source ? source_closed_gap : parameters.motion.closing_gap ();
  for (unsigned int c = 0; c < mesh.n_local; ++c)
  {
    double x[dim] = {};
    for (unsigned int k = 0; k < nv; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        x[d] += position[mesh.cell_vertex[c * nv + k] * dim + d] / nv;
    mesh.closed[c] =
        (gap_source ? gap_source (x) : parameters.motion.gap (x)) < gap;
  }
  mesh.closed_face.clear ();
  for (unsigned int f = 0; f < mesh.left.size (); ++f)
    if (mesh.closed[mesh.left[f]] || mesh.closed[mesh.right[f]])
      mesh.closed_face.push_back (f);
  mesh.closed_face_area.resize (mesh.closed_face.size ());
  mesh.closed_face_energy_flux.assign (mesh.closed_face.size (), 0.);
}

template <int dim>
double
CompressibleFV<dim>::moving_cell_fraction () const
{
  double owned = 0;
  for (const unsigned int c : mesh.moving_cell)
    owned += c < mesh.n_owned;
  return Utilities::MPI::sum (owned, comm) / n_cells ();
}

template <int dim>
void
CompressibleFV<dim>::set_face_speeds (const double dt)
{
  // A face on the axis of an axisymmetric mesh has no area and sweeps no
  // volume: it stays at rest.
  auto speed = [dt] (const double swept, const double area)
  { return area > 0 ? swept / (dt * area) : 0.; };
  for (const unsigned int f : mesh.moving_face)
    mesh.face_speed[f] = speed (mesh.face_swept[f], mesh.area[f]);
  for (const unsigned int f : mesh.moving_boundary_face)
    mesh.boundary_speed[f] =
        speed (mesh.boundary_swept[f], mesh.boundary_area[f]);
}

template <int dim>
void
CompressibleFV<dim>::setup_motion ()
{
  mesh.moving        = parameters.motion.moving () || position_source;
  reference_position = mesh.vertex_position;
  AssertThrow (mesh.moving || !parameters.rezone.active (),
               ExcBadParameter ("Gas/Rezone",
                                "Rezone below scaled Jacobian",
                                std::to_string (parameters.rezone.threshold),
                                "0 on a gas mesh that does not move (no "
                                "Gas/Mesh motion and no particles moving "
                                "it)"));
  if (!mesh.moving)
    return;
  // Vertices on the domain boundary (from owned and ghost cells, so that
  // every rank flags a shared vertex alike), and the smallest cell size.
  const unsigned int         nv = GeometryInfo<dim>::vertices_per_cell;
  std::vector<unsigned char> on_boundary (mesh.vertex_position.size () / dim,
                                          0);
  double                     h = std::numeric_limits<double>::max ();
  for (unsigned int i = 0; i < mesh.n_local; ++i)
  {
    const auto cell = local_cells[i];
    if (i < mesh.n_owned)
      h = std::min (h, cell->minimum_vertex_distance ());
    for (const auto f : cell->face_indices ())
      if (cell->face (f)->at_boundary ())
        for (unsigned int k = 0; k < GeometryInfo<dim>::vertices_per_face; ++k)
          on_boundary[mesh.cell_vertex
                          [i * nv + GeometryInfo<dim>::face_to_cell_vertices (
                                        f, k)]] = 1;
  }
  h = Utilities::MPI::min (h, comm);
  parameters.motion.initialize (mesh.vertex_position,
                                on_boundary,
                                std::vector<double> (on_boundary.size (), h));
  if (position_source)
  {
    // The vertices the source may move (all without a test).
    std::vector<unsigned char> moves (on_boundary.size (), 1);
    if (source_moves)
      for (std::size_t v = 0; v < moves.size (); ++v)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = mesh.vertex_position[v * dim + d];
        moves[v] = source_moves (x);
      }
    fv::set_moving_vertices (mesh, moves);
  }
  else
    fv::set_moving_vertices (mesh, parameters.motion.moving_vertices ());
  boundary_vertex = on_boundary;
  moving_vertex_flag.assign (on_boundary.size (), 0);
  for (const unsigned int v : mesh.moving_vertex)
    moving_vertex_flag[v] = 1;
  AssertThrow (!parameters.rezone.active () || !parameters.motion.laplacian (),
               ExcBadParameter ("Gas/Rezone",
                                "Rezone below scaled Jacobian",
                                std::to_string (parameters.rezone.threshold),
                                "0 with Gas/Mesh motion/Interior motion = "
                                "laplacian (its solve relaxes the interior "
                                "at every step)"));
  if (parameters.motion.laplacian ())
  {
    laplacian = std::make_unique<LaplacianMeshMotion<dim>> ();
    laplacian->setup (triangulation,
                      local_cells,
                      mesh.cell_vertex,
                      mesh.vertex_position,
                      parameters.motion.fixed_vertices (),
                      parameters.motion.stiffening (),
                      parameters.motion.solver_tolerance ());
  }
  if (gap_source)
    mesh.closed.assign (mesh.n_local, 0);
  else if (parameters.motion.closes_gaps ())
  {
    // Gap closure: each body is the hole at its centre.
    std::vector<double> radii;
    for (const auto &c : parameters.motion.body_centers ())
      for (unsigned int h = 0; h < parameters.hole_centers.size (); ++h)
        if (c.distance (parameters.hole_centers[h]) <=
            1e-9 * parameters.hole_radii[h])
          radii.push_back (parameters.hole_radii[h]);
    parameters.motion.set_body_radii (radii);
    mesh.closed.assign (mesh.n_local, 0);
  }
  const unsigned int nf = mesh.left.size (), nb = mesh.boundary_cell.size ();
  mesh.face_speed.assign (nf, 0.);
  mesh.face_swept.assign (nf, 0.);
  mesh.boundary_speed.assign (nb, 0.);
  mesh.boundary_swept.assign (nb, 0.);
  mesh.boundary_wall_velocity.assign (std::size_t (nb) * dim, 0.);
  mesh.cell_swept.assign (mesh.n_owned, 0.);
  old_position = mesh.vertex_position;
  new_position = mesh.vertex_position;
  volume0      = mesh.volume;
  // The mesh at t = 0 (the motion may displace it already).
  mesh_positions (0., mesh.vertex_position);
  worst_jacobian = 1;
  worst_aspect   = 1;
  check_mesh_quality (mesh.vertex_position, 0., true);
  fv::compute_metrics (mesh, true, settings.venkat_k);
  rate_estimate = 0;
}

template <int dim>
void
CompressibleFV<dim>::check_mesh_quality (const std::vector<double> &position,
                                         const double               time,
                                         const bool                 all)
{
  const double min_jacobian = parameters.motion.minimum_scaled_jacobian ();
  const double max_aspect   = parameters.motion.maximum_aspect_ratio ();
  int          bad          = -1;
  double       worst = 1, widest = 1, bad_jacobian = 0, bad_aspect = 0;
  const unsigned int n = all ? mesh.n_owned : mesh.moving_cell.size ();
  for (unsigned int k = 0; k < n; ++k)
  {
    const unsigned int i = all ? k : mesh.moving_cell[k];
    if (i >= mesh.n_owned)
      continue;
    double       aspect = 1;
    const double jacobian =
        fv::cell_quality (mesh, i, position.data (), aspect);
    // A closed cell (gap closure) carries no flux for the step: it need
    // not keep a good shape (not even convex corners), only a positive
    // volume, which holds its mass until it reopens.
    if (!mesh.closed.empty () && mesh.closed[i])
    {
      if (bad < 0 && !(fv::cell_volume (mesh, i, position.data ()) > 0))
      {
        bad          = i;
        bad_jacobian = jacobian;
        bad_aspect   = aspect;
      }
      continue;
    }
    worst  = std::min (worst, jacobian);
    widest = std::max (widest, aspect);
    if (bad < 0 && (jacobian < min_jacobian || aspect > max_aspect))
    {
      bad          = i;
      bad_jacobian = jacobian;
      bad_aspect   = aspect;
    }
  }
  worst_jacobian = std::min (worst_jacobian, Utilities::MPI::min (worst, comm));
  worst_aspect   = std::max (worst_aspect, Utilities::MPI::max (widest, comm));
  if (Utilities::MPI::max (bad, comm) < 0)
    return;
  std::ostringstream where;
  if (bad >= 0)
  {
    constexpr unsigned int nv = GeometryInfo<dim>::vertices_per_cell;
    where << "the cell at (";
    for (unsigned int d = 0; d < dim; ++d)
    {
      double x = 0;
      for (unsigned int k = 0; k < nv; ++k)
        x += position[mesh.cell_vertex[bad * nv + k] * dim + d] / nv;
      where << x << (d + 1 < dim ? ", " : ")");
    }
    if (!mesh.closed.empty () && mesh.closed[bad])
      where << " (closed by the gap closure) would reach a non-positive "
               "volume";
    else
      where << " would reach a scaled Jacobian of " << bad_jacobian
            << " and an aspect ratio of " << bad_aspect;
  }
  std::string cell;
  for (const auto &w : Utilities::MPI::all_gather (comm, where.str ()))
    if (cell.empty ())
      cell = w;
  std::ostringstream message;
  message << "the moving gas mesh degenerates at t = " << time << " s: " << cell
          << " (limits: Minimum scaled Jacobian " << min_jacobian
          << ", Maximum aspect ratio " << max_aspect
          << ", subsection Gas/Mesh motion). The state at t = " << current_time
          << " s is the last good one. Move the mesh less (a larger rigid or "
             "blend zone, a smaller displacement) or stop before this time.";
  AssertThrow (false, ExcSolverFailure (message.str ()));
}

template <int dim>
double
CompressibleFV<dim>::volume_error () const
{
  double error = 0;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    error = std::max (
        error,
        std::abs (mesh.volume[i] -
                  fv::cell_volume (mesh, i, mesh.vertex_position.data ())) /
            mesh.volume[i]);
  return Utilities::MPI::max (error, comm);
}
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
