// Compiled with RICOCHET_KERNEL_FLAGS (-O3 -march=native): see CMakeLists.txt.
#include <ricochet/fluid/fv_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ricochet
{
namespace fv
{
namespace
{
template <int dim>
void
primitive_impl (const Mesh   &mesh,
                const double  gamma,
                const double *U,
                double       *W)
{
  constexpr int nc = dim + 2;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const auto w = euler::primitive<dim> (U + i * nc, gamma);
    W[i * nc]    = w.rho;
    for (int d = 0; d < dim; ++d)
      W[i * nc + 1 + d] = w.u[d];
    W[i * nc + dim + 1] = w.p;
  }
}

// Limiter factor of one component: the reconstruction at the cell's face
// centroids stays within the neighbour range [q_min, q_max].
inline double
limit (const Limiter limiter,
       const double  delta, // unlimited change from centre to the face
       const double  q_min_delta,
       const double  q_max_delta,
       const double  eps2)
{
  if (delta == 0)
    return 1;
  const double bound = delta > 0 ? q_max_delta : q_min_delta;
  if (limiter == Limiter::venkatakrishnan)
  {
    // Venkatakrishnan (1995): a smooth min(1, bound / delta).
    const double b2 = bound * bound, d2 = delta * delta, bd = bound * delta;
    return (b2 + eps2 + 2 * bd) / (b2 + 2 * d2 + bd + eps2);
  }
  // min(1, bound / delta) without the division where the bound holds (most
  // cells; the same value: the quotient rounds to >= 1 exactly then).
  const bool within = delta > 0 ? bound >= delta : bound <= delta;
  return within ? 1. : bound / delta;
}

template <int dim>
void
gradients_impl (const Mesh     &mesh,
                const Settings &settings,
                const double   *W,
                double         *gradient,
                double         *limiter)
{
  constexpr int nc = dim + 2;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    double        rhs[nc][dim] = {};
    double        q_min[nc], q_max[nc];
    const double *wi = W + i * nc;
    for (int c = 0; c < nc; ++c)
      q_min[c] = q_max[c] = wi[c];
    const double *xi = &mesh.centroid[i * dim];
    for (unsigned int k = mesh.neighbour_start[i];
         k < mesh.neighbour_start[i + 1];
         ++k)
    {
      const unsigned int j  = mesh.neighbour[k];
      const double      *wj = W + j * nc;
      const double      *xj = &mesh.centroid[j * dim];
      for (int c = 0; c < nc; ++c)
      {
        const double dq = wj[c] - wi[c];
        for (int d = 0; d < dim; ++d)
          rhs[c][d] += (xj[d] - xi[d]) * dq;
        q_min[c] = std::min (q_min[c], wj[c]);
        q_max[c] = std::max (q_max[c], wj[c]);
      }
    }
    const double *M = &mesh.lsq_inverse[i * dim * dim];
    double       *g = gradient + i * nc * dim;
    for (int c = 0; c < nc; ++c)
      for (int d = 0; d < dim; ++d)
      {
        double sum = 0;
        for (int e = 0; e < dim; ++e)
          sum += M[d * dim + e] * rhs[c][e];
        g[c * dim + d] = sum;
      }
    const unsigned int stride = settings.limiter_values (nc);
    double            *phi_out =
        settings.stores_limiter_factors () ? limiter + i * stride : nullptr;
    // The characteristic limiter: a cell at an open boundary takes the
    // Barth–Jespersen state at all of its faces (its boundary faces need
    // the bounds, and a per-wave interior face next to them kept an
    // entropy error behind after Toro 3's contact left the domain).
    if (settings.limiter == Limiter::characteristic)
    {
      phi_out[nc] = 0;
      for (unsigned int k = mesh.boundary_start[i];
           k < mesh.boundary_start[i + 1];
           ++k)
        if (is_open (mesh.conditions
                         [mesh.boundary_condition[mesh.boundary_of_cell[k]]]
                             .type))
          phi_out[nc] = 1;
    }
    if (settings.limiter == Limiter::none)
    {
      if (phi_out)
        std::fill (phi_out, phi_out + nc, 1.);
      continue;
    }
    // Limit with the face centroids of the cell (interior faces through the
    // neighbours' midpoints would need the face list; the centroid
    // differences bound them for the meshes used here).
    // Venkatakrishnan's threshold (K h)^3 = K^3 V^(3/dim), precomputed.
    const double eps2 = settings.limiter == Limiter::venkatakrishnan
                            ? mesh.venkatakrishnan_threshold[i]
                            : 0.;
    // Barth–Jespersen and Venkatakrishnan: the factor decreases with the
    // change towards a neighbour on either side of the bound, so only the
    // largest increase and the largest decrease over the neighbours count:
    // one pass of dot products, then two evaluations per component.
    // Minmod is Barth–Jespersen with half the neighbour range as the bound:
    // in 1D with the central gradient this is exactly minmod(a, b) / h, and
    // unlike a ratio per neighbour (whose sign flips with the round-off of a
    // vanishing directional change) it is continuous in the data.
    double up[nc], down[nc];
    for (int c = 0; c < nc; ++c)
      up[c] = down[c] = 0;
    for (unsigned int k = mesh.neighbour_start[i];
         k < mesh.neighbour_start[i + 1];
         ++k)
    {
      const double *xj = &mesh.centroid[mesh.neighbour[k] * dim];
      double        half[dim];
      for (int d = 0; d < dim; ++d)
        half[d] = 0.5 * (xj[d] - xi[d]);
      for (int c = 0; c < nc; ++c)
      {
        double delta = 0;
        for (int d = 0; d < dim; ++d)
          delta += g[c * dim + d] * half[d];
        up[c]   = std::max (up[c], delta);
        down[c] = std::min (down[c], delta);
      }
    }
    // Open boundary faces too: a cell's reconstruction must stay within
    // the bounds at its open boundary faces as at its interior ones (else
    // the cell ahead of a shock leaving the domain keeps a steep one-sided
    // gradient and its interior face takes a post-shock state: negative
    // pressure in Toro's test 3 as the shock leaves). Walls mirror the
    // reconstructed state, so the flux through them stays consistent; they
    // are not bounded by the neighbours (that costs accuracy, e.g. the
    // rarefaction behind a receding piston) but only kept positive: the
    // density and pressure at a wall face stay above half the cell's
    // (else a strong shock arriving at a wall gives the cell ahead of it a
    // gradient that extrapolates to a negative wall state; the face then
    // fell back to first order while the other face kept the post-shock
    // value, and the cell lost positivity: pressure ratio 1e6 at a wall).
    double wall_down[nc];
    for (int c = 0; c < nc; ++c)
      wall_down[c] = 0;
    for (unsigned int k = mesh.boundary_start[i];
         k < mesh.boundary_start[i + 1];
         ++k)
    {
      const unsigned int f = mesh.boundary_of_cell[k];
      const bool         wall =
          !is_open (mesh.conditions[mesh.boundary_condition[f]].type);
      const double *xf = &mesh.boundary_face_centroid[f * dim];
      for (int c = 0; c < nc; ++c)
      {
        double delta = 0;
        for (int d = 0; d < dim; ++d)
          delta += g[c * dim + d] * (xf[d] - xi[d]);
        if (wall)
          wall_down[c] = std::min (wall_down[c], delta);
        else
        {
          up[c]   = std::max (up[c], delta);
          down[c] = std::min (down[c], delta);
        }
      }
    }
    const double range = settings.limiter == Limiter::minmod ? 0.5 : 1.;
    for (int c = 0; c < nc; ++c)
    {
      const double below = range * (q_min[c] - wi[c]);
      const double above = range * (q_max[c] - wi[c]);
      // (Venkatakrishnan's function exceeds 1 for small changes: capped.)
      double phi = std::min (
          1.,
          std::min (limit (settings.limiter, up[c], below, above, eps2),
                    limit (settings.limiter, down[c], below, above, eps2)));
      if ((c == 0 || c == nc - 1) && wall_down[c] < -0.5 * wi[c])
        phi = std::min (phi, -0.5 * wi[c] / wall_down[c]);
      if (phi_out)
        phi_out[c] = phi;
      else
        for (int d = 0; d < dim; ++d)
          g[c * dim + d] *= phi;
    }
  }
}

// phi: the Barth–Jespersen factors per component where they are stored
// apart from the gradients (Navier–Stokes, whose faces need the unlimited
// gradients, and the characteristic limiter's flagged cells), or nullptr
// (the gradients are limited already).
template <int dim>
inline euler::Primitive<dim>
reconstruct (const double *w,
             const double *g,
             const double *phi,
             const double *x_cell,
             const double *x_face,
             const bool    second_order,
             bool         &fell_back)
{
  constexpr int         nc = dim + 2;
  euler::Primitive<dim> s;
  double                q[nc];
  for (int c = 0; c < nc; ++c)
  {
    q[c] = w[c];
    if (second_order)
    {
      double dq = 0;
      for (int d = 0; d < dim; ++d)
        dq += g[c * dim + d] * (x_face[d] - x_cell[d]);
      q[c] += phi ? phi[c] * dq : dq;
    }
  }
  if (second_order && !(q[0] > 0 && q[nc - 1] > 0))
  {
    // Positivity: first order at this face.
    fell_back = true;
    for (int c = 0; c < nc; ++c)
      q[c] = w[c];
  }
  s.rho = q[0];
  for (int d = 0; d < dim; ++d)
    s.u[d] = q[1 + d];
  s.p = q[nc - 1];
  return s;
}

// The characteristic limiter's factors of the slope between a cell and its
// neighbour across a face, from the difference D to the neighbour and the
// cell's gradient projected on the same step, Q: the backward difference
// of a 1D stencil is C = 2 Q - D (Darwish & Moukalled 2003, Numer. Heat
// Transfer B 44: 91), and the factor is psi(D, C) / Q, so that the face
// takes factor x (gradient . (x_f - x_c)): exact for linear data on any
// mesh, the 1D TVD limiter psi on a uniform one.
// MC (van Leer 1977): psi = minmod(2 D, 2 C, (D + C) / 2).
inline double
mc_factor (const double D, const double Q)
{
  const double C = 2 * Q - D;
  if (!(D * C > 0))
    return 0;
  return std::min (1.,
                   2 * std::min (std::abs (D), std::abs (C)) / std::abs (Q));
}

// Superbee (Roe 1985): psi = max(minmod(2 D, C), minmod(D, 2 C)), the most
// compressive TVD limiter; for the linearly degenerate waves (contacts and
// shear layers), which no characteristic steepens.
inline double
superbee_factor (const double D, const double Q)
{
  const double C = 2 * Q - D;
  if (!(D * C > 0))
    return 0;
  const double a = std::abs (D), b = std::abs (C);
  return std::max (std::min (2 * a, b), std::min (a, 2 * b)) / std::abs (Q);
}

/**
 * The state of cell i at the face centroid xf of its face with cell j,
 * limited per wave of the Euler equations along the face normal n
 * (Toro, Riemann Solvers, sec. 14.4.3): the primitive changes dW map to the
 * wave strengths a_- = (dp - rho c du_n) / 2c^2, a_0 = drho - dp / c^2,
 * a_+ = (dp + rho c du_n) / 2c^2 and the shear du - du_n n at the cell's
 * state; MC limits the acoustic waves, superbee the entropy and shear
 * waves at captured contacts and slip lines (which then stay two to three
 * cells wide instead of spreading like sqrt(t)), MC elsewhere. The face
 * state stays within the two cells' values: positive.
 */
template <int dim>
inline euler::Primitive<dim>
reconstruct_characteristic (const double *wi,
                            const double *wj,
                            const double *g,
                            const double *xi,
                            const double *xj,
                            const double *xf,
                            const double *n,
                            const double  gamma)
{
  constexpr int nc = dim + 2;
  // A jump between two cells of more than this fraction of the density
  // (entropy) or of the sound speed (shear) is a captured discontinuity.
  constexpr double jump_threshold = 0.05;
  double           D[nc], Q[nc], P[nc];
  for (int c = 0; c < nc; ++c)
  {
    double q = 0, p = 0;
    for (int d = 0; d < dim; ++d)
    {
      q += g[c * dim + d] * (xj[d] - xi[d]);
      p += g[c * dim + d] * (xf[d] - xi[d]);
    }
    D[c] = wj[c] - wi[c];
    Q[c] = q;
    P[c] = p;
  }
  const double rho = wi[0], c2 = gamma * wi[nc - 1] / rho;
  const double rc = rho * std::sqrt (c2);
  // Wave strengths of a change V: acoustic minus, entropy, acoustic plus.
  auto waves = [&] (const double *V,
                    double       &minus,
                    double       &entropy,
                    double       &plus,
                    double       &un)
  {
    un = 0;
    for (int d = 0; d < dim; ++d)
      un += V[1 + d] * n[d];
    minus   = 0.5 * (V[nc - 1] - rc * un) / c2;
    plus    = 0.5 * (V[nc - 1] + rc * un) / c2;
    entropy = V[0] - V[nc - 1] / c2;
  };
  double Dm, D0, Dp, Dn, Qm, Q0, Qp, Qn, Pm, P0, Pp, Pn;
  waves (D, Dm, D0, Dp, Dn);
  waves (Q, Qm, Q0, Qp, Qn);
  waves (P, Pm, P0, Pp, Pn);
  const double am = mc_factor (Dm, Qm) * Pm;
  const double ap = mc_factor (Dp, Qp) * Pp;
  // Superbee only at a captured discontinuity: where the entropy jump to
  // the neighbour is a sizeable part of the density (a smooth profile
  // resolved by the mesh has small jumps per cell and keeps MC's second
  // order: thermal layers, vortices), is most of the jump (acoustic waves
  // carry shocks and rarefactions) and the gas is not expanding: in a
  // rarefaction into near vacuum superbee steepened the entropy errors
  // of the expansion into hot spots (the receding 15 km/s piston: the step
  // collapsed; with MC it runs without a retry).
  double expansion = 0; // (u_j - u_i) . e_ij / c: > 0 where the gas expands
  {
    double distance = 0;
    for (int d = 0; d < dim; ++d)
    {
      expansion += D[1 + d] * (xj[d] - xi[d]);
      distance += (xj[d] - xi[d]) * (xj[d] - xi[d]);
    }
    expansion /= std::sqrt (distance * c2);
  }
  const bool contact = std::abs (D0) > jump_threshold * rho &&
                       std::abs (D0) > std::abs (Dm) + std::abs (Dp) &&
                       expansion < 0.05;
  const double a0 =
      (contact ? superbee_factor (D0, Q0) : mc_factor (D0, Q0)) * P0;
  const double dun = rc / (rho * rho) * (ap - am); // (c / rho)(a+ - a-)
  euler::Primitive<dim> s;
  s.rho = wi[0] + am + a0 + ap;
  // Shear: superbee at a captured slip line (a jump of the tangential
  // velocity above jump_threshold c), MC in smooth shear.
  double shear_jump = 0;
  for (int d = 0; d < dim; ++d)
    shear_jump += (D[1 + d] - Dn * n[d]) * (D[1 + d] - Dn * n[d]);
  const bool slip_line = shear_jump > jump_threshold * jump_threshold * c2;
  for (int d = 0; d < dim; ++d)
  {
    const double Dt = D[1 + d] - Dn * n[d], Qt = Q[1 + d] - Qn * n[d];
    const double shear =
        (slip_line ? superbee_factor (Dt, Qt) : mc_factor (Dt, Qt)) *
        (P[1 + d] - Pn * n[d]);
    s.u[d] = wi[1 + d] + dun * n[d] + shear;
  }
  s.p = wi[nc - 1] + c2 * (am + ap);
  // The waves are limited one by one, so their sum can overshoot the two
  // cells' values (in near vacuum the velocity by far: du_n carries c /
  // rho): clipped to the range of the two cells, as a monotone
  // reconstruction is, the face states stay positive and bounded. The
  // temperature p / rho too: a face of near vacuum could otherwise take
  // the low density of one cell and the high pressure of the other, a
  // sound speed far above both (the receding 15 km/s piston's step
  // collapsed).
  auto clip = [] (const double q, const double a, const double b)
  { return std::clamp (q, std::min (a, b), std::max (a, b)); };
  s.rho = clip (s.rho, wi[0], wj[0]);
  for (int d = 0; d < dim; ++d)
    s.u[d] = clip (s.u[d], wi[1 + d], wj[1 + d]);
  s.p = clip (s.p, wi[nc - 1], wj[nc - 1]);
  s.p = s.rho * clip (s.p / s.rho, wi[nc - 1] / wi[0], wj[nc - 1] / wj[0]);
  return s;
}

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

template <int dim, bool Viscous>
double
residual_impl (Mesh           &mesh,
               const Settings &settings,
               const double   *W,
               const double   *gradient,
               const double   *limiter,
               const double   *shock_flags,
               double         *residual,
               unsigned long  &fallbacks)
{
  // HLLC is blended towards HLLE by the larger shock weight of a face's
  // cells (continuous, so round-off stays round-off).
  const bool switching = shock_flags && settings.flux == euler::FluxType::hllc;
  constexpr int nc     = dim + 2;
  std::fill (residual, residual + std::size_t (mesh.n_owned) * nc, 0.);
  // Gap closure: the faces of closed cells carry no flux in the face loops
  // (their area is zeroed for the loops and restored below).
  const unsigned int n_closed    = mesh.closed_face.size ();
  double            *closed_area = mesh.closed_face_area.data ();
  for (unsigned int k = 0; k < n_closed; ++k)
  {
    const unsigned int f = mesh.closed_face[k];
    closed_area[k]       = mesh.area[f];
    mesh.area[f]         = 0;
  }
  // Per owned cell: sum of |lambda| A over its faces (time step).
  std::vector<double> &rate = mesh.rate;
  std::fill (rate.begin (), rate.end (), 0.);
  const bool         second    = settings.second_order;
  const bool         low_mach  = second && settings.low_mach_correction;
  const bool         turbulent = Viscous && mesh.turbulence;
  const Turbulence  &model     = settings.turbulence;
  const double       y_v       = turbulent ? model.sublayer_edge () : 0.;
  const unsigned int nf        = mesh.left.size ();
  const double       R_gas     = settings.gas_constant;
  // Viscous diffusivity bound max(4/3, gamma/Pr) mu / rho, per mu / rho.
  const double nu_factor =
      std::max (4. / 3., settings.gamma / settings.prandtl);
  // Axisymmetric: v / r of the velocity u at the face centroid xf (0 on
  // the axis, where the face has no area; 0 for a plane flow).
  const bool            axisymmetric = dim == 2 && mesh.axisymmetric;
  [[maybe_unused]] auto hoop_rate =
      [axisymmetric] (const double *u, const double *xf)
  { return axisymmetric && xf[1] > 0 ? u[1] / xf[1] : 0.; };
  // The state of cell c reconstructed at the face centroid xf.
  const bool         factors = settings.stores_limiter_factors ();
  const unsigned int stride  = settings.limiter_values (nc);
  auto state_at = [&] (const unsigned int c, const double *xf, bool &fell_back)
  {
    return reconstruct<dim> (W + c * nc,
                             gradient + c * nc * dim,
                             factors ? limiter + c * stride : nullptr,
                             &mesh.centroid[c * dim],
                             xf,
                             second,
                             fell_back);
  };
  // The state of cell c at the face centroid xf of its face with cell o
  // (normal n): limited per wave with the characteristic limiter.
  // (Not with the low-Mach correction: at low Mach number the acoustic
  // strengths are +-rho du_n / 2c to leading order and the pressure change
  // is their small difference, which two limiter factors swamp with
  // O(rho c du); the correction then leaves that undamped: the low-Mach
  // vortex gained 74 % kinetic energy. Barth–Jespersen then, whose factors
  // the characteristic limiter keeps.)
  const bool characteristic = second &&
                              settings.limiter == Limiter::characteristic &&
                              !settings.low_mach_correction;
  auto interior_state = [&] (const unsigned int c,
                             const unsigned int o,
                             const double      *xf,
                             const double      *n,
                             bool              &fell_back)
  {
    // (Flagged: a cell at an open boundary or at first order.)
    if (!characteristic || limiter[c * stride + nc] > 0)
      return state_at (c, xf, fell_back);
    return reconstruct_characteristic<dim> (W + c * nc,
                                            W + o * nc,
                                            gradient + c * nc * dim,
                                            &mesh.centroid[c * dim],
                                            &mesh.centroid[o * dim],
                                            xf,
                                            n,
                                            settings.gamma);
  };
  // The state of cell c at its wall face f (centroid xf, normal n, wall
  // velocity u_wall or nullptr for a slip wall moving at normal speed s):
  // the characteristic limiter takes the cell's mirror image across the
  // face as the neighbour, so that all faces of the cell are limited alike
  // (in 1D the wall cell is then reconstructed as an interior cell whose
  // neighbour is the wall's image). That path leaves fell_back unset: its
  // face state is clipped to the two states' bounds, positive without a
  // fallback.
  auto wall_state = [&] (const unsigned int c,
                         const double      *xf,
                         const double      *n,
                         const double      *u_wall,
                         const double       s,
                         bool              &fell_back)
  {
    if (!characteristic || limiter[c * stride + nc] > 0)
      return state_at (c, xf, fell_back);
    const double *w  = W + c * nc;
    const double *xc = &mesh.centroid[c * dim];
    double        mirror[nc], x_mirror[dim], un = 0, along = 0;
    for (int d = 0; d < dim; ++d)
    {
      un += w[1 + d] * n[d];
      along += (xf[d] - xc[d]) * n[d];
    }
    mirror[0]      = w[0];
    mirror[nc - 1] = w[nc - 1];
    for (int d = 0; d < dim; ++d)
    {
      mirror[1 + d] =
          u_wall ? 2 * u_wall[d] - w[1 + d] : w[1 + d] - 2 * (un - s) * n[d];
      x_mirror[d] = xc[d] + 2 * along * n[d];
    }
    return reconstruct_characteristic<dim> (w,
                                            mirror,
                                            gradient + c * nc * dim,
                                            xc,
                                            x_mirror,
                                            xf,
                                            n,
                                            settings.gamma);
  };
  // The faces in batches (gather the reconstructed states, one vectorised
  // Riemann loop, add the viscous fluxes face by face, scatter); a batch
  // past the last face repeats that face and drops the copies.
  FaceBatch<dim> batch, hlle_batch;
  double         weight[face_batch];
  for (unsigned int f0 = 0; f0 < nf; f0 += face_batch)
  {
    const unsigned int nb        = std::min (face_batch, nf - f0);
    bool               any_shock = false;
    for (unsigned int b = 0; b < face_batch; ++b)
    {
      const unsigned int f = f0 + std::min (b, nb - 1);
      const unsigned int l = mesh.left[f], r = mesh.right[f];
      const double      *xf        = &mesh.face_centroid[f * dim];
      bool               fell_back = false;
      const double      *n         = &mesh.normal[f * dim];
      const auto         L         = interior_state (l, r, xf, n, fell_back);
      const auto         R         = interior_state (r, l, xf, n, fell_back);
      fallbacks += fell_back && b < nb;
      const double s = mesh.moving ? mesh.face_speed[f] : 0.;
      batch.rho_l[b] = L.rho;
      batch.p_l[b]   = L.p;
      batch.rho_r[b] = R.rho;
      batch.p_r[b]   = R.p;
      for (int d = 0; d < dim; ++d)
      {
        batch.u_l[d][b]    = L.u[d] - s * mesh.normal[f * dim + d];
        batch.u_r[d][b]    = R.u[d] - s * mesh.normal[f * dim + d];
        batch.normal[d][b] = mesh.normal[f * dim + d];
      }
      if (low_mach)
        scale_velocity_jump<dim> (batch, b, settings.gamma);
      weight[b] = switching ? std::max (shock_flags[l], shock_flags[r]) : 0.;
      any_shock |= weight[b] > 0;
    }
    batch_flux<dim> (settings.flux, batch, settings.gamma);
    if (any_shock)
    {
      // The shock switch: HLLE blended in by the weight.
      hlle_batch = batch;
      batch_flux<euler::FluxType::hlle> (hlle_batch, settings.gamma);
      for (unsigned int b = 0; b < face_batch; ++b)
      {
        const double w = std::min (weight[b], 1.);
        if (w <= 0)
          continue;
        for (int c = 0; c < nc; ++c)
          batch.flux[c][b] =
              w >= 1 ? hlle_batch.flux[c][b]
                     : (1 - w) * batch.flux[c][b] + w * hlle_batch.flux[c][b];
        batch.speed[b] = std::max (batch.speed[b], hlle_batch.speed[b]);
      }
    }
    for (unsigned int b = 0; b < nb; ++b)
    {
      const unsigned int f = f0 + b;
      const unsigned int l = mesh.left[f], r = mesh.right[f];
      const double       A = mesh.area[f];
      if (mesh.moving)
      {
        double F[nc];
        for (int c = 0; c < nc; ++c)
          F[c] = batch.flux[c][b];
        from_face_frame<dim> (F, &mesh.normal[f * dim], mesh.face_speed[f]);
        for (int c = 0; c < nc; ++c)
          batch.flux[c][b] = F[c];
      }
      if (turbulent)
        mesh.face_mass_flux[f] = batch.flux[0][b];
      if constexpr (Viscous)
      {
        const double *wl = W + l * nc, *wr = W + r * nc;
        double        Gl[dim][dim], Gr[dim][dim], gTl[dim], gTr[dim];
        velocity_temperature_gradient<dim> (
            wl, gradient + l * nc * dim, R_gas, Gl, gTl);
        velocity_temperature_gradient<dim> (
            wr, gradient + r * nc * dim, R_gas, Gr, gTr);
        double       e[dim];
        const double distance = unit_vector<dim> (
            &mesh.centroid[l * dim], &mesh.centroid[r * dim], e);
        double       G[dim][dim], gT[dim], u[dim];
        const double Tl = wl[nc - 1] / (wl[0] * R_gas);
        const double Tr = wr[nc - 1] / (wr[0] * R_gas);
        for (int i = 0; i < dim; ++i)
        {
          for (int j = 0; j < dim; ++j)
            G[i][j] = 0.5 * (Gl[i][j] + Gr[i][j]);
          correct_along<dim> (G[i], e, wr[1 + i] - wl[1 + i], distance);
          u[i] = 0.5 * (wl[1 + i] + wr[1 + i]);
        }
        for (int j = 0; j < dim; ++j)
          gT[j] = 0.5 * (gTl[j] + gTr[j]);
        correct_along<dim> (gT, e, Tr - Tl, distance);
        double       Fv[nc];
        const auto   el = eddy_state<dim> (settings, mesh, wl, l);
        const auto   er = eddy_state<dim> (settings, mesh, wr, r);
        const double mu =
            viscous_flux<dim> (settings,
                               u,
                               0.5 * (Tl + Tr),
                               G,
                               gT,
                               &mesh.normal[f * dim],
                               hoop_rate (u, &mesh.face_centroid[f * dim]),
                               Fv,
                               0.5 * (el.mu_t + er.mu_t),
                               0.5 * (el.rho_k + er.rho_k));
        for (int c = 0; c < nc; ++c)
          batch.flux[c][b] -= Fv[c];
        batch.speed[b] +=
            2 * nu_factor * mu / (0.5 * (wl[0] + wr[0])) / distance;
      }
      if (mesh.left_owned[f])
      {
        for (int c = 0; c < nc; ++c)
          residual[l * nc + c] -= batch.flux[c][b] * A;
        rate[l] += batch.speed[b] * A;
      }
      if (mesh.right_owned[f])
      {
        for (int c = 0; c < nc; ++c)
          residual[r * nc + c] += batch.flux[c][b] * A;
        rate[r] += batch.speed[b] * A;
      }
    }
  }
  const unsigned int nb  = mesh.boundary_cell.size ();
  const double       gam = settings.gamma;
  for (unsigned int f = 0; f < nb; ++f)
  {
    const unsigned int       i  = mesh.boundary_cell[f];
    const double            *n  = &mesh.boundary_normal[f * dim];
    const double            *xf = &mesh.boundary_face_centroid[f * dim];
    const BoundaryCondition &bc = mesh.conditions[mesh.boundary_condition[f]];
    bool                     fell_back = false;
    // A moving boundary face: the boundary condition in its frame.
    const double  s = mesh.moving ? mesh.boundary_speed[f] : 0.;
    const double *u_surface =
        mesh.moving ? &mesh.boundary_wall_velocity[f * dim] : bc.u;
    // A no-slip wall moves along itself with the surface and normal to
    // itself at the face's speed s, the one of the swept volume that the
    // geometric conservation law uses: the vertices' mean velocity differs
    // from it on a turning face, and the mirror state would then push mass
    // through the wall.
    double u_wall[dim], surface_normal = 0;
    for (int d = 0; d < dim; ++d)
      surface_normal += u_surface[d] * n[d];
    for (int d = 0; d < dim; ++d)
      u_wall[d] = u_surface[d] - (surface_normal - s) * n[d];
    auto L =
        is_open (bc.type)
            ? state_at (i, xf, fell_back)
            : wall_state (i,
                          xf,
                          n,
                          bc.type == Boundary::no_slip_wall ? u_wall : nullptr,
                          s,
                          fell_back);
    fallbacks += fell_back;
    if (mesh.moving)
      to_face_frame<dim> (L.u, n, s);
    double un = 0;
    for (int d = 0; d < dim; ++d)
      un += L.u[d] * n[d];
    // The outside state of the Riemann problem.
    euler::Primitive<dim> R = L;
    switch (bc.type)
    {
    case Boundary::transmissive:
      break;
    case Boundary::slip_wall:
    case Boundary::symmetry:
      for (int d = 0; d < dim; ++d)
        R.u[d] = L.u[d] - 2 * un * n[d];
      break;
    case Boundary::no_slip_wall:
      // Mirror about the wall velocity: zero mass flux through the wall.
      for (int d = 0; d < dim; ++d)
        R.u[d] = 2 * (u_wall[d] - s * n[d]) - L.u[d];
      break;
    case Boundary::supersonic_inflow:
      R.rho = bc.rho;
      for (int d = 0; d < dim; ++d)
        R.u[d] = bc.u[d] - s * n[d];
      R.p = bc.p;
      break;
    case Boundary::subsonic_inflow:
    {
      // Total pressure and temperature with the static pressure from the
      // inside: isentropic expansion p0/p = (1 + (gamma-1)/2 M^2)^(gamma /
      // (gamma-1)); M = 0 when the inside pressure reaches p0.
      const double p  = std::min (L.p, bc.total_pressure);
      const double m2 = 2 / (gam - 1) *
                        (std::pow (bc.total_pressure / p, (gam - 1) / gam) - 1);
      const double T = bc.total_temperature / (1 + 0.5 * (gam - 1) * m2);
      R.p            = p;
      R.rho          = p / (R_gas * T);
      const double speed_of_flow = std::sqrt (m2 * gam * R_gas * T);
      for (int d = 0; d < dim; ++d)
        R.u[d] = speed_of_flow * bc.direction[d] - s * n[d];
      break;
    }
    case Boundary::subsonic_outflow:
    {
      // Static pressure, unless the flow leaves supersonically.
      const double c = std::sqrt (gam * L.p / L.rho);
      if (un < c)
        R.p = bc.p;
      break;
    }
    }
    double F[nc];
    double speed = euler::numerical_flux<dim> (settings.flux, L, R, n, gam, F);
    if (mesh.moving)
      from_face_frame<dim> (F, n, s);
    if constexpr (Viscous)
    {
      // Walls and inflows: the face gradient from the cell's with the jump
      // to the boundary value along centroid -> face. Slip walls and
      // symmetry planes: no shear traction and no heat flux, the normal
      // viscous stress from the cell's gradient. Open boundaries: the
      // cell's gradient.
      const double *wi = W + i * nc;
      double        G[dim][dim], gT[dim], u[dim], e[dim];
      velocity_temperature_gradient<dim> (
          wi, gradient + i * nc * dim, R_gas, G, gT);
      const double distance = unit_vector<dim> (&mesh.centroid[i * dim], xf, e);
      const double Ti       = wi[nc - 1] / (wi[0] * R_gas);
      double       Tf       = Ti;
      for (int d = 0; d < dim; ++d)
        u[d] = wi[1 + d];
      const bool wall   = bc.type == Boundary::no_slip_wall;
      const bool inflow = bc.type == Boundary::supersonic_inflow;
      const bool mirror =
          bc.type == Boundary::slip_wall || bc.type == Boundary::symmetry;
      if (wall || inflow)
      {
        for (int d = 0; d < dim; ++d)
        {
          const double ub = wall ? u_wall[d] : bc.u[d];
          correct_along<dim> (G[d], e, ub - wi[1 + d], distance);
          u[d] = ub;
        }
        if (inflow || bc.isothermal)
        {
          Tf = inflow ? bc.p / (bc.rho * R_gas) : bc.wall_temperature;
          correct_along<dim> (gT, e, Tf - Ti, distance);
        }
      }
      if (mirror || (wall && !bc.isothermal))
      {
        // Adiabatic: no heat flux through the face.
        double gn = 0;
        for (int d = 0; d < dim; ++d)
          gn += gT[d] * n[d];
        for (int d = 0; d < dim; ++d)
          gT[d] -= gn * n[d];
      }
      double Fv[nc];
      // (At a wall k vanishes; a wall function carries the turbulent
      // shear and heat flux.)
      const auto ei =
          wall ? EddyState () : eddy_state<dim> (settings, mesh, wi, i);
      double mu = viscous_flux<dim> (
          settings, u, Tf, G, gT, n, hoop_rate (u, xf), Fv, ei.mu_t, ei.rho_k);
      if (turbulent && wall && model.low_reynolds)
      {
        // The sublayer resolved: y+ = y sqrt(rho tau_w) / mu of the wall
        // cell from the wall shear.
        double tnn = 0, shear = 0, along = 0;
        for (int d = 0; d < dim; ++d)
        {
          tnn += Fv[1 + d] * n[d];
          along += (xf[d] - mesh.centroid[i * dim + d]) * n[d];
        }
        for (int d = 0; d < dim; ++d)
          shear += (Fv[1 + d] - tnn * n[d]) * (Fv[1 + d] - tnn * n[d]);
        mesh.wall_y_star[f] = std::abs (along) *
                              std::sqrt (wi[0] * std::sqrt (shear)) /
                              settings.viscosity_at (Ti);
      }
      else if (turbulent && wall)
      {
        // The standard wall function: the shear along the wall from the log
        // law at the cell's distance y from it, the normal stress from the
        // gradient; an isothermal wall's heat flux rho c_p u* (T_w - T) / T+
        // with T+ = Pr y* in the sublayer, else Pr_t (ln(E y*) / kappa + P)
        // (Jayatilleke 1969); an adiabatic wall none.
        double v[dim], vn = 0, along = 0;
        for (int d = 0; d < dim; ++d)
        {
          v[d] = wi[1 + d] - u_wall[d];
          vn += v[d] * n[d];
          along += (xf[d] - mesh.centroid[i * dim + d]) * n[d];
        }
        double speed_t = 0;
        for (int d = 0; d < dim; ++d)
        {
          v[d] -= vn * n[d];
          speed_t += v[d] * v[d];
        }
        speed_t           = std::sqrt (speed_t);
        const double y    = std::abs (along);
        const double mu_w = settings.viscosity_at (Ti);
        const auto   law  = wall_law (
            model, y_v, wi[0], mu_w, mesh.turbulence[2 * i], speed_t, y);
        double tnn = 0, energy = 0;
        for (int d = 0; d < dim; ++d)
          tnn += Fv[1 + d] * n[d];
        for (int d = 0; d < dim; ++d)
        {
          Fv[1 + d] =
              tnn * n[d] - (speed_t > 0 ? law.shear * v[d] / speed_t : 0.);
          energy += u_wall[d] * Fv[1 + d];
        }
        if (bc.isothermal)
        {
          const double Pr     = settings.prandtl;
          double       T_plus = Pr * law.y_star;
          if (law.y_star > y_v)
            T_plus =
                std::min (T_plus,
                          model.prandtl * (std::log (model.E () * law.y_star) /
                                               model.kappa +
                                           model.jayatilleke (Pr)));
          const double cp = settings.gamma * R_gas / (settings.gamma - 1);
          energy +=
              wi[0] * cp * law.u_star * (bc.wall_temperature - Ti) / T_plus;
        }
        Fv[nc - 1]          = energy;
        mesh.wall_y_star[f] = law.y_star;
        if (speed_t > 0)
          mu = std::max (mu, law.shear * y / speed_t);
      }
      if (mirror)
      {
        // Keep the normal stress n . tau n only; u . n = 0 on the face, so
        // no work is done.
        double tnn = 0;
        for (int d = 0; d < dim; ++d)
          tnn += Fv[1 + d] * n[d];
        for (int d = 0; d < dim; ++d)
          Fv[1 + d] = tnn * n[d];
        Fv[nc - 1] = 0;
      }
      for (int c = 0; c < nc; ++c)
        F[c] -= Fv[c];
      speed += 2 * nu_factor * mu / wi[0] / (2 * distance);
    }
    const double A = mesh.boundary_area[f];
    for (int c = 0; c < nc; ++c)
      residual[i * nc + c] -= F[c] * A;
    for (int d = 0; d < dim; ++d)
      mesh.boundary_traction[f * dim + d] = F[1 + d];
    mesh.boundary_energy_flux[f] = F[nc - 1];
    mesh.boundary_mass_flux[f]   = F[0];
    rate[i] += speed * A;
  }
  if constexpr (dim == 2)
    if (mesh.axisymmetric)
      // The hoop stress: int (p - tau_thth)/r dV = 2 pi int (p - tau_thth)
      // dA of the meridian plane pushes the radial momentum outwards; the
      // pressure part balances the pressure on the ring's faces of a gas
      // at rest to round-off. tau_thth = mu (2 v/r - 2/3 div u) from the
      // cell's (unlimited) gradient at its centroid (r > 0 there).
      for (unsigned int i = 0; i < mesh.n_owned; ++i)
      {
        const double *wi     = W + i * nc;
        double        source = wi[nc - 1];
        if constexpr (Viscous)
        {
          double G[dim][dim], gT[dim];
          velocity_temperature_gradient<dim> (
              wi, gradient + i * nc * dim, R_gas, G, gT);
          const double hoop = wi[2] / mesh.centroid[i * dim + 1];
          const double T    = wi[nc - 1] / (wi[0] * R_gas);
          const auto   e    = eddy_state<dim> (settings, mesh, wi, i);
          source -= (settings.viscosity_at (T) + e.mu_t) *
                        (2 * hoop - 2. / 3. * (G[0][0] + G[1][1] + hoop)) -
                    2. / 3. * e.rho_k;
        }
        residual[i * nc + 2] += source * mesh.meridian_area[i];
      }
  if (settings.body_force)
    // A uniform body acceleration g: rho g V on the momentum, rho g . u V
    // on the energy (its work).
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
    {
      const double *wi   = W + i * nc;
      const double  m    = wi[0] * mesh.volume[i];
      double        work = 0;
      for (int d = 0; d < dim; ++d)
      {
        residual[i * nc + 1 + d] += m * settings.body_acceleration[d];
        work += settings.body_acceleration[d] * wi[1 + d];
      }
      residual[i * nc + nc - 1] += m * work;
    }
  if (!mesh.closed.empty ())
  {
    // The walls of the closed cells, seen from the open side: the slip
    // wall's Riemann problem in the frame of the moving face, along the
    // normal out of the open cell.
    for (unsigned int k = 0; k < n_closed; ++k)
    {
      const unsigned int f = mesh.closed_face[k];
      const double       A = closed_area[k];
      mesh.area[f]         = A;
      const unsigned int l = mesh.left[f], r = mesh.right[f];
      const bool left_open = !mesh.closed[l], right_open = !mesh.closed[r];
      double     flux_out = 0;
      if (left_open != right_open &&
          (left_open ? mesh.left_owned[f] : mesh.right_owned[f]))
      {
        const unsigned int i    = left_open ? l : r;
        const double       sign = left_open ? 1. : -1.;
        double             n[dim];
        for (int d = 0; d < dim; ++d)
          n[d] = sign * mesh.normal[f * dim + d];
        const double s         = sign * mesh.face_speed[f];
        bool         fell_back = false;
        auto         L = state_at (i, &mesh.face_centroid[f * dim], fell_back);
        fallbacks += fell_back;
        to_face_frame<dim> (L.u, n, s);
        double un = 0;
        for (int d = 0; d < dim; ++d)
          un += L.u[d] * n[d];
        euler::Primitive<dim> R = L;
        for (int d = 0; d < dim; ++d)
          R.u[d] = L.u[d] - 2 * un * n[d];
        double       F[nc];
        const double speed =
            euler::numerical_flux<dim> (settings.flux, L, R, n, gam, F);
        from_face_frame<dim> (F, n, s);
        for (int c = 0; c < nc; ++c)
          residual[i * nc + c] -= F[c] * A;
        rate[i] += speed * A;
        flux_out = F[nc - 1];
      }
      mesh.closed_face_energy_flux[k] = flux_out;
    }
    // Closed cells hold V U; their boundary faces carry nothing.
    for (unsigned int f = 0; f < nb; ++f)
      if (mesh.closed[mesh.boundary_cell[f]])
      {
        for (int d = 0; d < dim; ++d)
          mesh.boundary_traction[f * dim + d] = 0;
        mesh.boundary_energy_flux[f] = 0;
        mesh.boundary_mass_flux[f]   = 0;
      }
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      if (mesh.closed[i])
      {
        for (int c = 0; c < nc; ++c)
          residual[i * nc + c] = 0;
        rate[i] = 0;
      }
  }
  double largest = 0;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    largest = std::max (largest, rate[i] / mesh.volume[i]);
  return largest;
}
} // namespace

