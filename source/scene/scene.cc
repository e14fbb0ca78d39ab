#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/base/progress.h>
#include <ricochet/heat/particle_heat.h>
#include <ricochet/scene/scene.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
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
                   const InputLayout &layout,
                   const std::string &input_file,
                   const std::string &restart)
    : comm (comm)
{
  simulation.parse_parameters (prm);
  Checkpointer::Parameters checkpoint_parameters;
  checkpoint_parameters.parse_parameters (prm);
  if (!restart.empty ())
    restart_from = Checkpointer::find (restart);
  // Checkpoints once the parts are known (the end of the constructor).
  const auto make_checkpointer = [&] ()
  {
    std::string limitation;
    for (const ScenePart *part : parts)
      if (limitation.empty ())
        limitation = part->checkpoint_limitation ();
    const bool asked = checkpoint_parameters.step_interval > 0 ||
                       checkpoint_parameters.time_interval > 0 ||
                       checkpoint_parameters.wall_time_interval > 0;
    AssertThrow (limitation.empty () || !asked,
                 ExcBadParameter ("Simulation/Checkpoint",
                                  checkpoint_parameters.step_interval > 0
                                      ? "Step interval"
                                  : checkpoint_parameters.time_interval > 0
                                      ? "Time interval"
                                      : "Wall time interval",
                                  "> 0",
                                  "0 in this scene: " + limitation));
    AssertThrow (limitation.empty () || restart.empty (),
                 ExcInputError ("--restart: " + limitation));
    if (limitation.empty () && !input_file.empty ())
      checkpointer = std::make_unique<Checkpointer> (
          comm, checkpoint_parameters, simulation.output_directory, input_file);
  };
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
        make_checkpointer ();
        return;
      }
    rigid = std::make_unique<RigidPart> (comm, prm, layout, simulation);
    parts.push_back (rigid.get ());
    stepper = std::make_unique<RigidStepper> (*rigid);
    make_checkpointer ();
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
  make_checkpointer ();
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
  const bool restarting = !restart_from.directory.empty ();
  // A developed flow first (Coupling/Hold time): the start is its end (a
  // restart's state is after it).
  if (coupling && !restarting)
    coupling->hold (
        log, simulation.output_directory, simulation.time_series_interval);
  for (ScenePart *part : parts)
    part->start (log);
  if (simulation.field_output_interval > 0 ||
      simulation.field_output_time_interval > 0)
  {
    // Single precision values (VTU compresses below this, HDF5 does not).
    double values = 0;
    for (const ScenePart *part : parts)
      values += part->field_values ();
    const double formats =
        (simulation.write_vtu ? 1. : 0.) + (simulation.write_hdf5 ? 1. : 0.);
    log << "  field output: about " << 4e-6 * values * formats
        << " MB per output time";
    if (simulation.field_output_time_interval > 0)
      log << ", "
          << std::floor (simulation.end_time /
                         simulation.field_output_time_interval) +
                 2
          << " outputs or more to the End time";
    log << " (estimate; VTU compresses below it)" << std::endl;
  }
  const bool        root = Utilities::MPI::this_mpi_process (comm) == 0;
  const std::string name = simulation.output_directory + "/timeseries.csv";
  if (!restarting)
  {
    series = std::make_unique<TimeSeriesWriter> (name, root);
    return;
  }
  Checkpointer::read (comm,
                      restart_from,
                      [this] (CheckpointArchive &archive)
                      { checkpoint (archive); });
  series = std::make_unique<TimeSeriesWriter> (
      name, root, restart_from.time_series_bytes);
  log << "Restarted from the checkpoint " << restart_from.directory
      << " at t = " << stepper->time () << " s, loop step " << loop_steps
      << std::endl;
}

template <int dim>
void
Scene<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("scene/ranks", Utilities::MPI::n_mpi_processes (comm));
  archive.expect ("scene/rank", Utilities::MPI::this_mpi_process (comm));
  archive.expect ("scene/parts", parts.size ());
  archive.io ("scene/loop_steps", loop_steps);
  archive.io ("scene/field_index", field_index);
  archive.io ("scene/next_field_time", next_field_time);
  archive.io ("scene/next_checkpoint_time", checkpointer->next_time ());
  for (ScenePart *part : parts)
    part->checkpoint (archive);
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
typename Scene<dim>::Outcome
Scene<dim>::run ()
{
  const auto wall_start = std::chrono::steady_clock::now ();
  // Rank 0 speaks (a stream without buffer drops output).
  std::ostream  no_output (nullptr);
  std::ostream &log =
      Utilities::MPI::this_mpi_process (comm) == 0 ? std::cout : no_output;
  prepare (log);

  const unsigned int fields       = simulation.field_output_interval;
  const double       field_period = simulation.field_output_time_interval;
  const bool         any_fields   = fields > 0 || field_period > 0;
  // Fields after loop step n ending at time t (not the last).
  auto fields_due = [&] (const unsigned long n, const double t)
  {
    if (fields > 0 && n % fields == 0)
      return true;
    if (field_period > 0 && t >= next_field_time * (1 - 1e-12))
    {
      while (next_field_time <= t * (1 + 1e-12))
        next_field_time += field_period;
      return true;
    }
    return false;
  };
  if (restart_from.directory.empty ())
  {
    next_field_time = field_period;
    write_row (0.);
    if (any_fields)
      write_fields ();
  }
  const double end = simulation.end_time * (1. - 1e-12);
  // A time-series row follows loop step n ending at time t.
  auto row_due = [&] (const unsigned long n, const double t)
  { return n % simulation.time_series_interval == 0 || t >= end; };
  ProgressReporter progress (log, simulation.progress_interval);
  unsigned long   &n_loop = loop_steps;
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
    if (any_fields && (fields_due (n_loop, stepper->time ()) || last))
      write_fields ();
    progress.update (n_loop, stepper->time (), dt, simulation.end_time);
    if (checkpointer && !last)
    {
      const auto decision = checkpointer->due (n_loop, stepper->time ());
      if (decision.write)
      {
        CheckpointInfo info;
        info.time              = stepper->time ();
        info.loop_steps        = n_loop;
        info.time_series_bytes = series->bytes ();
        checkpointer->write ([this] (CheckpointArchive &archive)
                             { checkpoint (archive); },
                             info);
        log << "  checkpoint " << checkpointer->directory ()
            << " written at t = " << stepper->time () << " s" << std::endl;
      }
      if (decision.stop)
      {
        log << "Stopped by a signal at t = " << stepper->time ()
            << " s after writing the checkpoint; continue with: ricochet "
               "--restart "
            << checkpointer->directory () << std::endl;
        return Outcome::stopped;
      }
    }
  }
  stepper->finish (simulation.output_directory);
  finish (log, n_loop, wall_start);
  return Outcome::finished;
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
  if (checkpointer)
  {
    summary.add ("checkpoints_written", double (checkpointer->n_written ()));
    summary.add ("checkpoint_seconds", checkpointer->write_seconds ());
  }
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
