#ifndef ricochet_base_local_constraints_h
#define ricochet_base_local_constraints_h

#include <deal.II/base/index_set.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <vector>

namespace ricochet
{
/**
 * Hanging-node constraints applied on the local storage (owned + ghost
 * entries) of a distributed vector, as flat tables: what the explicit
 * updates of the solid and of the particles' heat need every step without
 * deal.II's general (and allocating) constraint machinery. A slave's value
 * is sum_j weight_j value(master_j); condensing moves a slave's partial sum
 * to its masters, so it commutes with compress(add).
 */
class LocalConstraints
{
public:
  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  /// The ghost set these updates need: every dof of a locally owned cell
  /// and the masters of the constrained ones among them.
  template <int dim>
  static dealii::IndexSet
  cell_ghosts (const dealii::DoFHandler<dim>           &dof_handler,
               const dealii::AffineConstraints<double> &constraints);

  /// The tables of the lines whose slave is stored on this rank (their
  /// masters must be stored too: cell_ghosts).
  void
  reinit (const dealii::AffineConstraints<double>   &constraints,
          const dealii::Utilities::MPI::Partitioner &partitioner);

  /// Slaves from their masters.
  void
  distribute (VectorType &vector) const;

  /// Slaves' values added to their masters, slaves zeroed.
  void
  condense (VectorType &vector) const;

  /// As condense, with |weight|: the bound of a row sum of absolute values
  /// (the heat's Gershgorin step bound).
  void
  condense_absolute (VectorType &vector) const;

  /// Per stored entry: 1, at a slave the sum of its |weights|.
  void
  absolute_weight_sums (VectorType &vector) const;

private:
  std::vector<unsigned int> slave_index, master_start, master_index;
  std::vector<double>       master_weight;
};
} // namespace ricochet

#endif
