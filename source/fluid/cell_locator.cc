#include <ricochet/fluid/cell_locator.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ricochet::fv
{
CellLocator::CellLocator (const Mesh &mesh) : dim (mesh.dim)
{
  const unsigned int n = mesh.n_owned;
  // Faces per owned cell: count, then fill (CSR).
  face_start.assign (n + 1, 0);
  neighbour_start.assign (n + 1, 0);
  const unsigned int nf = mesh.left.size (), nb = mesh.boundary_cell.size ();
  for (unsigned int f = 0; f < nf; ++f)
  {
    const bool l = mesh.left_owned[f], r = mesh.right_owned[f];
    if (l)
      ++face_start[mesh.left[f] + 1];
    if (r)
      ++face_start[mesh.right[f] + 1];
    if (l && r)
    {
      ++neighbour_start[mesh.left[f] + 1];
      ++neighbour_start[mesh.right[f] + 1];
    }
  }
  for (unsigned int f = 0; f < nb; ++f)
    ++face_start[mesh.boundary_cell[f] + 1];
  for (unsigned int i = 0; i < n; ++i)
  {
    face_start[i + 1] += face_start[i];
    neighbour_start[i + 1] += neighbour_start[i];
  }
  plane_point.resize (std::size_t (face_start[n]) * dim);
  plane_normal.resize (plane_point.size ());
  closed_side.resize (face_start[n]);
  neighbour.resize (neighbour_start[n]);
  std::vector<unsigned int> next (face_start.begin (), face_start.end () - 1),
      next_neighbour (neighbour_start.begin (), neighbour_start.end () - 1);
  auto add = [&] (const unsigned int cell,
                  const double      *point,
                  const double      *normal,
                  const double       sign,
                  const bool         closed)
  {
    const unsigned int k = next[cell]++;
    for (unsigned int d = 0; d < dim; ++d)
    {
      plane_point[k * dim + d]  = point[d];
      plane_normal[k * dim + d] = sign * normal[d];
    }
    closed_side[k] = closed;
  };
  for (unsigned int f = 0; f < nf; ++f)
  {
    const double *c   = &mesh.face_centroid[f * dim],
                 *nrm = &mesh.normal[f * dim];
    // The face's points belong to its right cell (the normal points in).
    if (mesh.left_owned[f])
      add (mesh.left[f], c, nrm, 1., false);
    if (mesh.right_owned[f])
      add (mesh.right[f], c, nrm, -1., true);
    if (mesh.left_owned[f] && mesh.right_owned[f])
    {
      neighbour[next_neighbour[mesh.left[f]]++]  = mesh.right[f];
      neighbour[next_neighbour[mesh.right[f]]++] = mesh.left[f];
    }
  }
  for (unsigned int f = 0; f < nb; ++f)
    add (mesh.boundary_cell[f],
         &mesh.boundary_face_centroid[f * dim],
         &mesh.boundary_normal[f * dim],
         1.,
         true);

  // Bounding boxes of the owned cells and the bucket grid over them.
  if (n == 0)
  {
    bucket_start.assign (2, 0);
    return;
  }
  const unsigned int  nv = 1u << dim;
  std::vector<double> low (std::size_t (n) * dim), high (low.size ());
  double              lo[3], hi[3];
  std::fill (lo, lo + 3, std::numeric_limits<double>::max ());
  std::fill (hi, hi + 3, -std::numeric_limits<double>::max ());
  double volume = 0;
  for (unsigned int i = 0; i < n; ++i)
  {
    volume += mesh.volume[i];
    for (unsigned int d = 0; d < dim; ++d)
    {
      double a = std::numeric_limits<double>::max (), b = -a;
      for (unsigned int k = 0; k < nv; ++k)
      {
        const double x =
            mesh.vertex_position[mesh.cell_vertex[i * nv + k] * dim + d];
        a = std::min (a, x);
        b = std::max (b, x);
      }
      low[i * dim + d]  = a;
      high[i * dim + d] = b;
      lo[d]             = std::min (lo[d], a);
      hi[d]             = std::max (hi[d], b);
    }
  }
  // Buckets about the mean cell size, at most about 2 per cell.
  double extent = 0;
  for (unsigned int d = 0; d < dim; ++d)
    extent = std::max (extent, hi[d] - lo[d]);
  tolerance             = 1e-12 * extent;
  const double h        = std::pow (volume / n, 1. / dim);
  double       nb_total = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    const double length = std::max (hi[d] - lo[d], 1e-300);
    count[d]            = std::clamp<unsigned int> (
        static_cast<unsigned int> (std::ceil (length / h)), 1u, 1u << 10);
    nb_total *= count[d];
  }
  while (nb_total > 2. * n + 8)
  {
    nb_total = 1;
    for (unsigned int d = 0; d < dim; ++d)
    {
      count[d] = std::max (1u, count[d] / 2);
      nb_total *= count[d];
    }
  }
  for (unsigned int d = 0; d < dim; ++d)
  {
    origin[d] = lo[d] - tolerance;
    width[d]  = (hi[d] - lo[d] + 2 * tolerance) / count[d];
  }
  const std::size_t n_buckets = std::size_t (nb_total);
  bucket_start.assign (n_buckets + 1, 0);
  auto range = [&] (const unsigned int i, unsigned int *from, unsigned int *to)
  {
    for (unsigned int d = 0; d < dim; ++d)
    {
      from[d] = std::min<unsigned int> (
          count[d] - 1,
          static_cast<unsigned int> (std::max (
              0., std::floor ((low[i * dim + d] - origin[d]) / width[d]))));
      to[d] = std::min<unsigned int> (
          count[d] - 1,
          static_cast<unsigned int> (std::max (
              0., std::floor ((high[i * dim + d] - origin[d]) / width[d]))));
    }
    for (unsigned int d = dim; d < 3; ++d)
      from[d] = to[d] = 0;
  };
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<unsigned int> fill;
    if (pass == 1)
    {
      for (std::size_t b = 0; b < n_buckets; ++b)
        bucket_start[b + 1] += bucket_start[b];
      bucket_cell.resize (bucket_start[n_buckets]);
      fill.assign (bucket_start.begin (), bucket_start.end () - 1);
    }
    for (unsigned int i = 0; i < n; ++i)
    {
      unsigned int from[3], to[3];
      range (i, from, to);
      for (unsigned int a = from[0]; a <= to[0]; ++a)
        for (unsigned int b = from[1]; b <= to[1]; ++b)
          for (unsigned int c = from[2]; c <= to[2]; ++c)
          {
            const std::size_t k =
                (std::size_t (c) * count[1] + b) * count[0] + a;
            if (pass == 0)
              ++bucket_start[k + 1];
            else
              bucket_cell[fill[k]++] = i;
          }
    }
  }
}

