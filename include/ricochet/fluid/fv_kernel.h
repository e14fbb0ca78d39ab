#ifndef ricochet_fluid_fv_kernel_h
#define ricochet_fluid_fv_kernel_h

#include <ricochet/fluid/riemann_flux.h>

#include <cmath>
#include <vector>

namespace ricochet
{
/**
 * The gas solver's hot loops over flat arrays built once from the deal.II
 * mesh (deal.II-free: compiled with -O3 -march=native). Cells are indexed
 * locally: owned cells first, then ghosts; a cell's nc = dim + 2 values are
 * contiguous. Geometry is kept in arrays so that the ALE issue can
 * recompute it from moving vertices.
 */
namespace fv
{
enum class Limiter
{
  none,   ///< unlimited least-squares gradients
  minmod, ///< Barth–Jespersen with half the neighbour range (1D: minmod)
  barth_jespersen, ///< Barth & Jespersen (1989)
  venkatakrishnan, ///< Venkatakrishnan (1995), K = 5
  /// Per face, in the characteristic variables along the face normal:
  /// MC on the two acoustic waves, superbee (compressive) on the entropy
  /// and shear waves; Barth–Jespersen at boundary faces.
  characteristic
};

/// Boundary condition of a boundary face.
enum class Boundary : unsigned char
{
  transmissive,      ///< zero-gradient extrapolation
  slip_wall,         ///< reflect the normal velocity; no viscous traction
  symmetry,          ///< a mirror plane (as slip wall)
  no_slip_wall,      ///< the gas sticks to the wall (adiabatic/isothermal)
  supersonic_inflow, ///< all of the state prescribed
  subsonic_inflow,   ///< total pressure, total temperature, direction
  subsonic_outflow,  ///< static pressure (extrapolated when supersonic)
  velocity_inflow    ///< density and velocity; pressure from inside
};

/// Open boundaries: the flow passes (not a wall or a mirror plane).
inline bool
is_open (const Boundary type)
{
  return !(type == Boundary::slip_wall || type == Boundary::symmetry ||
           type == Boundary::no_slip_wall);
}

/// Data of one boundary condition (one per boundary slot).
struct BoundaryCondition
{
  Boundary type = Boundary::transmissive;
  /// Supersonic inflow: the state; velocity inflow: rho and u; no-slip
  /// wall: u is the wall velocity; subsonic outflow: p is the static
  /// pressure.
  double rho = 1, u[3] = {0, 0, 0}, p = 1;
  /// No-slip wall: isothermal at wall_temperature, else adiabatic.
  bool   isothermal       = false;
  double wall_temperature = 300;
  /// No-slip wall whose temperature is given per face
  /// (Mesh::boundary_wall_temperature: a particle's surface, the conjugate
  /// exchange of issue 34); isothermal is then true.
  bool conjugate = false;
  /// Subsonic inflow: total (stagnation) pressure and temperature, unit
  /// flow direction.
  double total_pressure = 1, total_temperature = 300, direction[3] = {1, 0, 0};
  /// k–epsilon, inflows: turbulence intensity I and length scale l of the
  /// gas that enters (k = 3/2 (I |u|)^2, epsilon = C_mu^(3/4) k^(3/2) / l).
  double turbulence_intensity = 0.01, turbulence_length = 1e-3;
};

/**
 * Standard k–epsilon model (Launder & Spalding 1974) of the Favre-averaged
 * compressible Navier–Stokes equations: eddy viscosity mu_t = C_mu rho
 * k^2 / epsilon, Boussinesq Reynolds stress 2 mu_t (S - div u I / 3) -
 * 2/3 rho k I, turbulent heat flux c_p mu_t / Pr_t grad T, Sarkar's
 * compressibility dissipation Y_M = 2 alpha rho epsilon M_t^2 (M_t^2 =
 * k / c^2; Sarkar et al. 1991), standard wall functions (log law u+ =
 * ln(E y*) / kappa, E = exp(kappa B), with y* = rho C_mu^(1/4) k^(1/2) y /
 * mu; Launder & Spalding 1974) at no-slip walls.
 */
struct Turbulence
{
  bool active = false;
  /// The low-Reynolds-number form of Launder & Sharma (1974) instead of
  /// wall functions: epsilon is the isotropic dissipation (0 at walls,
  /// where k = 0 too), mu_t is damped by f_mu = exp(-3.4 / (1 + Re_t /
  /// 50)^2), Re_t = rho k^2 / (mu epsilon); the k equation loses D = 2 mu
  /// |grad sqrt k|^2 more, the epsilon equation's destruction is damped by
  /// f_2 = 1 - 0.3 exp(-Re_t^2) and gains E = 2 mu mu_t / rho |grad grad
  /// u|^2. Resolves the viscous sublayer (wall cells at y+ ~ 1).
  bool   low_reynolds = false;
  double c_mu = 0.09, c_epsilon1 = 1.44, c_epsilon2 = 1.92, sigma_k = 1.,
         sigma_epsilon = 1.3, prandtl = 0.9;
  /// alpha of Sarkar's Y_M (0: no compressibility correction).
  double sarkar = 1.;
  double kappa = 0.41, B = 5.2;

