#include <ricochet/base/exceptions.h>
#include <ricochet/scene/stepper.h>

#include <stdexcept>

namespace ricochet
{
double
RigidStepper::time () const
{
  return rigid.particles ().time ();
}

unsigned long
RigidStepper::n_steps () const
{
  return rigid.particles ().n_steps ();
}

double
RigidStepper::advance (const double max_dt,
                       const RowDue & /*row_due*/,
                       std::ostream & /*log*/)
{
  const double dt = std::min (rigid.particles ().stable_step (), max_dt);
  tried           = dt;
  try
  {
    rigid.particles ().advance (dt);
  }
  catch (const std::runtime_error &error)
  {
    AssertThrow (false, ExcSolverFailure (error.what ()));
  }
  rigid.sample_contact (dt);
  return dt;
}

double
RigidGasStepper::time () const
{
  return gas.gas ().time ();
}

double
RigidGasStepper::advance (const double max_dt,
                          const RowDue & /*row_due*/,
                          std::ostream &log)
{
  auto        &particles = rigid.particles ();
  auto        &coupling  = point.coupling ();
  const double gas_step  = std::min (gas.gas ().stable_step (), max_dt);
  tried                  = gas_step;
  // The particles may be ahead of the gas when its last step came out
  // shorter than planned; they stop at the end of this one.
  const double end = gas.gas ().time () + gas_step;
  try
  {
    const double drag_step = coupling.stable_step ();
    while (particles.time () < end - 1e-12 * gas_step)
    {
      const double h = std::min (
          {particles.stable_step (), drag_step, end - particles.time ()});
      tried = h;
      particles.advance (h);
      rigid.sample_contact (h);
    }
  }
  catch (const std::runtime_error &error)
  {
    AssertThrow (false, ExcSolverFailure (error.what ()));
  }
  const std::string failure = coupling.failure ();
  AssertThrow (failure.empty (), ExcSolverFailure (failure));
  coupling.flush ();
  const double dt = gas.gas ().advance (gas_step);
  gas.after_step (dt, log, dt >= max_dt);
  return dt;
}

template <int dim>
double
SolidStepper<dim>::time () const
{
  return solid.solid ().time ();
}

template <int dim>
unsigned long
SolidStepper<dim>::n_steps () const
{
  return solid.solid ().n_steps ();
}

template <int dim>
double
SolidStepper<dim>::advance (const double  max_dt,
                            const RowDue &row_due,
                            std::ostream &log)
{
  tried           = max_dt;
  const double dt = std::min (solid.next_step (log), max_dt);
  tried           = dt;
  // The row after this step evaluates the strain energy on current
  // volumes (a failure row in between uses the last ones).
  if (row_due (time () + dt))
    solid.solid ().record_deformation_next_step ();
  solid.solid ().step (dt);
  solid.after_step (dt);
  solid.update_fidelity (dt, log);
  return dt;
}

template <int dim>
std::optional<std::string>
SolidStepper<dim>::instability () const
{
  if (solid.unstable ())
    return solid.instability ();
  return std::nullopt;
}

template <int dim>
double
GasStepper<dim>::time () const
{
  return gas.gas ().time ();
}

template <int dim>
unsigned long
GasStepper<dim>::n_steps () const
{
  return gas.gas ().n_steps ();
}

template <int dim>
double
GasStepper<dim>::advance (const double max_dt,
                          const RowDue &,
                          std::ostream &log)
{
  tried           = max_dt;
  const double dt = gas.gas ().advance (max_dt);
  gas.after_step (dt, log, dt >= max_dt);
  return dt;
}

template <int dim>
void
GasStepper<dim>::finish (const std::string &directory) const
{
  gas.write_cells (directory);
}

template <int dim>
double
CoupledStepper<dim>::advance (const double                    max_dt,
                              const typename Stepper::RowDue &row_due,
                              std::ostream                   &log)
{
  auto &solid             = this->solid;
  auto &tried             = this->tried;
  tried                   = max_dt;
  const double solid_step = solid.next_step (log);
  // The step a failure inside advance() reports (the gas step is not
  // known until advance() returns; it holds subcycles of solid_step).
  tried = std::min (solid_step, max_dt);
  // The row after this step evaluates the strain energy on the volumes of
  // the step's first subcycle.
  if (row_due (this->time ()))
    solid.solid ().record_deformation_next_step ();
  const double dt = coupling.advance (
      max_dt, solid_step, [&solid] (const double h) { solid.after_step (h); });
  gas.after_step (dt, log, dt >= max_dt);
  return dt;
}

template <int dim>
std::unique_ptr<Stepper>
make_stepper (SolidPart<dim>    *solid,
              GasPart<dim>      *gas,
              CouplingPart<dim> *coupling)
{
  if (solid && gas)
  {
    Assert (coupling, dealii::ExcInternalError ());
    return std::make_unique<CoupledStepper<dim>> (*solid, *gas, *coupling);
  }
  if (solid)
    return std::make_unique<SolidStepper<dim>> (*solid);
  Assert (gas, dealii::ExcInternalError ());
  return std::make_unique<GasStepper<dim>> (*gas);
}

template class SolidStepper<2>;
template class SolidStepper<3>;
template class GasStepper<2>;
template class GasStepper<3>;
template class CoupledStepper<2>;
template class CoupledStepper<3>;
template std::unique_ptr<Stepper>
make_stepper (SolidPart<2> *, GasPart<2> *, CouplingPart<2> *);
template std::unique_ptr<Stepper>
make_stepper (SolidPart<3> *, GasPart<3> *, CouplingPart<3> *);
} // namespace ricochet
