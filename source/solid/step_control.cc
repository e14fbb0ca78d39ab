#include <ricochet/solid/step_control.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ricochet
{
template <int dim>
SolidStepControl<dim>::SolidStepControl (const double       initial_step,
                                         const double       safety_factor,
                                         const unsigned int update_interval)
    : initial (initial_step), safety_factor (safety_factor),
      update_interval (update_interval), current (initial_step),
      smallest (initial_step), reported (initial_step),
      next_update (update_interval)
{
}

template <int dim>
double
SolidStepControl<dim>::next_step (const ExplicitSolid<dim> &solid,
                                  std::ostream             &log)
{
  if (update_interval == 0 || solid.n_steps () < next_update)
    return current;
  next_update            = solid.n_steps () + update_interval;
  const double candidate = safety_factor * solid.current_critical_step ();
  current                = candidate < 0.95 * initial ? candidate : initial;
  smallest               = std::min (smallest, current);
  if (std::abs (current - reported) > 0.1 * reported)
  {
    log << "  step " << solid.n_steps () << ", t = " << solid.time ()
        << " s: time step " << current << " s (" << current / initial
        << " of the initial one; deformed cells)" << std::endl;
    reported = current;
  }
  return current;
}

template <int dim>
EnergyCreationMonitor<dim>::EnergyCreationMonitor (const double initial_energy)
    : initial_energy (initial_energy)
{
}

template <int dim>
void
EnergyCreationMonitor<dim>::update (
    const std::vector<ParticleState<dim>> &states,
    const unsigned long                    step,
    const double                           time)
{
  double created = -initial_energy;
  for (const auto &s : states)
    created += s.kinetic_energy + s.strain_energy + s.contact_stored +
               s.plastic_work + s.friction_work + s.damping_work +
               s.contact_damping_work - s.wall_work - s.external_work;
  max_created = std::max (max_created, created);
  if (unstable () || initial_energy <= 0 || created <= 0.05 * initial_energy)
    return;
  std::ostringstream out;
  out << "the solution became unstable at step " << step << ", t = " << time
      << " s: the scheme created " << created / initial_energy
      << " of the initial energy (kinetic + strain + penalty + "
         "dissipated energy exceeds what was there). Reduce 'Time "
         "step safety factor' (subsection Solid), e.g. to 0.4, and "
         "keep 'Time step update interval' above 0.";
  instability = out.str ();
}

template class SolidStepControl<2>;
template class SolidStepControl<3>;
template class EnergyCreationMonitor<2>;
template class EnergyCreationMonitor<3>;
} // namespace ricochet
