#ifndef ricochet_postprocess_output_writers_h
#define ricochet_postprocess_output_writers_h

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace ricochet
{
/**
 * summary.json: one flat JSON object of the study's scalar results in SI
 * units. Keys keep the order in which they were added.
 */
class Summary
{
public:
  void
  add (const std::string &key, double value);
  void
  add (const std::string &key, const std::string &value);
  /// Writes the file (call on one rank only).
  void
  write (const std::string &filename) const;

private:
  std::vector<std::pair<std::string, std::string>> entries;
};

/**
 * timeseries.csv: a header of column names, then one row per output step.
 * Opened and written by one rank only; rows are flushed as they come so a
 * run that stops early keeps its history.
 */
class TimeSeriesWriter
{
public:
  TimeSeriesWriter (const std::string              &filename,
                    const std::vector<std::string> &columns,
                    bool                            active);
  void
  write_row (const std::vector<double> &values);

private:
  std::ofstream file;
  std::size_t   n_columns;
  bool          active;
};
} // namespace ricochet

#endif
