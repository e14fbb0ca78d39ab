#include <ricochet/base/parameters.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/gas_rezone.h>

#include <algorithm>
#include <limits>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
GasRezone<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Rezone");
  prm.declare_entry (
      "Rezone below scaled Jacobian",
      "0",
      Patterns::Double (0, 1),
      "The rezone of the moving gas mesh (ALE's third step): when a step "
      "would take an open moving cell's smallest scaled Jacobian below "
      "this, the mesh is relaxed first (quality-guarded Laplacian smoothing "
      "of the vertices off the boundary; the particles' surfaces stay) and "
      "the gas state remapped onto it conservatively (mass, momentum, "
      "energy and k-epsilon to round-off, second order: the flux of the "
      "reconstructed state through the volume each face sweeps). 0: never; "
      "else above Gas/Mesh motion/Minimum scaled Jacobian (the run's "
      "stopping limit). Their number and cost are in summary.json "
      "(gas_rezones, gas_rezone_seconds).");
  prm.declare_entry ("Target scaled Jacobian",
                     "0.5",
                     Patterns::Double (0, 1),
                     "A rezone relaxes the vertices of the cells below this "
                     "quality and of 'Smoothing rings' rings of cells "
                     "around them; at least the rezone threshold.");
  prm.declare_entry ("Smoothing rings",
                     "2",
                     Patterns::Integer (0, 10),
                     "Rings of cells around the poor ones whose vertices "
                     "a rezone relaxes too.");
  prm.declare_entry ("Smoothing sweeps",
                     "20",
                     Patterns::Integer (1, 1000),
                     "Jacobi sweeps of the smoothing per rezone (it stops when "
                     "no vertex moves).");
  prm.declare_entry ("Remap Courant number",
                     "0.5",
                     Patterns::Double (0, 1),
                     "The remap moves the vertices in sub-steps, each "
                     "sweeping at most this fraction of a cell's volume out "
                     "of it (a convex combination of states: the remap "
                     "keeps density and pressure positive); in (0, 1].");
  prm.leave_subsection ();
}

template <int dim>
void
GasRezone<dim>::Parameters::parse_parameters (ParameterHandler &prm,
                                              const double      min_jacobian)
{
  const parameters::Subsection section (prm, "Rezone", "Gas");
  const std::string           &where = section.path ();
  threshold = prm.get_double ("Rezone below scaled Jacobian");
  target    = prm.get_double ("Target scaled Jacobian");
  rings     = prm.get_integer ("Smoothing rings");
  sweeps    = prm.get_integer ("Smoothing sweeps");
  courant   = prm.get_double ("Remap Courant number");
  parameters::require (
      threshold == 0 || (threshold > min_jacobian && threshold < 1),
      where,
      "Rezone below scaled Jacobian",
      prm.get ("Rezone below scaled Jacobian"),
      "0 (off) or a number in (" + std::to_string (min_jacobian) +
          ", 1): above Gas/Mesh motion/Minimum scaled "
          "Jacobian, where the run stops");
  parameters::require (target >= threshold,
                       where,
                       "Target scaled Jacobian",
                       prm.get ("Target scaled Jacobian"),
                       "a number in [Rezone below scaled Jacobian, 1)");
  parameters::require (courant > 0,
                       where,
                       "Remap Courant number",
                       prm.get ("Remap Courant number"),
                       "a number in (0, 1]");
}

namespace
{
template <int dim>
double
quality (const std::vector<unsigned int> &cells,
         const unsigned int               c,
         const std::vector<double>       &x)
{
  constexpr unsigned int nv = 1u << dim;
  double                 corners[nv * dim], aspect;
  for (unsigned int a = 0; a < nv; ++a)
    for (unsigned int d = 0; d < dim; ++d)
      corners[a * dim + d] = x[cells[c * nv + a] * dim + d];
  return fv::corner_quality (dim, corners, aspect);
}
} // namespace

