#ifndef ricochet_fluid_laplacian_mesh_motion_h
#define ricochet_fluid_laplacian_mesh_motion_h

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Interior gas-mesh motion by a Laplace solve (issue 14, the law for large
 * motions): each displacement component u solves div(k grad u) = 0 on the
 * reference mesh (Q1 elements on the gas cells), u given at the fixed
 * vertices (the boundary and the rigid zones around moving bodies). The
 * diffusivity k = (V_min / V)^chi stiffens small cells so that they move
 * more rigidly and large ones absorb the deformation (chi = 0: plain
 * Laplacian; Johnson & Tezduyar 1994 / Jasak's inverse-distance diffusivity
 * follow the same idea). The matrices are assembled once; every solve is
 * conjugate gradients with a Trilinos AMG preconditioner (built once)
 * warm-started from the last displacement. The answer depends on the
 * partition at the solver tolerance (not bit-identical across rank
 * counts).
 */
template <int dim> class LaplacianMeshMotion
{
public:
  /**
   * Builds the Q1 degrees of freedom on `triangulation` (its vertices at
   * the reference positions), assembles the matrices and the AMG.
   * `local_cells` are the owned and ghost cells of the gas mesh,
   * `cell_vertex` their local vertex indices (2^dim per cell, deal.II
   * order), `fixed` [local vertex] marks the vertices whose positions are
   * prescribed.
   */
  void
  setup (const dealii::parallel::distributed::Triangulation<dim> &triangulation,
         const std::vector<
             typename dealii::Triangulation<dim>::active_cell_iterator>
                                          &local_cells,
         const std::vector<unsigned int>  &cell_vertex,
         const std::vector<double>        &reference,
         const std::vector<unsigned char> &fixed,
         double                            stiffening,
         double                            tolerance);

  /**
   * Replaces the positions [vertex][dim] of the free vertices by those of
   * the Laplace solve with the fixed vertices at their positions in
   * `position`. Collective.
   */
  void
  solve (std::vector<double> &position);

  /// Solves so far, CG iterations summed over them and their components,
  /// and their wall time [s].
  unsigned long n_solves = 0, n_iterations = 0;
  double        seconds = 0;

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  MPI_Comm                comm;
  dealii::FE_Q<dim>       fe{1};
  dealii::DoFHandler<dim> dof_handler;
  dealii::IndexSet        owned, relevant;
  /// The full stiffness K (for the right-hand side -K u_fixed) and K with
  /// the fixed rows and columns replaced by the identity (the solve).
  dealii::TrilinosWrappers::SparseMatrix             full, reduced;
  dealii::TrilinosWrappers::PreconditionAMG          amg;
  dealii::TrilinosWrappers::MPI::Vector              given, rhs, ghosted;
  std::vector<dealii::TrilinosWrappers::MPI::Vector> displacement;
  /// [local vertex]: its degree of freedom; [owned dof - first]: fixed.
  std::vector<dealii::types::global_dof_index> vertex_dof;
  std::vector<unsigned char>                   vertex_fixed;
  std::vector<double>                          reference;
  double                                       tolerance = 1e-10;
};
} // namespace ricochet

#endif
