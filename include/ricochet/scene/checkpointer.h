#ifndef ricochet_scene_checkpointer_h
#define ricochet_scene_checkpointer_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ricochet/base/checkpoint_archive.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace ricochet
{
/// What a checkpoint's state.txt says of the run it was written by.
struct CheckpointInfo
{
  /// The directory the checkpoint was read from (DIR or DIR.previous).
  std::string   directory;
  unsigned int  n_ranks    = 0;
  double        time       = 0;
  unsigned long loop_steps = 0;
  /// Bytes of timeseries.csv when it was written (a restart cuts the file
  /// back to them, dropping the rows written after it).
  std::uint64_t time_series_bytes = 0;
};

/**
 * Checkpoints of a running study and the restart from one (issue 35 item
 * 1). When (Simulation/Checkpoint): every N loop steps, every T of
 * simulated time, every T of wall time, and when the process receives
 * SIGTERM or SIGUSR1 (what batch systems send before the wall-time limit):
 * then the run writes a checkpoint and stops with exit code 75.
 *
 * A checkpoint is a directory: study.prm (the input file as given),
 * rank-NNNN.bin (each rank's state, CheckpointArchive) and state.txt (time,
 * steps, ranks; written last, so a checkpoint without it is incomplete).
 * It is written as DIR.writing and renamed to DIR only when complete, the
 * previous one kept as DIR.previous until then: a kill at any moment
 * leaves DIR or DIR.previous complete, and find () takes that one.
 * `ricochet --restart DIR` continues from it on the same number of ranks.
 */
class Checkpointer
{
public:
  struct Parameters
  {
    unsigned long step_interval      = 0;
    double        time_interval      = 0;
    double        wall_time_interval = 0;
    bool          on_signal          = true;
    /// Empty: <Output directory>/checkpoint.
    std::string directory;

    static void
    declare_parameters (dealii::ParameterHandler &prm);
    void
    parse_parameters (dealii::ParameterHandler &prm);
  };

  /// `input_file`: the study's parameter file (copied into every
  /// checkpoint). Installs the signal handlers when on_signal is set.
  Checkpointer (MPI_Comm           comm,
                const Parameters  &parameters,
                const std::string &output_directory,
                const std::string &input_file);

  const std::string &
  directory () const
  {
    return path;
  }

  bool
  enabled () const
  {
    return parameters.step_interval > 0 || parameters.time_interval > 0 ||
           parameters.wall_time_interval > 0 || parameters.on_signal;
  }

  /// After loop step n ending at time t (collective): whether a checkpoint
  /// is due, and whether the run is to stop after it (a signal came).
  struct Decision
  {
    bool write = false, stop = false;
  };
  Decision
  due (unsigned long n, double t);
  /// The loop steps between the ranks' agreements on a signal or the wall
  /// time (one MPI reduction each).
  static constexpr unsigned int signal_check_interval = 10;

  /// Writes a checkpoint (collective): `save` writes this rank's state into
  /// the archive; `info` goes to state.txt.
  void
  write (const std::function<void (CheckpointArchive &)> &save,
         const CheckpointInfo                            &info);

  /// The complete checkpoint in `directory` (or, after a kill between the
  /// renames, in directory.previous); throws ExcInputError if neither is.
  static CheckpointInfo
  find (const std::string &directory);

  /// Reads this rank's state of the checkpoint `info` (collective; the
  /// rank count must be the checkpoint's).
  static void
  read (MPI_Comm                                         comm,
        const CheckpointInfo                            &info,
        const std::function<void (CheckpointArchive &)> &load);

  /// Checkpoints written by this run.
  unsigned int
  n_written () const
  {
    return written;
  }
  /// Wall time spent writing them [s].
  double
  write_seconds () const
  {
    return seconds;
  }

  /// The simulated time of the next due checkpoint (kept in the
  /// checkpoint, so a restart keeps the cadence).
  double &
  next_time ()
  {
    return next_checkpoint_time;
  }

private:
  MPI_Comm                              comm;
  Parameters                            parameters;
  std::string                           path, input_file;
  double                                next_checkpoint_time = 0;
  std::chrono::steady_clock::time_point last_wall;
  unsigned int                          written = 0;
  double                                seconds = 0;
};
} // namespace ricochet

#endif
