#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/scene/checkpointer.h>

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace ricochet
{
using namespace dealii;
namespace fs = std::filesystem;

namespace
{
/// The signal that asked for a checkpoint (0: none). Set by the handler
/// only; read by Checkpointer::due.
volatile std::sig_atomic_t received_signal = 0;

extern "C" void
request_checkpoint (const int signal)
{
  received_signal = signal;
}

/// Flushes a written file to the disk, so that the rename that publishes
/// a checkpoint never points at data still in the page cache.
void
sync_file (const std::string &name)
{
  const int fd = ::open (name.c_str (), O_RDONLY);
  if (fd >= 0)
  {
    ::fsync (fd);
    ::close (fd);
  }
}

std::string
rank_file (const std::string &directory, const unsigned int rank)
{
  std::ostringstream name;
  name << directory << "/rank-" << std::setw (4) << std::setfill ('0') << rank
       << ".bin";
  return name.str ();
}

/// The test hook of the kill-during-write check: RICOCHET_TEST_KILL_IN_
/// CHECKPOINT=k kills rank 0 with SIGKILL halfway through writing its
/// k-th checkpoint (tests/restart/check_restart.py).
unsigned int
kill_in_checkpoint ()
{
  const char *value = std::getenv ("RICOCHET_TEST_KILL_IN_CHECKPOINT");
  return value ? std::atoi (value) : 0;
}
} // namespace

void
Checkpointer::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Simulation");
  prm.enter_subsection ("Checkpoint");
  prm.declare_entry ("Step interval",
                     "0",
                     Patterns::Integer (0),
                     "Write a checkpoint every this many loop steps (solid "
                     "steps, or gas steps in a scene with gas); 0: not by "
                     "steps. A checkpoint holds the whole state of the "
                     "run; 'ricochet --restart DIR' continues from it bit "
                     "for bit on the same number of MPI ranks.");
  prm.declare_entry ("Time interval",
                     "0",
                     Patterns::Double (0),
                     "Write a checkpoint every this much simulated time [s]; "
                     "0: not by simulated time.");
  prm.declare_entry ("Wall time interval",
                     "0",
                     Patterns::Double (0),
                     "Write a checkpoint every this much wall time [s] "
                     "(for runs that a machine may lose; checked every 10 "
                     "loop steps); 0: not by wall time.");
  prm.declare_entry (
      "Write on signal",
      "true",
      Patterns::Bool (),
      "On SIGTERM or SIGUSR1 (what batch systems send before a job's "
      "wall-time limit; Slurm: --signal=USR1@300), write a checkpoint "
      "within 10 loop steps (the ranks agree on it every 10 steps) and "
      "stop with exit code 75. Scenes without a checkpoint (rigid "
      "particles) keep the default signal behaviour.");
  prm.declare_entry ("Directory",
                     "",
                     Patterns::Anything (),
                     "Where the checkpoint goes; empty: <Output "
                     "directory>/checkpoint. Written as <Directory>.writing "
                     "and renamed when complete, the previous one kept as "
                     "<Directory>.previous until then.");
  prm.leave_subsection ();
  prm.leave_subsection ();
}

void
Checkpointer::Parameters::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection simulation (prm, "Simulation");
  const parameters::Subsection section (prm, "Checkpoint", simulation);
  step_interval      = prm.get_integer ("Step interval");
  time_interval      = prm.get_double ("Time interval");
  wall_time_interval = prm.get_double ("Wall time interval");
  on_signal          = prm.get_bool ("Write on signal");
  directory          = prm.get ("Directory");
}

