#ifndef ricochet_base_free_rotation_h
#define ricochet_base_free_rotation_h

#include <deal.II/base/tensor.h>

namespace ricochet
{
/**
 * Torque-free rotation of a rigid body, for bodies whose inertia is not
 * isotropic: the implicit midpoint rule of Euler's equations in the body
 * frame, L_b' = cay(-dt Omega / 2) L_b with Omega = I^{-1} (L_b + L_b') / 2,
 * the orientation turned by the same Cayley rotation. It keeps both
 * quadratic invariants of free rotation, |L|^2 and the energy
 * L_b . I^{-1} L_b, and the world angular momentum exactly; the precession
 * rate is second order in dt (the scheme of RigidParticles, issue 31).
 */
namespace free_rotation
{
using Vector3 = dealii::Tensor<1, 3>;
using Matrix3 = dealii::Tensor<2, 3>;

/// The Cayley rotation cay(h) = (1 - [h]x)^{-1} (1 + [h]x)
/// = 1 + 2 / (1 + |h|^2) ([h]x + [h]x^2): a turn by 2 atan |h| about h.
Matrix3
cayley (const Vector3 &h);

/// cay(h) u = u + 2 / (1 + |h|^2) (h x u + h x (h x u)), without the
/// matrix.
Vector3
cayley_rotate (const Vector3 &h, const Vector3 &u);

/**
 * The body-frame angular velocity of one midpoint step of size dt,
 * Omega = I^{-1} (L_b + L_b') / 2 with L_b' = cay(-dt Omega / 2) L_b, by
 * fixed-point iteration (a contraction for dt |Omega| small); `momentum`
 * is L_b, `inertia` the principal moments. The body then turns by
 * cay(dt Omega / 2).
 */
Vector3
midpoint_body_rate (const Vector3 &momentum, const Vector3 &inertia, double dt);

/**
 * One step of size dt: `axes` (world from body, its columns the principal
 * axes) is turned, `momentum` (the world angular momentum about the
 * centre) is constant, `inertia` holds the principal moments. Returns the
 * world angular velocity at the end of the step, axes I^{-1} axes^T L.
 */
Vector3
step (Matrix3       &axes,
      const Vector3 &momentum,
      const Vector3 &inertia,
      double         dt);
} // namespace free_rotation
} // namespace ricochet

#endif