  double
  E () const
  {
    return std::exp (kappa * B);
  }
  /// The eddy viscosity of gas with density rho, molecular viscosity mu,
  /// k and epsilon: C_mu rho k^2 / epsilon, times f_mu (low Reynolds).
  double
  eddy_viscosity (const double rho,
                  const double mu,
                  const double k,
                  const double epsilon) const
  {
    const double mu_t = c_mu * rho * k * k / epsilon;
    if (!low_reynolds)
      return mu_t;
    const double a = 1 + mu_t / (c_mu * mu) / 50;
    return mu_t * std::exp (-3.4 / (a * a));
  }
  /// y* where the viscous sublayer u+ = y+ meets the log law (11.06 for
  /// kappa 0.41, B 5.2): the wall law is linear below it.
  double
  sublayer_edge () const
  {
    double y = 11;
    for (int i = 0; i < 50; ++i)
      y = std::log (E () * y) / kappa;
    return y;
  }
  /// The thermal sublayer's P function of Jayatilleke (1969) for the log
  /// law of the temperature T+ = Pr_t (u+ + P).
  double
  jayatilleke (const double molecular_prandtl) const
  {
    const double r = molecular_prandtl / prandtl;
    return 9.24 * (std::pow (r, 0.75) - 1) * (1 + 0.28 * std::exp (-0.007 * r));
  }
};

/// The wall shear stress of the standard wall function at a cell a
/// distance y from the wall with density rho, viscosity mu, turbulent
/// kinetic energy k and speed u_t along the wall (relative to it): the log
/// law for y* above the sublayer edge y_v, the linear law below.
struct WallLaw
{
  double shear, u_star, y_star;
};
inline WallLaw
wall_law (const Turbulence &t,
          const double      y_v,
          const double      rho,
          const double      mu,
          const double      k,
          const double      u_t,
          const double      y)
{
  WallLaw w;
  w.u_star = std::pow (t.c_mu, 0.25) * std::sqrt (k);
  w.y_star = rho * w.u_star * y / mu;
  w.shear  = w.y_star > y_v
                 ? rho * w.u_star * t.kappa * u_t / std::log (t.E () * w.y_star)
                 : mu * u_t / y;
  return w;
}

enum class ViscosityLaw
{
  constant,  ///< mu = mu_ref
  sutherland ///< mu = mu_ref (T/T_ref)^(3/2) (T_ref + S) / (T + S)
};

struct Mesh
{
  unsigned int dim = 0;
  /// 2D only: the mesh is the meridian plane (x the axis, y = r >= 0) of a
  /// body of revolution. Volumes and face areas are then those of the
  /// rings the cells and faces sweep about the x axis (2 pi int r dA, 2 pi
  /// int r dl), so every total (mass, force, energy flux) is that of the
  /// whole revolved body, and the radial momentum gets the hoop pressure
  /// source p meridian_area (the p/r term of the cylindrical equations).
  bool         axisymmetric = false;
  unsigned int n_owned      = 0;
  unsigned int n_local      = 0; ///< owned + ghosts
  /// [cell]: volume (owned) and [cell][d]: centroid (owned and ghosts).
  std::vector<double> volume, centroid;
  /// Axisymmetric: [owned cell] 2 pi times its area in the meridian plane
  /// (the volume of the hoop pressure source), at the current positions.
  std::vector<double> meridian_area;
  /// Interior faces: the two cells (left = smaller global index, the unit
  /// normal points from left to right), area, face centroid, and whether
  /// each side is owned (gets the flux).
  std::vector<unsigned int>  left, right;
  std::vector<double>        normal, area, face_centroid;
  std::vector<unsigned char> left_owned, right_owned;
  /// Boundary faces of owned cells: cell, outward unit normal, area,
  /// centroid, index into `conditions`.
  std::vector<unsigned int> boundary_cell;
  std::vector<double> boundary_normal, boundary_area, boundary_face_centroid;
  std::vector<unsigned char>     boundary_condition;
  std::vector<BoundaryCondition> conditions;
  /// [boundary face]: the voidage of the face when the gas holds point
  /// particles' voidage (boundary_area is then voidage times the face's
  /// area); empty otherwise (voidage 1). A velocity inflow's Velocity is
  /// the superficial one: the gas enters at Velocity / voidage.
  std::vector<double> boundary_voidage;
  /// Output of compute_residual: the force per area the gas exerts on each
  /// boundary face ([face][dim]: pressure and viscous traction, i.e. the
  /// momentum flux leaving the gas).
  std::vector<double> boundary_traction;
  /// [face]: the energy flux leaving the gas per area (the power per area
  /// the gas does on a moving wall, or the enthalpy flux out of an outlet).
  std::vector<double> boundary_energy_flux;
  /// [face]: of it, the heat conducted out of the gas per area (no-slip
  /// walls; 0 elsewhere).
  std::vector<double> boundary_heat_flux;
  /// [face]: the wall temperature of a conjugate no-slip wall
  /// (BoundaryCondition::conjugate), set by the coupling.
  std::vector<double> boundary_wall_temperature;
  /// Least squares: per owned cell the inverse of sum_j dx_j dx_j^T
  /// ([cell][dim*dim]) over its neighbours (CSR: start, neighbour) and its
  /// boundary faces (start_boundary, boundary face), whose value is the
  /// cell's own.
  std::vector<double>       lsq_inverse;
  std::vector<unsigned int> neighbour_start, neighbour;
  /// [cell]: h^3 = V^(3/dim), times K^3 the Venkatakrishnan threshold.
  std::vector<double> venkatakrishnan_threshold;
  /// Work array of the residual loop ([owned cell]), allocated once.
  std::vector<double> rate;
  /// Work array of the residual loop with the characteristic limiter
  /// ([local cell]: 1 where the cell's faces are limited per wave), its
  /// flags gathered from the strided limiter values once per residual so
  /// that the face loop reads one byte per cell; allocated once.
  std::vector<unsigned char> per_wave_cell;

