#ifndef ricochet_base_choice_h
#define ricochet_base_choice_h

#include <ricochet/base/exceptions.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace ricochet
{
/**
 * One user choice (a flux, a limiter, a boundary type, ...): the table of
 * its names in the input and the values they stand for. The table makes
 * both the entry's allowed values (Patterns::Selection, in the order
 * given, as --print-parameters shows them) and the parse, so a name is
 * typed once and a value outside the table is an error, never a silent
 * default (issue 30, item 2). Declare each table once, beside the type it
 * selects, as a function returning a static Choice.
 */
template <typename Value> class Choice
{
public:
  Choice (std::initializer_list<std::pair<std::string, Value>> table)
      : table (table)
  {
  }

  /// "name|name|...".
  std::string
  names () const
  {
    std::string result;
    for (const auto &[name, value] : table)
      result += (result.empty () ? "" : "|") + name;
    return result;
  }

  dealii::Patterns::Selection
  pattern () const
  {
    return dealii::Patterns::Selection (names ());
  }

  /// The input name of `value` (ExcInternalError when the table lacks it).
  const std::string &
  name (const Value value) const
  {
    for (const auto &entry : table)
      if (entry.second == value)
        return entry.first;
    AssertThrow (false, dealii::ExcInternalError ());
    return table.front ().first;
  }

  /// Declares `entry` with this table's pattern and `default_value`.
  void
  declare (dealii::ParameterHandler &prm,
           const std::string        &entry,
           const Value               default_value,
           const std::string        &documentation) const
  {
    prm.declare_entry (entry, name (default_value), pattern (), documentation);
  }

  /// The value `name` stands for; ExcBadParameter naming the subsection
  /// `where`, the entry and the allowed names when it is not in the table.
  Value
  parse (const std::string &name,
         const std::string &where,
         const std::string &entry) const
  {
    for (const auto &[n, value] : table)
      if (n == name)
        return value;
    AssertThrow (false,
                 ExcBadParameter (where, entry, name, "one of " + names ()));
    return table.front ().second;
  }

  /// Reads `entry` of the current subsection of prm.
  Value
  get (const dealii::ParameterHandler &prm,
       const std::string              &where,
       const std::string              &entry) const
  {
    return parse (dealii::Utilities::trim (prm.get (entry)), where, entry);
  }

private:
  std::vector<std::pair<std::string, Value>> table;
};
} // namespace ricochet

#endif
