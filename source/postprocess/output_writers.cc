#include <ricochet/base/exceptions.h>
#include <ricochet/postprocess/output_writers.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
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

TimeSeriesWriter::TimeSeriesWriter (const std::string &filename,
                                    const bool         active)
    : name (filename), active (active)
{
  if (!active)
    return;
  file.open (filename);
  AssertThrow (file.good (), ExcInputError ("cannot write <" + filename + ">"));
}

TimeSeriesWriter::TimeSeriesWriter (const std::string  &filename,
                                    const bool          active,
                                    const std::uint64_t bytes)
    : name (filename), active (active)
{
  if (!active)
    return;
  {
    std::ifstream old (filename);
    std::string   header;
    AssertThrow (std::getline (old, header) &&
                     std::filesystem::file_size (filename) >= bytes,
                 ExcInputError ("cannot continue <" + filename +
                                ">: it is missing or shorter than when the "
                                "checkpoint was written"));
    std::stringstream names (header);
    for (std::string name; std::getline (names, name, ',');)
      columns.push_back (name);
  }
  std::filesystem::resize_file (filename, bytes);
  file.open (filename, std::ios::app);
  file << std::setprecision (15);
  AssertThrow (file.good (), ExcInputError ("cannot write <" + filename + ">"));
}

std::uint64_t
TimeSeriesWriter::bytes ()
{
  if (!active)
    return 0;
  file.flush ();
  return std::filesystem::file_size (name);
}

void
TimeSeriesWriter::write_row (const TimeSeriesRow &row)
{
  if (!active)
    return;
  if (columns.empty ())
  {
    for (std::size_t i = 0; i < row.size (); ++i)
    {
      columns.push_back (row.name (i));
      file << (i ? "," : "") << row.name (i);
    }
    file << '\n' << std::setprecision (15);
  }
  for (std::size_t i = 0; i < std::max (row.size (), columns.size ()); ++i)
    AssertThrow (
        i < row.size () && i < columns.size () && row.name (i) == columns[i],
        dealii::ExcMessage (
            "time-series row: column " + std::to_string (i) + " is <" +
            (i < row.size () ? row.name (i) : std::string ("none")) +
            ">, the header has <" +
            (i < columns.size () ? columns[i] : std::string ("none")) + ">"));
  for (std::size_t i = 0; i < row.size (); ++i)
    file << (i ? "," : "") << row.value (i);
  file << std::endl;
}
} // namespace ricochet
