#ifndef ricochet_scene_stepper_h
#define ricochet_scene_stepper_h

#include <ricochet/scene/coupling_part.h>
#include <ricochet/scene/gas_part.h>
#include <ricochet/scene/point_particle_part.h>
#include <ricochet/scene/rigid_part.h>
#include <ricochet/scene/solid_part.h>

#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

namespace ricochet
{
/**
 * How a scene advances in time, chosen once when the scene is built
 * (issue 30, item 4): particles alone, gas alone, or both coupled; a new
 * kind of scene (rigid particles, point-particle gas coupling) adds a
 * stepper, not a branch of Scene::run. Scene::run keeps "when" (rows,
 * fields, the end, failures); a stepper does "what" one step is, in the
 * spirit of Lethe's SimulationControl.
 */
class Stepper
{
public:
  virtual ~Stepper () = default;

  /// The scene's time and step count (the solid's when there are
  /// particles: in a coupled scene the gas steps are the loop's).
  virtual double
  time () const = 0;
  virtual unsigned long
  n_steps () const = 0;

  /// Whether a time-series row will follow a step that ends at time t.
  using RowDue = std::function<bool (double t)>;

  /// One step of at most max_dt (the time left to the end); returns the
  /// step taken. Throws ExcSolverFailure when a part fails; step_tried()
  /// then says what step it was attempting.
  virtual double
  advance (double max_dt, const RowDue &row_due, std::ostream &log) = 0;

  /// The step the last advance() attempted (for the failure row).
  double
  step_tried () const
  {
    return tried;
  }

  /// A failure the step's checks found (the solid's energy monitor), the
  /// message; none: the state is sound.
  virtual std::optional<std::string>
  instability () const
  {
    return std::nullopt;
  }

  /// Output after the last step (beside the parts' own).
  virtual void
  finish (const std::string & /*directory*/) const
  {
  }

protected:
  double tried = 0;
};

/// Particles alone: one explicit solid step. (The scene's time, step count
/// and checks are the solid's, also in a coupled scene.)
template <int dim> class SolidStepper : public Stepper
{
public:
  explicit SolidStepper (SolidPart<dim> &solid) : solid (solid) {}
  double
  time () const override;
  unsigned long
  n_steps () const override;
  double
  advance (double max_dt, const RowDue &row_due, std::ostream &log) override;
  std::optional<std::string>
  instability () const override;

protected:
  SolidPart<dim> &solid;
};

/// Gas alone: one Runge–Kutta step of the gas; cells.csv at the end.
template <int dim> class GasStepper : public Stepper
{
public:
  explicit GasStepper (GasPart<dim> &gas) : gas (gas) {}
  double
  time () const override;
  unsigned long
  n_steps () const override;
  double
  advance (double max_dt, const RowDue &row_due, std::ostream &log) override;
  void
  finish (const std::string &directory) const override;

private:
  GasPart<dim> &gas;
};

/// Particles in gas: one gas step with the solid subcycling through it
/// (ParticleGasCoupling::advance); time, steps and checks as the solid's.
template <int dim> class CoupledStepper : public SolidStepper<dim>
{
public:
  CoupledStepper (SolidPart<dim>    &solid,
                  GasPart<dim>      &gas,
                  CouplingPart<dim> &coupling)
      : SolidStepper<dim> (solid), gas (gas), coupling (coupling)
  {
  }
  double
  advance (double                          max_dt,
           const typename Stepper::RowDue &row_due,
           std::ostream                   &log) override;

private:
  GasPart<dim>      &gas;
  CouplingPart<dim> &coupling;
};

/// Rigid particles: one step of the discrete element method, of the
/// size their contacts and speeds allow (RigidParticles::stable_step).
class RigidStepper : public Stepper
{
public:
  explicit RigidStepper (RigidPart &rigid) : rigid (rigid) {}
  double
  time () const override;
  unsigned long
  n_steps () const override;
  double
  advance (double max_dt, const RowDue &row_due, std::ostream &log) override;

protected:
  RigidPart &rigid;
};

/// Rigid particles in the gas as point particles (issue 32): the
/// particles step through the gas's next step (its CFL step) with their
/// own steps, no larger than the drag allows, in the gas state of the
/// step's start; their kicks' reaction then enters that gas step.
class RigidGasStepper : public RigidStepper
{
public:
  RigidGasStepper (RigidPart &rigid, GasPart<3> &gas, PointParticlePart &point)
      : RigidStepper (rigid), gas (gas), point (point)
  {
  }
  /// The gas's time: the particles are ahead of it by at most the part
  /// of a planned gas step that the gas did not take.
  double
  time () const override;
  double
  advance (double max_dt, const RowDue &row_due, std::ostream &log) override;
  /// cells.csv at the end (the gas's state).
  void
  finish (const std::string &directory) const override
  {
    gas.write_cells (directory);
  }

private:
  GasPart<3>        &gas;
  PointParticlePart &point;
};

/// The stepper for the parts a scene has (solid and/or gas; coupling
/// when both).
template <int dim>
std::unique_ptr<Stepper>
make_stepper (SolidPart<dim>    *solid,
              GasPart<dim>      *gas,
              CouplingPart<dim> *coupling);
} // namespace ricochet

#endif
