#ifndef ricochet_fluid_fv_kernel_h
#define ricochet_fluid_fv_kernel_h

#include <ricochet/fluid/riemann_flux.h>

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
  none,            ///< unlimited least-squares gradients
  minmod,          ///< per component: the most restrictive neighbour ratio
  barth_jespersen, ///< Barth & Jespersen (1989)
  venkatakrishnan  ///< Venkatakrishnan (1995), K = 5
};

/// Boundary condition of a boundary face.
enum class Boundary : unsigned char
{
  transmissive,     ///< zero-gradient extrapolation
  slip_wall,        ///< reflect the normal velocity
  supersonic_inflow ///< all of the state prescribed
};

struct Mesh
{
  unsigned int dim     = 0;
  unsigned int n_owned = 0;
  unsigned int n_local = 0; ///< owned + ghosts
  /// [cell]: volume (owned) and [cell][d]: centroid (owned and ghosts).
  std::vector<double> volume, centroid;
  /// Interior faces: the two cells (left = smaller global index, the unit
  /// normal points from left to right), area, face centroid, and whether
  /// each side is owned (gets the flux).
  std::vector<unsigned int>  left, right;
  std::vector<double>        normal, area, face_centroid;
  std::vector<unsigned char> left_owned, right_owned;
  /// Boundary faces of owned cells: cell, outward unit normal, area,
  /// centroid, condition, index into boundary_states (inflow).
  std::vector<unsigned int> boundary_cell;
  std::vector<double>   boundary_normal, boundary_area, boundary_face_centroid;
  std::vector<Boundary> boundary_type;
  std::vector<unsigned int> boundary_state_index;
  /// Prescribed primitive states ([index][nc]) of inflow faces.
  std::vector<double> boundary_states;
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
};

struct Settings
{
  euler::FluxType flux         = euler::FluxType::hllc;
  bool            second_order = true;
  Limiter         limiter      = Limiter::barth_jespersen;
  double          gamma        = 1.4;
  double          venkat_k     = 5.;
};

/// Primitive variables of the owned cells from the conserved ones.
void
compute_primitive (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *U,
                   double         *W);

/// Limited least-squares gradients of the primitive variables of the owned
/// cells (second order only).
void
compute_gradients (const Mesh     &mesh,
                   const Settings &settings,
                   const double   *W,
                   double         *gradient);

/**
 * residual = -sum over faces of F . n A (owned cells). Reconstructed face
 * states with non-positive density or pressure fall back to the cell value
 * (first order at that face); the number of such faces is added to
 * `fallbacks`. Returns the largest signal speed sum per cell volume,
 * max_i sum_f |lambda_f| A_f / V_i (the CFL time step is CFL / that).
 */
double
compute_residual (Mesh           &mesh,
                  const Settings &settings,
                  const double   *W,
                  const double   *gradient,
                  double         *residual,
                  unsigned long  &fallbacks);
} // namespace fv
} // namespace ricochet

#endif
