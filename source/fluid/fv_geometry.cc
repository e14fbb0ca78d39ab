#include <ricochet/fluid/fv_geometry.h>

#include <cmath>

namespace ricochet
{
namespace fv
{
namespace
{
// 2-point Gauss points on [0, 1] (weights 1/2 each).
constexpr double gauss[2] = {0.21132486540518711775, 0.78867513459481288225};
constexpr double two_pi   = 6.28318530717958647692;

// Raw area normal of face vertices v (in deal.II face order): 2D the edge
// rotated clockwise, 3D half the cross product of the diagonals.
template <int dim>
inline void
raw_area_normal (const double *x, const unsigned int *v, double *an)
{
  if constexpr (dim == 2)
  {
    an[0] = x[v[1] * 2 + 1] - x[v[0] * 2 + 1];
    an[1] = -(x[v[1] * 2] - x[v[0] * 2]);
  }
  else
  {
    double a[3], b[3];
    for (int d = 0; d < 3; ++d)
    {
      a[d] = x[v[3] * 3 + d] - x[v[0] * 3 + d];
      b[d] = x[v[2] * 3 + d] - x[v[1] * 3 + d];
    }
    an[0] = 0.5 * (a[1] * b[2] - a[2] * b[1]);
    an[1] = 0.5 * (a[2] * b[0] - a[0] * b[2]);
    an[2] = 0.5 * (a[0] * b[1] - a[1] * b[0]);
  }
}

template <int dim>
inline double
determinant (const double J[dim][dim])
{
  if constexpr (dim == 2)
    return J[0][0] * J[1][1] - J[0][1] * J[1][0];
  else
    return J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
           J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
           J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
}

// Volume of the trilinear hexahedron with vertices x[a] (a = i + 2j + 4k,
// lexicographic): x(xi, eta, zeta) = x0 + b xi + c eta + d zeta + e xi eta
// + f eta zeta + g xi zeta + h xi eta zeta, det J = x_xi . (x_eta x
// x_zeta) has degree 2 per direction, so 2x2x2 Gauss is exact.
inline double
hexahedron_volume (const double (*x)[3])
{
  double b[3], c[3], d[3], e[3], f[3], g[3], h[3];
  for (int k = 0; k < 3; ++k)
  {
    b[k] = x[1][k] - x[0][k];
    c[k] = x[2][k] - x[0][k];
    d[k] = x[4][k] - x[0][k];
    e[k] = x[3][k] - x[1][k] - c[k];
    f[k] = x[6][k] - x[2][k] - d[k];
    g[k] = x[5][k] - x[1][k] - d[k];
    h[k] = x[7][k] - x[6][k] - x[5][k] - x[3][k] + x[4][k] + x[2][k] + x[1][k] -
           x[0][k];
  }
  double volume = 0;
  for (int q = 0; q < 8; ++q)
  {
    const double xi = gauss[q & 1], eta = gauss[(q >> 1) & 1],
                 zeta = gauss[q >> 2];
    double J0[3], J1[3], J2[3];
    for (int k = 0; k < 3; ++k)
    {
      J0[k] = b[k] + e[k] * eta + g[k] * zeta + h[k] * eta * zeta;
      J1[k] = c[k] + e[k] * xi + f[k] * zeta + h[k] * xi * zeta;
      J2[k] = d[k] + f[k] * eta + g[k] * xi + h[k] * xi * eta;
    }
    volume += J0[0] * (J1[1] * J2[2] - J1[2] * J2[1]) +
              J0[1] * (J1[2] * J2[0] - J1[0] * J2[2]) +
              J0[2] * (J1[0] * J2[1] - J1[1] * J2[0]);
  }
  return 0.125 * volume;
}

// Exact area of the quadrilateral v0 v1 v3 v2 (deal.II order) in the plane.
inline double
quadrilateral_area (const double *x, const unsigned int *v)
{
  const double a0 = x[v[3] * 2] - x[v[0] * 2],
               a1 = x[v[3] * 2 + 1] - x[v[0] * 2 + 1];
  const double b0 = x[v[2] * 2] - x[v[1] * 2],
               b1 = x[v[2] * 2 + 1] - x[v[1] * 2 + 1];
  return 0.5 * (a0 * b1 - a1 * b0);
}

// Volume of the ring the quadrilateral v0 v1 v3 v2 sweeps about the x axis,
// 2 pi int y dA: by Green's theorem over its straight edges (i -> j
// counter-clockwise), int y dA = 1/6 sum (x_i y_j - x_j y_i) (y_i + y_j),
// exact.
inline double
ring_volume (const double *x, const unsigned int *v)
{
  const unsigned int loop[5] = {v[0], v[1], v[3], v[2], v[0]};
  double             sum     = 0;
  for (int k = 0; k < 4; ++k)
  {
    const double xi = x[loop[k] * 2], yi = x[loop[k] * 2 + 1];
    const double xj = x[loop[k + 1] * 2], yj = x[loop[k + 1] * 2 + 1];
    sum += (xi * yj - xj * yi) * (yi + yj);
  }
  return two_pi * sum / 6;
}

template <int dim>
double
cell_volume_impl (const Mesh &mesh, const unsigned int c, const double *x)
{
  const unsigned int *v = &mesh.cell_vertex[c << dim];
  if constexpr (dim == 2)
    return mesh.axisymmetric ? ring_volume (x, v) : quadrilateral_area (x, v);
  else
  {
    double corner[8][3];
    for (int a = 0; a < 8; ++a)
      for (int d = 0; d < 3; ++d)
        corner[a][d] = x[v[a] * 3 + d];
    return hexahedron_volume (corner);
  }
}

template <int dim>
inline void
invert (const double A[dim][dim], double *inverse)
{
  const double det = determinant<dim> (A);
  if constexpr (dim == 2)
  {
    inverse[0] = A[1][1] / det;
    inverse[1] = -A[0][1] / det;
    inverse[2] = -A[1][0] / det;
    inverse[3] = A[0][0] / det;
  }
  else
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        inverse[j * 3 + i] =
            (A[(i + 1) % 3][(j + 1) % 3] * A[(i + 2) % 3][(j + 2) % 3] -
             A[(i + 1) % 3][(j + 2) % 3] * A[(i + 2) % 3][(j + 1) % 3]) /
            det;
}

// Faces: unit normal, area and centroid of face vertices v with the sign.
// Axisymmetric: the area is that of the ring the edge sweeps, 2 pi L (y0 +
// y1)/2 (exact for a straight edge); the normal is the edge's.
template <int dim>
inline void
face_metrics (const double       *x,
              const unsigned int *v,
              const double        sign,
              const bool          axisymmetric,
              double             *normal,
              double             &area,
              double             *centroid)
{
  constexpr int nv = 1 << (dim - 1);
  double        an[dim];
  raw_area_normal<dim> (x, v, an);
  double a2 = 0;
  for (int d = 0; d < dim; ++d)
    a2 += an[d] * an[d];
  const double length = std::sqrt (a2);
  area                = length;
  if constexpr (dim == 2)
    if (axisymmetric)
      area *= 0.5 * two_pi * (x[v[0] * 2 + 1] + x[v[1] * 2 + 1]);
  for (int d = 0; d < dim; ++d)
  {
    normal[d]  = sign * an[d] / length;
    double sum = 0;
    for (int k = 0; k < nv; ++k)
      sum += x[v[k] * dim + d];
    centroid[d] = sum / nv;
  }
}

template <int dim>
inline void
cell_centroid (Mesh &mesh, const unsigned int c)
{
  constexpr int nv = 1 << dim;
  const double *x  = mesh.vertex_position.data ();
  for (int d = 0; d < dim; ++d)
  {
    double sum = 0;
    for (int k = 0; k < nv; ++k)
      sum += x[mesh.cell_vertex[c * nv + k] * dim + d];
    mesh.centroid[c * dim + d] = sum / nv;
  }
}

// Metrics of interior face f, or of boundary face f.
template <int dim>
inline void
face_entry (Mesh &mesh, const unsigned int f, const bool boundary)
{
  constexpr int nfv = 1 << (dim - 1);
  face_metrics<dim> (
      mesh.vertex_position.data (),
      &(boundary ? mesh.boundary_face_vertex : mesh.face_vertex)[f * nfv],
      (boundary ? mesh.boundary_face_sign : mesh.face_sign)[f],
      mesh.axisymmetric,
      &(boundary ? mesh.boundary_normal : mesh.normal)[f * dim],
      (boundary ? mesh.boundary_area : mesh.area)[f],
      &(boundary ? mesh.boundary_face_centroid : mesh.face_centroid)[f * dim]);
}

// Least squares: sum of dx dx^T over the neighbours and the boundary face
// centroids of owned cell i, inverted.
template <int dim>
inline void
least_squares (Mesh &mesh, const unsigned int i)
{
  double        M[dim][dim] = {};
  const double *xi          = &mesh.centroid[i * dim];
  auto          add         = [&] (const double *xj)
  {
    for (int d = 0; d < dim; ++d)
      for (int e = 0; e < dim; ++e)
        M[d][e] += (xj[d] - xi[d]) * (xj[e] - xi[e]);
  };
  for (unsigned int k = mesh.neighbour_start[i];
       k < mesh.neighbour_start[i + 1];
       ++k)
    add (&mesh.centroid[mesh.neighbour[k] * dim]);
  for (unsigned int k = mesh.boundary_start[i]; k < mesh.boundary_start[i + 1];
       ++k)
    add (&mesh.boundary_face_centroid[mesh.boundary_of_cell[k] * dim]);
  invert<dim> (M, &mesh.lsq_inverse[i * dim * dim]);
}

// Axisymmetric: 2 pi times the meridian area of owned cell c.
inline void
meridian_area (Mesh &mesh, const unsigned int c)
{
  mesh.meridian_area[c] =
      two_pi * quadrilateral_area (mesh.vertex_position.data (),
                                   &mesh.cell_vertex[c << 2]);
}

template <int dim>
void
metrics_impl (Mesh &mesh, const bool volumes, const double venkat_k)
{
  for (unsigned int c = 0; c < mesh.n_local; ++c)
    cell_centroid<dim> (mesh, c);
  if (mesh.axisymmetric)
  {
    mesh.meridian_area.resize (mesh.n_owned);
    for (unsigned int c = 0; c < mesh.n_owned; ++c)
      meridian_area (mesh, c);
  }
  if (volumes)
    for (unsigned int c = 0; c < mesh.n_owned; ++c)
    {
      mesh.volume[c] =
          cell_volume_impl<dim> (mesh, c, mesh.vertex_position.data ());
      // The cell size h^dim of the meridian plane (axisymmetric: its area,
      // not the ring's volume).
      const double size =
          mesh.axisymmetric ? mesh.meridian_area[c] / two_pi : mesh.volume[c];
      mesh.venkatakrishnan_threshold[c] =
          venkat_k * venkat_k * venkat_k * std::pow (size, 3.0 / dim);
    }
  for (unsigned int f = 0; f < mesh.left.size (); ++f)
    face_entry<dim> (mesh, f, false);
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
    face_entry<dim> (mesh, f, true);
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    least_squares<dim> (mesh, i);
}

template <int dim>
void
moving_metrics_impl (Mesh &mesh)
{
  for (const unsigned int c : mesh.moving_cell)
  {
    cell_centroid<dim> (mesh, c);
    if (mesh.axisymmetric && c < mesh.n_owned)
      meridian_area (mesh, c);
  }
  for (const unsigned int f : mesh.moving_face)
    face_entry<dim> (mesh, f, false);
  for (const unsigned int f : mesh.moving_boundary_face)
    face_entry<dim> (mesh, f, true);
  for (const unsigned int i : mesh.moving_lsq_cell)
    least_squares<dim> (mesh, i);
}

// Volume swept by face vertices v from positions x0 to x1 along the raw
// normal of that vertex order.
template <int dim>
inline double
swept_volume (const double       *x0,
              const double       *x1,
              const unsigned int *v,
              const bool          axisymmetric)
{
  if constexpr (dim == 2)
  {
    if (axisymmetric)
    {
      // The ring swept about the x axis: 2 pi int y (-(x_s x x_t)) ds dt
      // over the bilinear x(s, t); the integrand has degree 2 in s and in
      // t, so 2x2 Gauss is exact and a cell's swept rings sum to its
      // change of ring_volume to round-off.
      const double *a0 = x0 + v[0] * 2, *b0 = x0 + v[1] * 2;
      const double *a1 = x1 + v[0] * 2, *b1 = x1 + v[1] * 2;
      double        sum = 0;
      for (const double s : gauss)
        for (const double t : gauss)
        {
          double xs[2], xt[2];
          for (int d = 0; d < 2; ++d)
          {
            xs[d] = (1 - t) * (b0[d] - a0[d]) + t * (b1[d] - a1[d]);
            xt[d] = (1 - s) * (a1[d] - a0[d]) + s * (b1[d] - b0[d]);
          }
          const double y = (1 - t) * ((1 - s) * a0[1] + s * b0[1]) +
                           t * ((1 - s) * a1[1] + s * b1[1]);
          sum -= y * (xs[0] * xt[1] - xs[1] * xt[0]);
        }
      return two_pi * 0.25 * sum;
    }
    // x(s, t) = bilinear in the edge parameter s and time t; the area
    // -int (dx/ds x dx/dt) is exact at the midpoint. The raw normal (t1,
    // -t0) is dx/ds turned clockwise, hence the sign.
    double ds[2], dt[2];
    for (int d = 0; d < 2; ++d)
    {
      ds[d] = 0.5 * (x0[v[1] * 2 + d] - x0[v[0] * 2 + d] + x1[v[1] * 2 + d] -
                     x1[v[0] * 2 + d]);
      dt[d] = 0.5 * (x1[v[0] * 2 + d] - x0[v[0] * 2 + d] + x1[v[1] * 2 + d] -
                     x0[v[1] * 2 + d]);
    }
    return -(ds[0] * dt[1] - ds[1] * dt[0]);
  }
  else
  {
    // The trilinear hexahedron: the old face at the bottom, the new one on
    // top; d/ds1 x d/ds2 points along the raw normal.
    double corner[8][3];
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
      {
        corner[a][d]     = x0[v[a] * 3 + d];
        corner[a + 4][d] = x1[v[a] * 3 + d];
      }
    return hexahedron_volume (corner);
  }
}

template <int dim>
void
swept_impl (Mesh &mesh, const double *x0)
{
  constexpr int nfv = 1 << (dim - 1);
  const double *x1  = mesh.vertex_position.data ();
  for (const unsigned int c : mesh.moving_cell)
    if (c < mesh.n_owned)
      mesh.cell_swept[c] = 0;
  for (const unsigned int f : mesh.moving_face)
  {
    const double s = mesh.face_sign[f] *
                     swept_volume<dim> (
                         x0, x1, &mesh.face_vertex[f * nfv], mesh.axisymmetric);
    mesh.face_swept[f] = s;
    // The normal points out of the left cell.
    if (mesh.left_owned[f])
      mesh.cell_swept[mesh.left[f]] += s;
    if (mesh.right_owned[f])
      mesh.cell_swept[mesh.right[f]] -= s;
  }
  for (const unsigned int f : mesh.moving_boundary_face)
  {
    const double s =
        mesh.boundary_face_sign[f] *
        swept_volume<dim> (
            x0, x1, &mesh.boundary_face_vertex[f * nfv], mesh.axisymmetric);
    mesh.boundary_swept[f] = s;
    mesh.cell_swept[mesh.boundary_cell[f]] += s;
  }
}
template <int dim>
double
quality_impl (const double *x, double &aspect_ratio)
{
  constexpr int nv    = 1 << dim;
  double        worst = 1, longest = 0, shortest = 1e300;
  for (int a = 0; a < nv; ++a)
  {
    // The corner's edges along +-xi_d to its neighbours (vertex a ^ 2^d),
    // each pointing into the cell, so that det > 0 for a valid corner;
    // the sign of the corner's parity keeps the orientation.
    double e[dim][dim], length[dim], sign = 1;
    for (int d = 0; d < dim; ++d)
    {
      const int b = a ^ (1 << d);
      if ((a >> d) & 1)
        sign = -sign;
      double l2 = 0;
      for (int k = 0; k < dim; ++k)
      {
        e[d][k] = x[b * dim + k] - x[a * dim + k];
        l2 += e[d][k] * e[d][k];
      }
      length[d] = std::sqrt (l2);
      // Every edge is seen from both ends; count it once.
      if (!((a >> d) & 1))
      {
        longest  = std::max (longest, length[d]);
        shortest = std::min (shortest, length[d]);
      }
    }
    double J[dim][dim];
    for (int i = 0; i < dim; ++i)
      for (int d = 0; d < dim; ++d)
        J[i][d] = e[d][i];
    double scale = 1;
    for (int d = 0; d < dim; ++d)
      scale *= length[d];
    worst = std::min (worst, sign * determinant<dim> (J) / scale);
  }
  aspect_ratio = longest / shortest;
  return worst;
}

template <int dim>
double
quality_impl (const Mesh        &mesh,
              const unsigned int c,
              const double      *x,
              double            &aspect_ratio)
{
  constexpr int       nv = 1 << dim;
  const unsigned int *v  = &mesh.cell_vertex[c * nv];
  double              corners[nv * dim];
  for (int a = 0; a < nv; ++a)
    for (int k = 0; k < dim; ++k)
      corners[a * dim + k] = x[v[a] * dim + k];
  return quality_impl<dim> (corners, aspect_ratio);
}
} // namespace

double
corner_quality (const unsigned int dim, const double *x, double &aspect_ratio)
{
  return dim == 2 ? quality_impl<2> (x, aspect_ratio)
                  : quality_impl<3> (x, aspect_ratio);
}

double
cell_quality (const Mesh        &mesh,
              const unsigned int c,
              const double      *position,
              double            &aspect_ratio)
{
  return mesh.dim == 2 ? quality_impl<2> (mesh, c, position, aspect_ratio)
                       : quality_impl<3> (mesh, c, position, aspect_ratio);
}

void
compute_metrics (Mesh &mesh, const bool volumes, const double venkat_k)
{
  if (mesh.dim == 2)
    metrics_impl<2> (mesh, volumes, venkat_k);
  else
    metrics_impl<3> (mesh, volumes, venkat_k);
}

void
update_moving_metrics (Mesh &mesh)
{
  if (mesh.dim == 2)
    moving_metrics_impl<2> (mesh);
  else
    moving_metrics_impl<3> (mesh);
}

void
set_moving_vertices (Mesh &mesh, const std::vector<unsigned char> &moves)
{
  const unsigned int nv = 1u << mesh.dim, nfv = nv / 2;
  auto               any = [&] (const unsigned int *v, const unsigned int n)
  {
    for (unsigned int k = 0; k < n; ++k)
      if (moves[v[k]])
        return true;
    return false;
  };
  mesh.moving_vertex.clear ();
  for (unsigned int v = 0; v < moves.size (); ++v)
    if (moves[v])
      mesh.moving_vertex.push_back (v);
  std::vector<unsigned char> cell_moves (mesh.n_local, 0);
  mesh.moving_cell.clear ();
  for (unsigned int c = 0; c < mesh.n_local; ++c)
    if (any (&mesh.cell_vertex[c * nv], nv))
    {
      cell_moves[c] = 1;
      mesh.moving_cell.push_back (c);
    }
  mesh.moving_face.clear ();
  for (unsigned int f = 0; f < mesh.left.size (); ++f)
    if (any (&mesh.face_vertex[f * nfv], nfv))
      mesh.moving_face.push_back (f);
  mesh.moving_boundary_face.clear ();
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
    if (any (&mesh.boundary_face_vertex[f * nfv], nfv))
      mesh.moving_boundary_face.push_back (f);
  mesh.moving_lsq_cell.clear ();
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    bool sees = cell_moves[i];
    for (unsigned int k = mesh.neighbour_start[i];
         k < mesh.neighbour_start[i + 1] && !sees;
         ++k)
      sees = cell_moves[mesh.neighbour[k]];
    if (sees)
      mesh.moving_lsq_cell.push_back (i);
  }
}

void
compute_swept_volumes (Mesh &mesh, const double *old_position)
{
  if (mesh.dim == 2)
    swept_impl<2> (mesh, old_position);
  else
    swept_impl<3> (mesh, old_position);
}

double
cell_volume (const Mesh &mesh, const unsigned int c, const double *position)
{
  return mesh.dim == 2 ? cell_volume_impl<2> (mesh, c, position)
                       : cell_volume_impl<3> (mesh, c, position);
}
} // namespace fv
} // namespace ricochet
