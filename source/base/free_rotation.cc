#include <ricochet/base/free_rotation.h>

#include <cmath>

namespace ricochet
{
namespace free_rotation
{
Matrix3
cayley (const Vector3 &h)
{
  Matrix3 K; // [h]x
  K[0][1]   = -h[2];
  K[0][2]   = h[1];
  K[1][0]   = h[2];
  K[1][2]   = -h[0];
  K[2][0]   = -h[1];
  K[2][1]   = h[0];
  Matrix3 R = 2. / (1. + h * h) * (K + K * K);
  for (unsigned int i = 0; i < 3; ++i)
    R[i][i] += 1.;
  return R;
}

Vector3
cayley_rotate (const Vector3 &h, const Vector3 &u)
{
  const Vector3 hu = dealii::cross_product_3d (h, u);
  return u + 2. / (1. + h * h) * (hu + dealii::cross_product_3d (h, hu));
}

Vector3
midpoint_body_rate (const Vector3 &Lb, const Vector3 &inertia, const double dt)
{
  Vector3 omega;
  for (unsigned int k = 0; k < 3; ++k)
    omega[k] = Lb[k] / inertia[k];
  for (unsigned int it = 0; it < 50; ++it)
  {
    const Vector3 next = cayley_rotate (-0.5 * dt * omega, Lb);
    Vector3       w;
    for (unsigned int k = 0; k < 3; ++k)
      w[k] = 0.5 * (Lb[k] + next[k]) / inertia[k];
    const double change = (w - omega).norm ();
    omega               = w;
    if (change <= 1e-15 * omega.norm ())
      break;
  }
  return omega;
}

Vector3
step (Matrix3       &axes,
      const Vector3 &momentum,
      const Vector3 &inertia,
      const double   dt)
{
  const Vector3 omega =
      midpoint_body_rate (dealii::transpose (axes) * momentum, inertia, dt);
  axes = axes * cayley (0.5 * dt * omega);
  // The Cayley transform is orthogonal; Gram–Schmidt on the columns keeps
  // round-off from accumulating over many steps.
  for (unsigned int c = 0; c < 3; ++c)
  {
    for (unsigned int b = 0; b < c; ++b)
    {
      double dot = 0;
      for (unsigned int i = 0; i < 3; ++i)
        dot += axes[i][c] * axes[i][b];
      for (unsigned int i = 0; i < 3; ++i)
        axes[i][c] -= dot * axes[i][b];
    }
    double norm = 0;
    for (unsigned int i = 0; i < 3; ++i)
      norm += axes[i][c] * axes[i][c];
    norm = std::sqrt (norm);
    for (unsigned int i = 0; i < 3; ++i)
      axes[i][c] /= norm;
  }
  const Vector3 Lb_end = dealii::transpose (axes) * momentum;
  Vector3       w_body;
  for (unsigned int k = 0; k < 3; ++k)
    w_body[k] = Lb_end[k] / inertia[k];
  return axes * w_body;
}
} // namespace free_rotation
} // namespace ricochet
