#ifndef ricochet_postprocess_contact_statistics_h
#define ricochet_postprocess_contact_statistics_h

#include <deal.II/base/tensor.h>

#include <ricochet/postprocess/output_writers.h>

#include <string>

#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Collision statistics of contact pairs from their force history, updated
 * every step: start and end of contact, duration, peak normal force and its
 * direction, impulse, largest contact area. The contact lasts from the
 * first to the last step with a non-zero force (brief separations while a
 * coarse surface settles count as contact; a scene with several separate
 * collisions of the same pair reports their envelope).
 *
 * The filtered peak is the maximum of the normal force after two cascaded
 * first-order low-pass filters of time constant tau (a smooth peak of
 * duration T is lowered by about (2 tau / T)^2), applied to the force
 * vector so that the direction at that peak is filtered as well. With the
 * normal contact damping on, sampled and filtered peaks agree within a
 * few per cent (doc/validation.md); without it, surface nodes ring on
 * their penalty springs and only the filtered values are readable.
 */
template <int dim> class ContactStatistics
{
public:
  struct Pair
  {
    dealii::Tensor<1, dim> normal; ///< reference direction of the normal force
    bool                   in_contact = false;
    double                 start = -1, end = -1;
    double                 peak_force = 0;
    /// Peak of the low-pass filtered normal force.
    double peak_filtered_force = 0;
    /// States of the two filter stages (force vectors).
    dealii::Tensor<1, dim> filter[2];
    /// Direction of the force at the sampled and at the filtered peak.
    dealii::Tensor<1, dim> peak_direction, peak_filtered_direction;
    dealii::Tensor<1, dim> impulse;
    double                 max_area = 0;

    double
    duration () const
    {
      return (start >= 0 && end >= 0) ? end - start : 0.;
    }
  };

  /// @param filter_time time constant tau of the force filter [s].
  ContactStatistics (const std::vector<dealii::Tensor<1, dim>> &normals,
                     double                                     filter_time);

  /// Forces of the step that ended at `time` (size dt).
  void
  update (double                                     time,
          double                                     dt,
          const std::vector<dealii::Tensor<1, dim>> &forces,
          const std::vector<double>                 &areas);

  const std::vector<Pair> &
  pairs () const
  {
    return all;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

  /**
   * The summary entries of one pair under the prefix `pre` (contact
   * start, end and duration, peak forces and their directions, impulse,
   * largest area, in contact at the end) and its normal rebound ratio
   * -vn_after / vn_before from the relative normal velocities before and
   * after (the initial and final states: a free-flight scene with one
   * collision per pair). Both particle tiers write these names.
   */
  static void
  add_summary (Summary           &summary,
               const std::string &pre,
               const Pair        &pair,
               double             vn_before,
               double             vn_after);

private:
  std::vector<Pair> all;
  double            filter_time;
};
} // namespace ricochet

#endif
