#ifndef ricochet_scene_solid_part_h
#define ricochet_scene_solid_part_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>

#include <ricochet/contact/contact_sizing.h>
#include <ricochet/contact/contact_types.h>
#include <ricochet/contact/penalty_contact.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/heat/particle_heat.h>
#include <ricochet/material/solid_material.h>
#include <ricochet/postprocess/contact_statistics.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene_part.h>
#include <ricochet/solid/explicit_solid.h>
#include <ricochet/solid/mixed_fidelity.h>
#include <ricochet/solid/step_control.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * The particles of a study: their input (materials, particles, walls,
 * contact; read and checked in the constructor, before any work), the FE
 * solid with its contact, the solid's time-step policy and energy-creation
 * monitor (solid/step_control.h), the collision statistics and the
 * particles' output (columns p<i>_..., totals, contact forces; summary
 * entries per particle and per contact pair).
 */
template <int dim> class SolidPart : public ScenePart
{
public:
  SolidPart (MPI_Comm                    comm,
             dealii::ParameterHandler   &prm,
             const InputLayout          &layout,
             const SimulationParameters &simulation);

  const std::vector<ParticleDescription<dim>> &
  particles () const
  {
    return descriptions;
  }
  /// Density of every particle's material.
  std::vector<double>
  densities () const;

  /// The contact sizing's lines ('auto' entries) and the warnings from the
  /// predicted contacts: a pair closing faster than the stability sweep's
  /// range (doc/trade-study.md) relative to the softer body's bar-wave
  /// speed. start () logs the same.
  void
  check_report (std::ostream &out) const;

  /// Particles that are finite-element bodies now (all without mixed
  /// fidelity).
  unsigned int
  n_deformable () const;

  /// Builds the solid and its contact; setup() follows (after a coupling
  /// registered with the solid).
  void
  build () override;
  void
  setup () override;
  /// After setup(): the time step, the opening lines on `log` (in a
  /// coupled scene the step count is the gas's to say), the initial states
  /// and energy.
  void
  start (std::ostream &log) override;

  ExplicitSolid<dim> &
  solid ()
  {
    return *model;
  }
  const ExplicitSolid<dim> &
  solid () const
  {
    return *model;
  }

  /// The solid step to take next (SolidStepControl).
  double
  next_step (std::ostream &log)
  {
    return step_control->next_step (*model, log);
  }
  /// After every solid step: books its contact forces and updates the
  /// particles' heat when due.
  void
  after_step (double step);
  /// Mixed fidelity: switches particles between rigid and finite-element
  /// bodies after the step just taken (nothing without Mixed fidelity).
  void
  update_fidelity (double step, std::ostream &log)
  {
    if (fidelity)
      fidelity->update (*model, step, log);
  }

  /// Heat/Enabled (read in the constructor).
  bool
  heat_enabled () const
  {
    return heat_parameters.enabled;
  }
  /// The particles' temperature (null without Heat/Enabled; after build).
  ParticleHeat<dim> *
  particle_heat ()
  {
    return heat.get ();
  }
  /// Wall time of the heat's updates on this rank [s] (0 without heat).
  double
  heat_seconds () const
  {
    return heat ? heat->wall_seconds () : 0.;
  }
  /// The particles' temperatures of the last row (empty without heat).
  const std::vector<typename ParticleHeat<dim>::ParticleTemperature> &
  temperatures () const
  {
    return current_temperatures;
  }

  /// The particle states of the last row.
  const std::vector<ParticleState<dim>> &
  states () const
  {
    return current_states;
  }
  double
  initial_energy () const
  {
    return energy_at_start;
  }
  /// The scheme created energy (set by the last row; EnergyCreationMonitor).
  bool
  unstable () const
  {
    return monitor->unstable ();
  }
  const std::string &
  instability () const
  {
    return monitor->message ();
  }

  void
  add_row (TimeSeriesRow &row) override;
  /// The particles' states and the energy-creation monitor, before a
  /// row.
  void
  sample () override;
  void
  write_fields (const std::string &directory, unsigned int index) override;
  double
  field_values () const override;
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
  /// Books the contact forces of the solid step just taken.
  void
  sample_contact (double step);
  /// Fails unless every particle is a body of revolution about the x axis
  /// moving along it (axisymmetric scenes).
  void
  check_axisymmetric_particles () const;
  /// (kinetic + internal + contact - initial) / initial energy.
  double
  energy_balance_error () const;
  /// FE mass (and for balls moment of inertia) of every particle against
  /// the body it models, relative; prints the largest of each.
  void
  report_body_errors (std::ostream &log);
  bool
  has_pairs () const
  {
    return contact_parameters.particle_contact && descriptions.size () > 1;
  }

  /// Particles in gas (the coupling opens the run and counts its steps).
  bool                                    coupled = false;
  MPI_Comm                                comm;
  SimulationParameters                    simulation;
  typename ExplicitSolid<dim>::Parameters solid_parameters;
  std::vector<ParticleDescription<dim>>   descriptions;
  std::vector<SolidMaterial>              materials;
  ContactParameters                       contact_parameters;
  std::vector<RigidWall<dim>>             walls;
  /// What size_contact_zones said of the 'auto' entries (start () logs it).
  std::string contact_sizing_log;
  std::string contact_warnings;
  /// Each particle's largest predicted contact, and how many surface
  /// elements its contact radius spans on the mesh (start ()).
  std::vector<PredictedContact<dim>>  predicted;
  std::vector<double>                 contact_resolution;
  std::unique_ptr<ExplicitSolid<dim>> model;
  /// Walls and particle pairs (null without either): a load of model.
  std::shared_ptr<PenaltyContact<dim>>    contact;
  typename MixedFidelity<dim>::Parameters fidelity_parameters;
  std::unique_ptr<MixedFidelity<dim>>     fidelity;

  /// The particles' temperature (null without Heat/Enabled).
  typename ParticleHeat<dim>::Parameters heat_parameters;
  std::unique_ptr<ParticleHeat<dim>>     heat;
  std::vector<typename ParticleHeat<dim>::ParticleTemperature>
                      current_temperatures;
  std::vector<double> peak_temperature;
  double              max_heat_balance_error = 0;
  /// (heat content - plastic, friction and surface heat) / the heat put
  /// in, the particles summed (last sample); see its definition for the
  /// floor of the scale.
  double
  heat_balance_error () const;

  TimeStepReport<dim>                       step_report;
  std::optional<SolidStepControl<dim>>      step_control;
  std::optional<EnergyCreationMonitor<dim>> monitor;
  double                                    energy_at_start = 0;
  double                                    filter_time     = 0;
  std::vector<ParticleState<dim>>           initial_states, current_states;
  std::vector<double>                       mass_error, inertia_error;
  double                                    max_energy_error = 0;
  /// Particle-wall pairs [particle * n_walls + wall] and particle pairs
  /// p < q [p * n + q].
  std::unique_ptr<ContactStatistics<dim>>     wall_statistics;
  std::unique_ptr<ContactStatistics<dim>>     pair_statistics;
  std::vector<std::pair<double, std::string>> pvd;
  /// The HDF5 outputs' XDMF time collection (Field output format hdf5).
  std::vector<dealii::XDMFEntry> xdmf;
};
} // namespace ricochet

#endif