void
compute_primitive (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *U,
                   double         *W)
{
  if (mesh.dim == 2)
    primitive_impl<2> (mesh, settings.gamma, U, W);
  else
    primitive_impl<3> (mesh, settings.gamma, U, W);
}

void
compute_shock_flags (const Mesh     &mesh,
                     const Settings &settings,
                     const double   *W,
                     double         *flags)
{
  const unsigned int nc = mesh.dim + 2, p = nc - 1;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    double low = W[i * nc + p], high = low;
    for (unsigned int k = mesh.neighbour_start[i];
         k < mesh.neighbour_start[i + 1];
         ++k)
    {
      const double q = W[mesh.neighbour[k] * nc + p];
      low            = std::min (low, q);
      high           = std::max (high, q);
    }
    // 0 up to half the ratio's excess, 1 from the ratio on, linear between.
    const double excess = settings.shock_switch_ratio - 1;
    flags[i] = std::clamp (2 * (high / low - 1) / excess - 1, 0., 1.);
  }
}

void
widen_shock_flags (const Mesh &mesh, const double *flags, double *wide)
{
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    double w = flags[i];
    for (unsigned int k = mesh.neighbour_start[i];
         k < mesh.neighbour_start[i + 1];
         ++k)
      w = std::max (w, flags[mesh.neighbour[k]]);
    wide[i] = w;
  }
}

void
compute_gradients (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *W,
                   double         *gradient,
                   double         *limiter)
{
  if (mesh.dim == 2)
    gradients_impl<2> (mesh, settings, W, gradient, limiter);
  else
    gradients_impl<3> (mesh, settings, W, gradient, limiter);
}

double
compute_residual (Mesh           &mesh,
                  const Settings &settings,
                  const double   *W,
                  const double   *gradient,
                  const double   *limiter,
                  const double   *shock_flags,
                  double         *residual,
                  unsigned long  &fallbacks)
{
  // The compile-time variants: [3D][Navier–Stokes].
  using Variant                           = double (*) (Mesh &,
                              const Settings &,
                              const double *,
                              const double *,
                              const double *,
                              const double *,
                              double *,
                              unsigned long &);
  static constexpr Variant variants[2][2] = {
      {residual_impl<2, false>, residual_impl<2, true>},
      {residual_impl<3, false>, residual_impl<3, true>}};
  return variants[mesh.dim == 3][settings.viscous](
      mesh, settings, W, gradient, limiter, shock_flags, residual, fallbacks);
}
} // namespace fv
} // namespace ricochet
