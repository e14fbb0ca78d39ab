// The two tables of issue 30: a user choice (base/choice.h) makes its
// allowed values and its parse from one list of names, and refuses a name
// outside it; a time-series row is written by name, and a row whose names
// differ from the header's is refused instead of shifting a column.
#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/gas_choices.h>
#include <ricochet/postprocess/output_writers.h>

#include "test_tools.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace ricochet;
using ricochet_test::check_below;

namespace
{
// 1 when `attempt` throws an exception whose text contains `expected`.
template <typename Attempt>
double
fails_with (const Attempt &attempt, const std::string &expected)
{
  try
  {
    attempt ();
  }
  catch (const std::exception &e)
  {
    const bool named =
        std::string (e.what ()).find (expected) != std::string::npos;
    if (!named)
      std::cout << "  (message: " << e.what () << ")" << std::endl;
    return named ? 1. : 0.;
  }
  return 0.;
}
} // namespace

int
main ()
{
  // A choice: pattern, round trip of every name, and the refusal.
  const auto &flux = gas_choices::flux ();
  check_below ("flux names in input order (0: 'hllc|hlle|rusanov')",
               flux.names () == "hllc|hlle|rusanov" ? 0. : 1.,
               0.);
  double round_trip = 0;
  for (const auto value :
       {euler::FluxType::hllc, euler::FluxType::hlle, euler::FluxType::rusanov})
    round_trip +=
        flux.parse (flux.name (value), "Gas", "Flux") == value ? 0 : 1;
  check_below (
      "every flux name parses to its value (mismatches)", round_trip, 0.);
  check_below ("a name outside the table is refused, naming the allowed ones "
               "(1 - refused)",
               1. - fails_with ([&] { flux.parse ("roe", "Gas", "Flux"); },
                                "one of hllc|hlle|rusanov"),
               0.);
  const auto &boundary = gas_choices::boundary_type ();
  check_below ("'no-slip wall' is the no-slip condition (0: yes)",
               boundary.parse ("no-slip wall", "Gas/Boundary left", "Type") ==
                       fv::Boundary::no_slip_wall
                   ? 0.
                   : 1.,
               0.);

  // Rows by name: the header from the first row, values in its order.
  const std::string file = "choices_and_rows_timeseries.csv";
  {
    TimeSeriesWriter series (file, true);
    TimeSeriesRow    row;
    for (const double t : {0., 1.})
    {
      row.clear ();
      row.add ("time", t);
      row.add ("p0_vx", 10 * t + 1);
      series.write_row (row);
    }
    // The same names in another order: refused, naming the column.
    row.clear ();
    row.add ("p0_vx", 3.);
    row.add ("time", 2.);
    check_below ("a row with the columns swapped is refused (1 - refused)",
                 1. - fails_with ([&] { series.write_row (row); },
                                  "column 0 is <p0_vx>, the header has <time>"),
                 0.);
    row.clear ();
    row.add ("time", 2.);
    check_below ("a row with a column missing is refused (1 - refused)",
                 1. - fails_with ([&] { series.write_row (row); },
                                  "column 1 is <none>, the header has <p0_vx>"),
                 0.);
  }
  std::ifstream     in (file);
  std::stringstream text;
  text << in.rdbuf ();
  check_below ("timeseries.csv holds the header and the two good rows "
               "(0: as expected)",
               text.str () == "time,p0_vx\n0,1\n1,11\n" ? 0. : 1.,
               0.);
  std::filesystem::remove (file);
  return ricochet_test::result ();
}