  /// k–epsilon (Settings::turbulence.active): [local cell][2] the specific
  /// k and epsilon of the owned and ghost cells (set by the owner of the
  /// state before each residual); per interior face the mass flux per area
  /// along its normal, per boundary face out of the gas (outputs of
  /// compute_residual, in the face's frame); per boundary face y* of the
  /// wall function (no-slip walls; 0 elsewhere).
  const double       *turbulence = nullptr;
  std::vector<double> face_mass_flux, boundary_mass_flux, wall_y_star;

  /// Topology of the geometry (fixed; fv_geometry.h recomputes the metrics
  /// above from vertex positions): the vertices of the owned and ghost
  /// cells, current positions [vertex][dim]; per local cell its 2^dim
  /// vertices in deal.II order; per interior and per boundary face its
  /// 2^(dim-1) vertices and the sign that turns the raw area normal of
  /// that vertex order into the stored orientation; per owned cell its
  /// boundary faces (CSR, for the least-squares matrix).
  std::vector<double>       vertex_position;
  std::vector<unsigned int> cell_vertex, face_vertex, boundary_face_vertex;
  std::vector<double>       face_sign, boundary_face_sign;
  std::vector<unsigned int> boundary_start, boundary_of_cell;

  /// Moving mesh (ALE): the residual takes the flux through faces moving
  /// at normal speed face_speed / boundary_speed [m/s] (along the stored
  /// normals); no-slip walls stick to boundary_wall_velocity [face][dim].
  /// Volumes swept by each face over the step along its normal
  /// (face_swept, boundary_swept) and their sum per owned cell over its
  /// outward normals (cell_swept): the discrete geometric conservation
  /// law, dV = cell_swept.
  bool                moving = false;
  std::vector<double> face_speed, boundary_speed, boundary_wall_velocity;
  std::vector<double> face_swept, boundary_swept, cell_swept;
  /// What the motion moves (built once, fv::set_moving_vertices): the
  /// vertices, the local cells with a moving vertex, the interior and boundary
  /// faces with one, and the owned cells whose least-squares matrix sees a
  /// moving centroid (the cell or a neighbour moves). Metrics, swept volumes
  /// and quality checks of a step visit only these; the rest keep their values
  /// (a body moving in a large fixed gas mesh costs what it moves).
  std::vector<unsigned int> moving_vertex, moving_cell, moving_face,
      moving_boundary_face, moving_lsq_cell;

