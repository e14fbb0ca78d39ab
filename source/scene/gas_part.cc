#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/scene/gas_part.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
GasPart<dim>::GasPart (MPI_Comm                                     comm,
                       ParameterHandler                            &prm,
                       const SimulationParameters                  &simulation,
                       const std::vector<ParticleDescription<dim>> *particles,
                       const bool with_particles)
    : comm (comm), simulation (simulation),
      prefix (particles || with_particles ? "gas_" : ""),
      point_particles (with_particles)
{
  // One two-dimensional model for the scene: the gas's meridian plane
  // when the bodies are axisymmetric.
  gas_parameters.axisymmetric = simulation.axisymmetric;
  gas_parameters.parse_parameters (prm);
  if (!gas_parameters.holes_from_particles)
    return;
  AssertThrow (particles != nullptr,
               ExcBadParameter ("Gas",
                                "Hole centers",
                                "particles",
                                "hole centres (points separated by ';'): "
                                "'particles' needs particles (a coupled "
                                "study)"));
  // Gas/Hole centers = particles: hole p at particle p, with its radius.
  for (const auto &particle : *particles)
  {
    gas_parameters.hole_centers.push_back (particle.center);
    gas_parameters.hole_radii.push_back (particle.radius);
  }
  if (gas_parameters.block_size == 0)
    gas_parameters.block_size =
        4 * *std::max_element (gas_parameters.hole_radii.begin (),
                               gas_parameters.hole_radii.end ());
  gas_parameters.place_box_around_holes ();
}

template <int dim>
void
GasPart<dim>::build ()
{
  model = std::make_unique<CompressibleFV<dim>> (comm, gas_parameters);
}

template <int dim>
void
GasPart<dim>::setup ()
{
  model->setup ();
}

template <int dim>
void
GasPart<dim>::start (std::ostream &log)
{
  initial         = model->conserved_totals ();
  max_mass_change = max_energy_change = max_balance_error = 0;
  last_mass_change = last_mass_inflow = max_mass_balance_error = 0;
  max_closed_area = max_volume_error = 0;
  if (!prefix.empty ())
    return;
  log << "Ricochet gas: " << dim << "D"
      << (gas_parameters.axisymmetric ? " axisymmetric" : "") << ", "
      << model->n_cells () << " cells, "
      << Utilities::MPI::n_mpi_processes (comm) << " MPI rank(s), order "
      << gas_parameters.order << ", " << gas_parameters.runge_kutta
      << "-stage SSP Runge-Kutta, CFL " << gas_parameters.cfl << ", "
      << (gas_parameters.viscosity > 0
              ? std::string ("Navier-Stokes (") +
                    (gas_parameters.viscosity_law ==
                             fv::ViscosityLaw::sutherland
                         ? "Sutherland, "
                         : "constant ") +
                    "viscosity " + std::to_string (gas_parameters.viscosity) +
                    " Pa s, Prandtl " +
                    std::to_string (gas_parameters.prandtl) + ")"
              : std::string ("Euler (inviscid)"))
      << (model->turbulent ()
              ? std::string (gas_parameters.turbulence.low_reynolds
                                 ? ", low-Reynolds k-epsilon turbulence "
                                   "(Launder-Sharma"
                                 : ", k-epsilon turbulence (wall functions") +
                    ", Sarkar alpha " +
                    std::to_string (gas_parameters.turbulence.sarkar) + ")"
              : std::string ())
      << std::endl;
}

template <int dim>
void
GasPart<dim>::after_step (const double dt, std::ostream &log, const bool at_end)
{
  max_closed_area = std::max (max_closed_area, model->closed_area ());
  if (at_end && first_dt > 0)
    return;
  // A step that collapses (a near-vacuum cell of a viscous run, a
  // shrinking cell) makes the run's end unreachable without an error:
  // say once where and why.
  if (first_dt == 0)
    first_dt = dt;
  if (!warned_small_step && dt < 1e-2 * first_dt)
  {
    warned_small_step       = true;
    const std::string where = model->step_limit_report ();
    log << "WARNING: the gas step fell to " << dt << " s, below 1e-2 of the "
        << "first step (" << first_dt << " s), at t = " << model->time ()
        << " s; " << where << "\n";
  }
  min_dt = std::min (min_dt, dt);
}

