#ifndef ricochet_scene_scene_h
#define ricochet_scene_scene_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/scene/coupling_part.h>
#include <ricochet/scene/gas_part.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/solid_part.h>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * One study. The constructor reads and validates the whole parameter file
 * (no work is done on bad input) and creates only the parts the study
 * needs: particles (SolidPart), gas (GasPart) and, when both are there,
 * their coupling (CouplingPart). run() is the one time loop of every study:
 * one step is a solid step (particles alone), a gas step (gas alone) or a
 * coupled step (one gas step, the solid subcycling through it); the output
 * layer writes step, time and dt and lets every part add its columns, its
 * fields and its summary entries; a failure of any part writes the failed
 * state of all of them.
 */
template <int dim> class Scene
{
public:
  Scene (MPI_Comm                  comm,
         dealii::ParameterHandler &prm,
         const InputLayout        &layout);

  /// Runs the study; writes summary.json, timeseries.csv and fields.
  void
  run ();

private:
  /// Time and step count of the study (the solid's when there are
  /// particles: in a coupled scene the gas steps are the loop's).
  double
  time () const;
  unsigned long
  n_steps () const;
  std::vector<ScenePart *>
  parts () const;

  MPI_Comm                           comm;
  SimulationParameters               simulation;
  std::unique_ptr<SolidPart<dim>>    solid;
  std::unique_ptr<GasPart<dim>>      gas;
  std::unique_ptr<CouplingPart<dim>> coupling;
};
} // namespace ricochet

#endif