  /// Gap closure: [local cell] 1 for a closed cell (in a gap between two
  /// bodies narrower than the closing gap). A closed cell keeps V U (no
  /// flux in or out, so its mass, momentum and energy are held while its
  /// volume follows the mesh); its faces to open cells are slip walls
  /// moving at the face speed, seen from the open side; its boundary faces
  /// carry no load. closed_face lists the interior faces with a closed
  /// cell, closed_face_energy_flux [k] gets the energy flux per area that
  /// leaves the open side through it (the work on the closed wall; 0 when
  /// both cells are closed or the open one is a ghost). Empty: no cell
  /// closed.
  std::vector<unsigned char> closed;
  std::vector<unsigned int>  closed_face;
  std::vector<double>        closed_face_energy_flux;
  /// Work array: the true areas of the closed faces during a residual.
  std::vector<double> closed_face_area;
};

struct Settings
{
  euler::FluxType flux         = euler::FluxType::hllc;
  bool            second_order = true;
  Limiter         limiter      = Limiter::barth_jespersen;
  double          gamma        = 1.4;
  double          venkat_k     = 5.;
  /// HLLC only: faces next to a cell whose neighbours' pressures differ by
  /// this factor or more use HLLE, blended in from half its excess (the
  /// carbuncle fix); below 1: never.
  double shock_switch_ratio = 0;
  /// Second order: scale the jump of the reconstructed face velocities by
  /// the local Mach number (Thornber et al. 2008), which removes the O(1/M)
  /// excess dissipation of upwind fluxes in low-Mach flow.
  bool low_mach_correction = false;
  /// Specific gas constant R: T = p / (rho R).
  double gas_constant = 287.05;
  /// Navier–Stokes: viscous and heat fluxes (needs second_order, whose
  /// gradients it uses unlimited).
  bool         viscous       = false;
  ViscosityLaw viscosity_law = ViscosityLaw::constant;
  double       viscosity = 0, reference_temperature = 273.15,
         sutherland_constant = 110.4, prandtl = 0.72;
  /// k–epsilon turbulence (needs viscous).
  Turbulence turbulence;
  /// A uniform body acceleration g [m/s^2] (gravity, or the mean pressure
  /// gradient of a periodic channel per density): sources rho g of the
  /// momentum and rho g . u of the energy.
  double body_acceleration[3] = {0, 0, 0};
  bool   body_force           = false;

  /// Whether compute_gradients stores the limiter factors (and keeps the
  /// gradients unlimited).
  bool
  stores_limiter_factors () const
  {
    return viscous || limiter == Limiter::characteristic;
  }

  /// Values per cell of the stored limiter factors: one per component,
  /// and for the characteristic limiter one more, the cell's flag (1: the
  /// Barth–Jespersen state at all of its faces, as for a cell at the
  /// boundary or one at first order; 0: per wave at its interior faces).
  unsigned int
  limiter_values (const unsigned int n_components) const
  {
    return n_components + (limiter == Limiter::characteristic ? 1 : 0);
  }

  double
  viscosity_at (const double T) const
  {
    if (viscosity_law == ViscosityLaw::constant)
      return viscosity;
    const double r = T / reference_temperature;
    return viscosity * r * std::sqrt (r) *
           (reference_temperature + sutherland_constant) /
           (T + sutherland_constant);
  }
};

/// Primitive variables of the owned cells from the conserved ones.
void
compute_primitive (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *U,
                   double         *W);

/// Shock weights of the owned cells (HLLC shock switch): with r the ratio
/// of the largest to the smallest pressure of the cell and its neighbours
/// and s = settings.shock_switch_ratio, 0 for r <= 1 + (s - 1)/2, 1 for
/// r >= s, linear between.
void
compute_shock_flags (const Mesh     &mesh,
                     const Settings &settings,
                     const double   *W,
                     double         *flags);

/// One more layer of shock weights: each owned cell takes the largest
/// weight of itself and its neighbours (flags with ghosts up to date).
void
widen_shock_flags (const Mesh &mesh, const double *flags, double *wide);

/// Least-squares gradients of the primitive variables of the owned cells
/// (second order only) and their limiter factors: multiplied into the
/// gradients for Euler; stored in `limiter` ([cell][nc]) for Navier–Stokes,
/// whose viscous fluxes use the unlimited gradients, and for the
/// characteristic limiter (which limits per face; the factors serve the
/// cells at the boundary, flagged in the extra value of
/// Settings::limiter_values).
void
compute_gradients (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *W,
                   double         *gradient,
                   double         *limiter);

/**
 * residual = -sum over faces of F . n A (owned cells). Reconstructed face
 * states with non-positive density or pressure fall back to the cell value
 * (first order at that face); the number of such faces is added to
 * `fallbacks`. Navier–Stokes adds the viscous and heat fluxes (face
 * gradients: the average of the cells' gradients with the jump between
 * the centroids along their connecting line). Returns the largest rate
 * max_i sum_f (|lambda_f| + 2 nu_f / d_f) A_f / V_i (the CFL time step is
 * CFL / that), nu = max(4/3, gamma / Pr) mu / rho, d_f the centroid
 * distance. Fills mesh.boundary_traction. shock_flags (weights of owned
 * and ghost cells; nullptr: none) blend HLLC into HLLE at a face by the
 * larger weight of its cells.
 */
double
compute_residual (Mesh           &mesh,
                  const Settings &settings,
                  const double   *W,
                  const double   *gradient,
                  const double   *limiter,
                  const double   *shock_flags,
                  double         *residual,
                  unsigned long  &fallbacks);
} // namespace fv
} // namespace ricochet

#endif
