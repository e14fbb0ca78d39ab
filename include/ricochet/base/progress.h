#ifndef ricochet_base_progress_h
#define ricochet_base_progress_h

#include <chrono>
#include <ostream>

namespace ricochet
{
/**
 * Prints a progress line (step, t, dt, percent done, estimated time left)
 * at most every `interval` seconds of wall time. Only the stream given is
 * written, so pass a null stream on ranks other than 0.
 */
class ProgressReporter
{
public:
  ProgressReporter (std::ostream &out, double interval_seconds);

  /// Call once per step; prints only when the interval has passed.
  void
  update (unsigned long step, double time, double dt, double end_time);

private:
  using Clock = std::chrono::steady_clock;
  std::ostream     &out;
  double            interval;
  Clock::time_point start;
  Clock::time_point last;
};
} // namespace ricochet

#endif
