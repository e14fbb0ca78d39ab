#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/ssp_runge_kutta.h>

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
double
CompressibleFV<dim>::evaluate_residual ()
{
  constexpr unsigned int nc = dim + 2;
  double                *w  = W.begin ();
  fv::compute_primitive (mesh, settings, U.data (), w);
  // A cell that lost positivity stops the run (the reconstruction keeps
  // face states positive; the update itself may not).
  int bad = -1;
  for (unsigned int i = 0; i < mesh.n_owned && bad < 0; ++i)
    if (!(w[i * nc] > 0 && w[i * nc + nc - 1] > 0))
      bad = i;
  if (Utilities::MPI::max (bad >= 0 ? 1 : 0, comm) > 0)
  {
    if (retry_allowed)
    {
      for (unsigned int i = 0; i < mesh.n_owned; ++i)
        if (!(w[i * nc] > 0 && w[i * nc + nc - 1] > 0))
          mark_first_order (i);
      throw RetryStep ();
    }
    report_failure (bad);
  }
  W.update_ghost_values ();
  if (uses_shock_switch ())
  {
    fv::compute_shock_flags (mesh, settings, w, shock_flags.begin ());
    shock_flags.update_ghost_values ();
    for (unsigned int layer = 0; layer < parameters.shock_switch_layers;
         ++layer)
    {
      fv::widen_shock_flags (mesh, shock_flags.begin (), wide_flags.begin ());
      wide_flags.update_ghost_values ();
      shock_flags.swap (wide_flags);
    }
  }
  if (settings.second_order || settings.viscous)
  {
    fv::compute_gradients (
        mesh, settings, w, gradient.begin (), limiter_factor.begin ());
    // A retried step: first order in the troubled cells (the viscous
    // fluxes keep their gradients; the limiter factors drop them, and the
    // characteristic limiter's flag sends all faces to those factors).
    const unsigned int values = settings.limiter_values (nc);
    for (const unsigned int i : first_order_cells)
      if (settings.stores_limiter_factors ())
      {
        double *phi = limiter_factor.begin () + std::size_t (i) * values;
        std::fill (phi, phi + nc, 0.);
        if (values > nc)
          phi[nc] = 1;
      }
      else
        std::fill (gradient.begin () + std::size_t (i) * nc * dim,
                   gradient.begin () + std::size_t (i + 1) * nc * dim,
                   0.);
    gradient.update_ghost_values ();
    if (settings.stores_limiter_factors ())
      limiter_factor.update_ghost_values ();
  }
  unsigned long fallbacks = 0;
  const double  rate      = fv::compute_residual (
      mesh,
      settings,
      w,
      gradient.begin (),
      limiter_factor.begin (),
      uses_shock_switch () ? shock_flags.begin () : nullptr,
      residual.data (),
      fallbacks);
  fallback_count += fallbacks;
  if (has_voidage ())
    add_solid_pressure_flux ();
  return rate;
}

