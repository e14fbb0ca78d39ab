#ifndef ricochet_scene_point_particle_part_h
#define ricochet_scene_point_particle_part_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/coupling/point_particle_coupling.h>
#include <ricochet/scene/gas_part.h>
#include <ricochet/scene/rigid_part.h>
#include <ricochet/scene/scene_part.h>

#include <memory>

namespace ricochet
{
/**
 * Rigid particles in the gas as point particles (issue 32): the coupling
 * (PointParticleCoupling) and its output: what the gas gave the particles
 * (drag_momentum_x.., drag_work), the momentum and energy of gas and
 * particles together (mixture_momentum_x.., mixture_energy: conserved but
 * for the boundaries' and gravity's share), the particles outside the
 * gas, the smallest voidage, the largest particle Reynolds and Mach
 * numbers.
 */
class PointParticlePart : public ScenePart
{
public:
  /// `parameters`: subsection Point particles, read before the parts
  /// (its Gas walls go to the rigid part).
  PointParticlePart (MPI_Comm                       comm,
                     const PointParticleParameters &parameters,
                     RigidPart                     &rigid,
                     GasPart<3>                    &gas);

  PointParticleCoupling &
  coupling ()
  {
    return *model;
  }

  /// Asks the gas to keep its state for the particles (before its setup).
  void
  build () override;
  /// After the gas's and the particles' set-up: the first forces.
  void
  setup () override;
  void
  start (std::ostream &log) override;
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
    return "rigid point particles in the gas have no checkpoint yet";
  }

private:
  MPI_Comm                               comm;
  PointParticleParameters                parameters;
  RigidPart                             &rigid;
  GasPart<3>                            &gas;
  std::unique_ptr<PointParticleCoupling> model;
  double       max_reynolds = 0, max_mach = 0, min_voidage = 1;
  unsigned int max_outside = 0;
};
} // namespace ricochet

#endif
