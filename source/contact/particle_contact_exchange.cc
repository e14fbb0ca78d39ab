#include <ricochet/contact/particle_contact.h>

#include <algorithm>
#include <chrono>
#include <limits>

namespace ricochet
{
using namespace dealii;

namespace
{
constexpr int face_tag     = 7301;
constexpr int reaction_tag = 7302;

/// Adds the wall time of its scope to a counter [s].
class ScopedSeconds
{
public:
  explicit ScopedSeconds (double &total)
      : total (total), start (std::chrono::steady_clock::now ())
  {
  }
  ~ScopedSeconds ()
  {
    total += std::chrono::duration<double> (std::chrono::steady_clock::now () -
                                            start)
                 .count ();
  }

private:
  double                                     &total;
  const std::chrono::steady_clock::time_point start;
};

/// Whether two boxes stored as (-min, max) meet (an empty box, -inf
/// everywhere, meets nothing).
template <int dim>
bool
boxes_meet (const double *a, const double *b)
{
  for (unsigned int c = 0; c < dim; ++c)
    if (std::max (-a[c], -b[c]) > std::min (a[dim + c], b[dim + c]))
      return false;
  return true;
}

template <int dim>
void
extend_box (double *box, const double *other)
{
  for (unsigned int c = 0; c < 2 * dim; ++c)
    box[c] = std::max (box[c], other[c]);
}
} // namespace

template <int dim>
void
ParticleContact<dim>::exchange_faces (const double *X,
                                      const double *u,
                                      const double *v)
{
  const unsigned int nn      = faces.nodes_per_face;
  const unsigned int rank    = Utilities::MPI::this_mpi_process (comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes (comm);
  const unsigned int n_pairs = pairs.size ();
  // [pair][side][need, have][2 dim]
  const unsigned int box_size = 2 * dim;
  const unsigned int per_rank = n_pairs * 2 * 2 * box_size;
  local_boxes.assign (per_rank, -std::numeric_limits<double>::max ());
  auto local_box = [&] (unsigned int k, unsigned int side, unsigned int kind)
  { return &local_boxes[((k * 2 + side) * 2 + kind) * box_size]; };

  // Need: the points of the pair's particles inside its overlap (only
  // these search; the others finish a contact that ended).
  const unsigned int npf = points->nodes_per_face;
  point_position.resize (points->size ());
  for (unsigned int q = 0; q < points->size (); ++q)
  {
    const unsigned int  p  = points->particle[q];
    const unsigned int *id = &points->dof_index[std::size_t (q) * npf * dim];
    const double       *N  = &points->shape[std::size_t (q) * npf];
    Point<dim>         &x  = point_position[q];
    x                      = Point<dim> ();
    for (unsigned int a = 0; a < npf; ++a)
      for (unsigned int c = 0; c < dim; ++c)
        x[c] += N[a] * (X[id[a * dim + c]] + u[id[a * dim + c]]);
    for (unsigned int k = 0; k < n_pairs; ++k)
      if ((pairs[k].first == p || pairs[k].second == p) &&
          overlap[k].point_inside (x))
      {
        double *box = local_box (k, pairs[k].first == p ? 0 : 1, 0);
        for (unsigned int c = 0; c < dim; ++c)
        {
          box[c]       = std::max (box[c], -x[c]);
          box[dim + c] = std::max (box[dim + c], x[c]);
        }
      }
  }
  // Have: the faces whose centre lies in an overlap of their particle,
  // each box widened by half its diagonal (as the search tree's leaves).
  near_faces.clear ();
  near_boxes.clear ();
  for (unsigned int f = 0; f < faces.size (); ++f)
  {
    const unsigned int p = faces.particle[f];
    Point<dim>         centre, low, high;
    for (unsigned int a = 0; a < nn; ++a)
      for (unsigned int c = 0; c < dim; ++c)
      {
        const unsigned int i = faces.dof_index[(f * nn + a) * dim + c];
        const double       y = X[i] + u[i];
        centre[c] += y / nn;
        low[c]  = a == 0 ? y : std::min (low[c], y);
        high[c] = a == 0 ? y : std::max (high[c], y);
      }
    bool near = false;
    for (unsigned int k = 0; k < n_pairs && !near; ++k)
      near = (pairs[k].first == p || pairs[k].second == p) &&
             overlap[k].point_inside (centre);
    if (!near)
      continue;
    const double widen = 0.5 * low.distance (high);
    near_faces.push_back (f);
    for (unsigned int c = 0; c < dim; ++c)
      near_boxes.push_back (-(low[c] - widen));
    for (unsigned int c = 0; c < dim; ++c)
      near_boxes.push_back (high[c] + widen);
    const double *box = &near_boxes[near_boxes.size () - box_size];
    for (unsigned int k = 0; k < n_pairs; ++k)
      if (pairs[k].first == p || pairs[k].second == p)
        extend_box<dim> (local_box (k, pairs[k].first == p ? 0 : 1, 1), box);
  }

  // Every rank's boxes (per_rank doubles each: small, and all a rank
  // needs to know whom it sends to and whom it hears from).
  all_boxes.resize (std::size_t (per_rank) * n_ranks);
  if (per_rank > 0)
  {
    const ScopedSeconds timer (traffic.mpi_seconds);
    MPI_Allgather (local_boxes.data (),
                   per_rank,
                   MPI_DOUBLE,
                   all_boxes.data (),
                   per_rank,
                   MPI_DOUBLE,
                   comm);
  }
  auto box_of =
      [&] (unsigned int r, unsigned int k, unsigned int side, unsigned int kind)
  {
    return &all_boxes[std::size_t (r) * per_rank +
                      ((k * 2 + side) * 2 + kind) * box_size];
  };
  // r sends to s when r's faces of one side meet s's points of the other.
  auto talks = [&] (unsigned int from, unsigned int to)
  {
    for (unsigned int k = 0; k < n_pairs; ++k)
      for (unsigned int side = 0; side < 2; ++side)
        if (boxes_meet<dim> (box_of (from, k, side, 1),
                             box_of (to, k, 1 - side, 0)))
          return true;
    return false;
  };
  send_to.clear ();
  receive_from.clear ();
  for (unsigned int r = 0; r < n_ranks; ++r)
  {
    if (talks (rank, r))
      send_to.push_back (r);
    if (talks (r, rank))
      receive_from.push_back (r);
  }

  // Pack, per destination, the faces whose widened box meets its need
  // box of the partner particle.
  if (outgoing.size () < send_to.size ())
  {
    outgoing.resize (send_to.size ());
    sent_faces.resize (send_to.size ());
    returned.resize (send_to.size ());
  }
  for (unsigned int i = 0; i < send_to.size (); ++i)
  {
    outgoing[i].clear ();
    sent_faces[i].clear ();
    for (unsigned int n = 0; n < near_faces.size (); ++n)
    {
      const unsigned int f    = near_faces[n];
      const unsigned int p    = faces.particle[f];
      const double      *box  = &near_boxes[std::size_t (n) * box_size];
      bool               goes = false;
      for (unsigned int k = 0; k < n_pairs && !goes; ++k)
        if (pairs[k].first == p || pairs[k].second == p)
          goes = boxes_meet<dim> (
              box, box_of (send_to[i], k, pairs[k].first == p ? 1 : 0, 0));
      if (!goes)
        continue;
      std::vector<double> &out = outgoing[i];
      out.push_back (p);
      out.push_back (rank);
      out.push_back (f);
      out.push_back (faces.orientation[f]);
      out.push_back (faces.stiffness[f]);
      out.push_back (faces.mass_per_area[f]);
      for (unsigned int a = 0; a < nn; ++a)
        for (unsigned int c = 0; c < dim; ++c)
        {
          const unsigned int j = faces.dof_index[(f * nn + a) * dim + c];
          out.push_back (X[j] + u[j]);
        }
      for (unsigned int a = 0; a < nn; ++a)
        for (unsigned int c = 0; c < dim; ++c)
          out.push_back (v[faces.dof_index[(f * nn + a) * dim + c]]);
      sent_faces[i].push_back (f);
    }
  }

  // Send, then receive in rank order (this rank's own faces in its place).
  const ScopedSeconds timer (traffic.mpi_seconds);
  requests.clear ();
  for (unsigned int i = 0; i < send_to.size (); ++i)
    if (send_to[i] != rank)
    {
      requests.emplace_back ();
      MPI_Isend (outgoing[i].data (),
                 outgoing[i].size (),
                 MPI_DOUBLE,
                 send_to[i],
                 face_tag,
                 comm,
                 &requests.back ());
      traffic.bytes += sizeof (double) * outgoing[i].size ();
      ++traffic.messages;
    }
  shared.clear ();
  received_start.clear ();
  for (const unsigned int r : receive_from)
  {
    received_start.push_back (shared.size () / record_size);
    if (r == rank)
    {
      const auto i =
          std::find (send_to.begin (), send_to.end (), rank) - send_to.begin ();
      shared.insert (shared.end (), outgoing[i].begin (), outgoing[i].end ());
      continue;
    }
    MPI_Status status;
    MPI_Probe (r, face_tag, comm, &status);
    int count = 0;
    MPI_Get_count (&status, MPI_DOUBLE, &count);
    const std::size_t offset = shared.size ();
    shared.resize (offset + count);
    MPI_Recv (shared.data () + offset,
              count,
              MPI_DOUBLE,
              r,
              face_tag,
              comm,
              MPI_STATUS_IGNORE);
  }
  received_start.push_back (shared.size () / record_size);
  MPI_Waitall (requests.size (), requests.data (), MPI_STATUSES_IGNORE);
  ++traffic.calls;
  traffic.box_bytes += sizeof (double) * per_rank * (n_ranks - 1);
}

template <int dim>
void
ParticleContact<dim>::return_reactions (const std::size_t stride,
                                        double           *force,
                                        double           *heat)
{
  const unsigned int nn   = faces.nodes_per_face;
  const unsigned int rank = Utilities::MPI::this_mpi_process (comm);
  // The reactions on the faces from rank r go back to r in one message
  // (the faces in the order r sent them).
  const ScopedSeconds timer (traffic.mpi_seconds);
  requests.clear ();
  for (unsigned int i = 0; i < receive_from.size (); ++i)
    if (receive_from[i] != rank)
    {
      const std::size_t begin = received_start[i] * stride;
      const std::size_t count =
          (received_start[i + 1] - received_start[i]) * stride;
      requests.emplace_back ();
      MPI_Isend (reaction.data () + begin,
                 count,
                 MPI_DOUBLE,
                 receive_from[i],
                 reaction_tag,
                 comm,
                 &requests.back ());
      traffic.bytes += sizeof (double) * count;
      ++traffic.messages;
    }
  for (unsigned int i = 0; i < send_to.size (); ++i)
  {
    const double *r = nullptr;
    if (send_to[i] == rank)
    {
      const auto k =
          std::find (receive_from.begin (), receive_from.end (), rank) -
          receive_from.begin ();
      r = reaction.data () + received_start[k] * stride;
    }
    else
    {
      returned[i].resize (sent_faces[i].size () * stride);
      MPI_Recv (returned[i].data (),
                returned[i].size (),
                MPI_DOUBLE,
                send_to[i],
                reaction_tag,
                comm,
                MPI_STATUS_IGNORE);
      r = returned[i].data ();
    }
    for (unsigned int n = 0; n < sent_faces[i].size (); ++n)
    {
      const unsigned int f             = sent_faces[i][n];
      const double      *face_reaction = r + n * stride;
      for (unsigned int a = 0; a < nn; ++a)
        for (unsigned int c = 0; c < dim; ++c)
          force[faces.dof_index[(f * nn + a) * dim + c]] +=
              face_reaction[a * dim + c];
      if (heat != nullptr)
        for (unsigned int a = 0; a < nn; ++a)
          heat[faces.dof_index[(f * nn + a) * dim]] +=
              face_reaction[nn * dim + a];
    }
  }
  MPI_Waitall (requests.size (), requests.data (), MPI_STATUSES_IGNORE);
}

template void
ParticleContact<2>::exchange_faces (const double *,
                                    const double *,
                                    const double *);
template void
ParticleContact<3>::exchange_faces (const double *,
                                    const double *,
                                    const double *);
template void
ParticleContact<2>::return_reactions (std::size_t, double *, double *);
template void
ParticleContact<3>::return_reactions (std::size_t, double *, double *);
} // namespace ricochet
