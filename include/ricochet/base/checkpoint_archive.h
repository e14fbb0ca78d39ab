#ifndef ricochet_base_checkpoint_archive_h
#define ricochet_base_checkpoint_archive_h

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dealii
{
class XDMFEntry;
}

namespace ricochet
{
/// A checkpoint that does not fit the run reading it (names the entry).
DeclException1 (ExcCheckpointMismatch,
                std::string,
                << "the checkpoint does not fit this run: " << arg1);

/**
 * One rank's share of a checkpoint (issue 35 item 1): a stream of named
 * entries, each the raw bytes of a value, a vector of values or the local
 * storage (owned and ghost entries) of a distributed vector. Every class
 * with state writes one function, checkpoint (CheckpointArchive &), that
 * names its members in order; the same function writes them (saving ()) and
 * reads them back, so writing and reading can never disagree on the order.
 * Reading checks each entry's name, element size and, for mesh-sized data,
 * count, and throws ExcCheckpointMismatch naming the entry: a checkpoint of
 * another study, mesh, partition or code version is refused, never read
 * into the wrong place. Values are restored bit for bit.
 */
class CheckpointArchive
{
public:
  /// Writes to `out`.
  static CheckpointArchive
  writer (std::ostream &out);
  /// Reads from `in`.
  static CheckpointArchive
  reader (std::istream &in);

  bool
  saving () const
  {
    return out != nullptr;
  }

  /// A value of a trivially copyable type (numbers, Tensor, Point, plain
  /// structs of those).
  template <typename T>
  void
  io (const char *name, T &value)
  {
    static_assert (std::is_trivially_copyable_v<T>,
                   "checkpoint entries are trivially copyable values");
    std::uint64_t n = 1;
    entry (name, sizeof (T), n, &value, false);
  }

  /// A vector of values; reading resizes it to the stored size.
  template <typename T>
  void
  io (const char *name, std::vector<T> &values)
  {
    if constexpr (std::is_same_v<T, bool>)
    {
      std::vector<unsigned char> bytes (values.begin (), values.end ());
      io (name, bytes);
      values.assign (bytes.begin (), bytes.end ());
    }
    else if constexpr (std::is_trivially_copyable_v<T>)
    {
      std::uint64_t n = values.size ();
      entry (name, sizeof (T), n, nullptr, true);
      values.resize (n);
      payload (values.data (), sizeof (T) * n);
    }
    else
    {
      // Vectors of vectors or strings: a count, then each element.
      std::uint64_t n = values.size ();
      entry (name, 0, n, nullptr, true);
      values.resize (n);
      for (auto &value : values)
        io (name, value);
    }
  }

  void
  io (const char *name, std::string &text);

  template <typename A, typename B>
  void
  io (const char *name, std::pair<A, B> &value)
  {
    io (name, value.first);
    io (name, value.second);
  }

  template <typename T, std::size_t N>
  void
  io (const char *name, std::array<T, N> &values)
  {
    for (auto &value : values)
      io (name, value);
  }

  /// A distributed vector's local storage (owned and ghost entries). The
  /// vector must have its layout already; the counts must match (the same
  /// mesh on the same partition).
  void
  io (const char *name, dealii::LinearAlgebra::distributed::Vector<double> &v);

  /// An XDMF time collection (deal.II's serialization of its entries).
  void
  io (const char *name, std::vector<dealii::XDMFEntry> &entries);

  /// A check only: writes `value`, and on reading requires the stored one
  /// to equal it (a count the rebuilt scene has, such as cells or points).
  void
  expect (const char *name, std::uint64_t value);

private:
  CheckpointArchive (std::ostream *out, std::istream *in) : out (out), in (in)
  {
  }
  /// Writes or reads (and checks) an entry header; `data`, if given, is
  /// the payload of `count` elements of `size` bytes. `resizable`: the
  /// stored count replaces `count` on reading instead of being checked.
  void
  entry (const char    *name,
         std::uint64_t  size,
         std::uint64_t &count,
         void          *data,
         bool           resizable);
  void
  payload (void *data, std::uint64_t bytes);

  std::ostream *out;
  std::istream *in;
};
} // namespace ricochet

#endif
