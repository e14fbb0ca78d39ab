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
  return std::min (1., bound / delta);
}

template <int dim>
void
gradients_impl (const Mesh     &mesh,
                const Settings &settings,
                const double   *W,
                double         *gradient)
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
    if (settings.limiter == Limiter::none)
      continue;
    // Limit with the face centroids of the cell (interior faces through the
    // neighbours' midpoints would need the face list; the centroid
    // differences bound them for the meshes used here).
    // Venkatakrishnan's threshold (K h)^3 = K^3 V^(3/dim), precomputed.
    const double eps2 = settings.limiter == Limiter::venkatakrishnan
                            ? mesh.venkatakrishnan_threshold[i]
                            : 0.;
    for (int c = 0; c < nc; ++c)
    {
      double phi = 1;
      for (unsigned int k = mesh.neighbour_start[i];
           k < mesh.neighbour_start[i + 1];
           ++k)
      {
        const double *xj    = &mesh.centroid[mesh.neighbour[k] * dim];
        double        delta = 0;
        for (int d = 0; d < dim; ++d)
          delta += g[c * dim + d] * 0.5 * (xj[d] - xi[d]);
        const double f =
            settings.limiter == Limiter::minmod
                ? (delta == 0
                       ? 1.
                       : std::max (
                             0.,
                             std::min (
                                 1.,
                                 0.5 * (W[mesh.neighbour[k] * nc + c] - wi[c]) /
                                     delta)))
                : limit (settings.limiter,
                         delta,
                         q_min[c] - wi[c],
                         q_max[c] - wi[c],
                         eps2);
        phi = std::min (phi, f);
      }
      for (int d = 0; d < dim; ++d)
        g[c * dim + d] *= phi;
    }
  }
}

template <int dim>
inline euler::Primitive<dim>
reconstruct (const double *w,
             const double *g,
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
      for (int d = 0; d < dim; ++d)
        q[c] += g[c * dim + d] * (x_face[d] - x_cell[d]);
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

template <int dim>
double
residual_impl (Mesh           &mesh,
               const Settings &settings,
               const double   *W,
               const double   *gradient,
               double         *residual,
               unsigned long  &fallbacks)
{
  constexpr int nc = dim + 2;
  std::fill (residual, residual + std::size_t (mesh.n_owned) * nc, 0.);
  // Per owned cell: sum of |lambda| A over its faces (time step).
  std::vector<double> &rate = mesh.rate;
  std::fill (rate.begin (), rate.end (), 0.);
  const bool         second = settings.second_order;
  const unsigned int nf     = mesh.left.size ();
  for (unsigned int f = 0; f < nf; ++f)
  {
    const unsigned int l = mesh.left[f], r = mesh.right[f];
    const double      *xf        = &mesh.face_centroid[f * dim];
    bool               fell_back = false;
    const auto         L         = reconstruct<dim> (W + l * nc,
                                     gradient + l * nc * dim,
                                     &mesh.centroid[l * dim],
                                     xf,
                                     second,
                                     fell_back);
    const auto         R         = reconstruct<dim> (W + r * nc,
                                     gradient + r * nc * dim,
                                     &mesh.centroid[r * dim],
                                     xf,
                                     second,
                                     fell_back);
    fallbacks += fell_back;
    double       F[nc];
    const double speed = euler::numerical_flux<dim> (
        settings.flux, L, R, &mesh.normal[f * dim], settings.gamma, F);
    const double A = mesh.area[f];
    if (mesh.left_owned[f])
    {
      for (int c = 0; c < nc; ++c)
        residual[l * nc + c] -= F[c] * A;
      rate[l] += speed * A;
    }
    if (mesh.right_owned[f])
    {
      for (int c = 0; c < nc; ++c)
        residual[r * nc + c] += F[c] * A;
      rate[r] += speed * A;
    }
  }
  const unsigned int nb = mesh.boundary_cell.size ();
  for (unsigned int f = 0; f < nb; ++f)
  {
    const unsigned int i         = mesh.boundary_cell[f];
    const double      *n         = &mesh.boundary_normal[f * dim];
    bool               fell_back = false;
    const auto         L         = reconstruct<dim> (W + i * nc,
                                     gradient + i * nc * dim,
                                     &mesh.centroid[i * dim],
                                     &mesh.boundary_face_centroid[f * dim],
                                     second,
                                     fell_back);
    fallbacks += fell_back;
    euler::Primitive<dim> R = L;
    switch (mesh.boundary_type[f])
    {
    case Boundary::transmissive:
      break;
    case Boundary::slip_wall:
    {
      double un = 0;
      for (int d = 0; d < dim; ++d)
        un += L.u[d] * n[d];
      for (int d = 0; d < dim; ++d)
        R.u[d] = L.u[d] - 2 * un * n[d];
      break;
    }
    case Boundary::supersonic_inflow:
    {
      const double *s =
          &mesh.boundary_states[mesh.boundary_state_index[f] * nc];
      R.rho = s[0];
      for (int d = 0; d < dim; ++d)
        R.u[d] = s[1 + d];
      R.p = s[nc - 1];
      break;
    }
    }
    double       F[nc];
    const double speed =
        euler::numerical_flux<dim> (settings.flux, L, R, n, settings.gamma, F);
    const double A = mesh.boundary_area[f];
    for (int c = 0; c < nc; ++c)
      residual[i * nc + c] -= F[c] * A;
    rate[i] += speed * A;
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
compute_gradients (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *W,
                   double         *gradient)
{
  if (mesh.dim == 2)
    gradients_impl<2> (mesh, settings, W, gradient);
  else
    gradients_impl<3> (mesh, settings, W, gradient);
}

double
compute_residual (Mesh           &mesh,
                  const Settings &settings,
                  const double   *W,
                  const double   *gradient,
                  double         *residual,
                  unsigned long  &fallbacks)
{
  return mesh.dim == 2 ? residual_impl<2> (
                             mesh, settings, W, gradient, residual, fallbacks)
                       : residual_impl<3> (
                             mesh, settings, W, gradient, residual, fallbacks);
}
} // namespace fv
} // namespace ricochet
