#include <ricochet/base/local_constraints.h>

#include <deal.II/dofs/dof_tools.h>

#include <algorithm>
#include <cmath>

namespace ricochet
{
using namespace dealii;

template <int dim>
IndexSet
LocalConstraints::cell_ghosts (const DoFHandler<dim>           &dof_handler,
                               const AffineConstraints<double> &constraints)
{
  IndexSet ghosts;
  DoFTools::extract_locally_active_dofs (dof_handler, ghosts);
  std::vector<types::global_dof_index> masters;
  for (const auto i : ghosts)
    if (constraints.is_constrained (i))
      for (const auto &entry : *constraints.get_constraint_entries (i))
        masters.push_back (entry.first);
  std::sort (masters.begin (), masters.end ());
  masters.erase (std::unique (masters.begin (), masters.end ()),
                 masters.end ());
  ghosts.add_indices (masters.begin (), masters.end ());
  return ghosts;
}

void
LocalConstraints::reinit (const AffineConstraints<double>   &constraints,
                          const Utilities::MPI::Partitioner &partitioner)
{
  slave_index.clear ();
  master_index.clear ();
  master_weight.clear ();
  master_start.assign (1, 0);
  for (const auto &line : constraints.get_lines ())
  {
    if (!partitioner.in_local_range (line.index) &&
        !partitioner.is_ghost_entry (line.index))
      continue;
    slave_index.push_back (partitioner.global_to_local (line.index));
    for (const auto &entry : line.entries)
    {
      AssertThrow (partitioner.in_local_range (entry.first) ||
                       partitioner.is_ghost_entry (entry.first),
                   ExcInternalError ());
      master_index.push_back (partitioner.global_to_local (entry.first));
      master_weight.push_back (entry.second);
    }
    master_start.push_back (master_index.size ());
  }
}

void
LocalConstraints::distribute (VectorType &vector) const
{
  double *values = vector.begin ();
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    double sum = 0;
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      sum += master_weight[j] * values[master_index[j]];
    values[slave_index[s]] = sum;
  }
}

void
LocalConstraints::condense (VectorType &vector) const
{
  double *values = vector.begin ();
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    const double slave_value = values[slave_index[s]];
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      values[master_index[j]] += master_weight[j] * slave_value;
    values[slave_index[s]] = 0;
  }
}

void
LocalConstraints::condense_absolute (VectorType &vector) const
{
  double *values = vector.begin ();
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    const double slave_value = values[slave_index[s]];
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      values[master_index[j]] += std::abs (master_weight[j]) * slave_value;
    values[slave_index[s]] = 0;
  }
}

void
LocalConstraints::absolute_weight_sums (VectorType &vector) const
{
  double *values = vector.begin ();
  std::fill (values,
             values + vector.locally_owned_size () +
                 vector.get_partitioner ()->n_ghost_indices (),
             1.);
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    double sum = 0;
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      sum += std::abs (master_weight[j]);
    values[slave_index[s]] = sum;
  }
}

template IndexSet
LocalConstraints::cell_ghosts (const DoFHandler<2> &,
                               const AffineConstraints<double> &);
template IndexSet
LocalConstraints::cell_ghosts (const DoFHandler<3> &,
                               const AffineConstraints<double> &);
} // namespace ricochet