template <int dim>
void
GasPart<dim>::add_row (TimeSeriesRow &row)
{
  const auto totals = model->conserved_totals ();
  row.add (prefix + "mass", totals[0]);
  for (unsigned int d = 0; d < dim; ++d)
    row.add (prefix + "momentum_" + axis_names[d], totals[1 + d]);
  row.add (prefix + "energy", totals[dim + 1]);
  // Energy the gas gave away through its boundaries (work on moving walls
  // and holes, enthalpy through open ends): energy + boundary_work stays
  // constant.
  const double work = model->boundary_work ();
  row.add (prefix + "boundary_work", work);
  // Momentum through the boundaries: momentum + boundary_impulse stays
  // constant (without body forces and point particles).
  const auto impulse = model->boundary_momentum_outflow ();
  for (unsigned int d = 0; d < dim; ++d)
    row.add (prefix + "boundary_impulse_" + axis_names[d], impulse[d]);
  // Gap closure: the area of the closed cells' walls.
  const double closed = model->closed_area ();
  max_closed_area     = std::max (max_closed_area, closed);
  row.add (prefix + "closed_area", closed);
  row.add (prefix + "fallback_faces", double (model->n_fallbacks ()));
  // k–epsilon: int rho k dV.
  if (model->turbulent ())
    row.add (prefix + "turbulent_kinetic_energy",
             model->turbulent_kinetic_energy ());
  // Gas loads on the reported boundaries and on every hole of a channel
  // with holes (at the start of the step): force, then moment.
  auto add_load = [&] (const std::string &name, const std::vector<double> &load)
  {
    for (unsigned int d = 0; d < dim; ++d)
      row.add (prefix + "force_" + name + "_" + axis_names[d], load[d]);
    if (dim == 2)
      row.add (prefix + "moment_" + name, load[dim]);
    else
      for (unsigned int d = 0; d < dim; ++d)
        row.add (prefix + "moment_" + name + "_" + axis_names[d],
                 load[dim + d]);
  };
  const auto &names = boundary_slot_names ();
  for (const auto slot : gas_parameters.force_slots)
    add_load (names[slot], model->boundary_load (slot));
  for (unsigned int h = 0; h < model->n_holes (); ++h)
    add_load ("hole" + std::to_string (h + 1), model->hole_load (h));
  // Heat conducted out of the gas through each hole: over the last step
  // per dt [W], and since the start [J] (no-slip walls that are not
  // adiabatic; plane 2D: per metre of depth).
  if (gas_parameters.viscosity > 0)
    for (unsigned int h = 0; h < model->n_holes (); ++h)
    {
      row.add (prefix + "heat_rate_hole" + std::to_string (h + 1),
               model->hole_heat_rate (h));
      row.add (prefix + "heat_hole" + std::to_string (h + 1),
               model->boundary_heat (slot_index (BoundarySlot::hole), h));
    }
  max_volume_error = std::max (max_volume_error, model->volume_error ());
  max_mass_change  = std::max (max_mass_change,
                              std::abs (totals[0] - initial[0]) / initial[0]);
  // The mass balance: the change less what came in through the boundary.
  last_mass_change       = (totals[0] - initial[0]) / initial[0];
  last_mass_inflow       = -model->boundary_mass_outflow () / initial[0];
  max_mass_balance_error = std::max (
      max_mass_balance_error, std::abs (last_mass_change - last_mass_inflow));
  max_energy_change = std::max (max_energy_change,
                                std::abs (totals[dim + 1] - initial[dim + 1]) /
                                    initial[dim + 1]);
  // Point particles: less the energy their impulses and the voidage
  // changes gave the gas.
  const double received =
      model->received_impulse ()[dim] + model->voidage_work ();
  max_balance_error = std::max (
      max_balance_error,
      std::abs (totals[dim + 1] + work - received - initial[dim + 1]) /
          initial[dim + 1]);
}

template <int dim>
double
GasPart<dim>::field_values () const
{
  // Cell data at every vertex of every cell: coordinates, density,
  // velocity, pressure, temperature, Mach number (and k, epsilon, mu_t).
  return model->n_cells () * std::pow (2., dim) *
         (2 * dim + 4 + (model->turbulent () ? 3 : 0));
}

