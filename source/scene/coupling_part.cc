#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/gas_mesh.h>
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
  summary.add ("transfer_time",
               Utilities::MPI::max (coupling->transfer_seconds (), comm));
  // The cost split of the coupled step [s, largest over the ranks]:
  // solid (contact excluded), contact, gas (its mesh motion excluded),
  // mesh motion (the vertex positions excluded: the transfer has them),
  // transfer.
  const auto  &g       = gas.gas ();
  const double contact = solid.solid ().contact_seconds ();
  summary.add (
      "coupled_solid_time",
      Utilities::MPI::max (coupling->solid_seconds () - contact, comm));
  summary.add ("coupled_contact_time", Utilities::MPI::max (contact, comm));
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

template class CouplingPart<2>;
template class CouplingPart<3>;
} // namespace ricochet
