// Part of fv_kernel.cc (included there only, and so compiled with its
// RICOCHET_KERNEL_FLAGS): what a face adds to the reconstruction: the
// viscous and turbulent fluxes, the face frame, the batched Riemann fluxes
// and the low-Mach velocity-jump scaling.
#ifndef ricochet_source_fluid_fv_face_terms_h
#define ricochet_source_fluid_fv_face_terms_h

#include <ricochet/fluid/fv_kernel.h>

#include "fv_reconstruction.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ricochet
{
namespace fv
{
namespace
{
/// Velocity gradient G[i][j] = du_i/dx_j and temperature gradient of a
/// cell from the gradients of (rho, u, p): T = p / (rho R).
template <int dim>
inline void
velocity_temperature_gradient (const double *w,
                               const double *g,
                               const double  R,
                               double (&G)[dim][dim],
                               double (&gT)[dim])
{
  constexpr int nc = dim + 2;
  const double  T  = w[nc - 1] / (w[0] * R);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j)
      G[i][j] = g[(1 + i) * dim + j];
  for (int j = 0; j < dim; ++j)
    gT[j] = (g[(nc - 1) * dim + j] - R * T * g[j]) / (w[0] * R);
}

/**
 * Viscous flux (per area, to be added to the residual of the cell the
 * normal n points out of) of the Navier–Stokes equations at a face with
 * velocity u, temperature T, velocity gradient G and temperature gradient
 * gT: [0, tau n, u . tau n + k grad T . n] with tau = mu (G + G^T - 2/3 div
 * u I) and k = mu c_p / Pr (Stokes' hypothesis, Fourier's law).
 * Axisymmetric, `hoop` = v / r at the face: the divergence of the revolved
 * flow is u_x + v_r + v / r. k–epsilon: the eddy viscosity mu_t adds to mu
 * in tau and mu_t c_p / Pr_t to k, and the Reynolds stress has the
 * isotropic part -2/3 rho k I (Boussinesq). Returns the effective
 * viscosity of the time-step bound (mu + mu_t, times the largest of 1,
 * Pr / Pr_t and 1 / sigma_k,eps on mu_t).
 */
template <int dim>
inline double
viscous_flux (const Settings &s,
              const double   *u,
              const double    T,
              const double (&G)[dim][dim],
              const double (&gT)[dim],
              const double *n,
              const double  hoop,
              double       *f,
              const double  mu_t  = 0,
              const double  rho_k = 0)
{
  const double cp         = s.gamma * s.gas_constant / (s.gamma - 1);
  const double mu         = s.viscosity_at (T) + mu_t;
  const double k          = cp * ((mu - mu_t) / s.prandtl +
                         (mu_t > 0 ? mu_t / s.turbulence.prandtl : 0.));
  double       divergence = hoop;
  for (int d = 0; d < dim; ++d)
    divergence += G[d][d];
  f[0]          = 0;
  double energy = 0;
  for (int i = 0; i < dim; ++i)
  {
    double tn = 0;
    for (int j = 0; j < dim; ++j)
      tn += (G[i][j] + G[j][i]) * n[j];
    tn       = mu * (tn - 2. / 3. * divergence * n[i]) - 2. / 3. * rho_k * n[i];
    f[1 + i] = tn;
    energy += u[i] * tn + k * gT[i] * n[i];
  }
  f[dim + 1] = energy;
  // (The turbulent share counts the largest of the diffusivities mu_t,
  // mu_t Pr / Pr_t of the heat and mu_t / sigma of k and epsilon, so that
  // the step bound covers their explicit diffusion too.)
  const Turbulence &t = s.turbulence;
  return mu_t > 0 ? mu + mu_t * (std::max ({1.,
                                            s.prandtl / t.prandtl,
                                            1 / t.sigma_k,
                                            1 / t.sigma_epsilon}) -
                                 1)
                  : mu;
}

/// k–epsilon: the eddy viscosity (Turbulence::eddy_viscosity) and rho k of
/// cell c with primitive state w (zeros without a model).
struct EddyState
{
  double mu_t = 0, rho_k = 0;
};
template <int dim>
inline EddyState
eddy_state (const Settings &s,
            const Mesh     &mesh,
            const double   *w,
            const unsigned  c)
{
  EddyState e;
  if (mesh.turbulence)
  {
    constexpr int nc = dim + 2;
    const double  k = mesh.turbulence[2 * c], eps = mesh.turbulence[2 * c + 1];
    const double  T = w[nc - 1] / (w[0] * s.gas_constant);
    e.rho_k         = w[0] * k;
    e.mu_t = s.turbulence.eddy_viscosity (w[0], s.viscosity_at (T), k, eps);
  }
  return e;
}

/// Corrects a face gradient along the unit vector e between two points a
/// distance `distance` apart whose values differ by `jump`: the component
/// along e becomes jump / distance (compact, no odd–even decoupling).
template <int dim>
inline void
correct_along (double (&g)[dim],
               const double *e,
               const double  jump,
               const double  distance)
{
  double along = 0;
  for (int d = 0; d < dim; ++d)
    along += g[d] * e[d];
  const double c = jump / distance - along;
  for (int d = 0; d < dim; ++d)
    g[d] += c * e[d];
}

/// The unit vector e from a to b; returns |b - a|.
template <int dim>
inline double
unit_vector (const double *a, const double *b, double *e)
{
  double distance = 0;
  for (int d = 0; d < dim; ++d)
  {
    e[d] = b[d] - a[d];
    distance += e[d] * e[d];
  }
  distance = std::sqrt (distance);
  for (int d = 0; d < dim; ++d)
    e[d] /= distance;
  return distance;
}

/// Moving faces (ALE): the Riemann problem is solved in the frame of the
/// face, which moves at normal speed s (Euler is Galilean invariant):
/// velocities u - s n in, and the lab-frame flux through the moving face
/// out, from the face-frame flux (m', P', e'): momentum P' + s n m', energy
/// e' + s n . P' + s^2 m' / 2. A uniform state then gives exactly
/// F . n - s U, the flux that the geometric conservation law balances.
template <int dim>
inline void
to_face_frame (double *u, const double *n, const double s)
{
  for (int d = 0; d < dim; ++d)
    u[d] -= s * n[d];
}

template <int dim>
inline void
from_face_frame (double *F, const double *n, const double s)
{
  double nP = 0;
  for (int d = 0; d < dim; ++d)
    nP += n[d] * F[1 + d];
  F[dim + 1] += s * nP + 0.5 * s * s * F[0];
  for (int d = 0; d < dim; ++d)
    F[1 + d] += s * n[d] * F[0];
}

/// Faces evaluated together by the inviscid face loop: the Riemann solver
/// runs as one vectorised loop over them (structure of arrays).
constexpr unsigned int face_batch = 8;

/// States, normals and results of a batch of faces, one array per quantity.
template <int dim> struct FaceBatch
{
  double rho_l[face_batch], u_l[dim][face_batch], p_l[face_batch];
  double rho_r[face_batch], u_r[dim][face_batch], p_r[face_batch];
  double normal[dim][face_batch];
  double flux[dim + 2][face_batch], speed[face_batch];
};

/// The numerical flux of every face of the batch, flux type fixed at compile
/// time so that the loop has no branches and vectorises.
template <euler::FluxType type, int dim>
inline void
batch_flux (FaceBatch<dim> &batch, const double gamma)
{
#pragma GCC ivdep
  for (unsigned int b = 0; b < face_batch; ++b)
  {
    euler::Primitive<dim> L, R;
    double                n[dim], f[dim + 2];
    L.rho = batch.rho_l[b];
    L.p   = batch.p_l[b];
    R.rho = batch.rho_r[b];
    R.p   = batch.p_r[b];
    for (int d = 0; d < dim; ++d)
    {
      L.u[d] = batch.u_l[d][b];
      R.u[d] = batch.u_r[d][b];
      n[d]   = batch.normal[d][b];
    }
    batch.speed[b] = euler::numerical_flux<dim> (type, L, R, n, gamma, f);
    for (int c = 0; c < dim + 2; ++c)
      batch.flux[c][b] = f[c];
  }
}

template <int dim>
inline void
batch_flux (const euler::FluxType type,
            FaceBatch<dim>       &batch,
            const double          gamma)
{
  switch (type)
  {
  case euler::FluxType::hllc:
    batch_flux<euler::FluxType::hllc> (batch, gamma);
    break;
  case euler::FluxType::hlle:
    batch_flux<euler::FluxType::hlle> (batch, gamma);
    break;
  case euler::FluxType::rusanov:
    batch_flux<euler::FluxType::rusanov> (batch, gamma);
    break;
  }
}

/// Thornber et al. (2008), eq. (15): the face velocities of face b become
/// (u_L + u_R)/2 -+ z (u_R - u_L)/2 with z = min(1, max(M_L, M_R)) in the
/// face's frame, so that the upwind dissipation of the velocity jump
/// scales with the Mach number (density and pressure stay: positivity).
template <int dim>
inline void
scale_velocity_jump (FaceBatch<dim>    &batch,
                     const unsigned int b,
                     const double       gamma)
{
  double qL = 0, qR = 0;
  for (int d = 0; d < dim; ++d)
  {
    qL += batch.u_l[d][b] * batch.u_l[d][b];
    qR += batch.u_r[d][b] * batch.u_r[d][b];
  }
  const double M2L = qL * batch.rho_l[b] / (gamma * batch.p_l[b]);
  const double M2R = qR * batch.rho_r[b] / (gamma * batch.p_r[b]);
  const double z   = std::min (1., std::sqrt (std::max (M2L, M2R)));
  if (z >= 1)
    return;
  for (int d = 0; d < dim; ++d)
  {
    const double mean = 0.5 * (batch.u_l[d][b] + batch.u_r[d][b]);
    const double half = 0.5 * z * (batch.u_r[d][b] - batch.u_l[d][b]);
    batch.u_l[d][b]   = mean - half;
    batch.u_r[d][b]   = mean + half;
  }
}

} // namespace
} // namespace fv
} // namespace ricochet

#endif