template <int dim>
void
CompressibleFV<dim>::report_failure (const int local_cell) const
{
  constexpr unsigned int nc           = dim + 2;
  static const char     *type_names[] = {"transmissive",
                                         "slip wall",
                                         "symmetry",
                                         "no-slip wall",
                                         "supersonic inflow",
                                         "subsonic inflow",
                                         "subsonic outflow",
                                         "velocity inflow"};
  // What the cell is and touches: the facts that tell the causes apart.
  std::ostringstream where;
  bool               finite = true, at_boundary = false;
  if (local_cell >= 0)
  {
    const double rho = W.local_element (local_cell * nc);
    const double p   = W.local_element (local_cell * nc + nc - 1);
    finite           = std::isfinite (rho) && std::isfinite (p);
    // Where the cell is now (the metrics follow a moving mesh; the
    // triangulation's vertices only when fields are written).
    Point<dim> centroid;
    for (unsigned int d = 0; d < dim; ++d)
      centroid[d] = mesh.centroid[local_cell * dim + d];
    where << "cell at (" << centroid << ") has rho = " << rho << ", p = " << p;
    for (unsigned int k = mesh.boundary_start[local_cell];
         k < mesh.boundary_start[local_cell + 1];
         ++k)
    {
      const unsigned int f    = mesh.boundary_of_cell[k];
      const unsigned int slot = boundary_slot[f];
      where << (at_boundary ? ", " : "; it touches the boundary ")
            << boundary_slot_names ()[std::min<std::size_t> (
                   slot, boundary_slot_names ().size () - 1)]
            << " ("
            << type_names[static_cast<int> (
                   mesh.conditions[mesh.boundary_condition[f]].type)]
            << ")";
      at_boundary = true;
    }
    if (mesh.moving)
    {
      // How fast the cell's faces move, and whether one of its boundary
      // faces pulls away from the gas faster than the gas can follow: the
      // gas's escape speed into vacuum is u_n + 2 c / (gamma - 1) (Toro
      // 4.6), so such a wall opens a vacuum, which no positive update
      // follows. The gas state is its neighbours' (its own is the failed
      // one).
      double face_speed = 0, escape = 0, pull = 0;
      auto   escape_speed = [&] (const unsigned int j)
      {
        const double r = W.local_element (j * nc),
                     q = W.local_element (j * nc + nc - 1);
        if (!(r > 0 && q > 0))
          return;
        double u2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          u2 += W.local_element (j * nc + 1 + d) *
                W.local_element (j * nc + 1 + d);
        escape =
            std::max (escape,
                      std::sqrt (u2) + 2 * std::sqrt (settings.gamma * q / r) /
                                           (settings.gamma - 1));
      };
      for (unsigned int f = 0; f < mesh.left.size (); ++f)
        if (int (mesh.left[f]) == local_cell ||
            int (mesh.right[f]) == local_cell)
        {
          face_speed = std::max (face_speed, std::abs (mesh.face_speed[f]));
          escape_speed (int (mesh.left[f]) == local_cell ? mesh.right[f]
                                                         : mesh.left[f]);
        }
      for (unsigned int k = mesh.boundary_start[local_cell];
           k < mesh.boundary_start[local_cell + 1];
           ++k)
      {
        // Along the outward normal: > 0 moves away from the gas.
        const double w = mesh.boundary_speed[mesh.boundary_of_cell[k]];
        face_speed     = std::max (face_speed, std::abs (w));
        pull           = std::max (pull, w);
      }
      where << "; its faces move at up to " << face_speed << " m/s";
      if (escape > 0 && pull > escape)
        where << ", and its boundary pulls away from the gas at " << pull
              << " m/s, faster than the gas can follow (escape speed u + 2 "
                 "c / (gamma - 1) = "
              << escape
              << " m/s next to it): the wall opens a vacuum, which the "
                 "update cannot follow; slow the wall down";
    }
  }
  const auto all          = Utilities::MPI::all_gather (comm, where.str ());
  const bool any_boundary = Utilities::MPI::max (at_boundary ? 1 : 0, comm) > 0;
  const bool all_finite   = Utilities::MPI::min (finite ? 1 : 0, comm) > 0;
  std::ostringstream message;
  message << "the gas solution lost positivity at step " << step_count
          << ", t = " << current_time << " s";
  if (!first_order_cells.empty ())
    message << " (after " << parameters.positivity_retries
            << " retries of the step with troubled cells at first order, "
               "Gas/Positivity retries)";
  message << ": ";
  for (const auto &w : all)
    if (!w.empty ())
    {
      message << w;
      break;
    }
  message << ". The face states were positive (the reconstruction falls "
             "back to first order where one is not); the cell's update "
             "took more mass or energy than it held. ";
  if (!all_finite)
    message << "A value is not finite: look for an input that overflows "
               "(boundary data, a viscosity or state many orders from the "
               "rest) or a mesh cell that collapsed. ";
  if (any_boundary)
    message << "The cell is at a boundary: check that boundary's data "
               "against the flow arriving there (an outflow pressure or an "
               "inflow state far from the interior's), or make it "
               "transmissive to see whether it is the cause. ";
  if (mesh.moving)
    message << "The mesh moves: check its quality in summary.json "
               "(min_scaled_jacobian; gas_min_scaled_jacobian with "
               "particles) and the mesh motion's speed against the gas's. ";
  message << "Otherwise lower 'CFL number' (the second-order update is "
             "positive for CFL <= 0.5 in 1D and about 0.5 / dim on skewed "
             "cells) or run 'Order = 1' to confirm that the reconstruction "
             "is the cause (subsection Gas); a case that fails at CFL 0.25 "
             "is a solver defect worth reporting with its .prm.";
  AssertThrow (false, ExcSolverFailure (message.str ()));
}

template <int dim>
template <typename Attempt, typename Restore>
void
CompressibleFV<dim>::take_with_retries (const Attempt &attempt,
                                        const Restore &restore)
{
  // A step that loses positivity at second order is taken again from U^n
  // with its troubled cells at first order (Positivity retries): the check
  // at the start of stages 2, 3 (evaluate_residual, while retry_allowed)
  // and after the last stage throws RetryStep. (A state that is bad at
  // the start of a step is reported: there is nothing to go back to.)
  for (unsigned int k = 0;; ++k)
    try
    {
      attempt (k);
      retry_allowed = false;
      if (may_retry ())
        check_step_positivity (k);
      break;
    }
    catch (const RetryStep &)
    {
      std::copy (U0.begin (), U0.end (), U.begin ());
      restore ();
      retried_step = true;
    }
  retry_allowed = false;
  finish_retries ();
}

