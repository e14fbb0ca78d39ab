#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/gas_mesh.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria_description.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
void
make_channel_with_holes (Triangulation<dim>            &triangulation,
                         const Point<dim>              &lower,
                         const Point<dim>              &upper,
                         const double                   block,
                         const std::vector<Point<dim>> &centers,
                         const std::vector<double>     &radii)
{
  AssertThrow (radii.size () == centers.size (),
               ExcInputError ("one hole radius per hole centre expected (" +
                              std::to_string (radii.size ()) + " radii, " +
                              std::to_string (centers.size ()) + " centres)"));
  for (const double radius : radii)
    AssertThrow (block > 0 && radius > 0 && radius < 0.5 * block,
                 ExcInputError ("the holes (radius " + std::to_string (radius) +
                                ") must fit inside their blocks (edge " +
                                std::to_string (block) +
                                "): radius < block/2"));
  // Half holes (2D): holes centred on the lower side y = lower[1] cut the
  // lattice of blocks through their centres: the lattice starts half a
  // block below, and its bottom row is cut at y = lower[1] (blocks of b by
  // b/2; a hole's block there is the upper half of its O-grid).
  bool half_row = false;
  for (const auto &c : centers)
    half_row = half_row || (dim == 2 && std::abs (c[dim - 1] - lower[dim - 1]) <
                                            1e-9 * block);
  Point<dim> origin = lower;
  if (half_row)
    origin[dim - 1] -= 0.5 * block;
  std::array<unsigned int, 3> n{{1, 1, 1}};
  for (unsigned int d = 0; d < dim; ++d)
  {
    const double blocks = (upper[d] - origin[d]) / block;
    n[d]                = static_cast<unsigned int> (std::lround (blocks));
    AssertThrow (n[d] >= 1 && std::abs (blocks - n[d]) < 1e-9 * blocks,
                 ExcInputError ("the channel's extent in direction " +
                                std::to_string (d) + " (" +
                                std::to_string (upper[d] - lower[d]) +
                                ") must be a whole number of blocks of edge " +
                                std::to_string (block) +
                                (half_row && d == 1
                                     ? " plus the half row of the half holes "
                                       "on its lower side"
                                     : "")));
  }
  // Block of each hole (its centre at the block's centre).
  std::map<std::array<unsigned int, 3>, unsigned int> hole_of_block;
  for (unsigned int h = 0; h < centers.size (); ++h)
  {
    std::array<unsigned int, 3> b{{0, 0, 0}};
    for (unsigned int d = 0; d < dim; ++d)
    {
      const double       index = (centers[h][d] - origin[d]) / block - 0.5;
      const long         k     = std::lround (index);
      std::ostringstream where;
      where << "hole " << h + 1 << " at (" << centers[h] << ")";
      AssertThrow (k >= 0 && k < long (n[d]) &&
                       std::abs (index - k) < 1e-9 * (1 + std::abs (index)),
                   ExcInputError (where.str () +
                                  " is not at the centre of a block: centres "
                                  "must be lower corner + (i + 1/2) block "
                                  "(2D: or on the lower side, a half hole, "
                                  "whose row the others then share)"));
      b[d] = k;
    }
    AssertThrow (hole_of_block.emplace (b, h).second,
                 ExcInputError ("two holes in one block (hole " +
                                std::to_string (h + 1) + ")"));
  }

  // Vertices are collected with duplicates merged by their position on
  // the grid of block corners (plain corners) or by identity (hole
  // vertices).
  std::vector<Point<dim>>                 vertices;
  std::map<std::array<long, 3>, unsigned> corner_index;
  std::vector<CellData<dim>>              cells;
  auto corner = [&] (const std::array<unsigned int, 3> &b, unsigned int v)
  {
    std::array<long, 3> key{{0, 0, 0}};
    Point<dim>          x;
    for (unsigned int d = 0; d < dim; ++d)
    {
      key[d] = b[d] + ((v >> d) & 1);
      x[d]   = std::max (lower[d], origin[d] + key[d] * block);
    }
    const auto it = corner_index.find (key);
    if (it != corner_index.end ())
      return it->second;
    vertices.push_back (x);
    return corner_index[key] = vertices.size () - 1;
  };
  const unsigned int          n_v = GeometryInfo<dim>::vertices_per_cell;
  std::array<unsigned int, 3> b{{0, 0, 0}};
  for (b[2] = 0; b[2] < n[2]; ++b[2])
    for (b[1] = 0; b[1] < n[1]; ++b[1])
      for (b[0] = 0; b[0] < n[0]; ++b[0])
      {
        std::array<unsigned int, 8> outer{};
        for (unsigned int v = 0; v < n_v; ++v)
          outer[v] = corner (b, v);
        const auto hole = hole_of_block.find (b);
        if (hole == hole_of_block.end ())
        {
          CellData<dim> cell;
          for (unsigned int v = 0; v < n_v; ++v)
            cell.vertices[v] = outer[v];
          cells.push_back (cell);
          continue;
        }
        // The hole's corners: the block's corner directions on the sphere.
        const Point<dim>           &c = centers[hole->second];
        std::array<unsigned int, 8> inner{};
        for (unsigned int v = 0; v < n_v; ++v)
        {
          Tensor<1, dim> direction = vertices[outer[v]] - c;
          vertices.push_back (c + radii[hole->second] / direction.norm () *
                                      direction);
          inner[v] = vertices.size () - 1;
        }
        // One cell per block face f: between the hole's face f and the
        // block's face f (lexicographic vertices: the face's own vertices,
        // inner then outer along the face's normal direction). A half hole
        // meets its block's lower corners on the cut: no cell below it.
        const bool half_hole = half_row && b[dim - 1] == 0;
        for (const unsigned int f : GeometryInfo<dim>::face_indices ())
        {
          if (half_hole && f == 2)
            continue;
          CellData<dim> cell;
          for (unsigned int fv = 0; fv < GeometryInfo<dim>::vertices_per_face;
               ++fv)
          {
            const unsigned int v =
                GeometryInfo<dim>::face_to_cell_vertices (f, fv);
            cell.vertices[fv]                                        = inner[v];
            cell.vertices[fv + GeometryInfo<dim>::vertices_per_face] = outer[v];
          }
          // Right-handed: the face's two in-plane directions and the
          // inner -> outer direction; else outer comes first.
          const unsigned int   nf = GeometryInfo<dim>::vertices_per_face;
          const Tensor<1, dim> e0 =
              vertices[cell.vertices[1]] - vertices[cell.vertices[0]];
          const Tensor<1, dim> e2 =
              vertices[cell.vertices[nf]] - vertices[cell.vertices[0]];
          double orientation;
          if constexpr (dim == 2)
            orientation = e0[0] * e2[1] - e0[1] * e2[0];
          else
          {
            const Tensor<1, dim> e1 =
                vertices[cell.vertices[2]] - vertices[cell.vertices[0]];
            orientation = cross_product_3d (e0, e1) * e2;
          }
          if (orientation < 0)
            for (unsigned int fv = 0; fv < nf; ++fv)
              std::swap (cell.vertices[fv], cell.vertices[fv + nf]);
          cell.manifold_id = 1000 + hole->second;
          cells.push_back (cell);
        }
      }
  GridTools::consistently_order_cells (cells);
  triangulation.create_triangulation (vertices, cells, SubCellData ());

  // Boundary ids and manifolds.
  const double tolerance = 1e-9 * block;
  for (const auto &cell : triangulation.active_cell_iterators ())
  {
    if (cell->manifold_id () != numbers::flat_manifold_id)
      cell->set_all_manifold_ids (cell->manifold_id ());
  }
  for (const auto &cell : triangulation.active_cell_iterators ())
    for (const auto f : cell->face_indices ())
    {
      const auto face = cell->face (f);
      if (!face->at_boundary ())
      {
        // Faces between a hole block and a plain block stay flat.
        if (cell->manifold_id () != numbers::flat_manifold_id &&
            cell->neighbor (f)->manifold_id () != cell->manifold_id ())
          face->set_all_manifold_ids (numbers::flat_manifold_id);
        continue;
      }
      const Point<dim> x    = face->center ();
      bool             side = false;
      for (unsigned int d = 0; d < dim && !side; ++d)
        for (unsigned int s = 0; s < 2 && !side; ++s)
          if (std::abs (x[d] - (s ? upper[d] : lower[d])) < tolerance)
          {
            face->set_boundary_id (2 * d + s);
            face->set_all_manifold_ids (numbers::flat_manifold_id);
            side = true;
          }
      if (!side)
      {
        // Hole h: its own boundary id (for its loads and its motion).
        face->set_boundary_id (hole_boundary_id (cell->manifold_id () - 1000));
        face->set_all_manifold_ids (cell->manifold_id () - 1000 + 10);
      }
    }
  for (unsigned int h = 0; h < centers.size (); ++h)
    triangulation.set_manifold (10 + h, SphericalManifold<dim> (centers[h]));
  for (unsigned int h = 0; h < centers.size (); ++h)
  {
    TransfiniteInterpolationManifold<dim> transfinite;
    transfinite.initialize (triangulation);
    triangulation.set_manifold (1000 + h, transfinite);
  }
}

