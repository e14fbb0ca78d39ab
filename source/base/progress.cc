#include <ricochet/base/progress.h>

#include <iomanip>
#include <sstream>

namespace ricochet
{
ProgressReporter::ProgressReporter (std::ostream &out,
                                    const double  interval_seconds)
    : out (out), interval (interval_seconds), start (Clock::now ()),
      last (start)
{
}

void
ProgressReporter::update (const unsigned long step,
                          const double        time,
                          const double        dt,
                          const double        end_time)
{
  const auto now = Clock::now ();
  if (std::chrono::duration<double> (now - last).count () < interval)
    return;
  last                  = now;
  const double wall     = std::chrono::duration<double> (now - start).count ();
  const double fraction = time / end_time;
  const double left     = fraction > 0 ? wall * (1. - fraction) / fraction : 0;
  // Format into a local stream so the caller's stream keeps its flags.
  std::ostringstream line;
  line << "  step " << step << "  t = " << std::setprecision (4)
       << std::scientific << time << " s  dt = " << dt << " s  " << std::fixed
       << std::setprecision (1) << 100. * fraction << " %  about " << left
       << " s left";
  out << line.str () << std::endl;
}
} // namespace ricochet
