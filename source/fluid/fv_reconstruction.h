// Part of fv_kernel.cc (included there only, and so compiled with its
// RICOCHET_KERNEL_FLAGS): the cells' primitive variables, their limited
// least-squares gradients and the face reconstruction (MUSCL, per-wave).
#ifndef ricochet_source_fluid_fv_reconstruction_h
#define ricochet_source_fluid_fv_reconstruction_h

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
    // The neighbours of the cell two ahead, fetched early (those across
    // the slower mesh directions are far apart in memory).
    if (i + 2 < mesh.n_owned)
      for (unsigned int k = mesh.neighbour_start[i + 2];
           k < mesh.neighbour_start[i + 3];
           ++k)
      {
        __builtin_prefetch (W + mesh.neighbour[k] * nc);
        __builtin_prefetch (&mesh.centroid[mesh.neighbour[k] * dim]);
      }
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
    // (Per wave at every face, with the low-Mach correction off: the cell's
    // Barth–Jespersen factors are not read, so neither computed nor
    // stored.)
    if (settings.limiter == Limiter::characteristic &&
        !settings.low_mach_correction && phi_out[nc] == 0)
      continue;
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
// (Without branches, so that the loop over faces vectorises: where D C <= 0
// the quotient may be inf or NaN, and the selection drops it. The caller
// passes 1 / |Q|: one division for the two limiters of a wave.)
inline double
mc_factor (const double D, const double Q, const double inverse_abs_Q)
{
  const double C = 2 * Q - D;
  const double f =
      std::min (1., 2 * std::min (std::abs (D), std::abs (C)) * inverse_abs_Q);
  return D * C > 0 ? f : 0.;
}

// Superbee (Roe 1985): psi = max(minmod(2 D, C), minmod(D, 2 C)), the most
// compressive TVD limiter; for the linearly degenerate waves (contacts and
// shear layers), which no characteristic steepens.
inline double
superbee_factor (const double D, const double Q, const double inverse_abs_Q)
{
  const double C = 2 * Q - D;
  const double a = std::abs (D), b = std::abs (C);
  const double f =
      std::max (std::min (2 * a, b), std::min (a, 2 * b)) * inverse_abs_Q;
  return D * C > 0 ? f : 0.;
}

/// The characteristic reconstruction of N face states at once, one array
/// per quantity (lane b: cell i's state at the centroid x_f of its face
/// with cell j), so that the loop over the lanes vectorises: the inviscid
/// face loop fills two lanes per face (left and right), a wall face one.
template <int dim, unsigned int N> struct CharacteristicLanes
{
  static constexpr int nc = dim + 2;
  /// The two cells' primitive states.
  double wi[nc][N], wj[nc][N];
  /// Cell i's gradient of each component along x_j - x_i and x_f - x_i.
  double Q[nc][N], P[nc][N];
  /// x_j - x_i and the face's unit normal.
  double dx[dim][N], n[dim][N];
  /// The reconstructed face state.
  double rho[N], u[dim][N], p[N];

  /// Lane b: cell i (state wi, gradient g, centroid xi) at the centroid xf
  /// of its face with the cell of state wj and centroid xj, normal n.
  void
  set (const unsigned int b,
       const double      *w_i,
       const double      *w_j,
       const double      *g,
       const double      *xi,
       const double      *xj,
       const double      *xf,
       const double      *normal)
  {
    for (int c = 0; c < nc; ++c)
    {
      double q = 0, p_ = 0;
      for (int d = 0; d < dim; ++d)
      {
        q += g[c * dim + d] * (xj[d] - xi[d]);
        p_ += g[c * dim + d] * (xf[d] - xi[d]);
      }
      wi[c][b] = w_i[c];
      wj[c][b] = w_j[c];
      Q[c][b]  = q;
      P[c][b]  = p_;
    }
    for (int d = 0; d < dim; ++d)
    {
      dx[d][b] = xj[d] - xi[d];
      n[d][b]  = normal[d];
    }
  }

  euler::Primitive<dim>
  state (const unsigned int b) const
  {
    euler::Primitive<dim> s;
    s.rho = rho[b];
    for (int d = 0; d < dim; ++d)
      s.u[d] = u[d][b];
    s.p = p[b];
    return s;
  }
};

/**
 * The states of the lanes, limited per wave of the Euler equations along
 * the face normal n (Toro, Riemann Solvers, sec. 14.4.3): the primitive
 * changes dW map to the wave strengths a_- = (dp - rho c du_n) / 2c^2,
 * a_0 = drho - dp / c^2, a_+ = (dp + rho c du_n) / 2c^2 and the shear
 * du - du_n n at the cell's state; MC limits the acoustic waves, superbee
 * the entropy and shear waves at captured contacts and slip lines (which
 * then stay two to three cells wide instead of spreading like sqrt(t)), MC
 * elsewhere. The face state stays within the two cells' values: positive.
 */
