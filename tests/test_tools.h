#ifndef ricochet_tests_test_tools_h
#define ricochet_tests_test_tools_h

// Minimal checking for the physics tests: each check prints the measured
// value, the reference and the tolerance, and the test fails if any check
// fails.
#include <cmath>
#include <iostream>
#include <string>

namespace ricochet_test
{
inline int failures = 0;

/// |measured - reference| <= tolerance
inline void
check_close (const std::string &what,
             const double       measured,
             const double       reference,
             const double       tolerance)
{
  const bool ok = std::abs (measured - reference) <= tolerance;
  std::cout << (ok ? "PASS " : "FAIL ") << what << ": measured " << measured
            << ", reference " << reference << ", |difference| "
            << std::abs (measured - reference) << " (tolerance " << tolerance
            << ")" << std::endl;
  failures += ok ? 0 : 1;
}

/// measured <= bound
inline void
check_below (const std::string &what, const double measured, const double bound)
{
  const bool ok = measured <= bound;
  std::cout << (ok ? "PASS " : "FAIL ") << what << ": measured " << measured
            << ", bound " << bound << std::endl;
  failures += ok ? 0 : 1;
}

inline int
result ()
{
  std::cout << (failures ? "FAILED: " : "OK: ") << failures
            << " failed check(s)" << std::endl;
  return failures ? 1 : 0;
}
} // namespace ricochet_test

#endif
