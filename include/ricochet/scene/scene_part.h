#ifndef ricochet_scene_scene_part_h
#define ricochet_scene_scene_part_h

#include <ricochet/postprocess/output_writers.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
/// The names of the axes in column and summary names (p0_vx, momentum_y).
inline constexpr const char *axis_names[3] = {"x", "y", "z"};

/**
 * One module's share of a study's output, the output layer of Scene: the
 * module's time-series columns and their values, its fields, what it keeps
 * of a failed state, its summary entries and its closing report. Scene
 * builds a part for every module the study needs (particles, gas,
 * coupling) and calls them in that order, so each module writes its own
 * names and the scene writes none but step, time and dt.
 */
class ScenePart
{
public:
  virtual ~ScenePart () = default;

  /// Appends the part's time-series column names.
  virtual void
  add_columns (std::vector<std::string> &columns) const = 0;
  /// Appends the part's values of one row, in the order of add_columns();
  /// a part keeps its running extremes (for the summary) here.
  virtual void
  add_row (std::vector<double> &row) = 0;
  /// Writes the part's fields as output number `index` (collective).
  virtual void
  write_fields (const std::string &directory, unsigned int index) = 0;
  /// After a failure, files beside the failed state's fields (collective).
  virtual void
  write_failure_state (const std::string & /*directory*/)
  {
  }
  virtual void
  add_summary (Summary &summary) const = 0;
  /// The closing lines of the run (rank 0 prints them).
  virtual void
  report (std::ostream &out) const = 0;
};
} // namespace ricochet

#endif
