#ifndef ricochet_solid_step_control_h
#define ricochet_solid_step_control_h

#include <ricochet/solid/explicit_solid.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * The solid's time-step policy: the step starts at the safety factor times
 * the critical step of the undeformed mesh and follows the deformed mesh
 * (compressed cells shorten the critical step), re-evaluated every
 * `update_interval` solid steps (0: never). Hysteresis: the initial step is
 * kept until the deformed mesh needs at least 5 % less, so that mildly
 * deformed studies run at one step.
 */
template <int dim> class SolidStepControl
{
public:
  SolidStepControl (double       initial_step,
                    double       safety_factor,
                    unsigned int update_interval);

  /// The step to take next; says on `log` when it changed by more than 10 %
  /// since the last time it said so.
  double
  next_step (const ExplicitSolid<dim> &solid, std::ostream &log);

  double
  initial_step () const
  {
    return initial;
  }
  /// The step next_step() returned last.
  double
  current_step () const
  {
    return current;
  }
  /// Smallest step next_step() returned.
  double
  min_step () const
  {
    return smallest;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  double        initial, safety_factor;
  unsigned int  update_interval;
  double        current, smallest, reported;
  unsigned long next_update;
};

/**
 * Detects a solid scheme that creates energy (typically contact chatter or
 * cells crushed below the stable step). The mechanical energy as a state
 * function (kinetic + elastic strain energy of the current stresses +
 * penalty springs) plus what was dissipated (plastic, friction, damping)
 * minus the work of moving walls and external loads, against the initial
 * energy. The work-integral energy balance closes even when the scheme is
 * unstable; this does not. More than 5 % of the initial energy created is
 * an instability.
 */
template <int dim> class EnergyCreationMonitor
{
public:
  explicit EnergyCreationMonitor (double initial_energy);

  /// Books the particle states at solid step `step`, time `time`.
  void
  update (const std::vector<ParticleState<dim>> &states,
          unsigned long                          step,
          double                                 time);

  bool
  unstable () const
  {
    return !instability.empty ();
  }
  /// What happened and what to change (empty while stable).
  const std::string &
  message () const
  {
    return instability;
  }
  /// Largest energy created, relative to the initial energy (0 when the
  /// initial energy is zero).
  double
  max_relative_creation () const
  {
    return initial_energy > 0 ? max_created / initial_energy : 0.;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  double      initial_energy;
  double      max_created = 0;
  std::string instability;
};
} // namespace ricochet

#endif
