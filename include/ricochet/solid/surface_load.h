#ifndef ricochet_solid_surface_load_h
#define ricochet_solid_surface_load_h

#include <deal.II/lac/la_parallel_vector.h>

#include <functional>
#include <utility>
#include <vector>

namespace ricochet
{
/**
 * Quadrature points on the particles' boundary faces, as flat arrays: the
 * solid builds them once from its mesh (total Lagrangian: shape values and
 * reference area weights never change).
 */
struct SurfacePoints
{
  unsigned int dim            = 0;
  unsigned int nodes_per_face = 0;
  /// [point][node][component]: local index of the node's dof.
  std::vector<unsigned int> dof_index;
  /// [point][node]: face shape value at the point.
  std::vector<double> shape;
  /// [point]: reference area weight (quadrature weight x reference area).
  std::vector<double> weight;
  /// [point]: the plane-strain modulus E* = E / (1 - nu^2) of the point's
  /// material and the reference size h of its face (its length in 2D, the
  /// square root of its area in 3D): what a load's spring law needs.
  std::vector<double> modulus, face_size;
  /// [point]: normal spring stiffness per unit area [Pa/m]; left empty by
  /// the solid, filled by the load that owns the springs (contact:
  /// penalty_stiffness ()).
  std::vector<double> stiffness;
  /// [point]: lumped mass per unit area of the surface layer [kg/m^2], the
  /// smallest m_a / A_a of the point's nodes (A_a: the node's share of the
  /// surface); sets the normal damping.
  std::vector<double> mass_per_area;
  /// [point]: particle id.
  std::vector<unsigned int> particle;

  unsigned int
  size () const
  {
    return weight.size ();
  }
};
/// The boundary faces of the particles on this rank, as flat arrays.
struct SurfaceFaces
{
  unsigned int nodes_per_face = 0;
  /// [face][node][component]: local index of the node's dof.
  std::vector<unsigned int> dof_index;
  /// [face]: particle id, and the sign that turns the parametric normal
  /// d1 x d2 into the outward normal.
  std::vector<unsigned int> particle;
  std::vector<double>       orientation;
  /// [face]: E* of its material and its reference size h (as
  /// SurfacePoints), and the spring stiffness per unit area the load fills.
  std::vector<double> modulus, face_size, stiffness;
  /// [face]: mass per unit area of the surface layer (as
  /// SurfacePoints::mass_per_area, smallest over the face's nodes).
  std::vector<double> mass_per_area;
  /// Largest face diameter over all ranks (search margin).
  double max_size = 0;

  unsigned int
  size () const
  {
    return particle.size ();
  }
};

/**
 * The one slot through which ExplicitSolid takes loads on its surface:
 * contact (contact/penalty_contact.h) and gas tractions (the coupling)
 * both implement it. Once per step the solid calls add_forces() with the
 * state at the end of the step; the forces enter f^{n+1} like the internal
 * forces. Two kinds of bookkeeping: a load that books its own energy
 * (contact: penalty energy, friction, damping, per particle through
 * energy()) adds straight into the step's force; any other load is a
 * traction whose work int f . v dt the solid books per particle
 * (ParticleState::external_work), so it gets a vector of its own. A load
 * with surface springs (has_springs()) gets the solid's surface
 * quadrature points and faces (initialize()), chooses their stiffness
 * itself, and tells the solid each node's spring stiffness for the stable
 * step (add_spring_stiffness()).
 */
template <int dim> class SurfaceLoad
{
public:
  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  /// The solid at the end of a step: time t_{n+1}, step dt, reference
  /// positions, u^{n+1} and v^{n+1/2} (owned and ghost entries current).
  struct State
  {
    double            time;
    double            dt;
    const VectorType &reference_position;
    const VectorType &displacement;
    const VectorType &velocity;
  };

  /// Per particle, the energy a load books itself (this rank's share).
  struct Energy
  {
    /// Work taken out of the particle (penalty energy plus dissipation).
    double absorbed = 0;
    /// Energy held in the load's springs now.
    double stored = 0;
    /// Work done on the particle by moving boundaries (walls).
    double boundary_work = 0;
    /// Work dissipated by normal damping (part of absorbed).
    double damping = 0;
  };

  virtual ~SurfaceLoad () = default;

  /// Adds the load's nodal forces (owned and ghost entries, not yet
  /// condensed: the solid condenses and sums them over ranks).
  virtual void
  add_forces (const State &state, VectorType &force) = 0;

  /// True: the load books its work itself (energy()); false: the solid
  /// books it as external work.
  virtual bool
  books_own_energy () const
  {
    return false;
  }

  virtual Energy
  energy (unsigned int /*particle*/) const
  {
    return {};
  }

  /// Springs on the surface (contact's penalty): the solid builds its
  /// surface points and faces for this load (one per solid) and calls
  /// initialize().
  virtual bool
  has_springs () const
  {
    return false;
  }

  /// Once, in ExplicitSolid::setup(), for a load with springs: this rank's
  /// surface quadrature points and boundary faces (the solid does not keep
  /// them: copy what is needed), without their stiffness, which the load
  /// sets.
  virtual void
  initialize (const SurfacePoints & /*points*/, const SurfaceFaces & /*faces*/)
  {
  }

  /// After initialize(): adds each surface dof's lumped spring stiffness
  /// K_a = sum_q k_q |N_a(x_q)| w_q [N/m] into `stiffness` (local entries,
  /// not yet condensed or summed over ranks: the solid does both), from
  /// which the solid bounds the springs' frequency max_a K_a / m_a.
  virtual void
  add_spring_stiffness (VectorType & /*stiffness*/) const
  {
  }

  /// After initialize(): how the springs enter the stable step, omega^2 +=
  /// multiplier max_a K_a / m_a (0: no active springs; 1: springs to rigid
  /// walls; 2: springs joining two moving surfaces).
  virtual double
  spring_frequency_multiplier () const
  {
    return 0;
  }

  /// Largest damping ratio of the springs' dampers (the stable step).
  virtual double
  damping_ratio () const
  {
    return 0;
  }
};

/**
 * A traction given by a function of the time and the displacement u^{n+1}
 * (e.g. the gas's, ParticleGasCoupling): it adds nodal forces into a vector
 * laid out like u; the solid books its work as external work.
 */
template <int dim> class TractionFunction : public SurfaceLoad<dim>
{
public:
  using typename SurfaceLoad<dim>::State;
  using typename SurfaceLoad<dim>::VectorType;
  using Function = std::function<void (
      double time, const VectorType &displacement, VectorType &force)>;

  explicit TractionFunction (Function function)
      : function (std::move (function))
  {
  }

  void
  add_forces (const State &state, VectorType &force) override
  {
    function (state.time, state.displacement, force);
  }

private:
  Function function;
};
} // namespace ricochet

#endif
