#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/laplacian_mesh_motion.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
LaplacianMeshMotion<dim>::setup (
    const parallel::distributed::Triangulation<dim> &triangulation,
    const std::vector<typename Triangulation<dim>::active_cell_iterator>
                                     &local_cells,
    const std::vector<unsigned int>  &cell_vertex,
    const std::vector<double>        &reference_,
    const std::vector<unsigned char> &fixed,
    const double                      stiffening,
    const double                      tolerance_)
{
  comm         = triangulation.get_communicator ();
  reference    = reference_;
  vertex_fixed = fixed;
  tolerance    = tolerance_;
  dof_handler.reinit (triangulation);
  dof_handler.distribute_dofs (fe);
  owned = dof_handler.locally_owned_dofs ();
  DoFTools::extract_locally_relevant_dofs (dof_handler, relevant);

  // The degree of freedom of each local vertex of the gas mesh.
  constexpr unsigned int nv = GeometryInfo<dim>::vertices_per_cell;
  vertex_dof.assign (fixed.size (), numbers::invalid_dof_index);
  for (unsigned int i = 0; i < local_cells.size (); ++i)
  {
    const typename DoFHandler<dim>::active_cell_iterator cell (
        &triangulation,
        local_cells[i]->level (),
        local_cells[i]->index (),
        &dof_handler);
    for (unsigned int v = 0; v < nv; ++v)
      vertex_dof[cell_vertex[i * nv + v]] = cell->vertex_dof_index (v, 0);
  }
  // The fixed vertices: homogeneous constraints of the reduced matrix.
  AffineConstraints<double> constraints (relevant);
  for (std::size_t v = 0; v < fixed.size (); ++v)
    if (fixed[v] && !constraints.is_constrained (vertex_dof[v]))
      constraints.add_line (vertex_dof[v]);
  constraints.close ();

  DynamicSparsityPattern dsp (relevant);
  DoFTools::make_sparsity_pattern (dof_handler, dsp, constraints, true);
  SparsityTools::distribute_sparsity_pattern (dsp, owned, comm, relevant);
  full.reinit (owned, owned, dsp, comm);
  reduced.reinit (owned, owned, dsp, comm);

  // k = (V_min / V)^chi from the reference cell volumes.
  double smallest = std::numeric_limits<double>::max ();
  for (const auto &cell : triangulation.active_cell_iterators ())
    if (cell->is_locally_owned ())
      smallest = std::min (smallest, cell->measure ());
  smallest = Utilities::MPI::min (smallest, comm);

  const QGauss<dim> quadrature (2);
  FEValues<dim>     fe_values (
      fe, quadrature, update_gradients | update_JxW_values);
  const unsigned int                   n = fe.n_dofs_per_cell ();
  FullMatrix<double>                   cell_matrix (n, n);
  std::vector<types::global_dof_index> dofs (n);
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      fe_values.reinit (cell);
      const double k = std::pow (smallest / cell->measure (), stiffening);
      cell_matrix    = 0;
      for (unsigned int q = 0; q < quadrature.size (); ++q)
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < n; ++j)
            cell_matrix (i, j) += k * fe_values.shape_grad (i, q) *
                                  fe_values.shape_grad (j, q) *
                                  fe_values.JxW (q);
      cell->get_dof_indices (dofs);
      full.add (dofs, cell_matrix);
      constraints.distribute_local_to_global (cell_matrix, dofs, reduced);
    }
  full.compress (VectorOperation::add);
  reduced.compress (VectorOperation::add);

  TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
  amg_data.elliptic              = true;
  amg_data.higher_order_elements = false;
  amg_data.smoother_sweeps       = 2;
  amg_data.aggregation_threshold = 0.02;
  amg.initialize (reduced, amg_data);

  given.reinit (owned, comm);
  rhs.reinit (owned, comm);
  ghosted.reinit (owned, relevant, comm);
  displacement.assign (dim, TrilinosWrappers::MPI::Vector (owned, comm));
}

template <int dim>
void
LaplacianMeshMotion<dim>::solve (std::vector<double> &position)
{
  const auto        start = std::chrono::steady_clock::now ();
  const std::size_t nv    = vertex_dof.size ();
  for (unsigned int d = 0; d < dim; ++d)
  {
    // The prescribed displacements of the fixed vertices, -K of them on
    // the right, zero in the fixed rows (the reduced matrix's identity).
    given = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (vertex_fixed[v] && owned.is_element (vertex_dof[v]))
        given[vertex_dof[v]] = position[v * dim + d] - reference[v * dim + d];
    given.compress (VectorOperation::insert);
    full.vmult (rhs, given);
    rhs *= -1.;
    for (std::size_t v = 0; v < nv; ++v)
      if (vertex_fixed[v] && owned.is_element (vertex_dof[v]))
      {
        rhs[vertex_dof[v]]             = 0;
        displacement[d][vertex_dof[v]] = 0;
      }
    rhs.compress (VectorOperation::insert);
    displacement[d].compress (VectorOperation::insert);
    const double norm = rhs.l2_norm ();
    if (norm > 0)
    {
      SolverControl                           control (2000, tolerance * norm);
      SolverCG<TrilinosWrappers::MPI::Vector> cg (control);
      try
      {
        cg.solve (reduced, displacement[d], rhs, amg);
      }
      catch (const SolverControl::NoConvergence &e)
      {
        AssertThrow (false,
                     ExcSolverFailure (
                         "the Laplace mesh-motion solve did not converge in " +
                         std::to_string (e.last_step) +
                         " CG iterations (residual " +
                         std::to_string (e.last_residual) +
                         "): the mesh motion (subsection Gas/Mesh motion) is "
                         "too large for the mesh"));
      }
      n_iterations += control.last_step ();
    }
    else
      displacement[d] = 0;
    rhs = displacement[d];
    rhs += given;
    ghosted = rhs;
    for (std::size_t v = 0; v < nv; ++v)
      if (!vertex_fixed[v])
        position[v * dim + d] = reference[v * dim + d] + ghosted[vertex_dof[v]];
  }
  ++n_solves;
  seconds +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template class LaplacianMeshMotion<2>;
template class LaplacianMeshMotion<3>;
} // namespace ricochet