template <int dim>
typename GasRezone<dim>::Result
GasRezone<dim>::relax (MPI_Comm                          comm,
                       const Parameters                 &parameters,
                       const std::vector<double>        &reference,
                       const std::vector<unsigned int>  &cell_vertex,
                       const unsigned int                n_owned,
                       const std::vector<unsigned int>  &moving_cell,
                       const std::vector<unsigned char> &fixed,
                       const std::vector<unsigned char> &closed,
                       const std::vector<double>        &home,
                       std::vector<double>              &position)
{
  constexpr unsigned int nv = 1u << dim;
  using Key                 = std::array<double, dim>;
  // The owned moving cells of this rank: closed flag, then per vertex its
  // reference position, position and fixed flag.
  std::vector<double> mine;
  for (const unsigned int c : moving_cell)
    if (c < n_owned)
    {
      mine.push_back (!closed.empty () && closed[c]);
      for (unsigned int a = 0; a < nv; ++a)
      {
        const unsigned int v = cell_vertex[c * nv + a];
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back (reference[v * dim + d]);
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back (position[v * dim + d]);
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back (home[v * dim + d]);
        mine.push_back (fixed[v]);
      }
    }
  const auto chunks = Utilities::MPI::all_gather (comm, mine);

  // The vertices of all moving cells, numbered in the order of their
  // reference positions (the same on every rank).
  std::map<Key, unsigned int> index;
  const unsigned int          record = 1 + nv * (3 * dim + 1);
  for (const auto &chunk : chunks)
    for (std::size_t i = 0; i < chunk.size (); i += record)
      for (unsigned int a = 0; a < nv; ++a)
      {
        Key key;
        for (unsigned int d = 0; d < dim; ++d)
          key[d] = chunk[i + 1 + a * (3 * dim + 1) + d];
        index.emplace (key, 0);
      }
  unsigned int n = 0;
  for (auto &entry : index)
    entry.second = n++;
  std::vector<double>        x (std::size_t (n) * dim), x_home (x.size ());
  std::vector<unsigned char> stays (n, 0);
  std::vector<unsigned int>  cells;
  std::vector<unsigned char> cell_closed;
  for (const auto &chunk : chunks)
    for (std::size_t i = 0; i < chunk.size (); i += record)
    {
      const bool is_closed = chunk[i] != 0;
      cell_closed.push_back (is_closed);
      for (unsigned int a = 0; a < nv; ++a)
      {
        const double *r = &chunk[i + 1 + a * (3 * dim + 1)];
        Key           key;
        for (unsigned int d = 0; d < dim; ++d)
          key[d] = r[d];
        const unsigned int v = index[key];
        cells.push_back (v);
        for (unsigned int d = 0; d < dim; ++d)
        {
          x[v * dim + d]      = r[dim + d];
          x_home[v * dim + d] = r[2 * dim + d];
        }
        stays[v] |= r[3 * dim] != 0;
      }
    }
  const unsigned int n_cells = cell_closed.size ();

  // Cell qualities, the cells of each vertex and its edge neighbours.
  std::vector<double> q (n_cells);
  Result              result;
  result.worst_before = 1;
  for (unsigned int c = 0; c < n_cells; ++c)
  {
    q[c] = quality<dim> (cells, c, x);
    if (!cell_closed[c])
      result.worst_before = std::min (result.worst_before, q[c]);
  }
  std::vector<std::vector<unsigned int>> star (n), neighbours (n);
  for (unsigned int c = 0; c < n_cells; ++c)
    for (unsigned int a = 0; a < nv; ++a)
    {
      const unsigned int v = cells[c * nv + a];
      star[v].push_back (c);
      for (unsigned int d = 0; d < dim; ++d)
        neighbours[v].push_back (cells[c * nv + (a ^ (1u << d))]);
    }
  for (auto &list : neighbours)
  {
    std::sort (list.begin (), list.end ());
    list.erase (std::unique (list.begin (), list.end ()), list.end ());
  }

  // The vertices to relax: those of the poor cells and of `rings` rings
  // of cells around them, unless they stay.
  std::vector<unsigned char> active (n, 0);
  for (unsigned int c = 0; c < n_cells; ++c)
    if (q[c] < parameters.target)
      for (unsigned int a = 0; a < nv; ++a)
        active[cells[c * nv + a]] = 1;
  for (unsigned int ring = 0; ring < parameters.rings; ++ring)
  {
    std::vector<unsigned char> grown = active;
    for (unsigned int v = 0; v < n; ++v)
      if (active[v])
        for (const unsigned int c : star[v])
          for (unsigned int a = 0; a < nv; ++a)
            grown[cells[c * nv + a]] = 1;
    active.swap (grown);
  }
  std::vector<unsigned int> relaxed;
  for (unsigned int v = 0; v < n; ++v)
    if (active[v] && !stays[v])
      relaxed.push_back (v);

  // Jacobi sweeps: every vertex proposes its move from the sweep's start
  // (home first, then towards the mean of its edge neighbours by 1, 1/2,
  // 1/4: the first that raises its worst cell, closed ones included: the
  // gap's slivers are what the motion squeezes next), all moves are made
  // together, and a vertex whose worst cell its neighbours' moves took
  // below where it was, or one of whose open cells lost convexity, goes
  // back (until none does). The visiting order plays no part, so a mirror
  // symmetric mesh stays mirror symmetric, and the worst cell never gets
  // worse: a changed cell holds a moved vertex, whose worst did not fall.
  const std::vector<double> start = x;
  std::vector<double>       proposal (relaxed.size () * dim),
      before (relaxed.size ()), sweep_start;
  std::vector<unsigned char> moves (relaxed.size ());
  auto star_worst = [&] (const unsigned int v, bool &valid)
  {
    double worst = std::numeric_limits<double>::max ();
    valid        = true;
    for (const unsigned int c : star[v])
    {
      const double quality_c = quality<dim> (cells, c, x);
      valid                  = valid && (cell_closed[c] || quality_c > 0);
      worst                  = std::min (worst, quality_c);
    }
    return worst;
  };
  for (unsigned int sweep = 0; sweep < parameters.sweeps; ++sweep)
  {
    sweep_start = x;
    bool any    = false;
    for (std::size_t k = 0; k < relaxed.size (); ++k)
    {
      const unsigned int v = relaxed[k];
      moves[k]             = 0;
      before[k]            = std::numeric_limits<double>::max ();
      for (const unsigned int c : star[v])
        before[k] = std::min (before[k], q[c]);
      double mean[dim] = {}, old[dim];
      for (const unsigned int w : neighbours[v])
        for (unsigned int d = 0; d < dim; ++d)
          mean[d] += x[w * dim + d];
      for (unsigned int d = 0; d < dim; ++d)
      {
        mean[d] /= neighbours[v].size ();
        old[d] = x[v * dim + d];
      }
      for (const double fraction : {0., 1., 0.5, 0.25})
      {
        for (unsigned int d = 0; d < dim; ++d)
          x[v * dim + d] = fraction == 0
                               ? x_home[v * dim + d]
                               : old[d] + fraction * (mean[d] - old[d]);
        bool         valid;
        const double better = star_worst (v, valid);
        // A gain above round-off (else the sweeps never settle).
        if (valid && better > before[k] + 1e-9)
        {
          for (unsigned int d = 0; d < dim; ++d)
            proposal[k * dim + d] = x[v * dim + d];
          moves[k] = 1;
          any      = true;
          break;
        }
      }
      for (unsigned int d = 0; d < dim; ++d)
        x[v * dim + d] = old[d];
    }
    if (!any)
      break;
    for (std::size_t k = 0; k < relaxed.size (); ++k)
      if (moves[k])
        for (unsigned int d = 0; d < dim; ++d)
          x[relaxed[k] * dim + d] = proposal[k * dim + d];
    for (bool reverted = true; reverted;)
    {
      reverted = false;
      for (std::size_t k = 0; k < relaxed.size (); ++k)
        if (moves[k])
        {
          bool         valid;
          const double worst = star_worst (relaxed[k], valid);
          if (!valid || worst < before[k])
          {
            for (unsigned int d = 0; d < dim; ++d)
              x[relaxed[k] * dim + d] = sweep_start[relaxed[k] * dim + d];
            moves[k] = 0;
            reverted = true;
          }
        }
    }
    for (unsigned int c = 0; c < n_cells; ++c)
      q[c] = quality<dim> (cells, c, x);
  }
  result.worst_after = 1;
  for (unsigned int c = 0; c < n_cells; ++c)
    if (!cell_closed[c])
      result.worst_after = std::min (result.worst_after, q[c]);
  // Back to this rank's vertices: only those the relaxation moved. The
  // others keep this rank's own position (the ranks' positions of a shared
  // vertex on the particles' surfaces may differ at round-off, and the one
  // gathered last must not overwrite this rank's).
  std::vector<unsigned char> moved (n, 0);
  for (const unsigned int v : relaxed)
    for (unsigned int d = 0; d < dim; ++d)
      if (x[v * dim + d] != start[v * dim + d])
      {
        ++result.n_moved;
        moved[v] = 1;
        break;
      }
  for (std::size_t v = 0; v < position.size () / dim; ++v)
  {
    Key key;
    for (unsigned int d = 0; d < dim; ++d)
      key[d] = reference[v * dim + d];
    const auto found = index.find (key);
    if (found != index.end () && moved[found->second])
      for (unsigned int d = 0; d < dim; ++d)
        position[v * dim + d] = x[found->second * dim + d];
  }
  return result;
}

template class GasRezone<2>;
template class GasRezone<3>;
} // namespace ricochet
