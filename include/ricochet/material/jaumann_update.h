#ifndef ricochet_material_jaumann_update_h
#define ricochet_material_jaumann_update_h

/**
 * @file
 * Incrementally objective update of the Cauchy stress with the Jaumann rate
 * (Hughes & Winget 1980, Int. J. Numer. Meth. Eng. 15:1862). Written for any
 * number type (double, or a GCC vector of doubles in the vectorised solid
 * kernel), without deal.II, so that the material-point tests and the hot loop
 * run exactly the same code.
 *
 * Stress storage (symmetric): 3D [xx, yy, zz, xy, yz, xz]; 2D plane strain
 * [xx, yy, zz, xy]; 2D axisymmetric about x [xx, rr, hoop, xr].
 */

namespace ricochet
{
namespace jaumann
{
template <int dim>
constexpr unsigned int n_stress_components = (dim == 2 ? 4 : 6);

/**
 * Rotate the stress by the Hughes–Winget increment R = (I - A)^{-1}(I + A)
 * with A = dt/2 W and W = skew(L). For a skew A with axial vector a,
 * R = I + 2/(1 + a.a) (A + A^2) (Cayley transform), exactly orthogonal.
 */
template <typename Number>
inline void
rotate (Number (&s)[6], const Number (&L)[3][3], const Number dt)
{
  // Axial vector of A = (dt/2) W, W = (L - L^T)/2.
  const Number a0 = 0.25 * dt * (L[2][1] - L[1][2]);
  const Number a1 = 0.25 * dt * (L[0][2] - L[2][0]);
  const Number a2 = 0.25 * dt * (L[1][0] - L[0][1]);
  const Number aa = a0 * a0 + a1 * a1 + a2 * a2;
  const Number k  = 2.0 / (1.0 + aa);
  // R = I + k (A + a a^T - |a|^2 I), with A_{21} = a2, A_{02} = a1, ...
  Number R[3][3];
  R[0][0] = 1.0 + k * (a0 * a0 - aa);
  R[1][1] = 1.0 + k * (a1 * a1 - aa);
  R[2][2] = 1.0 + k * (a2 * a2 - aa);
  R[0][1] = k * (a0 * a1 - a2);
  R[1][0] = k * (a0 * a1 + a2);
  R[0][2] = k * (a0 * a2 + a1);
  R[2][0] = k * (a0 * a2 - a1);
  R[1][2] = k * (a1 * a2 - a0);
  R[2][1] = k * (a1 * a2 + a0);

  const Number S[3][3] = {
      {s[0], s[3], s[5]}, {s[3], s[1], s[4]}, {s[5], s[4], s[2]}};
  Number T[3][3]; // T = R S
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      T[i][j] = R[i][0] * S[0][j] + R[i][1] * S[1][j] + R[i][2] * S[2][j];
  auto rsrt = [&] (const int i, const int j)
  { return T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2]; };
  s[0] = rsrt (0, 0);
  s[1] = rsrt (1, 1);
  s[2] = rsrt (2, 2);
  s[3] = rsrt (0, 1);
  s[4] = rsrt (1, 2);
  s[5] = rsrt (0, 2);
}

/// Plane strain: the rotation is about the z axis; s_zz is unchanged.
template <typename Number>
inline void
rotate (Number (&s)[4], const Number (&L)[2][2], const Number dt)
{
  const Number a  = 0.25 * dt * (L[1][0] - L[0][1]);
  const Number k  = 1.0 / (1.0 + a * a);
  const Number c  = (1.0 - a * a) * k; // cos of the increment
  const Number sn = 2.0 * a * k;       // sin of the increment
  const Number xx = s[0], yy = s[1], xy = s[3];
  const Number cc = c * c, ss = sn * sn, cs = c * sn;
  s[0] = cc * xx - 2.0 * cs * xy + ss * yy;
  s[1] = ss * xx + 2.0 * cs * xy + cc * yy;
  s[3] = cs * (xx - yy) + (cc - ss) * xy;
}

/**
 * Hypoelastic increment: s += lambda tr(dE) I + 2 mu dE with the strain
 * increment dE = dt sym(L).
 */
template <typename Number>
inline void
elastic_increment (Number (&s)[6],
                   const Number (&L)[3][3],
                   const Number dt,
                   const Number lambda,
                   const Number two_mu)
{
  const Number vol = lambda * dt * (L[0][0] + L[1][1] + L[2][2]);
  const Number g   = two_mu * dt;
  s[0] += vol + g * L[0][0];
  s[1] += vol + g * L[1][1];
  s[2] += vol + g * L[2][2];
  s[3] += 0.5 * g * (L[0][1] + L[1][0]);
  s[4] += 0.5 * g * (L[1][2] + L[2][1]);
  s[5] += 0.5 * g * (L[0][2] + L[2][0]);
}

template <typename Number>
inline void
elastic_increment (Number (&s)[4],
                   const Number (&L)[2][2],
                   const Number dt,
                   const Number lambda,
                   const Number two_mu)
{
  const Number vol = lambda * dt * (L[0][0] + L[1][1]);
  const Number g   = two_mu * dt;
  s[0] += vol + g * L[0][0];
  s[1] += vol + g * L[1][1];
  s[2] += vol; // plane strain: D_zz = 0
  s[3] += 0.5 * g * (L[0][1] + L[1][0]);
}

/**
 * Axisymmetric hypoelastic increment: the in-plane (axial x, radial y)
 * rates L plus the hoop rate L_hoop = v_r / r, which is a principal
 * direction; s[2] is the hoop stress.
 */
template <typename Number>
inline void
elastic_increment (Number (&s)[4],
                   const Number (&L)[2][2],
                   const Number L_hoop,
                   const Number dt,
                   const Number lambda,
                   const Number two_mu)
{
  const Number vol = lambda * dt * (L[0][0] + L[1][1] + L_hoop);
  const Number g   = two_mu * dt;
  s[0] += vol + g * L[0][0];
  s[1] += vol + g * L[1][1];
  s[2] += vol + g * L_hoop;
  s[3] += 0.5 * g * (L[0][1] + L[1][0]);
}

/**
 * One objective elastic update over a step dt with the midpoint velocity
 * gradient L: half the increment, the Hughes–Winget rotation, the other
 * half, i.e. sigma_{n+1} = R (sigma_n + dsigma/2) R^T + dsigma/2. Rotating
 * and then adding the whole increment (the textbook form) is only first
 * order accurate in simple shear; this split is second order (see
 * tests/jaumann_simple_shear.cc) and still exact for rigid rotations
 * (dsigma = 0).
 */
template <typename Number, int dim>
inline void
update_elastic (Number (&s)[n_stress_components<dim>],
                const Number (&L)[dim][dim],
                const Number dt,
                const Number lambda,
                const Number two_mu)
{
  const Number half_dt = 0.5 * dt;
  elastic_increment (s, L, half_dt, lambda, two_mu);
  rotate (s, L, dt);
  elastic_increment (s, L, half_dt, lambda, two_mu);
}

/// The same for an axisymmetric body: the spin is in the (x, r) plane, so
/// the hoop stress is not rotated (Hughes–Winget as above).
template <typename Number>
inline void
update_elastic_axisymmetric (Number (&s)[4],
                             const Number (&L)[2][2],
                             const Number L_hoop,
                             const Number dt,
                             const Number lambda,
                             const Number two_mu)
{
  const Number half_dt = 0.5 * dt;
  elastic_increment (s, L, L_hoop, half_dt, lambda, two_mu);
  rotate (s, L, dt);
  elastic_increment (s, L, L_hoop, half_dt, lambda, two_mu);
}
} // namespace jaumann
} // namespace ricochet

#endif
