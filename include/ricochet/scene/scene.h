#ifndef ricochet_scene_scene_h
#define ricochet_scene_scene_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/postprocess/output_writers.h>
#include <ricochet/scene/input.h>
#include <ricochet/solid/explicit_solid.h>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * One study: reads and validates the whole parameter file in the
 * constructor (no work is done on bad input), builds the modules the scene
 * needs and runs the time loop in run(): the particles alone, or (Gas/Model
 * not none) the particles in the gas, coupled by ParticleGasCoupling: one
 * gas step, the solid subcycling through it.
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

  /// Access for tests that drive a scene directly.
  ExplicitSolid<dim> &
  solid_model ()
  {
    return *solid;
  }

private:
  std::vector<std::string>
  time_series_columns () const;
  /// Fails unless every particle is a body of revolution about the x axis
  /// moving along it (axisymmetric scenes).
  void
  check_axisymmetric_particles () const;
  std::vector<double>
  time_series_row (const std::vector<ParticleState<dim>> &states,
                   double                                 dt) const;
  /// (kinetic + internal + contact - initial) / initial energy.
  double
  energy_balance_error (const std::vector<ParticleState<dim>> &states) const;
  /// Coupled scenes: initial energy of particles and gas, and the
  /// relative error of the total energy (gas + particles + the work the
  /// gas gave away through the channel's sides).
  double
  total_initial_energy () const;
  double
  total_energy_balance_error (
      const std::vector<ParticleState<dim>> &states) const;
  /// FE mass (and for balls moment of inertia) of every particle against
  /// the body it models, relative; prints the largest of each.
  void
  report_body_errors (const std::vector<ParticleState<dim>> &states,
                      std::vector<double>                   &mass_error,
                      std::vector<double> &inertia_error) const;

  MPI_Comm                                comm;
  dealii::ConditionalOStream              pcout;
  SimulationParameters                    simulation;
  typename ExplicitSolid<dim>::Parameters solid_parameters;
  std::vector<ParticleDescription<dim>>   particles;
  std::vector<SolidMaterial>              particle_materials;
  ContactParameters                       contact_parameters;
  std::vector<RigidWall<dim>>             walls;
  std::unique_ptr<ExplicitSolid<dim>>     solid;
  double                                  initial_energy = 0;
  /// Coupled scenes: the gas and the coupling.
  bool                                          coupled = false;
  typename CompressibleFV<dim>::Parameters      gas_parameters;
  typename ParticleGasCoupling<dim>::Parameters coupling_parameters;
  std::unique_ptr<CompressibleFV<dim>>          gas;
  std::unique_ptr<ParticleGasCoupling<dim>>     coupling;
  /// Gas energy at t = 0 (coupled scenes).
  double initial_gas_energy = 0, initial_gas_mass = 0;
};
} // namespace ricochet

#endif
