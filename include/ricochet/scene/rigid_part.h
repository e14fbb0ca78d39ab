#ifndef ricochet_scene_rigid_part_h
#define ricochet_scene_rigid_part_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/dem/rigid_particle_parameters.h>
#include <ricochet/dem/rigid_particles.h>
#include <ricochet/postprocess/contact_statistics.h>
#include <ricochet/scene/input.h>
#include <ricochet/scene/scene_part.h>

#include <memory>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * The particles of a study as rigid bodies (Particles/Model = rigid,
 * issue 31): the same Particles, Materials and Contact subsections as the
 * finite element tier, plus subsection 'Rigid particles', read and
 * checked in the constructor. Its rows and summary use the finite element
 * tier's names where the quantity exists in both (p0_vx, pair0_1_peak_
 * normal_force, pair0_1_contact_duration, p0_rebound_ratio, ...), so a
 * study compares the tiers column by column; the rigid tier adds
 * pair<p>_<q>_max_overlap and _permanent_overlap (Thornton), the contact
 * count and the energy the contacts dissipated. The ranks share the
 * particles as Rigid particles/Decomposition says; rank 0 writes.
 */
class RigidPart : public ScenePart
{
public:
  /// `extra_walls`: planes beyond Contact's walls (the gas domain's
  /// walls in a gas), which take Contact's friction.
  RigidPart (MPI_Comm                            comm,
             dealii::ParameterHandler           &prm,
             const InputLayout                  &layout,
             const SimulationParameters         &simulation,
             const std::vector<dem::RigidPlane> &extra_walls = {},
             bool                                in_gas      = false);

  dem::RigidParticles &
  particles ()
  {
    return *model;
  }
  /// Books the contact forces of the step just taken (size dt).
  void
  sample_contact (double dt);

  void
  build () override;
  void
  setup () override
  {
  }
  void
  start (std::ostream &log) override;
  void
  add_row (TimeSeriesRow &row) override;
  void
  write_fields (const std::string &directory, unsigned int index) override;
  void
  add_summary (Summary &summary) const override;
  void
  report (std::ostream &out) const override;
  std::string
  checkpoint_limitation () const override
  {
    return "rigid particles (Particles/Model = rigid) have no checkpoint yet";
  }

  /// Whether rows and the summary list every particle and pair.
  bool
  per_particle () const
  {
    return bodies.size () <= parameters.settings.pair_statistics_limit;
  }

private:
  /// Kinetic + stored + potential energy now.
  double
  total_energy () const;

  MPI_Comm                              comm;
  SimulationParameters                  simulation;
  dem::RigidParticleParameters          parameters;
  std::vector<dem::RigidBodyInput>      bodies;
  std::vector<dem::RigidMaterial>       materials;
  std::vector<std::string>              material_of;
  std::vector<dem::RigidPlane>          walls;
  std::unique_ptr<dem::RigidParticles>  model;
  double                                energy_at_start = 0;
  std::unique_ptr<ContactStatistics<3>> pair_statistics, wall_statistics;
};
} // namespace ricochet

#endif
