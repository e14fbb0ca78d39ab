#include <ricochet/dem/ellipsoid_geometry.h>

#include <algorithm>
#include <cmath>

namespace ricochet::dem
{
namespace
{
/// Two unit vectors that complete the unit n to an orthonormal basis.
void
tangent_basis (const Vector3 &n, Vector3 &t1, Vector3 &t2)
{
  // The axis least aligned with n keeps the basis well conditioned.
  Vector3            axis;
  const unsigned int k = std::abs (n[0]) < std::abs (n[1])
                             ? (std::abs (n[0]) < std::abs (n[2]) ? 0 : 2)
                             : (std::abs (n[1]) < std::abs (n[2]) ? 1 : 2);
  axis[k]              = 1;
  t1                   = axis - (axis * n) * n;
  t1 /= t1.norm ();
  t2 = dealii::cross_product_3d (n, t1);
}

/// Q = R diag(a^2) R^T.
Matrix3
support_matrix (const EllipsoidPose &e)
{
  Matrix3 q;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        q[i][j] += e.rotation[i][k] * e.semi_axes[k] * e.semi_axes[k] *
                   e.rotation[j][k];
  return q;
}

/// The symmetric 2x2 restriction of K to the tangent plane (t1, t2).
void
restrict_to_plane (const Matrix3 &K,
                   const Vector3 &t1,
                   const Vector3 &t2,
                   double        &k11,
                   double        &k12,
                   double        &k22)
{
  k11 = t1 * (K * t1);
  k12 = 0.5 * (t1 * (K * t2) + t2 * (K * t1));
  k22 = t2 * (K * t2);
}
} // namespace

Vector3
support_point (const EllipsoidPose &e, const Vector3 &n, double &h)
{
  // Body frame: m = R^T n; the support point is a^2 m / |a m|.
  const Vector3 m = dealii::transpose (e.rotation) * n;
  Vector3       q;
  for (unsigned int k = 0; k < 3; ++k)
    q[k] = e.semi_axes[k] * e.semi_axes[k] * m[k];
  h = std::sqrt (m * q);
  return e.center + e.rotation * (q / h);
}

Matrix3
curvature_at_support (const EllipsoidPose &e, const Vector3 &n)
{
  // For x^T M x = 1 the second fundamental form is M / |M x|; at the
  // support point of n, |M x| = 1 / h with h = sqrt(m^T diag(a^2) m).
  const Vector3 m  = dealii::transpose (e.rotation) * n;
  double        h2 = 0;
  for (unsigned int k = 0; k < 3; ++k)
    h2 += e.semi_axes[k] * e.semi_axes[k] * m[k] * m[k];
  const double h = std::sqrt (h2);
  Matrix3      K;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        K[i][j] += e.rotation[i][k] * h / (e.semi_axes[k] * e.semi_axes[k]) *
                   e.rotation[j][k];
  return K;
}

double
contact_radius (const Matrix3 &curvature_sum, const Vector3 &n)
{
  Vector3 t1, t2;
  tangent_basis (n, t1, t2);
  double k11, k12, k22;
  restrict_to_plane (curvature_sum, t1, t2, k11, k12, k22);
  // kappa_1 kappa_2 = det; R* = 1 / (2 sqrt(A* B*)) = 1 / sqrt(det).
  const double det = k11 * k22 - k12 * k12;
  return det > 0 ? 1. / std::sqrt (det) : 0.;
}

Overlap
plane_overlap (const EllipsoidPose &e,
               const Vector3       &point,
               const Vector3       &normal)
{
  Overlap       o;
  double        h;
  const Vector3 x = support_point (e, -normal, h);
  o.depth         = (point - x) * normal;
  if (o.depth <= 0)
    return o;
  o.touching = true;
  o.normal   = -normal;
  o.point    = x + 0.5 * o.depth * normal;
  o.R_star   = contact_radius (curvature_at_support (e, -normal), normal);
  return o;
}

Overlap
ellipsoid_overlap (const EllipsoidPose &a,
                   const EllipsoidPose &b,
                   const Vector3       &guess)
{
  Overlap       o;
  const Matrix3 QA = support_matrix (a), QB = support_matrix (b);
  const Vector3 d = b.center - a.center;
  const double  size =
      std::max (*std::max_element (&a.semi_axes[0], &a.semi_axes[0] + 3),
                *std::max_element (&b.semi_axes[0], &b.semi_axes[0] + 3));
  auto g = [&] (const Vector3 &n)
  { return std::sqrt (n * (QA * n)) + std::sqrt (n * (QB * n)) - n * d; };

  Vector3 n     = guess.norm () > 0 ? guess / guess.norm () : d / d.norm ();
  double  value = g (n);
  for (unsigned int it = 0; it < 60; ++it)
  {
    o.iterations = it;
    // A direction with g < 0 separates the bodies (its n starts the next
    // search of this pair).
    if (value < 0)
    {
      o.normal = n;
      return o;
    }
    const Vector3 qa = QA * n, qb = QB * n;
    const double  sa = std::sqrt (n * qa), sb = std::sqrt (n * qb);
    const Vector3 grad = qa / sa + qb / sb - d;
    Vector3       t1, t2;
    tangent_basis (n, t1, t2);
    const double G1 = grad * t1, G2 = grad * t2;
    if (std::sqrt (G1 * G1 + G2 * G2) < 1e-13 * size)
      break;
    // Hessian of g on the sphere: T^T (Q_A/s_A - q_a q_a^T/s_A^3 + B) T - g.
    Matrix3 H;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        H[i][j] = QA[i][j] / sa - qa[i] * qa[j] / (sa * sa * sa) +
                  QB[i][j] / sb - qb[i] * qb[j] / (sb * sb * sb);
    double h11, h12, h22;
    restrict_to_plane (H, t1, t2, h11, h12, h22);
    h11 -= value;
    h22 -= value;
    const double det = h11 * h22 - h12 * h12;
    double       u1, u2;
    if (det > 0 && h11 > 0)
    {
      u1 = -(h22 * G1 - h12 * G2) / det;
      u2 = -(h11 * G2 - h12 * G1) / det;
    }
    else
    {
      // Not convex here: a gradient step of the size's order.
      const double scale = size / std::sqrt (G1 * G1 + G2 * G2);
      u1                 = -0.1 * G1 * scale / size;
      u2                 = -0.1 * G2 * scale / size;
    }
    // Backtracking: g must not grow.
    for (unsigned int half = 0; half < 40; ++half)
    {
      Vector3 trial = n + u1 * t1 + u2 * t2;
      trial /= trial.norm ();
      const double trial_value = g (trial);
      if (trial_value <= value || half == 39)
      {
        n     = trial;
        value = trial_value;
        break;
      }
      u1 *= 0.5;
      u2 *= 0.5;
    }
  }
  o.normal = n;
  if (value <= 0)
    return o;
  const Vector3 qa = QA * n, qb = QB * n;
  const Vector3 pa = a.center + qa / std::sqrt (n * qa);
  const Vector3 pb = b.center - qb / std::sqrt (n * qb);
  o.touching       = true;
  o.depth          = value;
  o.normal         = n;
  o.point          = 0.5 * (pa + pb);
  o.R_star         = contact_radius (
      curvature_at_support (a, n) + curvature_at_support (b, -n), n);
  return o;
}
} // namespace ricochet::dem