template <int dim>
double
CompressibleFV<dim>::advance (const double max_dt)
{
  if (mesh.moving)
    return advance_moving (max_dt);
  // SSP Runge–Kutta in Shu–Osher form (Shu & Osher 1988): U^(k) = a_k U^n +
  // (1 - a_k)(U^(k-1) + dt L(U^(k-1))). The first stage's residual also
  // gives the CFL step, so no residual is evaluated twice.
  const auto            &rk  = SSPRungeKutta::of_order (parameters.runge_kutta);
  const auto            &a   = rk.a;
  const auto            &tau = rk.tau;
  const unsigned int     stages = rk.stages;
  constexpr unsigned int nc     = dim + 2;
  const auto             start  = std::chrono::steady_clock::now ();
  std::copy (U.begin (), U.end (), U0.begin ());
  double dt = 0, largest = 0;
  take_with_retries (
      [&] (const unsigned int attempt)
      {
        largest = 0;
        for (unsigned int stage = 0; stage < stages; ++stage)
        {
          retry_allowed = may_retry () && stage > 0 &&
                          attempt < parameters.positivity_retries;
          const double rate = evaluate_residual ();
          add_stage_loads (stage);
          if (stage == 0)
            dt = std::min (max_dt,
                           parameters.cfl / Utilities::MPI::max (rate, comm));
          largest = std::max (largest, rate);
          if (stage_hook)
            stage_hook (stage, current_time + tau[stage] * dt);
          for (unsigned int i = 0; i < mesh.n_owned; ++i)
          {
            const double factor = dt / mesh.volume[i];
            for (unsigned int c = 0; c < nc; ++c)
            {
              const std::size_t k = std::size_t (i) * nc + c;
              U[k]                = a[stage] * U0[k] +
                     (1 - a[stage]) * (U[k] + factor * residual[k]);
            }
          }
          // Point particles' impulses J: the constant source J / dt of
          // every stage, whose weights sum to 1, so the step adds J.
          if (impulse_pending)
            for (unsigned int i = 0; i < mesh.n_owned; ++i)
              for (unsigned int c = 1; c < nc; ++c)
              {
                const std::size_t k = std::size_t (i) * nc + c;
                U[k] += (1 - a[stage]) * impulse[k] / mesh.volume[i];
              }
        }
      },
      [&] () {});
  // The next step's estimate (stable_step).
  rate_estimate = Utilities::MPI::max (largest, comm);
  if (settings.turbulence.active)
    advance_turbulence (dt);
  return finish_step (dt, stages, start);
}

template <int dim>
double
CompressibleFV<dim>::stable_step ()
{
  if (rate_estimate <= 0)
  {
    if (mesh.moving)
      estimate_first_rate (std::numeric_limits<double>::max ());
    else
      rate_estimate = Utilities::MPI::max (evaluate_residual (), comm);
  }
  return parameters.cfl / rate_estimate;
}

template <int dim>
void
CompressibleFV<dim>::mark_first_order (const unsigned int cell)
{
  // The cell and its owned neighbours (a ghost neighbour that fails is
  // marked by its owner in the next attempt).
  if (first_order_flag.size () != mesh.n_owned)
    first_order_flag.assign (mesh.n_owned, 0);
  auto mark = [&] (const unsigned int i)
  {
    if (i < mesh.n_owned && !first_order_flag[i])
    {
      first_order_flag[i] = 1;
      first_order_cells.push_back (i);
    }
  };
  mark (cell);
  for (unsigned int k = mesh.neighbour_start[cell];
       k < mesh.neighbour_start[cell + 1];
       ++k)
    mark (mesh.neighbour[k]);
}

template <int dim>
void
CompressibleFV<dim>::check_step_positivity (const unsigned int attempt)
{
  if (!mark_non_positive_cells ())
    return;
  if (attempt < parameters.positivity_retries)
    throw RetryStep ();
  // Retries exhausted: report the state the step left.
  constexpr unsigned int nc = dim + 2;
  fv::compute_primitive (mesh, settings, U.data (), W.begin ());
  int bad = -1;
  for (unsigned int i = 0; i < mesh.n_owned && bad < 0; ++i)
    if (!(W.local_element (i * nc) > 0 &&
          W.local_element (i * nc + nc - 1) > 0))
      bad = i;
  report_failure (bad);
}

