#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/postprocess/output_writers.h>
#include <ricochet/scene/coupling_part.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>

namespace ricochet
{
using namespace dealii;

template <int dim>
CouplingPart<dim>::CouplingPart (MPI_Comm                    comm,
                                 ParameterHandler           &prm,
                                 const SimulationParameters &simulation,
                                 SolidPart<dim>             &solid,
                                 GasPart<dim>               &gas)
    : comm (comm), solid (solid), gas (gas)
{
  AssertThrow (!gas.parameters ().motion.moving (),
               ExcBadParameter ("Gas/Mesh motion",
                                "Type",
                                "(not none)",
                                "none in a coupled scene: the particles "
                                "move the gas mesh (subsection Coupling)"));
  coupling_parameters.parse_parameters (prm);
  coupling_parameters.fit_to_scene (solid.particles (), simulation.end_time);
  ParticleGasCoupling<dim>::check_scene (solid.particles (), gas.parameters ());
  conjugate =
      gas.parameters ().boundaries[slot_index (BoundarySlot::hole)].conjugate;
  AssertThrow (!conjugate || solid.heat_enabled (),
               ExcBadParameter ("Gas/Boundary hole",
                                "Wall temperature",
                                "particle",
                                "Heat/Enabled = true (the particles need a "
                                "temperature for the gas to see)"));
}

template <int dim>
void
CouplingPart<dim>::build ()
{
  coupling = std::make_unique<ParticleGasCoupling<dim>> (comm,
                                                         coupling_parameters,
                                                         solid.particles (),
                                                         solid.densities (),
                                                         solid.solid (),
                                                         gas.gas ());
}

template <int dim>
void
CouplingPart<dim>::setup ()
{
  coupling->setup ();
  if (conjugate)
    coupling->couple_heat (*solid.particle_heat ());
}

template <int dim>
void
CouplingPart<dim>::hold (std::ostream      &log,
                         const std::string &directory,
                         const unsigned int interval)
{
  const double T = coupling_parameters.hold_time;
  if (T <= 0)
    return;
  auto            &g = gas.gas ();
  TimeSeriesWriter series (directory + "/hold.csv",
                           Utilities::MPI::this_mpi_process (comm) == 0);
  TimeSeriesRow    row;
  hold_loads.assign (g.n_holes (), {});
  gas.begin_hold ();
  auto record = [&] ()
  {
    hold_times.push_back (g.time ());
    for (unsigned int h = 0; h < g.n_holes (); ++h)
      hold_loads[h].push_back (g.hole_load (h));
  };
  auto write_row = [&] (const double dt)
  {
    gas.sample ();
    row.clear ();
    row.add ("step", double (g.n_steps ()));
    row.add ("time", g.time ());
    row.add ("dt", dt);
    gas.add_row (row);
    series.write_row (row);
  };
  record ();
  write_row (0.);
  const double end = T * (1 - 1e-12);
  while (g.time () < end)
  {
    const double dt = coupling->hold_step (T - g.time ());
    ++hold_steps;
    record ();
    const bool last = g.time () >= end;
    if (hold_steps % interval == 0 || last)
      write_row (dt);
    AssertThrow (last || dt > 1e-12 * T,
                 ExcSolverFailure ("the gas step collapsed to " +
                                   std::to_string (dt) +
                                   " s during the hold (Coupling/Hold time)"
                                   " at t = " +
                                   std::to_string (g.time ()) + " s"));
  }
  log << "  hold: the gas ran " << T << " s (" << hold_steps
      << " steps) with the particles held in place, at rest; its loads on "
         "them in hold.csv; the clock restarts at 0 and the particles are "
         "released\n";
  coupling->release ();
}

template <int dim>
void
CouplingPart<dim>::start (std::ostream &log)
{
  initial_energy =
      solid.initial_energy () + gas.gas ().conserved_totals ()[dim + 1];
  using P = typename ParticleGasCoupling<dim>::Parameters;
  log << "  gas: " << gas.gas ().n_cells () << " cells, "
      << (gas.parameters ().viscosity > 0 ? "Navier-Stokes" : "Euler")
      << ", CFL " << gas.parameters ().cfl
      << (coupling_parameters.mode == P::Mode::one_way
              ? "; one-way: the particles' translations move the gas "
                "mesh (not their deformation), the gas loads them ("
              : "; the particles move the gas mesh, the gas loads them (")
      << (coupling_parameters.load_exchange == P::LoadExchange::every_gas_step
              ? "held over each gas step"
              : "re-evaluated at every solid subcycle")
      << ")\n";
  if (coupling_parameters.minimum_gap > 0)
    log << "  gap closure: the gas holds the particles "
        << coupling_parameters.minimum_gap << " m apart and closes gaps under "
        << coupling_parameters.closed_gap << " m"
        << (coupling_parameters.automatic_minimum_gap ||
                    coupling_parameters.automatic_closed_gap
                ? " (auto: 0.1 and 0.6 times the smallest radius)"
                : "")
        << "\n";
}

template <int dim>
double
CouplingPart<dim>::advance (
    const double                          max_dt,
    const double                          solid_step,
    const std::function<void (double h)> &after_solid_step)
{
  const double dt = coupling->advance (max_dt, solid_step, after_solid_step);
  max_added_mass  = std::max (max_added_mass, coupling->added_mass_ratio ());
  added_mass_steps += coupling->step_limited_by_added_mass ();
  return dt;
}

template <int dim>
double
CouplingPart<dim>::total_energy_balance_error () const
{
  // Gas + particles + what the gas gave away through the channel's sides
  // (not the holes: that is the particles' external work) against the
  // start: the energy the coupling created, relative.
  const auto &g      = gas.gas ();
  double      energy = g.conserved_totals ()[dim + 1] + g.boundary_work () -
                  g.boundary_work (slot_index (BoundarySlot::hole));
  for (const auto &s : solid.states ())
    energy += s.kinetic_energy + s.internal_energy + s.contact_energy +
              s.damping_work;
  // The heat the gas conducted into the particles (their other heat is
  // part of their internal energy already: plastic and friction work).
  for (const auto &t : solid.temperatures ())
    energy += t.gas_heat;
  return (energy - initial_energy) / initial_energy;
}

template <int dim>
void
CouplingPart<dim>::add_row (TimeSeriesRow &row)
{
  // The solid's states of this row (SolidPart::sample, which runs before
  // any part adds its row).
  const auto &states = solid.states ();
  row.add ("subcycles", coupling->last_subcycles ());
  double external = 0;
  for (const auto &s : states)
    external += s.external_work;
  row.add ("external_work", external);
  row.add ("transfer_energy_error",
           coupling->transfer_energy_error (states) / initial_energy);
  const double balance = total_energy_balance_error ();
  max_total_balance    = std::max (max_total_balance, std::abs (balance));
  row.add ("total_energy_balance_error", balance);
  if (conjugate)
  {
    // The conjugate interface: the heat the gas conducted out through the
    // holes against what the particles booked from it.
    double booked = 0;
    for (const auto &t : solid.temperatures ())
      booked += t.gas_heat;
    const double given =
        gas.gas ().boundary_heat (slot_index (BoundarySlot::hole));
    const double scale = std::max (std::abs (given), 1e-300);
    const double error = (booked - given) / scale;
    max_interface_heat_error =
        std::max (max_interface_heat_error, std::abs (error));
    row.add ("gas_heat_to_particles", given);
    row.add ("interface_heat_error", error);
  }
  // Per particle: the load as the transfer applied it to the solid's
  // nodes (gas_), and as the gas integrated it on the hole (gas_side_),
  // both about the particle's centroid: force, then moment.
  const auto applied = coupling->applied_loads ();
  auto add_load = [&] (const std::string &pre, const std::vector<double> &load)
  {
    for (unsigned int d = 0; d < dim; ++d)
      row.add (pre + "force_" + axis_names[d], load[d]);
    if (dim == 2)
      row.add (pre + "moment", load[dim]);
    else
      for (unsigned int d = 0; d < dim; ++d)
        row.add (pre + "moment_" + axis_names[d], load[dim + d]);
  };
  for (unsigned int p = 0; p < states.size (); ++p)
  {
    const std::string pre = "p" + std::to_string (p);
    add_load (pre + "_gas_", applied[p]);
    add_load (pre + "_gas_side_", coupling->gas_load (p, states));
  }
}

template <int dim>
void
CouplingPart<dim>::add_summary (Summary &summary) const
{
  summary.add ("max_total_energy_balance_error", max_total_balance);
  summary.add ("transfer_energy_error",
               coupling->transfer_energy_error (solid.states ()) /
                   initial_energy);
  summary.add ("max_added_mass_ratio", max_added_mass);
  if (conjugate)
  {
    summary.add ("gas_heat_to_particles",
                 gas.gas ().boundary_heat (slot_index (BoundarySlot::hole)));
    summary.add ("interface_heat_error_max", max_interface_heat_error);
  }
  summary.add ("gas_steps_limited_by_added_mass", double (added_mass_steps));
  if (hold_steps > 0)
    add_hold_summary (summary);
  summary.add ("transfer_time",
               Utilities::MPI::max (coupling->transfer_seconds (), comm));
  // The cost split of the coupled step [s, largest over the ranks]:
  // solid (contact and heat excluded), contact, heat (the particles'
  // temperature; its exchange with the gas is in the transfer), gas (its
  // mesh motion excluded), mesh motion (the vertex positions excluded:
  // the transfer has them), transfer.
  const auto  &g       = gas.gas ();
  const double contact = solid.solid ().contact_seconds ();
  const double heat    = solid.heat_seconds ();
  summary.add (
      "coupled_solid_time",
      Utilities::MPI::max (coupling->solid_seconds () - contact - heat, comm));
  summary.add ("coupled_contact_time", Utilities::MPI::max (contact, comm));
  summary.add ("coupled_heat_time", Utilities::MPI::max (heat, comm));
  summary.add ("coupled_gas_time",
               Utilities::MPI::max (
                   g.step_wall_seconds () - g.mesh_motion_seconds (), comm));
  summary.add ("coupled_mesh_motion_time",
               Utilities::MPI::max (g.mesh_motion_seconds () -
                                        coupling->position_seconds (),
                                    comm));
}

template <int dim>
void
CouplingPart<dim>::add_hold_summary (Summary &summary) const
{
  // Per hole and force component, over the hold's second half: the mean,
  // half the range (the amplitude of a periodic load), the frequency of
  // its crossings of the mean (crossings / 2 / the time between the first
  // and the last; 0 with fewer than 3: no oscillation), and the drift:
  // the change over the last fifth of the hold, relative to the largest
  // force on that hole at the end (a steady load has none).
  summary.add ("hold_time", coupling_parameters.hold_time);
  summary.add ("hold_gas_steps", double (hold_steps));
  const std::size_t n = hold_times.size ();
  const double      T = hold_times.back ();
  const std::size_t half =
      std::lower_bound (hold_times.begin (), hold_times.end (), 0.5 * T) -
      hold_times.begin ();
  const std::size_t fifth =
      std::lower_bound (hold_times.begin (), hold_times.end (), 0.8 * T) -
      hold_times.begin ();
  for (unsigned int h = 0; h < hold_loads.size (); ++h)
  {
    const auto &loads = hold_loads[h];
    double      scale = 0;
    for (unsigned int d = 0; d < dim; ++d)
      scale = std::max (scale, std::abs (loads.back ()[d]));
    for (unsigned int d = 0; d < dim; ++d)
    {
      const std::string pre =
          "hold_force_hole" + std::to_string (h + 1) + "_" + axis_names[d];
      double mean = 0, low = loads[half][d], high = low;
      for (std::size_t k = half; k < n; ++k)
      {
        mean += loads[k][d] / (n - half);
        low  = std::min (low, loads[k][d]);
        high = std::max (high, loads[k][d]);
      }
      std::vector<double> crossings;
      for (std::size_t k = half + 1; k < n; ++k)
        if ((loads[k - 1][d] - mean) * (loads[k][d] - mean) < 0)
        {
          // Where the line between the two samples crosses the mean.
          const double a = loads[k - 1][d] - mean, b = loads[k][d] - mean;
          crossings.push_back (hold_times[k - 1] +
                               a / (a - b) *
                                   (hold_times[k] - hold_times[k - 1]));
        }
      const double frequency =
          crossings.size () >= 3 ? 0.5 * (crossings.size () - 1) /
                                       (crossings.back () - crossings.front ())
                                 : 0.;
      summary.add (pre, loads.back ()[d]);
      summary.add (pre + "_mean", mean);
      summary.add (pre + "_amplitude", 0.5 * (high - low));
      summary.add (pre + "_frequency", frequency);
      summary.add (pre + "_drift",
                   scale > 0 ? (loads.back ()[d] - loads[fifth][d]) / scale
                             : 0.);
    }
  }
}

template <int dim>
void
CouplingPart<dim>::report (std::ostream &out) const
{
  if (added_mass_steps > 0)
    out << "  the added-mass limit (Coupling/Maximum added-mass ratio = "
        << coupling_parameters.maximum_added_mass_ratio << ") shortened "
        << added_mass_steps << " of " << gas.gas ().n_steps ()
        << " gas steps (a light particle in dense gas)\n";
  out << "  largest total energy balance error (gas + particles) "
      << max_total_balance << " (relative)\n";
}

template <int dim>
void
CouplingPart<dim>::checkpoint (CheckpointArchive &archive)
{
  coupling->checkpoint (archive);
  archive.io ("coupling_part/initial_energy", initial_energy);
  archive.io ("coupling_part/max_total_balance", max_total_balance);
  archive.io ("coupling_part/max_added_mass", max_added_mass);
  archive.io ("coupling_part/max_interface_heat_error",
              max_interface_heat_error);
  archive.io ("coupling_part/added_mass_steps", added_mass_steps);
  archive.io ("coupling_part/hold_steps", hold_steps);
  archive.io ("coupling_part/hold_times", hold_times);
  archive.io ("coupling_part/hold_loads", hold_loads);
}

template class CouplingPart<2>;
template class CouplingPart<3>;
} // namespace ricochet
