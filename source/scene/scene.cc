#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/base/progress.h>
#include <ricochet/heat/particle_heat.h>
#include <ricochet/scene/scene.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
Scene<dim>::Scene (MPI_Comm           comm,
                   ParameterHandler  &prm,
                   const InputLayout &layout)
    : comm (comm)
{
  simulation.parse_parameters (prm);
  // The hold is the finite-element particles' in the gas (the coupling's).
  {
    prm.enter_subsection ("Coupling");
    const std::string hold      = prm.get ("Hold time");
    const double      hold_time = prm.get_double ("Hold time");
    prm.leave_subsection ();
    parameters::require (hold_time == 0 || (!layout.rigid && layout.gas &&
                                            layout.n_particles > 0),
                         "Coupling",
                         "Hold time",
                         hold,
                         "0 unless finite-element particles are in a gas "
                         "(it holds them while the gas develops: "
                         "Particles/Model = finite element with "
                         "Particles/Number of particles > 0 and a "
                         "Gas/Model)");
  }
  AssertThrow (simulation.dimension == dim, ExcInternalError ());
  if (layout.rigid)
  {
    typename MixedFidelity<dim>::Parameters fidelity;
    fidelity.parse_parameters (prm);
    parameters::require (!fidelity.enabled,
                         "Mixed fidelity",
                         "Enabled",
                         "true",
                         "false for rigid particles (mixed fidelity turns "
                         "finite-element particles rigid while they fly: "
                         "Particles/Model = finite element)");
    typename ParticleHeat<dim>::Parameters heat;
    heat.parse_parameters (prm);
    parameters::require (!heat.enabled,
                         "Heat",
                         "Enabled",
                         "true",
                         "false for rigid particles (the temperature lives "
                         "on the finite-element particles' meshes: "
                         "Particles/Model = finite element)");
    // read_input_layout allows rigid particles in 3D only.
    AssertThrow (dim == 3, ExcInternalError ());
    if constexpr (dim == 3)
      if (layout.gas)
      {
        // Point particles: the gas's walls are the particles' too.
        gas = std::make_unique<GasPart<dim>> (
            comm, prm, simulation, nullptr, true);
        PointParticleParameters point;
        point.parse_parameters (prm);
        rigid = std::make_unique<RigidPart> (
            comm,
            prm,
            layout,
            simulation,
            point.gas_walls ? gas_box_walls (gas->parameters ())
                            : std::vector<dem::RigidPlane> (),
            true);
        point_particles =
            std::make_unique<PointParticlePart> (comm, point, *rigid, *gas);
        parts.push_back (rigid.get ());
        parts.push_back (gas.get ());
        parts.push_back (point_particles.get ());
        stepper =
            std::make_unique<RigidGasStepper> (*rigid, *gas, *point_particles);
        return;
      }
    rigid = std::make_unique<RigidPart> (comm, prm, layout, simulation);
    parts.push_back (rigid.get ());
    stepper = std::make_unique<RigidStepper> (*rigid);
    return;
  }
  if (layout.n_particles > 0 || !layout.gas)
    solid = std::make_unique<SolidPart<dim>> (comm, prm, layout, simulation);
  if (layout.gas)
    gas = std::make_unique<GasPart<dim>> (
        comm, prm, simulation, solid ? &solid->particles () : nullptr);
  if (solid && gas)
    coupling = std::make_unique<CouplingPart<dim>> (
        comm, prm, simulation, *solid, *gas);
  else if (gas)
    for (const auto &bc : gas->parameters ().boundaries)
      AssertThrow (!bc.conjugate,
                   ExcBadParameter ("Gas/Boundary hole",
                                    "Wall temperature",
                                    "particle",
                                    "'adiabatic' or a temperature [K] in a "
                                    "scene without particles (particle: "
                                    "the surface temperature of "
                                    "finite-element particles in the gas)"));
  for (ScenePart *part : {static_cast<ScenePart *> (solid.get ()),
                          static_cast<ScenePart *> (gas.get ()),
                          static_cast<ScenePart *> (coupling.get ())})
    if (part)
      parts.push_back (part);
  stepper = make_stepper<dim> (solid.get (), gas.get (), coupling.get ());
}

template <int dim> Scene<dim>::~Scene () = default;

template <int dim>
void
Scene<dim>::prepare (std::ostream &log)
{
  // Build all, so that the coupling registers with both, then set up.
  for (ScenePart *part : parts)
    part->build ();
  for (ScenePart *part : parts)
    part->setup ();
  // Only after the meshes are built: an input error found there leaves no
  // output behind.
  if (Utilities::MPI::this_mpi_process (comm) == 0)
    std::filesystem::create_directories (simulation.output_directory);
  MPI_Barrier (comm);
  // A developed flow first (Coupling/Hold time): the start is its end.
  if (coupling)
    coupling->hold (
        log, simulation.output_directory, simulation.time_series_interval);
  for (ScenePart *part : parts)
    part->start (log);
  series = std::make_unique<TimeSeriesWriter> (
      simulation.output_directory + "/timeseries.csv",
      Utilities::MPI::this_mpi_process (comm) == 0);
}

