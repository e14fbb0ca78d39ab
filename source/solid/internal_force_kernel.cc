// Compiled with RICOCHET_KERNEL_FLAGS (-O3 -march=native): see CMakeLists.txt.
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/internal_force_kernel.h>

#include <cstring>
#include <limits>
#include <stdexcept>

namespace ricochet
{
namespace kernel
{
namespace
{
constexpr unsigned int W = simd_width;
// A batch of W doubles, one per cell; GCC lowers it to the widest
// vector registers of the target (AVX-512: one, AVX2: two).
typedef double Batch __attribute__ ((vector_size (W * sizeof (double))));

inline Batch
load (const double *p)
{
  Batch r;
  std::memcpy (&r, p, sizeof (Batch));
  return r;
}

inline void
store (double *p, const Batch &x)
{
  std::memcpy (p, &x, sizeof (Batch));
}

inline Batch
splat (const double x)
{
  return Batch{} + x;
}

/// Cofactor matrix cof(F) = det(F) F^{-T}; returns det(F).
inline Batch
cofactor (const Batch (&F)[2][2], Batch (&C)[2][2])
{
  C[0][0] = F[1][1];
  C[0][1] = -F[1][0];
  C[1][0] = -F[0][1];
  C[1][1] = F[0][0];
  return F[0][0] * F[1][1] - F[0][1] * F[1][0];
}

inline Batch
cofactor (const Batch (&F)[3][3], Batch (&C)[3][3])
{
  C[0][0] = F[1][1] * F[2][2] - F[1][2] * F[2][1];
  C[0][1] = F[1][2] * F[2][0] - F[1][0] * F[2][2];
  C[0][2] = F[1][0] * F[2][1] - F[1][1] * F[2][0];
  C[1][0] = F[0][2] * F[2][1] - F[0][1] * F[2][2];
  C[1][1] = F[0][0] * F[2][2] - F[0][2] * F[2][0];
  C[1][2] = F[0][1] * F[2][0] - F[0][0] * F[2][1];
  C[2][0] = F[0][1] * F[1][2] - F[0][2] * F[1][1];
  C[2][1] = F[0][2] * F[1][0] - F[0][0] * F[1][2];
  C[2][2] = F[0][0] * F[1][1] - F[0][1] * F[1][0];
  return F[0][0] * C[0][0] + F[0][1] * C[0][1] + F[0][2] * C[0][2];
}

/// The in-plane (dim x dim) part of the symmetric stress.
inline void
full_stress (const Batch (&s)[4], Batch (&S)[2][2])
{
  S[0][0] = s[0];
  S[1][1] = s[1];
  S[0][1] = S[1][0] = s[3];
}

inline void
full_stress (const Batch (&s)[6], Batch (&S)[3][3])
{
  S[0][0] = s[0];
  S[1][1] = s[1];
  S[2][2] = s[2];
  S[0][1] = S[1][0] = s[3];
  S[1][2] = S[2][1] = s[4];
  S[0][2] = S[2][0] = s[5];
}

template <int dim, int nn, int nq>
double
add_internal_forces_impl (const ElementData &data,
                          const double      *u,
                          const double      *v,
                          const double       dt_scalar,
                          double            *stress,
                          double            *force)
{
  constexpr int ns      = jaumann::n_stress_components<dim>;
  constexpr int ndof    = dim * nn;
  const Batch   dt      = splat (dt_scalar);
  const Batch   half_dt = splat (0.5 * dt_scalar);
  Batch         min_det = splat (std::numeric_limits<double>::max ());
  const double *grads   = data.shape_gradients.data ();

  for (unsigned int b = 0; b < data.n_batches; ++b)
  {
    const unsigned int *idx = &data.dof_index[std::size_t (b) * ndof * W];
    Batch               ue[dim][nn], ve[dim][nn], fe[dim][nn];
    for (int c = 0; c < dim; ++c)
      for (int a = 0; a < nn; ++a)
      {
        const unsigned int *id = idx + (c * nn + a) * W;
        double              tu[W], tv[W];
        for (unsigned int l = 0; l < W; ++l)
        {
          tu[l] = u[id[l]];
          tv[l] = v[id[l]];
        }
        ue[c][a] = load (tu);
        ve[c][a] = load (tv);
        fe[c][a] = Batch{};
      }
    const Batch lambda = load (&data.lambda[std::size_t (b) * W]);
    const Batch two_mu = load (&data.two_mu[std::size_t (b) * W]);

    for (int q = 0; q < nq; ++q)
    {
      const double *g = grads + q * nn * dim;
      // Reference gradients G = sum_a x_a (x) dN_a/dxi.
      Batch Gu[dim][dim] = {}, Gv[dim][dim] = {};
      for (int a = 0; a < nn; ++a)
        for (int k = 0; k < dim; ++k)
        {
          const double gk = g[a * dim + k];
          for (int c = 0; c < dim; ++c)
          {
            Gu[c][k] += ue[c][a] * gk;
            Gv[c][k] += ve[c][a] * gk;
          }
        }
      const std::size_t qp   = std::size_t (b) * nq + q;
      const double     *jinv = &data.inverse_jacobian[qp * dim * dim * W];
      Batch             K[dim][dim];
      for (int k = 0; k < dim; ++k)
        for (int i = 0; i < dim; ++i)
          K[k][i] = load (jinv + (k * dim + i) * W);

      // F = I + Grad u (t_{n+1}), Fdot = Grad v (t_{n+1/2}) and
      // the midpoint F_h = F - dt/2 Fdot.
      Batch F[dim][dim], Fd[dim][dim], Fh[dim][dim];
      for (int c = 0; c < dim; ++c)
        for (int i = 0; i < dim; ++i)
        {
          Batch h = Batch{}, hd = Batch{};
          for (int k = 0; k < dim; ++k)
          {
            h += Gu[c][k] * K[k][i];
            hd += Gv[c][k] * K[k][i];
          }
          F[c][i]  = h + (c == i ? 1.0 : 0.0);
          Fd[c][i] = hd;
          Fh[c][i] = F[c][i] - half_dt * hd;
        }

      // L = Fdot F_h^{-1} = Fdot cof(F_h)^T / det F_h.
      Batch       Ch[dim][dim];
      const Batch inv_det_h = 1.0 / cofactor (Fh, Ch);
      Batch       L[dim][dim];
      for (int c = 0; c < dim; ++c)
        for (int j = 0; j < dim; ++j)
        {
          Batch sum = Batch{};
          for (int i = 0; i < dim; ++i)
            sum += Fd[c][i] * Ch[j][i];
          L[c][j] = sum * inv_det_h;
        }

      double *sp = stress + qp * ns * W;
      Batch   s[ns];
      for (int i = 0; i < ns; ++i)
        s[i] = load (sp + i * W);
      jaumann::update_elastic<Batch, dim> (s, L, dt, lambda, two_mu);
      for (int i = 0; i < ns; ++i)
        store (sp + i * W, s[i]);

      // P = J sigma F^{-T} = sigma cof(F); T = jxw P K^T.
      Batch       C[dim][dim], S[dim][dim];
      const Batch det = cofactor (F, C);
      min_det         = det < min_det ? det : min_det;
      full_stress (s, S);
      const Batch jxw = load (&data.jxw[qp * W]);
      Batch       T[dim][dim];
      for (int c = 0; c < dim; ++c)
      {
        Batch P[dim];
        for (int i = 0; i < dim; ++i)
        {
          Batch sum = Batch{};
          for (int j = 0; j < dim; ++j)
            sum += S[c][j] * C[j][i];
          P[i] = sum * jxw;
        }
        for (int k = 0; k < dim; ++k)
        {
          Batch sum = Batch{};
          for (int i = 0; i < dim; ++i)
            sum += P[i] * K[k][i];
          T[c][k] = sum;
        }
      }
      for (int a = 0; a < nn; ++a)
        for (int k = 0; k < dim; ++k)
        {
          const double gk = g[a * dim + k];
          for (int c = 0; c < dim; ++c)
            fe[c][a] -= T[c][k] * gk;
        }
    }

    const unsigned int n_lanes = data.n_lanes[b];
    for (int c = 0; c < dim; ++c)
      for (int a = 0; a < nn; ++a)
      {
        const unsigned int *id = idx + (c * nn + a) * W;
        double              tf[W];
        store (tf, fe[c][a]);
        for (unsigned int l = 0; l < n_lanes; ++l)
          force[id[l]] += tf[l];
      }
  }

  double result = std::numeric_limits<double>::max ();
  for (unsigned int l = 0; l < W; ++l)
    result = min_det[l] < result ? min_det[l] : result;
  return result;
}
} // namespace

double
add_internal_forces (const ElementData &data,
                     const double      *u,
                     const double      *v,
                     const double       dt,
                     double            *stress,
                     double            *force)
{
  const unsigned int key = 10 * data.dim + data.degree;
  switch (key)
  {
  case 21:
    return add_internal_forces_impl<2, 4, 4> (data, u, v, dt, stress, force);
  case 22:
    return add_internal_forces_impl<2, 9, 9> (data, u, v, dt, stress, force);
  case 31:
    return add_internal_forces_impl<3, 8, 8> (data, u, v, dt, stress, force);
  case 32:
    return add_internal_forces_impl<3, 27, 27> (data, u, v, dt, stress, force);
  default:
    throw std::invalid_argument (
        "add_internal_forces: dimension 2 or 3 and degree 1 or 2 expected");
  }
}
} // namespace kernel
} // namespace ricochet
