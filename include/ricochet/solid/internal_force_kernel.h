#ifndef ricochet_solid_internal_force_kernel_h
#define ricochet_solid_internal_force_kernel_h

#include <ricochet/material/flow_curve.h>

#include <vector>

namespace ricochet
{
/**
 * The solid's hot loop: internal forces and the objective stress update of
 * all locally owned cells, over flat structure-of-arrays data prepared once
 * from deal.II's mesh and dofs (total Lagrangian: the reference geometry
 * never changes). Cells are processed in batches of `simd_width` lanes so
 * that the compiler vectorises across cells. This header is deal.II-free
 * because its source is compiled with -O3 -march=native.
 */
namespace kernel
{
/// Lanes per batch. Fixed (not taken from the compiler flags) so the data
/// layout is the same in every translation unit.
constexpr unsigned int simd_width = 8;

struct ElementData
{
  unsigned int dim            = 0;
  unsigned int degree         = 0;
  unsigned int nodes_per_cell = 0; ///< (degree+1)^dim
  unsigned int n_q_points     = 0; ///< (degree+1)^dim Gauss points
  unsigned int n_batches      = 0;
  unsigned int n_stress       = 0; ///< 4 (2D) or 6 (3D)
  /// 2D only: axisymmetric about the x axis (y = radius >= 0). The third
  /// stress component is then the hoop stress, jxw carries the 2 pi r of
  /// the ring, and the hoop strain u_y / y enters the kinematics.
  bool axisymmetric = false;

  /// [batch][component][node][lane]: index into the local (owned + ghost)
  /// storage of the displacement, velocity and force vectors.
  std::vector<unsigned int> dof_index;
  /// [batch][q][k*dim+i][lane]: inverse reference Jacobian dxi_k/dX_i.
  std::vector<double> inverse_jacobian;
  /// [batch][q][lane]: quadrature weight times reference Jacobian det.
  std::vector<double> jxw;
  /// [batch][lane]: Lamé lambda and 2 mu of the cell's material.
  std::vector<double> lambda;
  std::vector<double> two_mu;
  /// [batch]: number of lanes that hold a real cell.
  std::vector<unsigned int> n_lanes;
  /// [batch][lane]: index into flow_curves of a J2-plastic cell, -1 for an
  /// elastic one.
  std::vector<int>       flow_curve;
  std::vector<FlowCurve> flow_curves;
  /// [batch][lane]: 1 where the volumetric strain rate is replaced by its
  /// cell average (mean dilatation, against volumetric locking), else 0.
  std::vector<double> mean_dilatation;
  /// [batch]: any plastic lane / any mean-dilatation lane.
  std::vector<unsigned char> batch_plastic, batch_mean_dilatation;
  /// [batch]: 0 where the batch's cells are skipped (a particle moving as a
  /// rigid body, mixed fidelity); empty: every batch is computed.
  std::vector<unsigned char> batch_active;
  /// [q][node][k]: reference shape-function gradients dN/dxi_k.
  std::vector<double> shape_gradients;
  /// Axisymmetric only: [q][node] shape values and [batch][q][lane] the
  /// inverse reference radius 1/Y of the quadrature point.
  std::vector<double> shape_values;
  std::vector<double> inverse_radius;

  std::size_t
  stress_size () const
  {
    return std::size_t (n_batches) * n_q_points * n_stress * simd_width;
  }

  /// Size of the per-quadrature-point scalar state ([batch][q][lane]).
  std::size_t
  point_state_size () const
  {
    return std::size_t (n_batches) * n_q_points * simd_width;
  }
};

/// Plastic state of the cells of J2 materials (null pointers when no cell is
/// plastic).
struct PlasticState
{
  /// [batch][q][lane]: equivalent plastic strain.
  double *strain = nullptr;
  /// [batch][q][lane]: flow stress sigma_y(strain); +infinity in elastic
  /// cells, so a batch whose trial stresses all stay below it skips the
  /// (scalar) return mapping.
  double *flow_stress = nullptr;
  /// [batch][lane]: plastic work of each cell, added to.
  double *work = nullptr;
  /// [batch][lane]: factor on the flow curve (thermal softening); null: 1.
  const double *softening = nullptr;
};

/// Written by the kernel where not null: det F at t_{n+1} of every
/// quadrature point ([batch][q][lane]), for the strain energy on current
/// volumes.
struct PointOutput
{
  double *det = nullptr;
};

/**
 * For every cell: F = I + Grad u at t_{n+1}, L = dF/dt F^{-1} at the
 * midpoint t_{n+1/2}, Hughes–Winget update of the Cauchy stress at every
 * quadrature point (with the cell-averaged volumetric rate where
 * mean_dilatation is set, then the radial return of plastic cells), then
 * adds the nodal forces -int P : Grad N dV with P = J sigma F^{-T} to
 * `force`.
 *
 * @param u     displacement at t_{n+1} (local storage, ghosts current)
 * @param v     velocity at t_{n+1/2}
 * @param dt    t_{n+1} - t_n
 * @param stress Cauchy stress at quadrature points, updated in place
 * @param plastic plastic strain, flow stress and work, updated
 * @param force  nodal forces, added to (not zeroed here)
 * @param output det F per quadrature point, where asked for
 * @return the smallest det F over all quadrature points (inversion check)
 */
double
add_internal_forces (const ElementData  &data,
                     const double       *u,
                     const double       *v,
                     double              dt,
                     double             *stress,
                     const PlasticState &plastic,
                     double             *force,
                     const PointOutput  &output = PointOutput ());
} // namespace kernel
} // namespace ricochet

#endif
