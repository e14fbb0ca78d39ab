#ifndef ricochet_scene_scene_h
#define ricochet_scene_scene_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/scene/checkpointer.h>
#include <ricochet/scene/coupling_part.h>
#include <ricochet/scene/gas_part.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/rigid_part.h>
#include <ricochet/scene/solid_part.h>
#include <ricochet/scene/stepper.h>

#include <chrono>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * One study. The constructor reads and validates the whole parameter file
 * (no work is done on bad input) and creates only the parts the study
 * needs: particles (SolidPart), gas (GasPart) and, when both are there,
 * their coupling (CouplingPart), and the Stepper that advances them (a
 * solid step for particles alone, a gas step for gas alone, a coupled
 * step: one gas step, the solid subcycling through it). run() is the one
 * time loop of every study and knows no scene kind; the output
 * layer writes step, time and dt and lets every part add its columns, its
 * fields and its summary entries; a failure of any part writes the failed
 * state of all of them.
 */
template <int dim> class Scene
{
public:
  /// `input_file`: the parameter file prm was read from (checkpoints copy
  /// it); `restart`: a checkpoint directory to continue from (empty: start
  /// at t = 0).
  Scene (MPI_Comm                  comm,
         dealii::ParameterHandler &prm,
         const InputLayout        &layout,
         const std::string        &input_file = "",
         const std::string        &restart    = "");

  ~Scene ();

  /// How run () ended.
  enum class Outcome
  {
    finished, ///< at the End time
    stopped   ///< by a signal, after writing a checkpoint
  };

  /// Runs the study; writes summary.json, timeseries.csv and fields.
  Outcome
  run ();

  /// What `ricochet --check` says of the scene beyond its validity: the
  /// finite-element particles' predicted contacts, their sizing and
  /// warnings (SolidPart::check_report).
  void
  check_report (std::ostream &out) const;

private:
  /// Builds, sets up and starts every part, creates the output directory
  /// and the time series; on a restart, reads the checkpoint.
  void
  prepare (std::ostream &log);
  /// Writes or reads the scene's state and every part's.
  void
  checkpoint (CheckpointArchive &archive);
  /// One time-series row after a step of size dt (every part adds its
  /// values).
  void
  write_row (double dt);
  /// Every part's fields, as output number field_index.
  void
  write_fields ();
  /// The failed state: a row, the fields, the parts' failure files and
  /// failure.txt with the message (collective; the caller throws).
  void
  write_failure (const std::string &message, double dt, std::ostream &log);
  std::string
  collapse_message (double dt) const;
  /// summary.json and the closing report.
  void
  finish (std::ostream                                &log,
          unsigned long                                n_loop,
          const std::chrono::steady_clock::time_point &wall_start);

  MPI_Comm                           comm;
  SimulationParameters               simulation;
  std::unique_ptr<SolidPart<dim>>    solid;
  std::unique_ptr<GasPart<dim>>      gas;
  std::unique_ptr<CouplingPart<dim>> coupling;
  /// Rigid particles (Particles/Model = rigid, 3D): in place of solid.
  std::unique_ptr<RigidPart> rigid;
  /// Rigid particles in the gas: the point-particle coupling.
  std::unique_ptr<PointParticlePart> point_particles;
  /// The parts present, in the order solid, gas, coupling.
  std::vector<ScenePart *>          parts;
  std::unique_ptr<Stepper>          stepper;
  std::unique_ptr<TimeSeriesWriter> series;
  TimeSeriesRow                     row;
  unsigned int                      field_index = 0;
  /// Loop steps taken (a restart goes on counting).
  unsigned long loop_steps = 0;
  /// The simulated time of the next field output by time.
  double next_field_time = 0;
  /// Checkpoints (null where the scene has none; see its constructor).
  std::unique_ptr<Checkpointer> checkpointer;
  /// The checkpoint a restart continues from (empty directory: none).
  CheckpointInfo restart_from;
};
} // namespace ricochet

#endif
