// Compiled with RICOCHET_KERNEL_FLAGS (-O3 -march=native): see CMakeLists.txt.
#include <ricochet/fluid/fv_kernel.h>

#include <algorithm>
#include <cmath>
#include <limits>

// The helpers of residual_impl (fv_face_terms.h includes the
// reconstruction first: the order of the one translation unit they form).
#include "fv_face_terms.h"
#include "fv_reconstruction.h"

namespace ricochet
{
namespace fv
{
namespace
{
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
  // (Flagged cells, at an open boundary or at first order, take the
  // Barth–Jespersen state at all of their faces.)
  if (characteristic)
  {
    mesh.per_wave_cell.resize (mesh.n_local);
    for (unsigned int c = 0; c < mesh.n_local; ++c)
      mesh.per_wave_cell[c] = !(limiter[c * stride + nc] > 0);
  }
  const unsigned char *per_wave_cell = mesh.per_wave_cell.data ();
  auto                 per_wave      = [&] (const unsigned int c)
  { return characteristic && per_wave_cell[c]; };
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
    if (!per_wave (c))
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
    CharacteristicLanes<dim, 1> lane;
    lane.set (0, w, mirror, gradient + c * nc * dim, xc, x_mirror, xf, n);
    characteristic_states (lane, settings.gamma);
    return lane.state (0);
  };
  // The faces in batches (gather the reconstructed states, one vectorised
  // Riemann loop, add the viscous fluxes face by face, scatter); a batch
  // past the last face repeats that face and drops the copies.
  // (The face loops' arrays as plain pointers: the stores to the residual
  // would otherwise make the compiler reload them from the mesh.)
  const unsigned int *face_left    = mesh.left.data (),
                     *face_right   = mesh.right.data ();
  const double        *face_area   = mesh.area.data ();
  const unsigned char *left_owned  = mesh.left_owned.data ();
  const unsigned char *right_owned = mesh.right_owned.data ();
  double              *cell_rate   = rate.data ();
  const bool           moving      = mesh.moving;
  // The characteristic limiter's states of a batch: lane b the left
  // cell's at face f0 + b, lane face_batch + b the right cell's.
  FaceBatch<dim>                           batch, hlle_batch;
  CharacteristicLanes<dim, 2 * face_batch> lanes;
  double                                   weight[face_batch];
  for (unsigned int f0 = 0; f0 < nf; f0 += face_batch)
  {
    const unsigned int nb        = std::min (face_batch, nf - f0);
    bool               any_shock = false;
    // The right cells of the faces two batches ahead, fetched early: they
    // are far apart in memory (the face list runs along the left cells).
    if (f0 + 3 * face_batch <= nf)
      for (unsigned int b = 0; b < face_batch; ++b)
      {
        const unsigned int r = face_right[f0 + 2 * face_batch + b];
        __builtin_prefetch (cell_rate + r, 1);
        __builtin_prefetch (W + r * nc);
        __builtin_prefetch (gradient + r * nc * dim);
        __builtin_prefetch (gradient + r * nc * dim + 8);
        __builtin_prefetch (gradient + r * nc * dim + nc * dim - 1);
        __builtin_prefetch (&mesh.centroid[r * dim]);
        __builtin_prefetch (residual + r * nc, 1);
      }
    if (characteristic)
    {
      for (unsigned int b = 0; b < face_batch; ++b)
      {
        const unsigned int f = f0 + std::min (b, nb - 1);
        const unsigned int l = mesh.left[f], r = mesh.right[f];
        const double      *xf = &mesh.face_centroid[f * dim];
        const double      *n  = &mesh.normal[f * dim];
        const double      *xl = &mesh.centroid[l * dim];
        const double      *xr = &mesh.centroid[r * dim];
        lanes.set (
            b, W + l * nc, W + r * nc, gradient + l * nc * dim, xl, xr, xf, n);
        lanes.set (face_batch + b,
                   W + r * nc,
                   W + l * nc,
                   gradient + r * nc * dim,
                   xr,
                   xl,
                   xf,
                   n);
      }
      characteristic_states (lanes, settings.gamma);
    }
    for (unsigned int b = 0; b < face_batch; ++b)
    {
      const unsigned int f = f0 + std::min (b, nb - 1);
      const unsigned int l = mesh.left[f], r = mesh.right[f];
      const double      *xf        = &mesh.face_centroid[f * dim];
      bool               fell_back = false;
      const auto         L =
          per_wave (l) ? lanes.state (b) : state_at (l, xf, fell_back);
      const auto R = per_wave (r) ? lanes.state (face_batch + b)
                                  : state_at (r, xf, fell_back);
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
      const unsigned int l = face_left[f], r = face_right[f];
      const double       A = face_area[f];
      if (moving)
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
      if (left_owned[f])
      {
        for (int c = 0; c < nc; ++c)
          residual[l * nc + c] -= batch.flux[c][b] * A;
        cell_rate[l] += batch.speed[b] * A;
      }
      if (right_owned[f])
      {
        for (int c = 0; c < nc; ++c)
          residual[r * nc + c] += batch.flux[c][b] * A;
        cell_rate[r] += batch.speed[b] * A;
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
    mesh.boundary_heat_flux[f]         = 0;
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
    // The outside state of the Riemann problem. An inflow's gas velocity:
    // a velocity inflow's superficial one over the face's voidage.
    const double voidage =
        mesh.boundary_voidage.empty () ? 1. : mesh.boundary_voidage[f];
    double inflow_u[dim];
    for (int d = 0; d < dim; ++d)
      inflow_u[d] =
          bc.type == Boundary::velocity_inflow ? bc.u[d] / voidage : bc.u[d];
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
    case Boundary::velocity_inflow:
      // A prescribed mass flux (a fluidized bed's distributor): density
      // and superficial velocity given, the pressure from the inside, so
      // that the outgoing acoustic wave leaves.
      R.rho = bc.rho;
      for (int d = 0; d < dim; ++d)
        R.u[d] = inflow_u[d] - s * n[d];
      break;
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
      const bool   wall             = bc.type == Boundary::no_slip_wall;
      const double wall_temperature = bc.conjugate
                                          ? mesh.boundary_wall_temperature[f]
                                          : bc.wall_temperature;
      const bool   inflow           = bc.type == Boundary::supersonic_inflow ||
                          bc.type == Boundary::velocity_inflow;
      const bool mirror =
          bc.type == Boundary::slip_wall || bc.type == Boundary::symmetry;
      if (wall || inflow)
      {
        for (int d = 0; d < dim; ++d)
        {
          const double ub = wall ? u_wall[d] : inflow_u[d];
          correct_along<dim> (G[d], e, ub - wi[1 + d], distance);
          u[d] = ub;
        }
        if (inflow || bc.isothermal)
        {
          Tf = inflow ? R.p / (R.rho * R_gas) : wall_temperature;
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
          energy += wi[0] * cp * law.u_star * (wall_temperature - Ti) / T_plus;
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
      // The conducted part of the energy flux: what the viscous energy
      // flux carries beyond the traction's work on the face's velocity.
      if (wall)
      {
        double work = 0;
        for (int d = 0; d < dim; ++d)
          work += u[d] * Fv[1 + d];
        mesh.boundary_heat_flux[f] = -(Fv[nc - 1] - work);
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
        mesh.boundary_heat_flux[f]   = 0;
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
