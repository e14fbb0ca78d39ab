#include <ricochet/fluid/k_epsilon_kernel.h>

#include <algorithm>
#include <cmath>

namespace ricochet
{
namespace fv
{
namespace
{
/// Whether a boundary brings gas in with the condition's turbulence.
inline bool
is_inflow (const Boundary type)
{
  return type == Boundary::supersonic_inflow ||
         type == Boundary::subsonic_inflow || type == Boundary::velocity_inflow;
}

template <int dim>
int
advance_impl (const Mesh     &mesh,
              const Settings &settings,
              const double   *W,
              const double   *gradient,
              const double   *face_flux,
              const double   *boundary_flux,
              const double   *mass_old,
              const double   *mass_new,
              const double    dt,
              const double   *kE,
              double         *next,
              double         *change)
{
  constexpr int      nc         = dim + 2;
  const Turbulence  &model      = settings.turbulence;
  const unsigned int n          = mesh.n_owned;
  const double       R          = settings.gas_constant;
  const double       sigma[2]   = {model.sigma_k, model.sigma_epsilon};
  const bool         any_closed = !mesh.closed.empty ();
  auto               closed     = [&] (const unsigned int c)
  { return any_closed && mesh.closed[c]; };
  auto viscosity = [&] (const unsigned int c)
  {
    const double *w = W + c * nc;
    return settings.viscosity_at (w[nc - 1] / (w[0] * R));
  };
  auto eddy = [&] (const unsigned int c)
  {
    return model.eddy_viscosity (
        W[c * nc], viscosity (c), kE[2 * c], kE[2 * c + 1]);
  };
  const bool low_re = model.low_reynolds;
  // Low Reynolds: k = epsilon = 0 at no-slip walls.
  auto wall_value = [&] (const unsigned int f)
  {
    return low_re && mesh.conditions[mesh.boundary_condition[f]].type ==
                         Boundary::no_slip_wall;
  };
  std::fill (change, change + 2 * std::size_t (n), 0.);
  // Interior faces: upwind convection, two-point diffusion.
  const unsigned int nf = mesh.left.size ();
  for (unsigned int f = 0; f < nf; ++f)
  {
    const unsigned int l = mesh.left[f], r = mesh.right[f];
    if (closed (l) || closed (r))
      continue;
    const double A        = mesh.area[f];
    const double F        = face_flux[f];
    double       distance = 0;
    for (int d = 0; d < dim; ++d)
    {
      const double dx = mesh.centroid[r * dim + d] - mesh.centroid[l * dim + d];
      distance += dx * dx;
    }
    distance                = std::sqrt (distance);
    const double       mu   = 0.5 * (viscosity (l) + viscosity (r));
    const double       mu_t = 0.5 * (eddy (l) + eddy (r));
    const unsigned int up   = F > 0 ? l : r;
    for (int q = 0; q < 2; ++q)
    {
      const double flux =
          F * kE[2 * up + q] - (mu + mu_t / sigma[q]) * A / distance *
                                   (kE[2 * r + q] - kE[2 * l + q]);
      if (mesh.left_owned[f])
        change[2 * l + q] -= flux;
      if (mesh.right_owned[f])
        change[2 * r + q] += flux;
    }
  }
  // Boundary faces: inflows bring their turbulence (convected and
  // diffused from the face), other open boundaries convect the cell's
  // values; walls and symmetry planes carry no flux.
  const unsigned int nb = mesh.boundary_cell.size ();
  for (unsigned int f = 0; f < nb; ++f)
  {
    const unsigned int i = mesh.boundary_cell[f];
    if (closed (i))
      continue;
    const BoundaryCondition &bc = mesh.conditions[mesh.boundary_condition[f]];
    if (wall_value (f))
    {
      // Diffusion to the wall value 0 over the normal distance (mu_t = 0
      // at the wall).
      double along = 0;
      for (int d = 0; d < dim; ++d)
        along += (mesh.boundary_face_centroid[f * dim + d] -
                  mesh.centroid[i * dim + d]) *
                 mesh.boundary_normal[f * dim + d];
      const double D = viscosity (i) * mesh.boundary_area[f] / std::abs (along);
      for (int q = 0; q < 2; ++q)
        change[2 * i + q] -= D * kE[2 * i + q];
      continue;
    }
    if (!is_open (bc.type))
      continue;
    const double A = mesh.boundary_area[f];
    const double F = boundary_flux[f];
    if (!is_inflow (bc.type))
    {
      for (int q = 0; q < 2; ++q)
        change[2 * i + q] -= F * kE[2 * i + q];
      continue;
    }
    double speed = 0, distance = 0;
    for (int d = 0; d < dim; ++d)
    {
      speed += bc.u[d] * bc.u[d];
      const double dx =
          mesh.boundary_face_centroid[f * dim + d] - mesh.centroid[i * dim + d];
      distance += dx * dx;
    }
    speed             = bc.type == Boundary::supersonic_inflow ||
                    bc.type == Boundary::velocity_inflow
                            ? std::sqrt (speed)
                            : std::abs (boundary_flux[f]) / (A * W[i * nc]);
    distance          = std::sqrt (distance);
    const auto   in   = inflow_turbulence (model, bc, speed);
    const double mu   = viscosity (i);
    const double mu_t = eddy (i);
    for (int q = 0; q < 2; ++q)
      change[2 * i + q] -=
          F * (F < 0 ? in[q] : kE[2 * i + q]) -
          (mu + mu_t / sigma[q]) * A / distance * (in[q] - kE[2 * i + q]);
  }
  // Sources, point-implicit; wall cells from the wall function (not at low
  // Reynolds numbers).
  const double y_v          = model.sublayer_edge ();
  const double c_mu4        = std::pow (model.c_mu, 0.25);
  const bool   axisymmetric = dim == 2 && mesh.axisymmetric;
  int          bad          = -1;
  for (unsigned int i = 0; i < n; ++i)
  {
    double *out = next + 2 * i;
    if (closed (i))
    {
      out[0] = kE[2 * i];
      out[1] = kE[2 * i + 1];
      continue;
    }
    const double *w   = W + i * nc;
    const double *g   = gradient + std::size_t (i) * nc * dim;
    const double  rho = w[0], k = kE[2 * i], eps = kE[2 * i + 1];
    const double  V = mesh.volume[i];
    // 2 S:S - 2/3 (div u)^2 = 2 S_d:S_d with S_d the deviatoric strain rate.
    double divergence = 0;
    for (int a = 0; a < dim; ++a)
      divergence += g[(1 + a) * dim + a];
    double hoop = 0;
    if (axisymmetric)
    {
      hoop = w[2] / mesh.centroid[i * dim + 1];
      divergence += hoop;
    }
    double strain = 0;
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b)
      {
        const double s = 0.5 * (g[(1 + a) * dim + b] + g[(1 + b) * dim + a]) -
                         (a == b ? divergence / 3 : 0.);
        strain += 2 * s * s;
      }
    if (axisymmetric)
      strain += 2 * (hoop - divergence / 3) * (hoop - divergence / 3);
    else if (dim == 2)
      // The plane flow's third direction: S_zz = 0, deviatoric -div / 3.
      strain += 2 * divergence * divergence / 9;
    const double mu         = viscosity (i);
    const double mu_t       = model.eddy_viscosity (rho, mu, k, eps);
    double       production = mu_t * strain - 2. / 3. * rho * k * divergence;
    // Low Reynolds (Launder & Sharma 1974): D = 2 mu |grad sqrt k|^2 and
    // E = 2 mu mu_t / rho |grad grad u|^2 from least-squares gradients of
    // sqrt k (0 at no-slip walls; linear in the wall distance near a
    // wall, so that the gradient is exact there, where that of k, quadratic,
    // comes out 1.7 times too large) and of the velocity gradient (the
    // cell's own at boundary faces); f_2.
    double D = 0, E = 0, f2 = 1;
    if (low_re)
    {
      double        gk[dim] = {}, rhs[dim] = {}, rhs2[dim][dim][dim] = {};
      const double *xi = &mesh.centroid[i * dim];
      for (unsigned int j = mesh.neighbour_start[i];
           j < mesh.neighbour_start[i + 1];
           ++j)
      {
        const unsigned int o  = mesh.neighbour[j];
        const double      *xo = &mesh.centroid[o * dim];
        const double      *go = gradient + std::size_t (o) * nc * dim;
        for (int d = 0; d < dim; ++d)
        {
          const double dx = xo[d] - xi[d];
          rhs[d] += dx * (std::sqrt (kE[2 * o]) - std::sqrt (k));
          for (int a = 0; a < dim; ++a)
            for (int b = 0; b < dim; ++b)
              rhs2[a][b][d] +=
                  dx * (go[(1 + a) * dim + b] - g[(1 + a) * dim + b]);
        }
      }
      // Wall cells: D from the one-sided difference to the wall, 2 mu k /
      // y^2 (mean over the wall faces; y the normal distance).
      double       wall_rate = 0;
      unsigned int walls     = 0;
      for (unsigned int j = mesh.boundary_start[i];
           j < mesh.boundary_start[i + 1];
           ++j)
      {
        const unsigned int f = mesh.boundary_of_cell[j];
        if (!wall_value (f))
          continue;
        double along = 0;
        for (int d = 0; d < dim; ++d)
        {
          const double dx = mesh.boundary_face_centroid[f * dim + d] - xi[d];
          rhs[d] -= dx * std::sqrt (k);
          along += dx * mesh.boundary_normal[f * dim + d];
        }
        wall_rate += 1 / (along * along);
        ++walls;
      }
      const double *M     = &mesh.lsq_inverse[std::size_t (i) * dim * dim];
      double        curv2 = 0, gk2 = 0;
      for (int d = 0; d < dim; ++d)
      {
        for (int e = 0; e < dim; ++e)
          gk[d] += M[d * dim + e] * rhs[e];
        gk2 += gk[d] * gk[d];
      }
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
          for (int d = 0; d < dim; ++d)
          {
            double h = 0;
            for (int e = 0; e < dim; ++e)
              h += M[d * dim + e] * rhs2[a][b][e];
            curv2 += h * h;
          }
      // (The wall cell's least-squares gradient keeps the jump to the
      // next cell as its own k falls, a destruction rate D / k without
      // bound that drove k to zero.)
      D = walls > 0 ? 2 * mu * k * wall_rate / walls : 2 * mu * gk2;
      E = 2 * mu * mu_t / rho * curv2;
      const double R = rho * k * k / (mu * eps);
      f2             = 1 - 0.3 * std::exp (-R * R);
    }
    // Wall cells: the wall function's production and dissipation.
    unsigned int walls           = 0;
    double       wall_production = 0, wall_length = 0;
    for (unsigned int j = mesh.boundary_start[i];
         j < mesh.boundary_start[i + 1];
         ++j)
    {
      const unsigned int       f  = mesh.boundary_of_cell[j];
      const BoundaryCondition &bc = mesh.conditions[mesh.boundary_condition[f]];
      if (bc.type != Boundary::no_slip_wall || low_re)
        continue;
      const double *nrm = &mesh.boundary_normal[f * dim];
      const double *u_wall =
          mesh.moving ? &mesh.boundary_wall_velocity[f * dim] : bc.u;
      double v[dim], vn = 0, along = 0;
      for (int d = 0; d < dim; ++d)
      {
        v[d] = w[1 + d] - u_wall[d];
        vn += v[d] * nrm[d];
        along += (mesh.boundary_face_centroid[f * dim + d] -
                  mesh.centroid[i * dim + d]) *
                 nrm[d];
      }
      double speed = 0;
      for (int d = 0; d < dim; ++d)
        speed += (v[d] - vn * nrm[d]) * (v[d] - vn * nrm[d]);
      const double y = std::abs (along);
      const auto   law =
          wall_law (model, y_v, rho, viscosity (i), k, std::sqrt (speed), y);
      wall_production +=
          law.shear * law.shear / (rho * model.kappa * law.u_star * y);
      wall_length += 1 / (model.kappa * y);
      ++walls;
    }
    if (walls > 0)
      production = wall_production / walls;
    const double gain = std::max (production, 0.),
                 loss = std::max (-production, 0.);
    const double c2   = settings.gamma * w[nc - 1] / rho;
    const double Mt2  = k / c2;
    // (The destruction rho eps (...) V as mass_new eps (...): the mass the
    // step's fluxes left in the cell, so that on a moving mesh a uniform
    // k decays uniformly.)
    out[0] = (mass_old[i] * k + dt * (change[2 * i] + V * gain)) /
             (mass_new[i] * (1 + dt * eps / k * (1 + 2 * model.sarkar * Mt2)) +
              dt * V * (loss + D) / k);
    out[1] =
        walls > 0
            ? c_mu4 * c_mu4 * c_mu4 * out[0] * std::sqrt (out[0]) *
                  wall_length / walls
            : (mass_old[i] * eps +
               dt * (change[2 * i + 1] +
                     V * (model.c_epsilon1 * eps / k * gain + E))) /
                  (mass_new[i] * (1 + dt * model.c_epsilon2 * f2 * eps / k) +
                   dt * V * model.c_epsilon1 * loss / k);
    if (bad < 0 && !(out[0] > 0 && out[1] > 0 && std::isfinite (out[0]) &&
                     std::isfinite (out[1])))
      bad = int (i);
  }
  return bad;
}
} // namespace

int
advance_k_epsilon (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *W,
                   const double   *gradient,
                   const double   *face_flux,
                   const double   *boundary_flux,
                   const double   *mass_old,
                   const double   *mass_new,
                   const double    dt,
                   const double   *k_epsilon,
                   double         *next,
                   double         *work)
{
  return (mesh.dim == 3 ? advance_impl<3> : advance_impl<2>)(mesh,
                                                             settings,
                                                             W,
                                                             gradient,
                                                             face_flux,
                                                             boundary_flux,
                                                             mass_old,
                                                             mass_new,
                                                             dt,
                                                             k_epsilon,
                                                             next,
                                                             work);
}
} // namespace fv
} // namespace ricochet
