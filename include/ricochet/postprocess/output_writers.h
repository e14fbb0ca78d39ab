#ifndef ricochet_postprocess_output_writers_h
#define ricochet_postprocess_output_writers_h

#include <cstdint>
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
 * One time-series row, filled by name (row.add ("p0_vx", v)), as ASPECT's
 * postprocessors return name-value pairs: each module names its own
 * columns where it computes their values. clear() keeps the storage, so a
 * row reused for every output step allocates nothing once it has grown.
 */
class TimeSeriesRow
{
public:
  void
  add (const std::string &name, const double value)
  {
    if (n < names.size ())
      names[n] = name;
    else
      names.push_back (name);
    if (n < values.size ())
      values[n] = value;
    else
      values.push_back (value);
    ++n;
  }
  void
  clear ()
  {
    n = 0;
  }
  std::size_t
  size () const
  {
    return n;
  }
  const std::string &
  name (const std::size_t i) const
  {
    return names[i];
  }
  double
  value (const std::size_t i) const
  {
    return values[i];
  }

private:
  std::vector<std::string> names;
  std::vector<double>      values;
  std::size_t              n = 0;
};

/**
 * timeseries.csv: a header of column names, then one row per output step.
 * The first row fixes the columns (its names in the order added); every
 * later row must bring the same names in the same order, else
 * ExcInternalError names the first that differs (a column can never shift
 * under another's name). Opened and written by one rank only; rows are
 * flushed as they come so a run that stops early keeps its history.
 */
class TimeSeriesWriter
{
public:
  TimeSeriesWriter (const std::string &filename, bool active);
  /// A restart (issue 35): the file a checkpointed run wrote, cut back to
  /// its first `bytes` (the rows up to the checkpoint), continued with the
  /// columns of its header.
  TimeSeriesWriter (const std::string &filename,
                    bool               active,
                    std::uint64_t      bytes);
  void
  write_row (const TimeSeriesRow &row);
  /// Bytes written so far (rank 0; 0 on the others).
  std::uint64_t
  bytes ();

private:
  std::string              name;
  std::ofstream            file;
  std::vector<std::string> columns;
  bool                     active;
};
} // namespace ricochet

#endif
