#include <ricochet/base/exceptions.h>
#include <ricochet/base/progress.h>
#include <ricochet/scene/scene.h>

#include <sstream>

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
  AssertThrow (simulation.dimension == dim, ExcInternalError ());
  if (layout.n_particles > 0 || !layout.gas)
    solid = std::make_unique<SolidPart<dim>> (comm, prm, layout, simulation);
  if (layout.gas)
    gas = std::make_unique<GasPart<dim>> (
        comm, prm, simulation, solid ? &solid->particles () : nullptr);
  if (solid && gas)
    coupling = std::make_unique<CouplingPart<dim>> (
        comm, prm, simulation, *solid, *gas);
}

template <int dim>
double
Scene<dim>::time () const
{
  return solid ? solid->solid ().time () : gas->gas ().time ();
}

template <int dim>
unsigned long
Scene<dim>::n_steps () const
{
  return solid ? solid->solid ().n_steps () : gas->gas ().n_steps ();
}

template <int dim>
std::vector<ScenePart *>
Scene<dim>::parts () const
{
  std::vector<ScenePart *> result;
  for (ScenePart *part : {static_cast<ScenePart *> (solid.get ()),
                          static_cast<ScenePart *> (gas.get ()),
                          static_cast<ScenePart *> (coupling.get ())})
    if (part)
      result.push_back (part);
  return result;
}

template <int dim>
void
Scene<dim>::run ()
{
  const auto wall_start = std::chrono::steady_clock::now ();
  const bool root       = Utilities::MPI::this_mpi_process (comm) == 0;
  // Rank 0 speaks (a stream without buffer drops output).
  std::ostream  no_output (nullptr);
  std::ostream &log = root ? std::cout : no_output;

  // Build, let the coupling register with both, then set up.
  if (solid)
    solid->build ();
  if (gas)
    gas->build ();
  if (coupling)
    coupling->build ();
  if (solid)
    solid->setup ();
  if (gas)
    gas->setup ();
  if (coupling)
    coupling->setup ();
  // Only after the meshes are built: an input error found there leaves no
  // output behind.
  const std::string &directory = simulation.output_directory;
  if (root)
    std::filesystem::create_directories (directory);
  MPI_Barrier (comm);
  if (solid)
    solid->start (log, coupling != nullptr);
  if (gas)
    gas->start (log);
  if (coupling)
    coupling->start (log);

  std::vector<std::string> columns{"step", "time", "dt"};
  for (const auto part : parts ())
    part->add_columns (columns);
  TimeSeriesWriter series (directory + "/timeseries.csv", columns, root);
  auto             write_row = [&] (const double dt)
  {
    std::vector<double> row{double (n_steps ()), time (), dt};
    for (const auto part : parts ())
      part->add_row (row);
    series.write_row (row);
  };
  unsigned int field_index  = 0;
  auto         write_fields = [&] ()
  {
    for (const auto part : parts ())
      part->write_fields (directory, field_index);
    ++field_index;
  };
  // On failure every rank arrives here together (the checks are
  // collective). Keep what the user needs to see where and why: one
  // time-series row, the fields of the failed state (the field output
  // before it is the last good state), what the parts keep of it and
  // failure.txt with the message.
  auto write_failure = [&] (const std::string &message, const double dt)
  {
    log << "FAILURE: writing the failed state to " << directory << "/ (fields "
        << field_index << ", failure.txt)" << std::endl;
    write_row (dt);
    write_fields ();
    for (const auto part : parts ())
      part->write_failure_state (directory);
    if (root)
    {
      std::ofstream out (directory + "/failure.txt");
      out << "time " << time () << "\nlast good field output ";
      if (field_index >= 2)
        out << field_index - 2;
      else
        out << "none (Simulation/Field output interval = 0)";
      out << "\n" << message << std::endl;
    }
  };

  write_row (0.);
  if (simulation.field_output_interval > 0)
    write_fields ();
  const double end = simulation.end_time * (1. - 1e-12);
  // A time-series row follows loop step n ending at time t.
  auto row_due = [&] (const unsigned long n, const double t)
  { return n % simulation.time_series_interval == 0 || t >= end; };
  ProgressReporter progress (log, simulation.progress_interval);
  unsigned long    n_loop = 0;
  auto sample_contact     = [&] (const double h) { solid->sample_contact (h); };
  while (time () < end)
  {
    const double left = simulation.end_time - time ();
    double       dt   = left;
    try
    {
      if (coupling)
      {
        const double solid_step = solid->next_step (log);
        // The step a failure inside advance() reports (the gas step is not
        // known until advance() returns; it holds subcycles of solid_step).
        dt = std::min (solid_step, left);
        // The row after this step evaluates the strain energy on the
        // volumes of the step's first subcycle.
        if (row_due (n_loop + 1, time ()))
          solid->solid ().record_deformation_next_step ();
        dt = coupling->advance (left, solid_step, sample_contact);
        gas->after_step (dt, log);
      }
      else if (solid)
      {
        dt = std::min (solid->next_step (log), left);
        // The row after this step evaluates the strain energy on current
        // volumes (a failure row in between uses the last ones).
        if (row_due (n_loop + 1, time () + dt))
          solid->solid ().record_deformation_next_step ();
        solid->solid ().step (dt);
        solid->sample_contact (dt);
      }
      else
      {
        dt = gas->gas ().advance (left);
        gas->after_step (dt, log);
      }
    }
    catch (const ExcSolverFailure &failure)
    {
      write_failure (failure.what (), dt);
      throw;
    }
    ++n_loop;
    const bool last = time () >= end;
    if (row_due (n_loop, time ()))
      write_row (dt);
    if (solid && solid->unstable ())
    {
      write_failure (solid->instability (), dt);
      AssertThrow (false, ExcSolverFailure (solid->instability ()));
    }
    // A step this small cannot reach the end (1e12 more steps; below the
    // time's round-off, t + dt == t, the loop would never end).
    if (!last && !(dt > 1e-12 * simulation.end_time))
    {
      std::ostringstream message;
      message << "the time step collapsed to " << dt << " s at t = " << time ()
              << " s, below 1e-12 of the End time " << simulation.end_time
              << " s: the run cannot reach its end. The warning above (or "
                 "the solid's step report) names what sets the step.";
      write_failure (message.str (), dt);
      AssertThrow (false, ExcSolverFailure (message.str ()));
    }
    if (simulation.field_output_interval > 0 &&
        (n_loop % simulation.field_output_interval == 0 || last))
      write_fields ();
    progress.update (n_loop, time (), dt, simulation.end_time);
  }
  if (gas && !solid)
    gas->write_cells (directory);

  const double wall = std::chrono::duration<double> (
                          std::chrono::steady_clock::now () - wall_start)
                          .count ();
  Summary summary;
  summary.add ("dimension", double (dim));
  summary.add ("n_mpi_ranks", double (Utilities::MPI::n_mpi_processes (comm)));
  summary.add ("end_time", time ());
  summary.add ("wall_time", wall);
  for (const auto part : parts ())
    part->add_summary (summary);
  if (root)
    summary.write (directory + "/summary.json");
  log << "Done: t = " << time () << " s in " << n_loop << " steps, " << wall
      << " s wall time\n";
  for (const auto part : parts ())
    part->report (log);
  log << "  results in " << directory << "/" << std::endl;
}

template class Scene<2>;
template class Scene<3>;
} // namespace ricochet
