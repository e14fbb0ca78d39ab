#ifndef ricochet_contact_wall_contact_h
#define ricochet_contact_wall_contact_h

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <ricochet/contact/contact_types.h>
#include <ricochet/solid/surface_load.h>

#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Penalty contact of particle surfaces with rigid planar walls, with Coulomb
 * friction (static and dynamic coefficients, regularised stick by a
 * tangential penalty). At every surface quadrature point the gap to each
 * wall is g = (x - p(t)) . n; the normal traction is k max(0, -g) n. The
 * tangential traction is updated incrementally from the tangential relative
 * displacement k_t dt v_t and limited to mu p (slip).
 *
 * Works on the solid's local storage (owned + ghost dofs), so it runs on
 * every rank on its own surface points without communication.
 */
template <int dim> class WallContact
{
public:
  /// Each wall carries its own penalty law and friction (RigidWall::friction).
  WallContact (const std::vector<RigidWall<dim>> &walls,
               unsigned int                       n_particles);

  void
  initialize (SurfacePoints &&points);

  /**
   * Adds the contact forces at t_{n+1} to `force`. Positions are
   * X + u (t_{n+1}), velocities v_{n+1/2}; `time` is t_{n+1}. Accumulates,
   * per particle, the work the walls take out of the particle (trapezoidal,
   * consistent with the solid's energy bookkeeping) and, per particle and
   * wall, the normal and tangential force. Where `heat` is given (laid
   * out like u), each point's friction heat (friction_heat) goes to its
   * nodes' x entries, all of it into the particle (the walls are rigid
   * and take no heat).
   */
  void
  add_forces (const double *reference_position,
              const double *u,
              const double *v,
              double        time,
              double        dt,
              double       *force,
              double       *heat = nullptr);

  unsigned int
  n_walls () const
  {
    return walls.size ();
  }

  /// Per particle: the energy booked by the walls (this rank).
  const ContactEnergies &
  energies () const
  {
    return energy;
  }

  /// [particle * n_walls + wall][component]: force of the wall on the
  /// particle in the last call, on this rank.
  const std::vector<dealii::Tensor<1, dim>> &
  wall_forces () const
  {
    return forces;
  }

  /// Contact area per particle-wall pair in the last call, on this rank.
  const std::vector<double> &
  contact_areas () const
  {
    return areas;
  }

  /// Largest penetration depth over all points in the last call (this rank).
  double
  max_penetration () const
  {
    return deepest;
  }

  const SurfacePoints &
  surface () const
  {
    return points;
  }

  /// Active contact points of the last call on this rank (see
  /// contact_point_record_size).
  const std::vector<double> &
  active_points () const
  {
    return active;
  }

  /// Writes or reads the contact history a restart needs (issue 35).
  void
  checkpoint (CheckpointArchive &archive);

private:
  std::vector<RigidWall<dim>> walls;
  unsigned int                n_particles;
  SurfacePoints               points;
  // [point][wall]: tangential traction and whether the point slides.
  std::vector<dealii::Tensor<1, dim>> tangential;
  std::vector<unsigned char>          sliding;
  // [point][wall]: total traction and its damping part of the previous
  // call (for the work).
  std::vector<dealii::Tensor<1, dim>> previous_traction, previous_damping;
  ContactEnergies                     energy;
  std::vector<dealii::Tensor<1, dim>> forces;
  std::vector<double>                 areas;
  double                              deepest = 0;
  std::vector<double>                 active;
};
} // namespace ricochet

#endif
