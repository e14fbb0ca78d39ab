#ifndef ricochet_fluid_riemann_flux_h
#define ricochet_fluid_riemann_flux_h

/**
 * @file
 * Approximate Riemann solvers of the Euler equations for an ideal gas:
 * the numerical flux through a face with unit normal n between a left and a
 * right primitive state (rho, u, p). deal.II-free, shared by the
 * finite-volume kernel (compiled -O3 -march=native) and the tests.
 *
 * Conserved variables per cell: [rho, rho u_0 .. rho u_{dim-1}, rho E],
 * E = p / ((gamma - 1) rho) + |u|^2 / 2.
 */

#include <algorithm>
#include <cmath>

namespace ricochet
{
namespace euler
{
enum class FluxType
{
  hllc,   ///< Toro, Spruce & Speares (1994): contact and shear resolved
  hlle,   ///< Einfeldt (1988): positively conservative, smears contacts
  rusanov ///< local Lax–Friedrichs: the most diffusive, most robust
};

/// A primitive state.
template <int dim> struct Primitive
{
  double rho;
  double u[dim];
  double p;
};

/// Physical flux F(U) . n of the state w, with un = u . n.
template <int dim>
inline void
physical_flux (const Primitive<dim> &w,
               const double         *n,
               const double          un,
               const double          gamma,
               double               *f)
{
  double kinetic = 0;
  for (int d = 0; d < dim; ++d)
    kinetic += w.u[d] * w.u[d];
  const double energy = w.p / (gamma - 1) + 0.5 * w.rho * kinetic;
  f[0]                = w.rho * un;
  for (int d = 0; d < dim; ++d)
    f[1 + d] = w.rho * w.u[d] * un + w.p * n[d];
  f[dim + 1] = (energy + w.p) * un;
}

template <int dim>
inline void
conserved (const Primitive<dim> &w, const double gamma, double *U)
{
  double kinetic = 0;
  U[0]           = w.rho;
  for (int d = 0; d < dim; ++d)
  {
    U[1 + d] = w.rho * w.u[d];
    kinetic += w.u[d] * w.u[d];
  }
  U[dim + 1] = w.p / (gamma - 1) + 0.5 * w.rho * kinetic;
}

template <int dim>
inline Primitive<dim>
primitive (const double *U, const double gamma)
{
  Primitive<dim> w;
  w.rho          = U[0];
  double kinetic = 0;
  for (int d = 0; d < dim; ++d)
  {
    w.u[d] = U[1 + d] / U[0];
    kinetic += w.u[d] * w.u[d];
  }
  w.p = (gamma - 1) * (U[dim + 1] - 0.5 * w.rho * kinetic);
  return w;
}

/**
 * Numerical flux through a face of unit normal n (from L to R); f gets
 * dim + 2 components per unit area. Returns the largest signal speed
 * |lambda| (for the time step).
 */
template <int dim>
[[gnu::always_inline]] inline double
numerical_flux (const FluxType        type,
                const Primitive<dim> &L,
                const Primitive<dim> &R,
                const double         *n,
                const double          gamma,
                double               *f)
{
  double unL = 0, unR = 0;
  for (int d = 0; d < dim; ++d)
  {
    unL += L.u[d] * n[d];
    unR += R.u[d] * n[d];
  }
  const double cL = std::sqrt (gamma * L.p / L.rho);
  const double cR = std::sqrt (gamma * R.p / R.rho);
  double       fL[dim + 2], fR[dim + 2], UL[dim + 2], UR[dim + 2];
  conserved (L, gamma, UL);
  conserved (R, gamma, UR);

  if (type == FluxType::rusanov)
  {
    physical_flux (L, n, unL, gamma, fL);
    physical_flux (R, n, unR, gamma, fR);
    const double s = std::max (std::abs (unL) + cL, std::abs (unR) + cR);
    for (int i = 0; i < dim + 2; ++i)
      f[i] = 0.5 * (fL[i] + fR[i]) - 0.5 * s * (UR[i] - UL[i]);
    return s;
  }

  // Wave-speed estimates of Einfeldt (Roe averages bounded by the
  // one-sided speeds), used by HLLE and HLLC alike.
  const double sqL = std::sqrt (L.rho), sqR = std::sqrt (R.rho);
  double       kL = 0, kR = 0, roe_un = 0, roe_k = 0;
  for (int d = 0; d < dim; ++d)
  {
    kL += L.u[d] * L.u[d];
    kR += R.u[d] * R.u[d];
    const double ud = (sqL * L.u[d] + sqR * R.u[d]) / (sqL + sqR);
    roe_un += ud * n[d];
    roe_k += ud * ud;
  }
  const double hL    = (UL[dim + 1] + L.p) / L.rho;
  const double hR    = (UR[dim + 1] + R.p) / R.rho;
  const double roe_h = (sqL * hL + sqR * hR) / (sqL + sqR);
  const double roe_c =
      std::sqrt (std::max ((gamma - 1) * (roe_h - 0.5 * roe_k), 1e-300));
  const double sL    = std::min (unL - cL, roe_un - roe_c);
  const double sR    = std::max (unR + cR, roe_un + roe_c);
  const double speed = std::max (std::abs (sL), std::abs (sR));

  // Only the fluxes the answer needs (supersonic faces: one side).
  if (sL >= 0)
  {
    physical_flux (L, n, unL, gamma, f);
    return speed;
  }
  if (sR <= 0)
  {
    physical_flux (R, n, unR, gamma, f);
    return speed;
  }
  if (type == FluxType::hlle)
  {
    physical_flux (L, n, unL, gamma, fL);
    physical_flux (R, n, unR, gamma, fR);
    // Central flux plus dissipation (Harten, Lax & van Leer 1983) rather
    // than (sR fL - sL fR + sL sR (UR - UL)) / (sR - sL): identical in exact
    // arithmetic, but this form returns the physical flux exactly when
    // L = R (a uniform gas stays uniform bit for bit) and is exactly
    // antisymmetric under swapping L and R with n -> -n.
    const double inv  = 1 / (sR - sL);
    const double mean = (sR + sL) * inv, diss = sL * sR * inv;
    for (int i = 0; i < dim + 2; ++i)
      f[i] = 0.5 * (fL[i] + fR[i]) - 0.5 * mean * (fR[i] - fL[i]) +
             diss * (UR[i] - UL[i]);
    return speed;
  }

  // HLLC: the contact speed s* (Toro, eq. 10.37) and the star states.
  const double s_star =
      (R.p - L.p + L.rho * unL * (sL - unL) - R.rho * unR * (sR - unR)) /
      (L.rho * (sL - unL) - R.rho * (sR - unR));
  const bool            left = s_star >= 0;
  const Primitive<dim> &K    = left ? L : R;
  const double          sK   = left ? sL : sR;
  const double          unK  = left ? unL : unR;
  const double         *UK   = left ? UL : UR;
  double               *fK   = left ? fL : fR;
  physical_flux (K, n, unK, gamma, fK);
  const double factor = K.rho * (sK - unK) / (sK - s_star);
  double       U_star[dim + 2];
  U_star[0] = factor;
  for (int d = 0; d < dim; ++d)
    U_star[1 + d] = factor * (K.u[d] + (s_star - unK) * n[d]);
  U_star[dim + 1] =
      factor * (UK[dim + 1] / K.rho +
                (s_star - unK) * (s_star + K.p / (K.rho * (sK - unK))));
  for (int i = 0; i < dim + 2; ++i)
    f[i] = fK[i] + sK * (U_star[i] - UK[i]);
  return speed;
}
} // namespace euler
} // namespace ricochet

#endif
