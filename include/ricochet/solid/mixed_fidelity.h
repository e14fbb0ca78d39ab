#ifndef ricochet_solid_mixed_fidelity_h
#define ricochet_solid_mixed_fidelity_h

#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Mixed fidelity (issue 33 item 4, doc/mixed-fidelity.md): a finite-element
 * particle moves as a rigid body while nothing is near it, and as a
 * finite-element body from the moment another particle or a wall comes
 * within the switch gap until it has separated again and its vibration
 * has settled. A rigid particle costs one pass over its nodes per step
 * instead of the internal-force kernel over its cells.
 *
 * Switching. After every step, each particle's bounding sphere (of its
 * current nodes, about its last centroid) is compared with every other
 * particle's and every wall; a pair whose gap
 * is below the switch gap g_s = max(Switch gap, Lead steps x dt x closing
 * speed) makes both finite-element bodies (the closing speed is the larger
 * of the approach of the centroids along the line between them and the
 * rate at which the gap shrank over the last step, which sees rotation
 * too). The spheres' gap is a lower bound of the true one (exact for
 * balls), so the switch is never late. A finite-element particle
 * whose gaps are all above 2 g_s (and above zero: nothing touches it) becomes
 * rigid once its vibration energy, the kinetic energy of its motion relative to
 * the rigid field plus its strain energy, is at most `Vibration energy
 * fraction` of the largest kinetic energy it had as a finite-element body
 * (tested every `Check interval` steps).
 *
 * Transfer. To rigid (ExplicitSolid::freeze): the rigid field of the lumped
 * masses with the particle's momentum and angular momentum (exact); its
 * shape, stresses and plastic strains are kept as they are; the kinetic
 * energy of the deformation is discarded and booked. Back
 * (ExplicitSolid::thaw): the nodes already follow the rigid motion, the kept
 * stresses are turned with the body and its internal forces at that state
 * become the step's force, so nothing jumps.
 */
template <int dim> class MixedFidelity
{
public:
  struct Parameters
  {
    bool         enabled            = false;
    double       switch_gap         = 0;
    unsigned int lead_steps         = 20;
    double       vibration_fraction = 0.05;
    unsigned int check_interval     = 10;

    static void
    declare_parameters (dealii::ParameterHandler &prm);
    void
    parse_parameters (dealii::ParameterHandler &prm);
  };

  /// A plane wall the particles must not reach as rigid bodies: point (at
  /// t = 0), outward normal (into the particles' side) and velocity.
  struct Plane
  {
    dealii::Point<dim>     point;
    dealii::Tensor<1, dim> normal, velocity;
  };

  MixedFidelity (const Parameters &parameters, const std::vector<Plane> &walls);

  /**
   * Switches particles (collective): call once after ExplicitSolid::setup
   * (particles far from everything start rigid) and after every step, with
   * the step just taken.
   */
  void
  update (ExplicitSolid<dim> &solid, double dt, std::ostream &log);

  unsigned long
  switches_to_deformable () const
  {
    return to_deformable;
  }
  unsigned long
  switches_to_rigid () const
  {
    return to_rigid;
  }
  /// Particle-steps taken as finite-element bodies over all particle-steps
  /// (the share of the kernel's work that is left).
  double
  deformable_fraction () const;

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  Parameters         parameters;
  std::vector<Plane> walls;
  /// Per update: within the switch gap of something; within twice that
  /// (or touching), so not yet allowed back to rigid; what switched it.
  std::vector<unsigned char>       need, near;
  std::vector<std::string>         cause;
  std::vector<BoundingSphere<dim>> spheres;
  std::vector<double>              mass, largest_energy;
  /// Gaps at the last update, pairs [p * n + q] and walls [n * n + p *
  /// n_walls + w]; negative infinity before the first.
  std::vector<double> last_gap;
  double              last_time         = 0;
  unsigned int        steps_since_check = 0;
  unsigned long       to_deformable = 0, to_rigid = 0;
  double              deformable_steps = 0, particle_steps = 0;
};
} // namespace ricochet

#endif
