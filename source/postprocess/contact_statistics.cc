#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/postprocess/contact_statistics.h>

#include <cmath>

namespace ricochet
{
template <int dim>
ContactStatistics<dim>::ContactStatistics (
    const std::vector<dealii::Tensor<1, dim>> &normals,
    const double                               filter_time)
    : all (normals.size ()), filter_time (filter_time)
{
  for (unsigned int i = 0; i < normals.size (); ++i)
    all[i].normal = normals[i];
}

template <int dim>
void
ContactStatistics<dim>::update (
    const double                               time,
    const double                               dt,
    const std::vector<dealii::Tensor<1, dim>> &forces,
    const std::vector<double>                 &areas)
{
  // Exact discretisation of d f / dt = (F - f) / tau for a step dt.
  const double alpha = filter_time > 0 ? 1 - std::exp (-dt / filter_time) : 1.;
  for (unsigned int i = 0; i < all.size (); ++i)
  {
    auto        &pair = all[i];
    const double size = forces[i].norm ();
    pair.filter[0] += alpha * (forces[i] - pair.filter[0]);
    pair.filter[1] += alpha * (pair.filter[0] - pair.filter[1]);
    const double filtered = pair.filter[1] * pair.normal;
    if (filtered > pair.peak_filtered_force)
    {
      pair.peak_filtered_force     = filtered;
      pair.peak_filtered_direction = pair.filter[1] / pair.filter[1].norm ();
    }
    if (size == 0)
    {
      pair.in_contact = false;
      continue;
    }
    // The force is evaluated at t_{n+1} = time; contact began (ends) about
    // half a step before (after) the first (last) step with a force.
    if (pair.start < 0)
      pair.start = time - 0.5 * dt;
    pair.end        = time + 0.5 * dt;
    pair.in_contact = true;
    pair.impulse += dt * forces[i];
    const double normal_force = forces[i] * pair.normal;
    if (normal_force > pair.peak_force)
    {
      pair.peak_force     = normal_force;
      pair.peak_direction = forces[i] / size;
    }
    pair.max_area = std::max (pair.max_area, areas[i]);
  }
}

template <int dim>
void
ContactStatistics<dim>::add_summary (Summary           &summary,
                                     const std::string &pre,
                                     const Pair        &pair,
                                     const double       vn_before,
                                     const double       vn_after)
{
  static constexpr const char *axes[3] = {"x", "y", "z"};
  summary.add (pre + "contact_start", pair.start);
  summary.add (pre + "contact_end", pair.end);
  summary.add (pre + "contact_duration", pair.duration ());
  summary.add (pre + "peak_normal_force", pair.peak_force);
  summary.add (pre + "peak_normal_force_filtered", pair.peak_filtered_force);
  for (unsigned int d = 0; d < dim; ++d)
    summary.add (pre + "peak_force_direction_" + axes[d],
                 pair.peak_direction[d]);
  for (unsigned int d = 0; d < dim; ++d)
    summary.add (pre + "peak_filtered_force_direction_" + axes[d],
                 pair.peak_filtered_direction[d]);
  for (unsigned int d = 0; d < dim; ++d)
    summary.add (pre + "impulse_" + axes[d], pair.impulse[d]);
  summary.add (pre + "max_contact_area", pair.max_area);
  summary.add (pre + "normal_rebound_ratio",
               vn_before != 0 ? -vn_after / vn_before : 0.);
  summary.add (pre + "in_contact_at_end", pair.in_contact ? 1. : 0.);
}

template <int dim>
void
ContactStatistics<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.expect ("contact_statistics/pairs", all.size ());
  archive.io ("contact_statistics/state", all);
}

template class ContactStatistics<2>;
template class ContactStatistics<3>;
} // namespace ricochet
