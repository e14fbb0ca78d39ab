#ifndef ricochet_scene_scene_part_h
#define ricochet_scene_scene_part_h

#include <ricochet/postprocess/output_writers.h>

#include <ostream>
#include <string>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/// The names of the axes in column and summary names (p0_vx, momentum_y).
inline constexpr const char *axis_names[3] = {"x", "y", "z"};

/**
 * One module's share of a study's output, the output layer of Scene: its
 * sampling before a row, the module's time-series values by name, its
 * fields, what it keeps
 * of a failed state, its summary entries and its closing report. Scene
 * builds a part for every module the study needs (particles, gas,
 * coupling) and calls them in that order, so each module writes its own
 * names and the scene writes none but step, time and dt.
 */
class ScenePart
{
public:
  virtual ~ScenePart () = default;

  /// Builds the module (its mesh, its solver); Scene builds every part
  /// before it sets any up, so that a coupling can register with both.
  virtual void
  build () = 0;
  /// Set-up after every part is built.
  virtual void
  setup () = 0;
  /// After every set-up: the initial state's figures, the opening lines on
  /// `log`.
  virtual void
  start (std::ostream &log) = 0;

  /// Before each time-series row, for every part: brings what the rows
  /// read up to date (the solid: its particles' states and the
  /// energy-creation monitor). Rows may read other parts' sampled state;
  /// sampling does not depend on the row itself.
  virtual void
  sample ()
  {
  }
  /// Adds the part's values of one row by name (its running extremes for
  /// the summary are kept here).
  virtual void
  add_row (TimeSeriesRow &row) = 0;
  /// Writes the part's fields as output number `index` (collective).
  virtual void
  write_fields (const std::string &directory, unsigned int index) = 0;
  /// Values one field output writes (points times their coordinates and
  /// fields, all ranks; for the start-up's size estimate).
  virtual double
  field_values () const
  {
    return 0;
  }
  /// After a failure, files beside the failed state's fields (collective).
  virtual void
  write_failure_state (const std::string & /*directory*/)
  {
  }
  virtual void
  add_summary (Summary &summary) const = 0;

  /// Whether checkpoint () can write and read this part's state, and if
  /// not, why (empty: it can).
  virtual std::string
  checkpoint_limitation () const
  {
    return "this part has no checkpoint";
  }
  /// Writes or reads everything of the part's state that a restarted run
  /// needs to go on bit for bit (issue 35 item 1); called after start ()
  /// on a restart, at the end of a loop step when writing (collective).
  virtual void
  checkpoint (CheckpointArchive & /*archive*/)
  {
  }
  /// The closing lines of the run (rank 0 prints them).
  virtual void
  report (std::ostream &out) const = 0;
};
} // namespace ricochet

#endif
