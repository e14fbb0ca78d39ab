#ifndef ricochet_dem_ellipsoid_geometry_h
#define ricochet_dem_ellipsoid_geometry_h

#include <deal.II/base/tensor.h>

namespace ricochet::dem
{
using Vector3 = dealii::Tensor<1, 3>;
using Matrix3 = dealii::Tensor<2, 3>;

/**
 * A rigid ellipsoid (semi-axes a along its body x, b along y, c along z)
 * at center c with rotation R (body to world): the surface x^T M x = 1,
 * M = R diag(1/a^2, 1/b^2, 1/c^2) R^T, about the center. A sphere is the
 * case a = b = c.
 */
struct EllipsoidPose
{
  Vector3 center;
  Matrix3 rotation;
  Vector3 semi_axes;
};

/// The point of the ellipsoid farthest along the unit direction n (its
/// support point), and h = n . (x - c), the support distance.
Vector3
support_point (const EllipsoidPose &e, const Vector3 &n, double &h);

/// The second fundamental form of the surface at the support point of
/// direction n (world frame, a 3x3 tensor acting in the tangent plane of
/// n; a sphere of radius R: (I - n n^T) / R).
Matrix3
curvature_at_support (const EllipsoidPose &e, const Vector3 &n);

/**
 * The contact radius R* = 1 / (2 sqrt(A* B*)) of two surfaces touching
 * with the common normal n (seed 002's Table 1), A*, B* half the principal
 * relative curvatures: the eigenvalues of the sum of the two curvature
 * tensors in the tangent plane. A flat wall: the other tensor is zero.
 */
double
contact_radius (const Matrix3 &curvature_sum, const Vector3 &n);

/// The overlap of two bodies along their common normal, and where.
struct Overlap
{
  bool   touching = false;
  double depth    = 0; ///< delta > 0 when touching
  /// Unit, from the first body into the second; for ellipsoids apart, the
  /// last direction of the search (a warm start for the next one).
  Vector3      normal;
  Vector3      point;          ///< contact point (midway between the surfaces)
  double       R_star     = 0; ///< contact radius
  unsigned int iterations = 0;
};

/**
 * Ellipsoid against ellipsoid. The overlap is the penetration depth of
 * two convex bodies, delta = min over unit n of g(n) = h_A(n) + h_B(-n) -
 * n . (c_B - c_A), h the support distances (sqrt(n^T Q n), Q = R diag(a^2)
 * R^T): the smallest translation that separates them. At the minimum n is
 * the common normal of the two surfaces and the support points lie on
 * one line along it (the common-normal contact of ellipsoids, e.g. Lin &
 * Ng 1995); g < 0 for some n means the bodies are apart. A projected
 * Newton iteration on the unit sphere finds n from `guess` (the last
 * step's normal, or the line of centres), with a gradient step where the
 * Hessian is not positive, to |grad g| < 1e-13 of the size.
 */
Overlap
ellipsoid_overlap (const EllipsoidPose &a,
                   const EllipsoidPose &b,
                   const Vector3       &guess);

/// A sphere against a sphere (closed form; inline: the contact loop calls
/// it for every listed pair at every step).
inline Overlap
sphere_overlap (const Vector3 &ca,
                const double   ra,
                const Vector3 &cb,
                const double   rb)
{
  Overlap       o;
  const Vector3 d        = cb - ca;
  const double  distance = d.norm ();
  o.depth                = ra + rb - distance;
  if (o.depth <= 0 || distance == 0)
    return o;
  o.touching = true;
  o.normal   = d / distance;
  o.point    = ca + (ra - 0.5 * o.depth) * o.normal;
  o.R_star   = ra * rb / (ra + rb);
  return o;
}

/// An ellipsoid against the plane through `point` with unit `normal`
/// pointing to the side where the body belongs; the returned normal is
/// -normal (from the body into the wall).
Overlap
plane_overlap (const EllipsoidPose &e,
               const Vector3       &point,
               const Vector3       &normal);
} // namespace ricochet::dem

#endif