template <int dim>
void
grade_hole_blocks (Triangulation<dim>            &triangulation,
                   const double                   block,
                   const std::vector<Point<dim>> &centers,
                   const std::vector<double>     &radii,
                   const double                   grading)
{
  AssertThrow (grading >= 1,
               ExcInputError ("the hole grading must be >= 1 (the radial "
                              "cells grow away from the hole)"));
  if (grading == 1)
    return;
  const double      k = std::log (grading);
  std::vector<bool> moved (triangulation.n_vertices (), false);
  for (const auto &cell : triangulation.active_cell_iterators ())
    for (const unsigned int v : cell->vertex_indices ())
    {
      if (moved[cell->vertex_index (v)])
        continue;
      moved[cell->vertex_index (v)] = true;
      Point<dim> &x                 = cell->vertex (v);
      for (unsigned int h = 0; h < centers.size (); ++h)
      {
        const Tensor<1, dim> d      = x - centers[h];
        double               widest = 0;
        for (unsigned int i = 0; i < dim; ++i)
          widest = std::max (widest, std::abs (d[i]));
        if (widest > 0.5 * block * (1 - 1e-12) || widest == 0)
          continue;
        // The ray meets the hole at radii[h] and the block's faces at
        // `outer`; s is where x sits between them.
        const double r     = d.norm ();
        const double outer = 0.5 * block * r / widest;
        const double s =
            std::clamp ((r - radii[h]) / (outer - radii[h]), 0., 1.);
        const double graded = std::expm1 (k * s) / std::expm1 (k);
        x = centers[h] + (radii[h] + graded * (outer - radii[h])) / r * d;
        break;
      }
    }
}

