#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/gas_rezone.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace ricochet
{
using namespace dealii;

template <int dim>
double
CompressibleFV<dim>::worst_open_quality (
    const std::vector<double> &position) const
{
  double worst = 1;
  for (const unsigned int i : mesh.moving_cell)
    if (i < mesh.n_owned && (mesh.closed.empty () || !mesh.closed[i]))
    {
      double aspect;
      worst = std::min (worst,
                        fv::cell_quality (mesh, i, position.data (), aspect));
    }
  return Utilities::MPI::min (worst, comm);
}

template <int dim>
bool
CompressibleFV<dim>::rezone_if_needed (const double max_dt, double &dt)
{
  // The step's mesh as advance_moving will predict it.
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      old_position[v * dim + d] = mesh.vertex_position[v * dim + d];
  if (rate_estimate <= 0)
    estimate_first_rate (max_dt);
  dt = std::min (max_dt, parameters.cfl / rate_estimate);
  mesh_positions (current_time + dt, new_position);
  close_cells (new_position);
  const double worst = worst_open_quality (new_position);
  // Below the threshold, and clearly below what the last rezone reached
  // (a mesh the relaxation cannot improve is not rezoned every step).
  if (!(worst < std::min (parameters.rezone.threshold, rezone_floor)))
    return true;
  rezone ();
  rate_estimate = 0;
  return false;
}

template <int dim>
void
CompressibleFV<dim>::rezone ()
{
  const auto start = std::chrono::steady_clock::now ();
  // The vertices that stay: on the boundary (walls, holes: the particles'
  // surfaces) or not moved by the motion.
  std::vector<unsigned char> fixed (boundary_vertex.size ());
  for (std::size_t v = 0; v < fixed.size (); ++v)
    fixed[v] = boundary_vertex[v] || !moving_vertex_flag[v];
  std::vector<double> target = mesh.vertex_position, home = target;
  if (!rezone_offset.empty ())
    for (std::size_t k = 0; k < home.size (); ++k)
      home[k] -= rezone_offset[k];
  const auto result  = GasRezone<dim>::relax (comm,
                                             parameters.rezone,
                                             reference_position,
                                             mesh.cell_vertex,
                                             mesh.n_owned,
                                             mesh.moving_cell,
                                             fixed,
                                             mesh.closed,
                                             home,
                                             target);
  const auto relaxed = std::chrono::steady_clock::now ();
  rezone_stats.relax_seconds +=
      std::chrono::duration<double> (relaxed - start).count ();
  ++rezone_stats.rezones;
  rezone_stats.moved_vertices += result.n_moved;
  rezone_stats.worst_before =
      std::min (rezone_stats.worst_before, result.worst_before);
  rezone_stats.worst_after =
      std::min (rezone_stats.worst_after, result.worst_after);
  rezone_floor = 0.9 * result.worst_after;
  if (result.n_moved == 0)
    return;
  if (rezone_offset.empty ())
    rezone_offset.assign (mesh.vertex_position.size (), 0.);
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      rezone_offset[v * dim + d] +=
          target[v * dim + d] - mesh.vertex_position[v * dim + d];
  remap_to (target);
}

template <int dim>
void
CompressibleFV<dim>::remap_to (const std::vector<double> &target)
{
  constexpr unsigned int nc        = dim + 2;
  const bool             turbulent = settings.turbulence.active;
  const auto             start     = std::chrono::steady_clock::now ();
  AssertThrow (target.size () == mesh.vertex_position.size (),
               ExcInternalError ("remap_to: the target positions must hold "
                                 "every local vertex"));
  for (std::size_t v = 0; v < boundary_vertex.size (); ++v)
    for (unsigned int d = 0; d < dim; ++d)
      if (target[v * dim + d] != mesh.vertex_position[v * dim + d])
        AssertThrow (moving_vertex_flag[v] && !boundary_vertex[v],
                     ExcInternalError ("remap_to: only the moving vertices "
                                       "off the boundary may move"));
  if (remap_state.size () == 0)
  {
    remap_state.reinit (W);
    remap_gradient.reinit (gradient);
    remap_extensive.resize (U.size ());
    if (turbulent)
    {
      remap_turbulence.reinit (W);
      remap_turbulence_gradient.reinit (gradient);
      remap_turbulent.resize (2 * std::size_t (mesh.n_owned));
    }
  }
  remap_start = mesh.vertex_position;
  remap_previous.resize (remap_start.size ());
  // The reconstruction: least squares with Barth–Jespersen (the face
  // states stay within the neighbours' range), of any nc values per cell.
  fv::Settings limited = settings;
  limited.second_order = true;
  limited.viscous      = false;
  limited.limiter      = fv::Limiter::barth_jespersen;

  // Sub-steps: the volume each cell's faces sweep out of it over the whole
  // remap, over Courant times its volume.
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      mesh.vertex_position[v * dim + d] = target[v * dim + d];
  fv::compute_swept_volumes (mesh, remap_start.data ());
  mesh.vertex_position = remap_start;
  std::vector<double> out (mesh.n_owned, 0.);
  for (const unsigned int f : mesh.moving_face)
  {
    const double s = mesh.face_swept[f];
    if (s < 0 && mesh.left[f] < mesh.n_owned)
      out[mesh.left[f]] -= s;
    if (s > 0 && mesh.right[f] < mesh.n_owned)
      out[mesh.right[f]] += s;
  }
  double ratio = 0;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    ratio = std::max (ratio, out[i] / mesh.volume[i]);
  ratio = Utilities::MPI::max (ratio, comm);
  const unsigned int n_sub =
      std::max (1., std::ceil (ratio / parameters.rezone.courant));

  for (unsigned int sub = 1; sub <= n_sub; ++sub)
  {
    // The state, its gradients and those of k and epsilon on the mesh at
    // the sub-step's start, with ghosts.
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      for (unsigned int c = 0; c < nc; ++c)
        remap_state.local_element (i * nc + c) = U[i * nc + c];
    remap_state.update_ghost_values ();
    fv::compute_gradients (
        mesh, limited, remap_state.begin (), remap_gradient.begin (), nullptr);
    remap_gradient.update_ghost_values ();
    if (turbulent)
    {
      for (unsigned int i = 0; i < mesh.n_owned; ++i)
        for (unsigned int c = 0; c < nc; ++c)
          remap_turbulence.local_element (i * nc + c) =
              c < 2 ? turbulence_state.local_element (2 * i + c) : 0.;
      remap_turbulence.update_ghost_values ();
      fv::compute_gradients (mesh,
                             limited,
                             remap_turbulence.begin (),
                             remap_turbulence_gradient.begin (),
                             nullptr);
      remap_turbulence_gradient.update_ghost_values ();
    }
    remap_centroid      = mesh.centroid;
    remap_face_centroid = mesh.face_centroid;
    remap_previous      = mesh.vertex_position;
    const double tau    = double (sub) / n_sub;
    for (const unsigned int v : mesh.moving_vertex)
      for (unsigned int d = 0; d < dim; ++d)
        mesh.vertex_position[v * dim + d] =
            (1 - tau) * remap_start[v * dim + d] + tau * target[v * dim + d];
    fv::compute_swept_volumes (mesh, remap_previous.data ());
    fv::update_moving_metrics (mesh);

    for (unsigned int i = 0; i < mesh.n_owned; ++i)
    {
      for (unsigned int c = 0; c < nc; ++c)
        remap_extensive[i * nc + c] = mesh.volume[i] * U[i * nc + c];
      if (turbulent)
        for (unsigned int c = 0; c < 2; ++c)
          remap_turbulent[2 * i + c] =
              mesh.volume[i] * U[i * nc] *
              turbulence_state.local_element (2 * i + c);
    }
    for (const unsigned int f : mesh.moving_face)
    {
      const double       swept = mesh.face_swept[f];
      const unsigned int left = mesh.left[f], right = mesh.right[f];
      if (swept == 0)
        continue;
      // swept > 0: the face moves into the right cell, whose gas the left
      // one takes; the donor's state at the middle of the swept region.
      const unsigned int donor = swept > 0 ? right : left;
      double             dx[dim];
      for (unsigned int d = 0; d < dim; ++d)
        dx[d] = 0.5 * (remap_face_centroid[f * dim + d] +
                       mesh.face_centroid[f * dim + d]) -
                remap_centroid[donor * dim + d];
      const double *u = remap_state.begin () + std::size_t (donor) * nc;
      const double *g =
          remap_gradient.begin () + std::size_t (donor) * nc * dim;
      double face[nc];
      for (unsigned int c = 0; c < nc; ++c)
      {
        face[c] = u[c];
        for (unsigned int d = 0; d < dim; ++d)
          face[c] += g[c * dim + d] * dx[d];
      }
      // A face state without positive density and pressure: the cell's
      // own (first order; the convex combination keeps the cells positive).
      double kinetic = 0;
      for (unsigned int d = 0; d < dim; ++d)
        kinetic += 0.5 * face[1 + d] * face[1 + d];
      if (!(face[0] > 0 && face[nc - 1] - kinetic / face[0] > 0))
        std::copy (u, u + nc, face);
      for (unsigned int c = 0; c < nc; ++c)
      {
        if (left < mesh.n_owned)
          remap_extensive[left * nc + c] += swept * face[c];
        if (right < mesh.n_owned)
          remap_extensive[right * nc + c] -= swept * face[c];
      }
      if (turbulent)
      {
        const double *k = remap_turbulence.begin () + std::size_t (donor) * nc;
        const double *gk =
            remap_turbulence_gradient.begin () + std::size_t (donor) * nc * dim;
        for (unsigned int c = 0; c < 2; ++c)
        {
          double value = k[c];
          for (unsigned int d = 0; d < dim; ++d)
            value += gk[c * dim + d] * dx[d];
          if (!(value > 0))
            value = k[c];
          const double carried = swept * face[0] * value;
          if (left < mesh.n_owned)
            remap_turbulent[2 * left + c] += carried;
          if (right < mesh.n_owned)
            remap_turbulent[2 * right + c] -= carried;
        }
      }
    }
    // (The boundary's vertices stay: its faces sweep round-off only.)
    for (const unsigned int f : mesh.moving_boundary_face)
      AssertThrow (std::abs (mesh.boundary_swept[f]) <=
                       1e-10 * mesh.volume[mesh.boundary_cell[f]],
                   ExcInternalError ("remap_to: a boundary face moved"));
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
    {
      const double V = mesh.volume[i] + mesh.cell_swept[i];
      AssertThrow (V > 0, ExcInternalError ("remap_to: a cell would invert"));
      mesh.volume[i] = V;
      for (unsigned int c = 0; c < nc; ++c)
        U[i * nc + c] = remap_extensive[i * nc + c] / V;
      if (turbulent)
        for (unsigned int c = 0; c < 2; ++c)
          turbulence_state.local_element (2 * i + c) =
              remap_turbulent[2 * i + c] / (V * U[i * nc]);
    }
  }
  // The primitive variables and ghosts of the remapped state.
  fv::compute_primitive (mesh, settings, U.data (), W.begin ());
  W.update_ghost_values ();
  if (turbulent)
    turbulence_state.update_ghost_values ();
  rezone_stats.substeps += n_sub;
  rezone_stats.remap_seconds +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