bool
CellLocator::contains (const unsigned int cell, const double *x) const
{
  for (unsigned int k = face_start[cell]; k < face_start[cell + 1]; ++k)
  {
    double s = 0;
    for (unsigned int d = 0; d < dim; ++d)
      s += (x[d] - plane_point[k * dim + d]) * plane_normal[k * dim + d];
    if (s > 0 || (s == 0 && !closed_side[k]))
      return false;
  }
  return true;
}

int
CellLocator::search (const double *x) const
{
  if (bucket_cell.empty ())
    return -1;
  std::size_t k = 0, stride = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    const double r = (x[d] - origin[d]) / width[d];
    if (!(r >= 0 && r < count[d]))
      return -1;
    k += stride * static_cast<std::size_t> (r);
    stride *= count[d];
  }
  for (unsigned int j = bucket_start[k]; j < bucket_start[k + 1]; ++j)
    if (contains (bucket_cell[j], x))
      return bucket_cell[j];
  return -1;
}

int
CellLocator::locate (const double *x, const int hint) const
{
  if (hint >= 0 && std::size_t (hint) + 1 < face_start.size ())
  {
    if (contains (hint, x))
      return hint;
    for (unsigned int k = neighbour_start[hint]; k < neighbour_start[hint + 1];
         ++k)
      if (contains (neighbour[k], x))
        return neighbour[k];
  }
  return search (x);
}
} // namespace ricochet::fv