template <int dim>
void
GasPart<dim>::write_fields (const std::string &directory,
                            const unsigned int index)
{
  // The gas on its (moved) mesh: gas.pvd and/or gas.xdmf.
  const std::string pvtu = model->write_fields (
      directory, index, simulation.write_vtu, simulation.write_hdf5);
  if (!simulation.write_vtu)
    return;
  pvd.emplace_back (model->time (), pvtu);
  if (Utilities::MPI::this_mpi_process (comm) == 0)
  {
    std::ofstream out (directory + "/gas.pvd");
    DataOutBase::write_pvd_record (out, pvd);
  }
}

template <int dim>
void
GasPart<dim>::write_cells (const std::string &directory) const
{
  model->write_cells_csv (directory + "/cells.csv");
  if (model->turbulent ())
    model->write_walls_csv (directory + "/walls.csv");
}

template <int dim>
void
GasPart<dim>::write_failure_state (const std::string &directory)
{
  write_cells (directory);
}

template <int dim>
void
GasPart<dim>::add_summary (Summary &summary) const
{
  auto add = [&] (const std::string &key, const double value)
  { summary.add (prefix + key, value); };
  const auto totals = model->conserved_totals ();
  if (prefix.empty ())
    add ("axisymmetric", gas_parameters.axisymmetric ? 1. : 0.);
  add ("n_cells", double (model->n_cells ()));
  add ("n_steps", double (model->n_steps ()));
  // The partition (issue 35 item 5): load balance and halo size.
  add ("cells_per_rank_max",
       Utilities::MPI::max (double (model->n_owned_cells ()), comm));
  add ("cells_per_rank_mean",
       double (model->n_cells ()) / Utilities::MPI::n_mpi_processes (comm));
  add ("ghost_entries_max",
       Utilities::MPI::max (double (model->n_ghost_entries ()), comm));
  // Weighted by cost (Gas/Partition): the split by count, the split used.
  add ("partition_imbalance_by_count", model->partition_imbalance ()[0]);
  add ("partition_imbalance", model->partition_imbalance ()[1]);
  add ("min_time_step", min_dt);
  add ("initial_mass", initial[0]);
  add ("final_mass", totals[0]);
  for (unsigned int d = 0; d < dim; ++d)
  {
    add (std::string ("initial_momentum_") + axis_names[d], initial[1 + d]);
    add (std::string ("final_momentum_") + axis_names[d], totals[1 + d]);
  }
  add ("initial_energy", initial[dim + 1]);
  add ("final_energy", totals[dim + 1]);
  add ("max_relative_mass_change", max_mass_change);
  add ("max_relative_mass_balance_error", max_mass_balance_error);
  add ("max_relative_energy_change", max_energy_change);
  add ("max_relative_energy_balance_error", max_balance_error);
  add ("boundary_work", model->boundary_work ());
  add ("max_mesh_volume_error", max_volume_error);
  add ("moving_cell_fraction", model->moving_cell_fraction ());
  const auto cost = model->mesh_motion_solver_cost ();
  add ("mesh_motion_solves", cost[0]);
  add ("mesh_motion_cg_iterations", cost[1]);
  add ("mesh_motion_solve_seconds", cost[2]);
  add ("max_closed_area", max_closed_area);
  const auto &rezones = model->rezone_statistics ();
  add ("rezones", double (rezones.rezones));
  add ("rezone_moved_vertices", double (rezones.moved_vertices));
  add ("remap_substeps", double (rezones.substeps));
  add ("rezone_relax_seconds", rezones.relax_seconds);
  add ("rezone_remap_seconds", rezones.remap_seconds);
  add ("rezone_cost_share",
       model->step_wall_seconds () > 0
           ? (rezones.relax_seconds + rezones.remap_seconds) /
                 model->step_wall_seconds ()
           : 0.);
  add ("rezone_worst_before", rezones.worst_before);
  add ("rezone_worst_after", rezones.worst_after);
  add ("min_scaled_jacobian", model->mesh_quality ().first);
  add ("max_aspect_ratio", model->mesh_quality ().second);
  add ("fallback_faces", double (model->n_fallbacks ()));
  add ("first_order_retries", double (model->first_order_retries ()));
  add ("first_order_cells", double (model->first_order_cell_count ()));
  const auto &names = boundary_slot_names ();
  for (const auto slot : gas_parameters.force_slots)
  {
    const auto load = model->boundary_load (slot);
    for (unsigned int d = 0; d < dim; ++d)
      add ("final_force_" + names[slot] + "_" + axis_names[d], load[d]);
  }
  for (unsigned int h = 0; h < model->n_holes (); ++h)
  {
    const auto load = model->hole_load (h);
    for (unsigned int d = 0; d < dim; ++d)
      add ("final_force_hole" + std::to_string (h + 1) + "_" + axis_names[d],
           load[d]);
  }
  if (model->turbulent ())
  {
    const auto y = model->wall_y_plus ();
    add ("min_wall_y_plus", y[0]);
    add ("mean_wall_y_plus", y[1]);
    add ("max_wall_y_plus", y[2]);
  }
  add ("ns_per_cell_stage", model->ns_per_cell_stage ());
}