template <int dim>
void
Scene<dim>::write_row (const double dt)
{
  for (ScenePart *part : parts)
    part->sample ();
  row.clear ();
  row.add ("step", double (stepper->n_steps ()));
  row.add ("time", stepper->time ());
  row.add ("dt", dt);
  for (ScenePart *part : parts)
    part->add_row (row);
  series->write_row (row);
}

template <int dim>
void
Scene<dim>::write_fields ()
{
  for (ScenePart *part : parts)
    part->write_fields (simulation.output_directory, field_index);
  ++field_index;
}

template <int dim>
void
Scene<dim>::write_failure (const std::string &message,
                           const double       dt,
                           std::ostream      &log)
{
  // On failure every rank arrives here together (the checks are
  // collective). Keep what the user needs to see where and why: one
  // time-series row, the fields of the failed state (the field output
  // before it is the last good state), what the parts keep of it and
  // failure.txt with the message.
  const std::string &directory = simulation.output_directory;
  log << "FAILURE: writing the failed state to " << directory << "/ (fields "
      << field_index << ", failure.txt)" << std::endl;
  write_row (dt);
  write_fields ();
  for (ScenePart *part : parts)
    part->write_failure_state (directory);
  if (Utilities::MPI::this_mpi_process (comm) == 0)
  {
    std::ofstream out (directory + "/failure.txt");
    out << "time " << stepper->time () << "\nlast good field output ";
    if (field_index >= 2)
      out << field_index - 2;
    else
      out << "none (Simulation/Field output interval = 0)";
    out << "\n" << message << std::endl;
  }
}

template <int dim>
std::string
Scene<dim>::collapse_message (const double dt) const
{
  std::ostringstream message;
  message << "the time step collapsed to " << dt
          << " s at t = " << stepper->time ()
          << " s, below 1e-12 of the End time " << simulation.end_time
          << " s: the run cannot reach its end. The warning above (or the "
             "solid's step report) names what sets the step.";
  return message.str ();
}

template <int dim>
void
Scene<dim>::check_report (std::ostream &out) const
{
  if (solid)
    solid->check_report (out);
}

template <int dim>
void
Scene<dim>::run ()
{
  const auto wall_start = std::chrono::steady_clock::now ();
  // Rank 0 speaks (a stream without buffer drops output).
  std::ostream  no_output (nullptr);
  std::ostream &log =
      Utilities::MPI::this_mpi_process (comm) == 0 ? std::cout : no_output;
  prepare (log);

  const unsigned int fields = simulation.field_output_interval;
  write_row (0.);
  if (fields > 0)
    write_fields ();
  const double end = simulation.end_time * (1. - 1e-12);
  // A time-series row follows loop step n ending at time t.
  auto row_due = [&] (const unsigned long n, const double t)
  { return n % simulation.time_series_interval == 0 || t >= end; };
  ProgressReporter progress (log, simulation.progress_interval);
  unsigned long    n_loop = 0;
  while (stepper->time () < end)
  {
    double dt = 0;
    try
    {
      dt = stepper->advance (
          simulation.end_time - stepper->time (),
          [&] (const double t) { return row_due (n_loop + 1, t); },
          log);
    }
    catch (const ExcSolverFailure &failure)
    {
      write_failure (failure.what (), stepper->step_tried (), log);
      throw;
    }
    ++n_loop;
    const bool last = stepper->time () >= end;
    if (row_due (n_loop, stepper->time ()))
      write_row (dt);
    if (const auto instability = stepper->instability ())
    {
      write_failure (*instability, dt, log);
      AssertThrow (false, ExcSolverFailure (*instability));
    }
    // A step this small cannot reach the end (1e12 more steps; below the
    // time's round-off, t + dt == t, the loop would never end).
    if (!last && !(dt > 1e-12 * simulation.end_time))
    {
      write_failure (collapse_message (dt), dt, log);
      AssertThrow (false, ExcSolverFailure (collapse_message (dt)));
    }
    if (fields > 0 && (n_loop % fields == 0 || last))
      write_fields ();
    progress.update (n_loop, stepper->time (), dt, simulation.end_time);
  }
  stepper->finish (simulation.output_directory);
  finish (log, n_loop, wall_start);
}

template <int dim>
void
Scene<dim>::finish (std::ostream                                &log,
                    const unsigned long                          n_loop,
                    const std::chrono::steady_clock::time_point &wall_start)
{
  const double wall = std::chrono::duration<double> (
                          std::chrono::steady_clock::now () - wall_start)
                          .count ();
  Summary summary;
  summary.add ("dimension", double (dim));
  summary.add ("n_mpi_ranks", double (Utilities::MPI::n_mpi_processes (comm)));
  summary.add ("end_time", stepper->time ());
  summary.add ("wall_time", wall);
  for (const ScenePart *part : parts)
    part->add_summary (summary);
  const std::string &directory = simulation.output_directory;
  if (Utilities::MPI::this_mpi_process (comm) == 0)
    summary.write (directory + "/summary.json");
  log << "Done: t = " << stepper->time () << " s in " << n_loop << " steps, "
      << wall << " s wall time\n";
  for (const ScenePart *part : parts)
    part->report (log);
  log << "  results in " << directory << "/" << std::endl;
}

template class Scene<2>;
template class Scene<3>;
} // namespace ricochet