template <int dim>
void
CompressibleFV<dim>::finish_retries ()
{
  // After a step: count a retried step and its first-order cells, clear
  // the marks (they hold for one step).
  if (!retried_step)
    return;
  ++retried_steps;
  retried_cells +=
      Utilities::MPI::sum ((unsigned long)(first_order_cells.size ()), comm);
  for (const unsigned int i : first_order_cells)
    first_order_flag[i] = 0;
  first_order_cells.clear ();
  retried_step = false;
}

template <int dim>
bool
CompressibleFV<dim>::mark_non_positive_cells ()
{
  // The conserved state after the last stage: rho > 0 and p > 0 (and
  // finite), as compute_primitive will require at the next step.
  constexpr unsigned int nc  = dim + 2;
  bool                   any = false;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const double *u       = &U[std::size_t (i) * nc];
    double        kinetic = 0;
    for (unsigned int d = 0; d < dim; ++d)
      kinetic += 0.5 * u[1 + d] * u[1 + d] / u[0];
    const double p = (parameters.gamma - 1) * (u[dim + 1] - kinetic);
    if (!(u[0] > 0 && p > 0))
    {
      mark_first_order (i);
      any = true;
    }
  }
  return Utilities::MPI::max (any ? 1 : 0, comm) > 0;
}

template <int dim>
double
CompressibleFV<dim>::finish_step (
    const double                                 dt,
    const unsigned int                           stages,
    const std::chrono::steady_clock::time_point &start)
{
  for (unsigned int f = 0; f < step_power.size (); ++f)
  {
    boundary_work_done[f] += dt * step_power[f];
    boundary_heat_done[f] += dt * step_heat[f];
  }
  // The mass that left through the boundary faces (of owned cells) over
  // the step, with the stages' weights: what the cells lost.
  for (const double flux : step_boundary_flux)
    mass_outflow += dt * flux;
  for (std::size_t k = 0; k < step_force.size (); ++k)
    momentum_outflow[k % dim] += dt * step_force[k];
  closed_wall_work += dt * step_closed_power;
  step_closed_power = 0;
  if (point_particles)
    finish_point_particle_step ();
  current_time += dt;
  ++step_count;
  stage_count += stages;
  step_seconds +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  return dt;
}

template <int dim>
double
CompressibleFV<dim>::advance_at_rest (const double max_dt)
{
  // The fixed mesh's step: the current metrics, no face speeds, the
  // walls' own velocities (bc.u). (The flag back also when the step
  // fails: the failure report writes the state.)
  struct Restore
  {
    bool &flag;
    bool  value;
    ~Restore () { flag = value; }
  } restore{mesh.moving, mesh.moving};
  mesh.moving = false;
  return advance (max_dt);
}