Checkpointer::Checkpointer (MPI_Comm           comm,
                            const Parameters  &parameters,
                            const std::string &output_directory,
                            const std::string &input_file)
    : comm (comm), parameters (parameters),
      path (parameters.directory.empty () ? output_directory + "/checkpoint"
                                          : parameters.directory),
      input_file (input_file), next_checkpoint_time (parameters.time_interval),
      last_wall (std::chrono::steady_clock::now ())
{
  // A trailing slash would make DIR.writing a folder inside DIR.
  while (path.size () > 1 && path.back () == '/')
    path.pop_back ();
  if (parameters.on_signal)
  {
    struct sigaction action = {};
    action.sa_handler       = request_checkpoint;
    sigemptyset (&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction (SIGTERM, &action, nullptr);
    sigaction (SIGUSR1, &action, nullptr);
  }
}

Checkpointer::Decision
Checkpointer::due (const unsigned long n, const double t)
{
  Decision decision;
  if (parameters.step_interval > 0 && n % parameters.step_interval == 0)
    decision.write = true;
  if (parameters.time_interval > 0 && t >= next_checkpoint_time * (1 - 1e-12))
  {
    decision.write = true;
    while (next_checkpoint_time <= t * (1 + 1e-12))
      next_checkpoint_time += parameters.time_interval;
  }
  // Signals and wall clocks differ between ranks: the largest decides, in
  // one reduction every signal_check_interval loop steps (not every step:
  // at many ranks each reduction waits for the slowest rank).
  if ((parameters.on_signal || parameters.wall_time_interval > 0) &&
      n % signal_check_interval == 0)
  {
    int flags[2] = {received_signal != 0 ? 1 : 0, 0};
    if (parameters.wall_time_interval > 0 &&
        std::chrono::duration<double> (std::chrono::steady_clock::now () -
                                       last_wall)
                .count () >= parameters.wall_time_interval)
      flags[1] = 1;
    if (Utilities::MPI::n_mpi_processes (comm) > 1)
      MPI_Allreduce (MPI_IN_PLACE, flags, 2, MPI_INT, MPI_MAX, comm);
    decision.stop  = flags[0] != 0;
    decision.write = decision.write || flags[0] != 0 || flags[1] != 0;
  }
  return decision;
}

void
Checkpointer::write (const std::function<void (CheckpointArchive &)> &save,
                     const CheckpointInfo                            &info)
{
  const auto         start   = std::chrono::steady_clock::now ();
  const unsigned int rank    = Utilities::MPI::this_mpi_process (comm);
  const std::string  writing = path + ".writing", previous = path + ".previous";
  if (rank == 0)
  {
    fs::remove_all (writing);
    fs::create_directories (writing);
    fs::copy_file (input_file, writing + "/study.prm");
  }
  MPI_Barrier (comm);
  ++written;
  const bool kill = kill_in_checkpoint () == written && rank == 0;
  {
    const std::string name = rank_file (writing, rank);
    std::ofstream     out (name, std::ios::binary);
    AssertThrow (out,
                 ExcInputError ("cannot write the checkpoint <" + name + ">"));
    auto archive = CheckpointArchive::writer (out);
    save (archive);
    if (kill)
    {
      // Halfway: the rank file is there, state.txt is not.
      out.flush ();
      std::raise (SIGKILL);
    }
    out.close ();
    AssertThrow (out,
                 ExcInputError ("writing the checkpoint <" + name +
                                "> failed (disk full?)"));
    sync_file (name);
  }
  MPI_Barrier (comm);
  if (rank == 0)
  {
    {
      std::ofstream state (writing + "/state.txt");
      state << std::setprecision (17) << "ricochet checkpoint 1\n"
            << "ranks " << Utilities::MPI::n_mpi_processes (comm) << "\n"
            << "time " << info.time << "\n"
            << "loop_steps " << info.loop_steps << "\n"
            << "time_series_bytes " << info.time_series_bytes << "\n";
      AssertThrow (state,
                   ExcInputError ("cannot write <" + writing + "/state.txt>"));
    }
    sync_file (writing + "/state.txt");
    // Publish: the old one steps aside before the new one takes its name.
    fs::remove_all (previous);
    if (fs::exists (path))
      fs::rename (path, previous);
    fs::rename (writing, path);
    fs::remove_all (previous);
  }
  MPI_Barrier (comm);
  last_wall = std::chrono::steady_clock::now ();
  seconds += std::chrono::duration<double> (last_wall - start).count ();
}

CheckpointInfo
Checkpointer::find (const std::string &directory)
{
  std::string base = directory;
  while (base.size () > 1 && base.back () == '/')
    base.pop_back ();
  for (const std::string &candidate : {base, base + ".previous"})
  {
    std::ifstream state (candidate + "/state.txt");
    if (!state)
      continue;
    CheckpointInfo info;
    info.directory = candidate;
    std::string line, key;
    std::getline (state, line);
    AssertThrow (line == "ricochet checkpoint 1",
                 ExcInputError ("<" + candidate +
                                "/state.txt> is not a checkpoint of this "
                                "version of ricochet"));
    while (state >> key)
      if (key == "ranks")
        state >> info.n_ranks;
      else if (key == "time")
        state >> info.time;
      else if (key == "loop_steps")
        state >> info.loop_steps;
      else if (key == "time_series_bytes")
        state >> info.time_series_bytes;
      else
        std::getline (state, line);
    return info;
  }
  AssertThrow (false,
               ExcInputError ("no complete checkpoint in <" + base +
                              "> (no state.txt there or in <" + base +
                              ".previous>): give the directory a run wrote "
                              "with Simulation/Checkpoint"));
  return {};
}

void
Checkpointer::read (MPI_Comm                                         comm,
                    const CheckpointInfo                            &info,
                    const std::function<void (CheckpointArchive &)> &load)
{
  const unsigned int n = Utilities::MPI::n_mpi_processes (comm);
  AssertThrow (
      info.n_ranks == n,
      ExcInputError ("the checkpoint <" + info.directory + "> was written on " +
                     std::to_string (info.n_ranks) +
                     " MPI rank(s), this run has " + std::to_string (n) +
                     ": restart on the same number of ranks (the "
                     "state is stored per rank, in its partition)"));
  const std::string name =
      rank_file (info.directory, Utilities::MPI::this_mpi_process (comm));
  std::ifstream in (name, std::ios::binary);
  AssertThrow (in, ExcInputError ("cannot read the checkpoint <" + name + ">"));
  auto archive = CheckpointArchive::reader (in);
  load (archive);
  in.peek ();
  AssertThrow (
      in.eof (),
      ExcCheckpointMismatch ("<" + name + "> holds more than this run reads"));
}
} // namespace ricochet
