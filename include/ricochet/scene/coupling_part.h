#ifndef ricochet_scene_coupling_part_h
#define ricochet_scene_coupling_part_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/scene/gas_part.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene_part.h>
#include <ricochet/scene/solid_part.h>

#include <functional>
#include <memory>

namespace ricochet
{
/**
 * The coupling of a study with particles in the gas: its input (subsection
 * Coupling, and the checks that the particles and the gas fit each other,
 * before any work), the ParticleGasCoupling that advances both, and its
 * output: subcycles per gas step, the work exchanged, the transfer's and
 * the whole scene's energy balance (gas + particles + what left through the
 * channel's sides), the gas loads on every particle as the transfer applied
 * them and as the gas integrated them, the added-mass ratio and the cost
 * split of the coupled step.
 */
template <int dim> class CouplingPart : public ScenePart
{
public:
  CouplingPart (MPI_Comm                    comm,
                dealii::ParameterHandler   &prm,
                const SimulationParameters &simulation,
                SolidPart<dim>             &solid,
                GasPart<dim>               &gas);

  /// Registers the coupling with the built solid and gas (before their
  /// setup()).
  void
  build () override;
  /// The maps (after both setup()s); fails with ExcInputError naming what
  /// does not fit.
  void
  setup () override;
  /// The energy at the start, the opening line on `log`.
  void
  start (std::ostream &log) override;

  /// Coupling/Hold time > 0 (after setup(), before the parts' start()):
  /// runs the gas with the particles held in place for the hold time,
  /// writes its rows to hold.csv (every Simulation/Time series interval
  /// gas steps), keeps the loads on the holes for the summary and
  /// releases the particles (ParticleGasCoupling::hold_step, release).
  void
  hold (std::ostream &log, const std::string &directory, unsigned int interval);

  /// One gas step of at most max_dt with the solid subcycling at
  /// solid_step (ParticleGasCoupling::advance); returns the step taken.
  double
  advance (double                                max_dt,
           double                                solid_step,
           const std::function<void (double h)> &after_solid_step);

  void
  add_row (TimeSeriesRow &row) override;
  void
  write_fields (const std::string &, unsigned int) override
  {
  }
  void
  add_summary (Summary &summary) const override;
  void
  report (std::ostream &out) const override;
  std::string
  checkpoint_limitation () const override
  {
    return "";
  }
  void
  checkpoint (CheckpointArchive &archive) override;

private:
  /// (gas + particles + what the gas gave away through the channel's sides
  /// - the start) / the start.
  double
  total_energy_balance_error () const;
  /// The hold's loads in the summary (hold_*).
  void
  add_hold_summary (Summary &summary) const;

  MPI_Comm                                      comm;
  typename ParticleGasCoupling<dim>::Parameters coupling_parameters;
  SolidPart<dim>                               &solid;
  GasPart<dim>                                 &gas;
  std::unique_ptr<ParticleGasCoupling<dim>>     coupling;
  double                                        initial_energy    = 0;
  double                                        max_total_balance = 0;
  double                                        max_added_mass    = 0;
  /// Gas/Boundary hole/Wall temperature = particle: the conjugate heat
  /// exchange, and the largest relative mismatch of its interface.
  bool   conjugate                = false;
  double max_interface_heat_error = 0;
  /// Gas steps shortened by the added-mass limit.
  unsigned long added_mass_steps = 0;
  /// The hold: its gas steps, and per gas step its time and the loads on
  /// each hole (hole_load: force, then moment).
  unsigned long                                 hold_steps = 0;
  std::vector<double>                           hold_times;
  std::vector<std::vector<std::vector<double>>> hold_loads;
};
} // namespace ricochet

#endif
