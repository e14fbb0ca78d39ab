#include <ricochet/base/exceptions.h>
#include <ricochet/postprocess/output_writers.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace ricochet
{
namespace
{
std::string
json_number (const double value)
{
  if (!std::isfinite (value))
    return "null";
  std::ostringstream s;
  s << std::setprecision (17) << value;
  return s.str ();
}
} // namespace

void
Summary::add (const std::string &key, const double value)
{
  entries.emplace_back (key, json_number (value));
}

void
Summary::add (const std::string &key, const std::string &value)
{
  std::string quoted = "\"";
  for (const char c : value)
    quoted +=
        (c == '"' || c == '\\') ? std::string ("\\") + c : std::string (1, c);
  entries.emplace_back (key, quoted + "\"");
}

void
Summary::write (const std::string &filename) const
{
  std::ofstream out (filename);
  AssertThrow (out.good (), ExcInputError ("cannot write <" + filename + ">"));
  out << "{\n";
  for (std::size_t i = 0; i < entries.size (); ++i)
    out << "  \"" << entries[i].first << "\": " << entries[i].second
        << (i + 1 < entries.size () ? ",\n" : "\n");
  out << "}\n";
}

TimeSeriesWriter::TimeSeriesWriter (const std::string              &filename,
                                    const std::vector<std::string> &columns,
                                    const bool                      active)
    : n_columns (columns.size ()), active (active)
{
  if (!active)
    return;
  file.open (filename);
  AssertThrow (file.good (), ExcInputError ("cannot write <" + filename + ">"));
  for (std::size_t i = 0; i < columns.size (); ++i)
    file << (i ? "," : "") << columns[i];
  file << '\n' << std::setprecision (15);
}

void
TimeSeriesWriter::write_row (const std::vector<double> &values)
{
  if (!active)
    return;
  AssertThrow (values.size () == n_columns, dealii::ExcInternalError ());
  for (std::size_t i = 0; i < values.size (); ++i)
    file << (i ? "," : "") << values[i];
  file << std::endl;
}
} // namespace ricochet
