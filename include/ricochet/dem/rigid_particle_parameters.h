#ifndef ricochet_dem_rigid_particle_parameters_h
#define ricochet_dem_rigid_particle_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <ricochet/dem/rigid_particles.h>

namespace ricochet::dem
{
/**
 * Subsection 'Rigid particles': the contact laws and the time step of
 * the rigid tier (Particles/Model = rigid). The friction coefficients are
 * Contact's (Static friction, Dynamic friction, and each wall's own), so
 * that one .prm serves both tiers.
 */
struct RigidParticleParameters
{
  RigidContactSettings settings;
  /// Hertz's law: the coefficient of restitution the damping gives.
  double restitution = 1;
  /// Thornton's law: p_y = factor x the material's initial yield stress.
  double yield_pressure_factor = 1.6;
  /// Decomposition: automatic is resolved by the scene (spatial on more
  /// than one rank without a gas and with more particles than the Pair
  /// statistics limit).
  enum class DecompositionChoice
  {
    automatic,
    replicated,
    spatial
  };
  DecompositionChoice decomposition = DecompositionChoice::automatic;

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  /// Reads the subsection; the friction coefficients come from Contact.
  void
  parse_parameters (dealii::ParameterHandler &prm,
                    double                    static_friction,
                    double                    dynamic_friction);
};
} // namespace ricochet::dem

#endif