template <int dim>
void
fit_holes_to_spheres (Triangulation<dim>              &triangulation,
                      const std::vector<unsigned int> &ids,
                      const std::vector<Point<dim>>   &centers,
                      const std::vector<double>       &radii,
                      const std::string               &source)
{
  if (ids.size () != centers.size () || radii.size () != centers.size ())
  {
    std::ostringstream message;
    message << source << ": Gas/Boundary ids names " << ids.size ()
            << " hole id(s) ('hole: ...'), the scene has " << centers.size ()
            << " particle(s): list one hole id per particle, in the "
               "particles' order";
    AssertThrow (false, ExcInputError (message.str ()));
  }
  // Every rank holds the whole coarse mesh: the same check everywhere.
  const unsigned int  n = ids.size ();
  std::vector<double> nearest (n, std::numeric_limits<double>::max ()),
      farthest (n, 0.);
  for (const auto &cell : triangulation.cell_iterators_on_level (0))
    for (const auto f : cell->face_indices ())
    {
      const auto face = cell->face (f);
      if (!face->at_boundary ())
        continue;
      const auto it =
          std::find (ids.begin (), ids.end (), face->boundary_id ());
      if (it == ids.end ())
        continue;
      const unsigned int h = it - ids.begin ();
      for (const auto v : face->vertex_indices ())
      {
        const double r = face->vertex (v).distance (centers[h]);
        nearest[h]     = std::min (nearest[h], r);
        farthest[h]    = std::max (farthest[h], r);
      }
      face->set_all_manifold_ids (10 + h);
    }
  for (unsigned int h = 0; h < n; ++h)
  {
    const double tolerance = 1e-6 * radii[h];
    if (farthest[h] == 0 || std::abs (nearest[h] - radii[h]) > tolerance ||
        std::abs (farthest[h] - radii[h]) > tolerance)
    {
      std::ostringstream message;
      message << source << ": the hole of boundary id " << ids[h] << " (hole "
              << h << ") must lie on the sphere of particle " << h
              << " (center " << centers[h] << ", radius " << radii[h] << ")";
      if (farthest[h] == 0)
        message << ", but no boundary face has that id";
      else
        message << ", but its vertices are " << nearest[h] << " to "
                << farthest[h] << " from that center";
      AssertThrow (false, ExcInputError (message.str ()));
    }
    triangulation.set_manifold (10 + h, SphericalManifold<dim> (centers[h]));
  }
}

template void
fit_holes_to_spheres (Triangulation<2> &,
                      const std::vector<unsigned int> &,
                      const std::vector<Point<2>> &,
                      const std::vector<double> &,
                      const std::string &);
template void
fit_holes_to_spheres (Triangulation<3> &,
                      const std::vector<unsigned int> &,
                      const std::vector<Point<3>> &,
                      const std::vector<double> &,
                      const std::string &);

template void
grade_hole_blocks (Triangulation<2> &,
                   double,
                   const std::vector<Point<2>> &,
                   const std::vector<double> &,
                   double);
template void
grade_hole_blocks (Triangulation<3> &,
                   double,
                   const std::vector<Point<3>> &,
                   const std::vector<double> &,
                   double);

template void
make_channel_with_holes (Triangulation<2> &,
                         const Point<2> &,
                         const Point<2> &,
                         double,
                         const std::vector<Point<2>> &,
                         const std::vector<double> &);
template void
make_channel_with_holes (Triangulation<3> &,
                         const Point<3> &,
                         const Point<3> &,
                         double,
                         const std::vector<Point<3>> &,
                         const std::vector<double> &);
} // namespace ricochet
