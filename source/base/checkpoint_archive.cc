#include <ricochet/base/checkpoint_archive.h>

#include <deal.II/base/data_out_base.h>

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/serialization/vector.hpp>

#include <istream>
#include <ostream>
#include <sstream>

namespace ricochet
{
CheckpointArchive
CheckpointArchive::writer (std::ostream &out)
{
  return CheckpointArchive (&out, nullptr);
}

CheckpointArchive
CheckpointArchive::reader (std::istream &in)
{
  return CheckpointArchive (nullptr, &in);
}

void
CheckpointArchive::payload (void *data, const std::uint64_t bytes)
{
  if (bytes == 0)
    return;
  if (out)
    out->write (static_cast<const char *> (data), bytes);
  else
  {
    in->read (static_cast<char *> (data), bytes);
    AssertThrow (*in, ExcCheckpointMismatch ("the file ends early"));
  }
}

void
CheckpointArchive::entry (const char         *name,
                          const std::uint64_t size,
                          std::uint64_t      &count,
                          void               *data,
                          const bool          resizable)
{
  const std::string   key (name);
  const std::uint32_t length = key.size ();
  if (out)
  {
    out->write (reinterpret_cast<const char *> (&length), sizeof (length));
    out->write (key.data (), length);
    out->write (reinterpret_cast<const char *> (&size), sizeof (size));
    out->write (reinterpret_cast<const char *> (&count), sizeof (count));
    AssertThrow (*out, ExcCheckpointMismatch ("cannot write entry " + key));
  }
  else
  {
    std::uint32_t stored_length = 0;
    in->read (reinterpret_cast<char *> (&stored_length),
              sizeof (stored_length));
    AssertThrow (*in && stored_length < 4096,
                 ExcCheckpointMismatch ("expected the entry <" + key +
                                        ">, the file ends or is damaged"));
    std::string stored (stored_length, ' ');
    in->read (stored.data (), stored_length);
    std::uint64_t stored_size = 0, stored_count = 0;
    in->read (reinterpret_cast<char *> (&stored_size), sizeof (stored_size));
    in->read (reinterpret_cast<char *> (&stored_count), sizeof (stored_count));
    AssertThrow (*in && stored == key,
                 ExcCheckpointMismatch (
                     "expected the entry <" + key + ">, found <" + stored +
                     "> (a checkpoint of another code version or scene)"));
    AssertThrow (stored_size == size,
                 ExcCheckpointMismatch ("entry <" + key + ">: elements of " +
                                        std::to_string (stored_size) +
                                        " bytes, this run has " +
                                        std::to_string (size)));
    AssertThrow (resizable || stored_count == count,
                 ExcCheckpointMismatch (
                     "entry <" + key + ">: " + std::to_string (stored_count) +
                     " values stored, this run has " + std::to_string (count) +
                     " (another mesh, partition or input)"));
    count = stored_count;
  }
  if (data)
    payload (data, size * count);
}

void
CheckpointArchive::io (const char *name, std::string &text)
{
  std::vector<char> chars (text.begin (), text.end ());
  io (name, chars);
  text.assign (chars.begin (), chars.end ());
}

void
CheckpointArchive::io (const char                                         *name,
                       dealii::LinearAlgebra::distributed::Vector<double> &v)
{
  std::uint64_t n =
      v.locally_owned_size () + v.get_partitioner ()->n_ghost_indices ();
  entry (name, sizeof (double), n, nullptr, false);
  payload (v.begin (), sizeof (double) * n);
}

void
CheckpointArchive::io (const char                     *name,
                       std::vector<dealii::XDMFEntry> &entries)
{
  std::string bytes;
  if (saving ())
  {
    std::ostringstream              text;
    boost::archive::binary_oarchive archive (text);
    archive << entries;
    bytes = text.str ();
  }
  io (name, bytes);
  if (!saving ())
  {
    std::istringstream              text (bytes);
    boost::archive::binary_iarchive archive (text);
    archive >> entries;
  }
}

void
CheckpointArchive::expect (const char *name, std::uint64_t value)
{
  std::uint64_t stored = value;
  std::uint64_t n      = 1;
  entry (name, sizeof (value), n, &stored, false);
  AssertThrow (stored == value,
               ExcCheckpointMismatch ("<" + std::string (name) + "> is " +
                                      std::to_string (stored) +
                                      " in the checkpoint, " +
                                      std::to_string (value) + " in this run"));
}
} // namespace ricochet