template <int dim>
double
CompressibleFV<dim>::advance_moving (const double max_dt)
{
  const auto            &rk  = SSPRungeKutta::of_order (parameters.runge_kutta);
  const auto            &a   = rk.a;
  const auto            &tau = rk.tau;
  const unsigned int     stages = rk.stages;
  constexpr unsigned int nc     = dim + 2;
  constexpr unsigned int nfv    = GeometryInfo<dim>::vertices_per_face;
  const auto             start  = std::chrono::steady_clock::now ();
  // Gas/Rezone: a step whose mesh would have a poor cell relaxes the mesh
  // and remaps the state first; otherwise its predicted positions serve.
  // (Its prediction of the step's positions is mesh motion; the relaxation
  // and remap are the gas's, timed by the rezone statistics.)
  double       predicted_dt = 0;
  const double rezone_before =
      rezone_stats.relax_seconds + rezone_stats.remap_seconds;
  const bool predicted =
      parameters.rezone.active () && rezone_if_needed (max_dt, predicted_dt);
  motion_seconds +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count () -
      (rezone_stats.relax_seconds + rezone_stats.remap_seconds - rezone_before);
  std::copy (U.begin (), U.end (), U0.begin ());
  std::copy (mesh.volume.begin (), mesh.volume.end (), volume0.begin ());
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      old_position[v * dim + d] = mesh.vertex_position[v * dim + d];
  if (rate_estimate <= 0)
    estimate_first_rate (max_dt);
  const auto   place = [this] (const double tau) { place_vertices (tau); };
  const double dt    = std::min (max_dt, parameters.cfl / rate_estimate);
  // The mesh motion's share of the step (positions, quality, swept
  // volumes, metrics, face speeds), for the cost split of coupled runs.
  auto motion_start = std::chrono::steady_clock::now ();
  auto add_motion   = [&] ()
  {
    const auto now = std::chrono::steady_clock::now ();
    motion_seconds +=
        std::chrono::duration<double> (now - motion_start).count ();
    motion_start = now;
  };
  if (!(predicted && dt == predicted_dt))
  {
    mesh_positions (current_time + dt, new_position);
    // Closed cells first: the quality limits are for the cells that stay
    // open.
    close_cells (new_position);
  }
  check_mesh_quality (new_position, current_time + dt);
  place (1);
  fv::compute_swept_volumes (mesh, old_position.data ());
  // No-slip walls move with their vertices.
  for (const unsigned int f : mesh.moving_boundary_face)
    for (unsigned int d = 0; d < dim; ++d)
    {
      double sum = 0;
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const unsigned int v = mesh.boundary_face_vertex[f * nfv + k];
        sum += new_position[v * dim + d] - old_position[v * dim + d];
      }
      mesh.boundary_wall_velocity[f * dim + d] = sum / (nfv * dt);
    }
  add_motion ();
  double largest  = 0;
  int    inverted = -1;
  take_with_retries (
      [&] (const unsigned int attempt)
      {
        largest  = 0;
        inverted = -1;
        for (unsigned int stage = 0; stage < stages; ++stage)
        {
          // The geometry at the stage's time (at tau = 0 that of the step's
          // start, current already).
          motion_start = std::chrono::steady_clock::now ();
          place (tau[stage]);
          if (tau[stage] > 0)
            fv::update_moving_metrics (mesh);
          // Each face moves at the speed that sweeps its step volume.
          set_face_speeds (dt);
          add_motion ();
          retry_allowed = may_retry () && stage > 0 &&
                          attempt < parameters.positivity_retries;
          largest = std::max (largest, evaluate_residual ());
          add_stage_loads (stage);
          if (stage_hook)
            stage_hook (stage, current_time + tau[stage] * dt);
          // Shu–Osher form for the extensive variables V U and the volume.
          for (unsigned int i = 0; i < mesh.n_owned; ++i)
          {
            const double V  = mesh.volume[i];
            const double Vk = a[stage] * volume0[i] +
                              (1 - a[stage]) * (V + mesh.cell_swept[i]);
            if (!(Vk > 0) && inverted < 0)
              inverted = i;
            for (unsigned int c = 0; c < nc; ++c)
            {
              const std::size_t k = std::size_t (i) * nc + c;
              U[k]                = (a[stage] * volume0[i] * U0[k] +
                      (1 - a[stage]) * (V * U[k] + dt * residual[k])) /
                     Vk;
            }
            mesh.volume[i] = Vk;
          }
        }
      },
      [&] ()
      {
        std::copy (volume0.begin (), volume0.end (), mesh.volume.begin ());
        place (0);
        fv::update_moving_metrics (mesh);
      });
  if (tau[stages - 1] != 1)
  {
    place (1);
    fv::update_moving_metrics (mesh);
  }
  if (Utilities::MPI::max (inverted, comm) >= 0)
  {
    std::ostringstream where;
    if (inverted >= 0)
      where << "a cell at (" << mesh.centroid[inverted * dim] << ", "
            << mesh.centroid[inverted * dim + 1]
            << (dim == 3
                    ? ", " + std::to_string (mesh.centroid[inverted * dim + 2])
                    : std::string ())
            << ")";
    const auto  all = Utilities::MPI::all_gather (comm, where.str ());
    std::string cell;
    for (const auto &w : all)
      if (!w.empty () && cell.empty ())
        cell = w;
    AssertThrow (
        false,
        ExcSolverFailure ("the moving gas mesh inverted " + cell +
                          " at t = " + std::to_string (current_time + dt) +
                          " s (its volume became non-positive): the "
                          "mesh motion (subsection Gas/Mesh motion) "
                          "moves vertices too far"));
  }
  rate_estimate = Utilities::MPI::max (largest, comm);
  if (settings.turbulence.active)
    advance_turbulence (dt);
  return finish_step (dt, stages, start);
}

template <int dim>
double
CompressibleFV<dim>::ns_per_cell_stage () const
{
  const double local =
      stage_count > 0 ? 1e9 * step_seconds /
                            (double (stage_count) * std::max (1u, mesh.n_owned))
                      : 0.;
  return Utilities::MPI::max (local, comm);
}

template <int dim>
unsigned long
CompressibleFV<dim>::n_fallbacks () const
{
  return Utilities::MPI::sum (fallback_count, comm);
}
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
