#ifndef ricochet_dem_mindlin_springs_h
#define ricochet_dem_mindlin_springs_h

#include <ricochet/dem/ellipsoid_geometry.h>

namespace ricochet::dem
{
/**
 * Mindlin-Deresiewicz tangential contact under any history of normal and
 * tangential loading, by the method of dimensionality reduction (MDR;
 * Popov & Hess, Method of Dimensionality Reduction in Contact Mechanics
 * and Friction, Springer 2015, ch. 5, after Jaeger's superposition; the
 * tangential problem uncoupled from the normal one as in Cattaneo and
 * Mindlin). The contact of two elastic bodies with the Hertz gap r^2 /
 * (2 R*) is equivalent, for the normal and the tangential force, to a row
 * of independent springs at x along a line with the gap x^2 / R*: normal
 * stiffness E* dx, tangential stiffness G* dx with 1/G* = sum (2 - nu) /
 * (4 G) (so 2 a G* = Mindlin's 8 G a / (2 - nu) for an elastic sphere on
 * a rigid plane), each spring with its own Coulomb limit. A spring enters
 * the contact without tangential displacement when the contact radius a =
 * sqrt(R* delta) passes it, follows the relative tangential displacement
 * of the surfaces while it sticks, slides at mu_d times its normal load
 * once its force reaches mu_s times that, and leaves with its
 * displacement when the contact recedes. This is the theory in which Maw,
 * Barber & Fawcett (1976, Wear 38:101) solved the oblique impact of
 * elastic spheres: stick inside, microslip at the edge, and the reversal
 * of the tangential force during restitution, which Table 1's law (a
 * function of the present overlap and spring length only) does not have.
 *
 * Discretisation: n springs at x_k = (k + 1/2) h, h = (grid radius) / n,
 * each standing for the pair +-x_k (stiffness 2 h G*). The local normal
 * loads follow the Hertz gap, w_k = delta - x_k^2 / R*, scaled so that
 * they sum to the whole normal force f_n (elastic and damping; Thornton's
 * law: an approximation of its pressure): a contact that slides
 * throughout then takes mu_d f_n, as with Table 1. The grid radius is set
 * when the contact starts (1.25 times Hertz's largest contact radius at
 * the closing speed, and at least twice the present radius); a contact
 * that outgrows it is regridded to 1.5 a (linear interpolation of the
 * displacements). 16 springs give the oblique impact of MBF to 0.005 in
 * the normalised rebound angle (doc/dem.md). The springs turn with the
 * contact plane, keeping their lengths.
 */
/// A tangential spring turned into the plane normal to the unit `normal`
/// keeping its length (the contact plane turns with the bodies).
inline void
turn_into_plane (Vector3 &u, const Vector3 &normal)
{
  // (One root: the ratio of the squared lengths.)
  const double length = u.norm_square ();
  u -= (u * normal) * normal;
  const double projected = u.norm_square ();
  if (projected > 0)
    u *= std::sqrt (length / projected);
}

struct MindlinSprings
{
  /// The springs of one contact: u[0 .. n), and its grid radius (0: not
  /// started).
  struct State
  {
    Vector3 *u;
    double  &grid_radius;
  };

  /// Springs per contact (>= 4).
  unsigned int n = 16;

  /**
   * One step: turns the springs into the plane normal to `normal`, adds
   * the tangential displacement `increment` (j's surface relative to i's)
   * to every spring in contact, applies each spring's Coulomb limit, and
   * returns the elastic tangential force on the first body (along the
   * springs). `stiffness` returns the tangential stiffness of the
   * sticking springs (for the damping). `start_radius` is the grid radius
   * of a new contact.
   */
  Vector3
  force (State          s,
         const Vector3 &normal,
         const Vector3 &increment,
         double         delta,
         double         R_star,
         double         G_star,
         double         f_n,
         double         static_friction,
         double         dynamic_friction,
         double         start_radius,
         double        &stiffness) const;

  /// The elastic energy the springs hold, sum h G* |u_k|^2.
  double
  energy (const Vector3 *u, double grid_radius, double G_star) const;

  /// Clears the springs of a new contact.
  void
  clear (State s) const;
};
} // namespace ricochet::dem

#endif