template <int dim>
void
GasPart<dim>::report (std::ostream &out) const
{
  out << "  gas: " << model->n_steps () << " steps, "
      << model->ns_per_cell_stage ()
      << " ns per cell and Runge-Kutta stage; the second-order "
         "reconstruction fell back to first order at "
      << model->n_fallbacks () << " face evaluations (positivity)";
  if (model->first_order_retries () > 0)
    out << "; " << model->first_order_retries ()
        << " step(s) lost positivity and were taken again with "
        << model->first_order_cell_count ()
        << " cell(s) at first order (Gas/Positivity retries)";
  if (model->turbulent () && model->wall_y_plus ()[2] > 0)
  {
    // The wall function is the log law: wall cells below y* = 11 are in
    // the viscous sublayer (the linear law then), above ~300 beyond the
    // log layer.
    // The low-Reynolds model resolves the sublayer: wall cells at y+ ~ 1.
    const auto y      = model->wall_y_plus ();
    const bool low_re = gas_parameters.turbulence.low_reynolds;
    out << "\n  k-epsilon wall cells: " << (low_re ? "y+" : "y*") << " from "
        << y[0] << " to " << y[2] << " (area mean " << y[1] << ")";
    if (low_re && y[2] > 2)
      out << "; WARNING: the low-Reynolds model wants the wall cells at y+ "
             "<= 1 (at most ~2): refine the cells at the walls";
    if (!low_re && (y[0] < 11 || y[2] > 300))
      out << "; WARNING: the standard wall function wants 30 < y* < 300 "
             "(y* < 11 takes the linear law): refine or coarsen the cells "
             "at the walls";
  }
  // An open domain's mass changes by what flows in: the balance (the
  // change less the net inflow) is the solver's error.
  out << "\n"
      << "  gas mass: changed by " << last_mass_change
      << " of the initial mass, net inflow through the boundaries "
      << last_mass_inflow << ", balance error (change - inflow) "
      << max_mass_balance_error << " (largest); gas energy: largest "
      << "relative change " << max_energy_change
      << ", balance error (change + work done through the boundaries) "
      << max_balance_error << " (largest)\n";
}

template <int dim>
void
GasPart<dim>::checkpoint (CheckpointArchive &archive)
{
  model->checkpoint (archive);
  archive.io ("gas_part/initial", initial);
  archive.io ("gas_part/max_mass_change", max_mass_change);
  archive.io ("gas_part/last_mass_change", last_mass_change);
  archive.io ("gas_part/last_mass_inflow", last_mass_inflow);
  archive.io ("gas_part/max_mass_balance_error", max_mass_balance_error);
  archive.io ("gas_part/max_energy_change", max_energy_change);
  archive.io ("gas_part/max_balance_error", max_balance_error);
  archive.io ("gas_part/max_closed_area", max_closed_area);
  archive.io ("gas_part/max_volume_error", max_volume_error);
  archive.io ("gas_part/min_dt", min_dt);
  archive.io ("gas_part/first_dt", first_dt);
  archive.io ("gas_part/warned_small_step", warned_small_step);
  archive.io ("gas_part/pvd", pvd);
}

template class GasPart<2>;
template class GasPart<3>;
} // namespace ricochet
