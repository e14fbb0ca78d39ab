// The spatial decomposition of the rigid particles (Rigid particles/
// Decomposition = spatial): slabs cut at equal counts, particles moving to
// their owners with their contact histories, ghosts refreshed every step.
#include <ricochet/dem/rigid_particles.h>

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace ricochet::dem
{
namespace
{
/// Numbers per particle sent at a redistribution, and per ghost per step.
constexpr unsigned int particle_words = 35, ghost_words = 19;
/// Bins of the histogram that places the cuts.
constexpr unsigned int histogram_bins = 1024;

inline void
put (double *&b, const Vector3 &value)
{
  for (unsigned int k = 0; k < 3; ++k)
    *b++ = value[k];
}

inline void
get (const double *&b, Vector3 &value)
{
  for (unsigned int k = 0; k < 3; ++k)
    value[k] = *b++;
}

/// Displacements of a counts array (its exclusive prefix sum); the total.
int
offsets_of (const std::vector<int> &counts, std::vector<int> &offsets)
{
  offsets.resize (counts.size ());
  int total = 0;
  for (std::size_t r = 0; r < counts.size (); ++r)
  {
    offsets[r] = total;
    total += counts[r];
  }
  return total;
}
} // namespace

unsigned int
RigidParticles::owner_of (const double c) const
{
  return static_cast<unsigned int> (
      std::upper_bound (cuts.begin (), cuts.end (), c) - cuts.begin ());
}

void
RigidParticles::choose_cuts ()
{
  cuts.assign (n_ranks - 1, 0.);
  if (n_ranks == 1)
    return;
  // The owned particles' extent along the axis, over all ranks.
  double range[2] = {std::numeric_limits<double>::max (),
                     std::numeric_limits<double>::max ()};
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
    {
      range[0] = std::min (range[0], x[i][slab_axis]);
      range[1] = std::min (range[1], -x[i][slab_axis]);
    }
  MPI_Allreduce (MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MIN, comm);
  const double low = range[0], width = (-range[1] - low) / histogram_bins;
  if (!(width > 0))
  {
    std::fill (cuts.begin (), cuts.end (), low);
    return;
  }
  histogram.assign (histogram_bins, 0.);
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
      histogram[std::min (
          histogram_bins - 1,
          static_cast<unsigned int> ((x[i][slab_axis] - low) / width))] += 1;
  MPI_Allreduce (MPI_IN_PLACE,
                 histogram.data (),
                 histogram_bins,
                 MPI_DOUBLE,
                 MPI_SUM,
                 comm);
  // Cut r where the cumulative count reaches r n / N (linear in its bin).
  double       below = 0;
  unsigned int b     = 0;
  for (unsigned int r = 1; r < n_ranks; ++r)
  {
    const double target = double (r) * n_global / n_ranks;
    while (b < histogram_bins - 1 && below + histogram[b] < target)
      below += histogram[b++];
    const double share =
        histogram[b] > 0 ? std::clamp ((target - below) / histogram[b], 0., 1.)
                         : 0.;
    cuts[r - 1] = low + width * (b + share);
  }
}

void
RigidParticles::exchange_particles ()
{
  double moved = 0;
  if (redistributions > 0)
    for (unsigned int i = 0; i < n; ++i)
      if (owned[i])
        moved = std::max (moved, (x[i] - built_at[i]).norm_square ());
  if (n_ranks > 1)
    MPI_Allreduce (MPI_IN_PLACE, &moved, 1, MPI_DOUBLE, MPI_MAX, comm);
  moved_since_build = std::sqrt (moved);
  // (A collective decision: every rank has redistributed as often, and
  // moved is the same on all.)
  if (redistributions == 0 || 4. * moved >= skin * skin)
  {
    redistribute ();
    moved_since_build = 0;
  }
  else
    update_ghosts ();
}

void
RigidParticles::redistribute ()
{
  static_assert (std::is_trivially_copyable_v<Contact>,
                 "contacts travel between ranks as bytes");
  constexpr unsigned int contact_bytes = sizeof (Contact);
  // Mindlin-Deresiewicz's springs of each contact (none for Table 1).
  const unsigned int n_springs = settings.mindlin_springs > 0 ? mindlin.n : 0;
  const unsigned int contact_words =
      5 + (contact_bytes + sizeof (double) - 1) / sizeof (double) +
      3 * n_springs;
  choose_cuts ();
  ++redistributions;
  const unsigned int N = n_ranks;
  // Owner first, then the ranks whose slab lies within the halo.
  auto for_each_destination = [&] (const unsigned int i, const auto &visit)
  {
    const double       c = x[i][slab_axis];
    const unsigned int o = owner_of (c);
    visit (o, true);
    for (int r = int (o) - 1; r >= 0 && c < cuts[r] + halo; --r)
      visit (unsigned (r), false);
    for (unsigned int r = o + 1; r < N && c >= cuts[r - 1] - halo; ++r)
      visit (r, false);
  };

  // 1. The particles this rank owns, to their owners and ghost ranks.
  send_counts.assign (N, 0);
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
      for_each_destination (i,
                            [&] (const unsigned int r, bool)
                            { send_counts[r] += particle_words; });
  outgoing.resize (offsets_of (send_counts, send_offsets));
  cursor = send_offsets;
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
      for_each_destination (i,
                            [&] (const unsigned int r, const bool owner)
                            {
                              double *b = &outgoing[cursor[r]];
                              *b++      = gid[i];
                              put (b, x[i]);
                              put (b, v[i]);
                              put (b, L[i]);
                              for (unsigned int k = 0; k < 4; ++k)
                                *b++ = q[i][k];
                              put (b, v_end[i]);
                              put (b, w_half[i]);
                              put (b, w_end[i]);
                              put (b, axes[i]);
                              put (b, inertia[i]);
                              *b++ = m[i];
                              *b++ = radius[i];
                              *b++ = diameter[i];
                              *b++ = material[i];
                              *b++ = sphere[i];
                              *b++ = owner;
                              cursor[r] += particle_words;
                              // (The first placement is not a migration.)
                              migrated += owner && int (r) != this_rank &&
                                          redistributions > 1;
                            });

  // 2. The contacts in progress, to the owners of their particles: a
  // pair's to both (a rank that held a copy sends it too; the receiver
  // keeps one), a wall's to its particle's.
  contact_send_counts.assign (N, 0);
  auto for_each_contact = [&] (const auto &visit)
  {
    for (std::size_t k = 0; k < neighbour_pairs.size (); ++k)
      if (pair_contact[k].active)
      {
        const unsigned int oi = owner_of (x[neighbour_pairs[k].i][slab_axis]),
                           oj = owner_of (x[neighbour_pairs[k].j][slab_axis]);
        const Vector3 *springs =
            pair_springs.empty () ? nullptr : &pair_springs[k * n_springs];
        visit (oi,
               gid[neighbour_pairs[k].i],
               gid[neighbour_pairs[k].j],
               neighbour_pairs[k].normal,
               pair_contact[k],
               springs);
        if (oj != oi)
          visit (oj,
                 gid[neighbour_pairs[k].i],
                 gid[neighbour_pairs[k].j],
                 neighbour_pairs[k].normal,
                 pair_contact[k],
                 springs);
      }
    for (unsigned int i = 0; i < n; ++i)
      if (owned[i])
        for (unsigned int w = 0; w < walls.size (); ++w)
        {
          const std::size_t slot = std::size_t (i) * walls.size () + w;
          if (wall_contact[slot].active)
            visit (owner_of (x[i][slab_axis]),
                   gid[i],
                   n_global + w,
                   Vector3 (),
                   wall_contact[slot],
                   wall_springs.empty () ? nullptr
                                         : &wall_springs[slot * n_springs]);
        }
  };
  for_each_contact ([&] (const unsigned int r, auto &&...)
                    { contact_send_counts[r] += contact_words; });
  contacts_out.resize (offsets_of (contact_send_counts, receive_offsets));
  cursor = receive_offsets;
  for_each_contact (
      [&] (const unsigned int   r,
           const unsigned int   a,
           const unsigned int   b,
           const Vector3       &normal,
           const Contact       &c,
           const Vector3 *const springs)
      {
        double *p = &contacts_out[cursor[r]];
        p[0]      = a;
        p[1]      = b;
        p[2]      = normal[0];
        p[3]      = normal[1];
        p[4]      = normal[2];
        std::memcpy (p + 5, &c, contact_bytes);
        double *s = p + contact_words - 3 * n_springs;
        for (unsigned int k = 0; k < n_springs; ++k)
          for (unsigned int d = 0; d < 3; ++d)
            *s++ = springs[k][d];
        cursor[r] += contact_words;
      });

  // 3. Exchange both.
  auto exchange = [&] (const std::vector<double> &out,
                       const std::vector<int>    &counts,
                       std::vector<double>       &in)
  {
    std::vector<int> &offsets = send_offsets;
    offsets_of (counts, offsets);
    MPI_Alltoall (
        counts.data (), 1, MPI_INT, receive_counts.data (), 1, MPI_INT, comm);
    in.resize (offsets_of (receive_counts, receive_offsets));
    MPI_Alltoallv (out.data (),
                   counts.data (),
                   offsets.data (),
                   MPI_DOUBLE,
                   in.data (),
                   receive_counts.data (),
                   receive_offsets.data (),
                   MPI_DOUBLE,
                   comm);
  };
  receive_counts.resize (N);
  exchange (outgoing, send_counts, incoming);
  exchange (contacts_out, contact_send_counts, contacts_in);

  // 4. The new local particles, in the scene's order.
  const unsigned int received = incoming.size () / particle_words;
  order.resize (received);
  std::iota (order.begin (), order.end (), 0u);
  std::sort (order.begin (),
             order.end (),
             [&] (const unsigned int a, const unsigned int b)
             {
               return incoming[std::size_t (a) * particle_words] <
                      incoming[std::size_t (b) * particle_words];
             });
  n = received;
  resize_particle_arrays ();
  for (unsigned int i = 0; i < n; ++i)
  {
    const double *b = &incoming[std::size_t (order[i]) * particle_words];
    gid[i]          = static_cast<unsigned int> (*b++);
    get (b, x[i]);
    get (b, v[i]);
    get (b, L[i]);
    for (unsigned int k = 0; k < 4; ++k)
      q[i][k] = *b++;
    get (b, v_end[i]);
    get (b, w_half[i]);
    get (b, w_end[i]);
    get (b, axes[i]);
    get (b, inertia[i]);
    m[i]        = *b++;
    radius[i]   = *b++;
    diameter[i] = *b++;
    material[i] = static_cast<unsigned int> (*b++);
    sphere[i]   = static_cast<unsigned char> (*b++);
    owned[i]    = static_cast<unsigned char> (*b++);
  }
  first_owned = 0;
  last_owned  = n;

  // 5. The contacts in progress at their new local indices: walls into
  // their slots, pairs (sorted, one copy each) carried into the new list.
  auto local_of = [&] (const unsigned int g)
  {
    const auto it = std::lower_bound (gid.begin (), gid.end (), g);
    return it != gid.end () && *it == g ? unsigned (it - gid.begin ()) : n;
  };
  wall_contact.assign (std::size_t (n) * walls.size (), Contact ());
  if (n_springs > 0)
    wall_springs.assign (wall_contact.size () * n_springs, Vector3 ());
  carried_pairs.clear ();
  carried_contacts.clear ();
  carried_springs.clear ();
  for (std::size_t r = 0; r < contacts_in.size (); r += contact_words)
  {
    const double      *p = &contacts_in[r];
    const unsigned int i = local_of (static_cast<unsigned int> (p[0]));
    const unsigned int g = static_cast<unsigned int> (p[1]);
    Contact            c;
    std::memcpy (&c, p + 5, contact_bytes);
    const double *s = p + contact_words - 3 * n_springs;
    Vector3      *springs;
    if (g >= n_global)
    {
      const std::size_t slot = std::size_t (i) * walls.size () + g - n_global;
      wall_contact[slot]     = c;
      springs = n_springs > 0 ? &wall_springs[slot * n_springs] : nullptr;
    }
    else
    {
      const unsigned int j = local_of (g);
      if (i == n || j == n)
        throw std::logic_error ("a contact in progress arrived on a rank "
                                "without both of its particles");
      carried_pairs.push_back ({i, j, Vector3 ({p[2], p[3], p[4]})});
      carried_contacts.push_back (c);
      carried_springs.resize (carried_springs.size () + n_springs);
      springs = carried_springs.data () + carried_springs.size () - n_springs;
    }
    for (unsigned int k = 0; k < n_springs; ++k)
      for (unsigned int d = 0; d < 3; ++d)
        springs[k][d] = *s++;
  }
  // Sorted and one copy of each (the list being rebuilt holds them).
  order.resize (carried_pairs.size ());
  std::iota (order.begin (), order.end (), 0u);
  std::sort (order.begin (),
             order.end (),
             [&] (const unsigned int a, const unsigned int b)
             { return carried_pairs[a] < carried_pairs[b]; });
  neighbour_pairs.clear ();
  pair_contact.clear ();
  pair_springs.clear ();
  for (const unsigned int k : order)
  {
    if (!neighbour_pairs.empty () &&
        neighbour_pairs.back ().i == carried_pairs[k].i &&
        neighbour_pairs.back ().j == carried_pairs[k].j)
      continue;
    neighbour_pairs.push_back (carried_pairs[k]);
    pair_contact.push_back (carried_contacts[k]);
    pair_springs.insert (pair_springs.end (),
                         carried_springs.begin () + k * n_springs,
                         carried_springs.begin () + (k + 1) * n_springs);
  }
  std::swap (neighbour_pairs, carried_pairs);
  std::swap (pair_contact, carried_contacts);
  std::swap (pair_springs, carried_springs);
  list_pairs_and_merge ();

  // 6. The ghost links: this rank sends its particles to the ranks they
  // are ghosts of, and receives its ghosts from their owners, both in
  // the scene's order (the two sides agree: the same positions and cuts).
  ghost_links.resize (N);
  for (unsigned int r = 0; r < N; ++r)
  {
    ghost_links[r].rank = r;
    ghost_links[r].send.clear ();
    ghost_links[r].receive.clear ();
  }
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
      for_each_destination (i,
                            [&] (const unsigned int r, const bool owner)
                            {
                              if (!owner)
                                ghost_links[r].send.push_back (i);
                            });
    else
      ghost_links[owner_of (x[i][slab_axis])].receive.push_back (i);
  std::size_t out = 0, in = 0;
  for (const auto &link : ghost_links)
  {
    out += link.send.size ();
    in += link.receive.size ();
  }
  ghost_out.resize (out * ghost_words);
  ghost_in.resize (in * ghost_words);
}

void
RigidParticles::update_ghosts ()
{
  ghost_requests.clear ();
  double *b = ghost_out.data ();
  double *a = ghost_in.data ();
  for (const auto &link : ghost_links)
  {
    if (!link.receive.empty ())
    {
      ghost_requests.emplace_back ();
      MPI_Irecv (a,
                 int (link.receive.size () * ghost_words),
                 MPI_DOUBLE,
                 link.rank,
                 31,
                 comm,
                 &ghost_requests.back ());
      a += link.receive.size () * ghost_words;
    }
    if (link.send.empty ())
      continue;
    double *const start = b;
    for (const unsigned int i : link.send)
    {
      put (b, x[i]);
      for (unsigned int k = 0; k < 4; ++k)
        *b++ = q[i][k];
      put (b, v[i]);
      put (b, v_end[i]);
      put (b, w_half[i]);
      put (b, w_end[i]);
    }
    ghost_requests.emplace_back ();
    MPI_Isend (start,
               int (link.send.size () * ghost_words),
               MPI_DOUBLE,
               link.rank,
               31,
               comm,
               &ghost_requests.back ());
  }
  MPI_Waitall (int (ghost_requests.size ()),
               ghost_requests.data (),
               MPI_STATUSES_IGNORE);
  const double *c = ghost_in.data ();
  for (const auto &link : ghost_links)
    for (const unsigned int i : link.receive)
    {
      get (c, x[i]);
      for (unsigned int k = 0; k < 4; ++k)
        q[i][k] = *c++;
      get (c, v[i]);
      get (c, v_end[i]);
      get (c, w_half[i]);
      get (c, w_end[i]);
    }
}

void
RigidParticles::reduce_step_bounds ()
{
  double bounds[3] = {fastest, 0., -std::numeric_limits<double>::max ()};
  for (unsigned int i = 0; i < n; ++i)
    if (owned[i])
      bounds[1] = std::max (bounds[1], force[i].norm () / m[i]);
  // (softest_contact is already the same on every rank.)
  if (settings.fixed_step == 0 &&
      softest_contact == std::numeric_limits<double>::max ())
    bounds[2] = -free_gap ();
  if (n_ranks > 1)
    MPI_Allreduce (MPI_IN_PLACE, bounds, 3, MPI_DOUBLE, MPI_MAX, comm);
  fastest          = bounds[0];
  acceleration_max = bounds[1];
  gap_global       = -bounds[2];
}

std::vector<double>
RigidParticles::gathered_states () const
{
  // gid and 16 numbers per counted particle, gathered on rank 0.
  std::vector<double> mine;
  for (unsigned int i = 0; i < n; ++i)
    if (counts (i))
    {
      mine.push_back (gid[i]);
      const Vector3 w = angular_velocity (i);
      for (const Vector3 *f : {&x[i], &v[i], &w})
        for (unsigned int k = 0; k < 3; ++k)
          mine.push_back ((*f)[k]);
      for (const double c : q[i])
        mine.push_back (c);
      for (unsigned int k = 0; k < 3; ++k)
        mine.push_back (axes[i][k]);
    }
  std::vector<int> counts_of (n_ranks), offsets;
  const int        size = mine.size ();
  MPI_Gather (&size, 1, MPI_INT, counts_of.data (), 1, MPI_INT, 0, comm);
  std::vector<double> all (this_rank == 0 ? offsets_of (counts_of, offsets)
                                          : 0);
  MPI_Gatherv (mine.data (),
               size,
               MPI_DOUBLE,
               all.data (),
               counts_of.data (),
               offsets.data (),
               MPI_DOUBLE,
               0,
               comm);
  std::vector<double> states;
  if (this_rank != 0)
    return states;
  if (all.size () != std::size_t (n_global) * 17)
    throw std::logic_error ("gathered " + std::to_string (all.size () / 17) +
                            " particles of " + std::to_string (n_global));
  states.resize (std::size_t (n_global) * 16);
  for (std::size_t r = 0; r < all.size (); r += 17)
    std::copy_n (
        &all[r + 1], 16, &states[static_cast<std::size_t> (all[r]) * 16]);
  return states;
}

unsigned long
RigidParticles::n_migrations () const
{
  unsigned long total = migrated;
  if (n_ranks > 1)
    MPI_Allreduce (MPI_IN_PLACE, &total, 1, MPI_UNSIGNED_LONG, MPI_SUM, comm);
  return total;
}

std::array<unsigned int, 3>
RigidParticles::balance () const
{
  unsigned int mine = 0;
  for (unsigned int i = 0; i < n; ++i)
    mine += counts (i);
  unsigned int low = mine, high = mine, ghosts = spatial ? n - mine : 0;
  if (n_ranks > 1)
  {
    MPI_Allreduce (MPI_IN_PLACE, &low, 1, MPI_UNSIGNED, MPI_MIN, comm);
    MPI_Allreduce (MPI_IN_PLACE, &high, 1, MPI_UNSIGNED, MPI_MAX, comm);
    MPI_Allreduce (MPI_IN_PLACE, &ghosts, 1, MPI_UNSIGNED, MPI_SUM, comm);
  }
  return {{low, high, ghosts}};
}
} // namespace ricochet::dem
