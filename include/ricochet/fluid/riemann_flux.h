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

/// What the fluxes need of one side of a face, computed once: 1/rho,
/// normal velocity, total energy per volume, sound speed.
template <int dim> struct FaceSide
{
  double inv_rho, un, energy, c;
};

template <int dim>
[[gnu::always_inline]] inline FaceSide<dim>
face_side (const Primitive<dim> &w, const double *n, const double gamma)
{
  FaceSide<dim> s;
  s.inv_rho      = 1 / w.rho;
  s.un           = 0;
  double kinetic = 0;
  for (int d = 0; d < dim; ++d)
  {
    s.un += w.u[d] * n[d];
    kinetic += w.u[d] * w.u[d];
  }
  s.energy = w.p / (gamma - 1) + 0.5 * w.rho * kinetic;
  s.c      = std::sqrt (gamma * w.p * s.inv_rho);
  return s;
}

/// Physical flux F(U) . n of a state from its face side data.
template <int dim>
[[gnu::always_inline]] inline void
side_flux (const Primitive<dim> &w,
           const FaceSide<dim>  &s,
           const double         *n,
           double               *f)
{
  f[0] = w.rho * s.un;
  for (int d = 0; d < dim; ++d)
    f[1 + d] = w.rho * w.u[d] * s.un + w.p * n[d];
  f[dim + 1] = (s.energy + w.p) * s.un;
}

/**
 * Numerical flux through a face of unit normal n (from L to R); f gets
 * dim + 2 components per unit area. Returns the largest signal speed
 * |lambda| (for the time step).
 *
 * Branch-free (both one-sided fluxes are formed and the answer selected),
 * so that the finite-volume kernel can evaluate it for a batch of faces in
 * one vectorised loop: the square roots and divisions of the solver are
 * about half of a second-order stage, and one face at a time they wait on
 * each other. Few of them: 1/rho once per side, the Roe weights from one
 * square root of rho_R / rho_L.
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
  const FaceSide<dim> sl  = face_side (L, n, gamma);
  const FaceSide<dim> sr  = face_side (R, n, gamma);
  const double        unL = sl.un, unR = sr.un, cL = sl.c, cR = sr.c;
  double              fL[dim + 2], fR[dim + 2], dU[dim + 2];
  side_flux (L, sl, n, fL);
  side_flux (R, sr, n, fR);
  dU[0] = R.rho - L.rho;
  for (int d = 0; d < dim; ++d)
    dU[1 + d] = R.rho * R.u[d] - L.rho * L.u[d];
  dU[dim + 1] = sr.energy - sl.energy;

  if (type == FluxType::rusanov)
  {
    const double s = std::max (std::abs (unL) + cL, std::abs (unR) + cR);
    for (int i = 0; i < dim + 2; ++i)
      f[i] = 0.5 * (fL[i] + fR[i]) - 0.5 * s * dU[i];
    return s;
  }

  // Wave-speed estimates of Einfeldt (Roe averages bounded by the
  // one-sided speeds), used by HLLE and HLLC alike. Roe weights
  // sqrt(rho_K) / (sqrt(rho_L) + sqrt(rho_R)) from r = sqrt(rho_R / rho_L).
  const double r  = std::sqrt (R.rho * sl.inv_rho);
  const double wL = 1 / (1 + r), wR = r * wL;
  double       roe_un = 0, roe_k = 0;
  for (int d = 0; d < dim; ++d)
  {
    const double ud = wL * L.u[d] + wR * R.u[d];
    roe_un += ud * n[d];
    roe_k += ud * ud;
  }
  const double hL    = (sl.energy + L.p) * sl.inv_rho;
  const double hR    = (sr.energy + R.p) * sr.inv_rho;
  const double roe_h = wL * hL + wR * hR;
  const double roe_c =
      std::sqrt (std::max ((gamma - 1) * (roe_h - 0.5 * roe_k), 1e-300));
  const double sL    = std::min (unL - cL, roe_un - roe_c);
  const double sR    = std::max (unR + cR, roe_un + roe_c);
  const double speed = std::max (std::abs (sL), std::abs (sR));
  // Supersonic faces take one side's flux (selected at the end).
  const bool from_left = sL >= 0, from_right = sR <= 0;

  if (type == FluxType::hlle)
  {
    // Central flux minus dissipation (Harten, Lax & van Leer 1983) rather
    // than (sR fL - sL fR + sL sR (UR - UL)) / (sR - sL): identical in exact
    // arithmetic, but this form returns the physical flux exactly when
    // L = R (a uniform gas stays uniform bit for bit) and is exactly
    // antisymmetric under swapping L and R with n -> -n.
    const double inv  = 1 / (sR - sL);
    const double mean = (sR + sL) * inv, diss = sL * sR * inv;
    for (int i = 0; i < dim + 2; ++i)
    {
      const double hlle =
          0.5 * (fL[i] + fR[i]) - 0.5 * mean * (fR[i] - fL[i]) + diss * dU[i];
      f[i] = from_left ? fL[i] : from_right ? fR[i] : hlle;
    }
    return speed;
  }

  // HLLC: the contact speed s* (Toro, eq. 10.37) and the flux
  // F_K + s_K (U*_K - U_K) of the side K the contact leaves behind, with
  // U*_K - U_K written so that it vanishes exactly when s* = u_K . n.
  const double s_star =
      (R.p - L.p + L.rho * unL * (sL - unL) - R.rho * unR * (sR - unR)) /
      (L.rho * (sL - unL) - R.rho * (sR - unR));
  const bool   left    = s_star >= 0;
  const double rhoK    = left ? L.rho : R.rho;
  const double pK      = left ? L.p : R.p;
  const double sK      = left ? sL : sR;
  const double unK     = left ? unL : unR;
  const double inv_rho = left ? sl.inv_rho : sr.inv_rho;
  const double energyK = left ? sl.energy : sr.energy;
  const double ds      = s_star - unK;
  const double dfac    = rhoK * ds / (sK - s_star); // rho*_K - rho_K
  const double factor  = rhoK + dfac;
  double       dU_star[dim + 2];
  dU_star[0] = dfac;
  for (int d = 0; d < dim; ++d)
    dU_star[1 + d] = dfac * (left ? L.u[d] : R.u[d]) + factor * ds * n[d];
  dU_star[dim + 1] = dfac * energyK * inv_rho +
                     factor * ds * (s_star + pK * inv_rho / (sK - unK));
  for (int i = 0; i < dim + 2; ++i)
  {
    const double hllc = (left ? fL[i] : fR[i]) + sK * dU_star[i];
    f[i]              = from_left ? fL[i] : from_right ? fR[i] : hllc;
  }
  return speed;
}
} // namespace euler
} // namespace ricochet

#endif