template <int dim, unsigned int N>
inline void
characteristic_states (CharacteristicLanes<dim, N> &lanes, const double gamma)
{
  constexpr int nc = dim + 2;
  // A jump between two cells of more than this fraction of the density
  // (entropy) or of the sound speed (shear) is a captured discontinuity.
  constexpr double jump_threshold = 0.05;
#pragma GCC ivdep
  for (unsigned int b = 0; b < N; ++b)
  {
    double D[nc], Q[nc], P[nc], wi[nc], wj[nc], n[dim];
#pragma GCC unroll 8
    for (int c = 0; c < nc; ++c)
    {
      wi[c] = lanes.wi[c][b];
      wj[c] = lanes.wj[c][b];
      D[c]  = wj[c] - wi[c];
      Q[c]  = lanes.Q[c][b];
      P[c]  = lanes.P[c][b];
    }
#pragma GCC unroll 8
    for (int d = 0; d < dim; ++d)
      n[d] = lanes.n[d][b];
    const double rho = wi[0], c2 = gamma * wi[nc - 1] / rho;
    const double inverse_c2 = 1 / c2;
    const double rc         = rho * std::sqrt (c2);
    // Wave strengths of a change V: acoustic minus, entropy, acoustic plus.
    auto waves = [&] (const double *V,
                      double       &minus,
                      double       &entropy,
                      double       &plus,
                      double       &un)
    {
      un = 0;
#pragma GCC unroll 8
      for (int d = 0; d < dim; ++d)
        un += V[1 + d] * n[d];
      minus   = 0.5 * (V[nc - 1] - rc * un) * inverse_c2;
      plus    = 0.5 * (V[nc - 1] + rc * un) * inverse_c2;
      entropy = V[0] - V[nc - 1] * inverse_c2;
    };
    double Dm, D0, Dp, Dn, Qm, Q0, Qp, Qn, Pm, P0, Pp, Pn;
    waves (D, Dm, D0, Dp, Dn);
    waves (Q, Qm, Q0, Qp, Qn);
    waves (P, Pm, P0, Pp, Pn);
    const double am = mc_factor (Dm, Qm, 1 / std::abs (Qm)) * Pm;
    const double ap = mc_factor (Dp, Qp, 1 / std::abs (Qp)) * Pp;
    // Superbee only at a captured discontinuity: where the entropy jump to
    // the neighbour is a sizeable part of the density (a smooth profile
    // resolved by the mesh has small jumps per cell and keeps MC's second
    // order: thermal layers, vortices), is most of the jump (acoustic waves
    // carry shocks and rarefactions) and the gas is not expanding: in a
    // rarefaction into near vacuum superbee steepened the entropy errors
    // of the expansion into hot spots (the receding 15 km/s piston: the
    // step collapsed; with MC it runs without a retry).
    double expansion = 0; // (u_j - u_i) . e_ij / c: > 0 where the gas expands
    double distance  = 0;
#pragma GCC unroll 8
    for (int d = 0; d < dim; ++d)
    {
      expansion += D[1 + d] * lanes.dx[d][b];
      distance += lanes.dx[d][b] * lanes.dx[d][b];
    }
    expansion /= std::sqrt (distance * c2);
    // (& rather than &&: no branches in the vectorised loop.)
    const bool contact = (std::abs (D0) > jump_threshold * rho) &
                         (std::abs (D0) > std::abs (Dm) + std::abs (Dp)) &
                         (expansion < 0.05);
    const double inverse_Q0       = 1 / std::abs (Q0);
    const double entropy_superbee = superbee_factor (D0, Q0, inverse_Q0);
    const double entropy_mc       = mc_factor (D0, Q0, inverse_Q0);
    const double a0  = (contact ? entropy_superbee : entropy_mc) * P0;
    const double dun = rc / (rho * rho) * (ap - am); // (c / rho)(a+ - a-)
    // Shear: superbee at a captured slip line (a jump of the tangential
    // velocity above jump_threshold c), MC in smooth shear.
    double shear_jump = 0;
#pragma GCC unroll 8
    for (int d = 0; d < dim; ++d)
      shear_jump += (D[1 + d] - Dn * n[d]) * (D[1 + d] - Dn * n[d]);
    const bool slip_line = shear_jump > jump_threshold * jump_threshold * c2;
    // The waves are limited one by one, so their sum can overshoot the two
    // cells' values (in near vacuum the velocity by far: du_n carries c /
    // rho): clipped to the range of the two cells, as a monotone
    // reconstruction is, the face states stay positive and bounded. The
    // temperature p / rho too: a face of near vacuum could otherwise take
    // the low density of one cell and the high pressure of the other, a
    // sound speed far above both (the receding 15 km/s piston's step
    // collapsed).
    auto clip = [] (const double q, const double a, const double b_)
    { return std::min (std::max (q, std::min (a, b_)), std::max (a, b_)); };
#pragma GCC unroll 8
    for (int d = 0; d < dim; ++d)
    {
      const double Dt = D[1 + d] - Dn * n[d], Qt = Q[1 + d] - Qn * n[d];
      const double inverse_Qt     = 1 / std::abs (Qt);
      const double shear_superbee = superbee_factor (Dt, Qt, inverse_Qt);
      const double shear_mc       = mc_factor (Dt, Qt, inverse_Qt);
      const double shear =
          (slip_line ? shear_superbee : shear_mc) * (P[1 + d] - Pn * n[d]);
      lanes.u[d][b] =
          clip (wi[1 + d] + dun * n[d] + shear, wi[1 + d], wj[1 + d]);
    }
    const double r = clip (wi[0] + am + a0 + ap, wi[0], wj[0]);
    const double p = clip (wi[nc - 1] + c2 * (am + ap), wi[nc - 1], wj[nc - 1]);
    lanes.rho[b]   = r;
    lanes.p[b]     = r * clip (p / r, wi[nc - 1] / wi[0], wj[nc - 1] / wj[0]);
  }
}

} // namespace
} // namespace fv
} // namespace ricochet

#endif
