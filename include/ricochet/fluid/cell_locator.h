#ifndef ricochet_fluid_cell_locator_h
#define ricochet_fluid_cell_locator_h

#include <ricochet/fluid/fv_kernel.h>

#include <vector>

namespace ricochet::fv
{
/**
 * Which owned cell of a finite-volume mesh holds a point (the point-
 * particle coupling of issue 32 asks it for every particle and step).
 * A cell holds x when x lies on the inner side of every face plane (face
 * centroid and normal of fv::Mesh: exact for cells with planar faces).
 * Faces are half-open, so that a point on a face shared by two cells
 * belongs to one of them, the same one on every rank: the right cell of
 * an interior face (the normal points into it) takes the points on the
 * face, a boundary face's cell those on its plane. A uniform grid of
 * buckets over the cells' bounding boxes narrows the search; a hint (the
 * cell of the last call) and its face neighbours are tried first. Built
 * once for a mesh that does not move.
 */
class CellLocator
{
public:
  CellLocator () = default;
  explicit CellLocator (const Mesh &mesh);

  /// The owned cell holding x ([dim]), -1 if none on this rank; hint: a
  /// cell to try first (-1: none).
  int
  locate (const double *x, int hint = -1) const;

private:
  bool
  contains (unsigned int cell, const double *x) const;
  int
  search (const double *x) const;

  unsigned int dim = 3;
  /// Per owned cell its faces (CSR): a point on the plane, the normal out
  /// of the cell and whether the plane itself belongs to the cell.
  std::vector<unsigned int>  face_start;
  std::vector<double>        plane_point, plane_normal;
  std::vector<unsigned char> closed_side;
  /// Per owned cell its owned face neighbours (CSR).
  std::vector<unsigned int> neighbour_start, neighbour;
  /// Buckets: the grid's origin, bucket size and counts per direction;
  /// the cells whose bounding box meets each bucket (CSR).
  double                    origin[3] = {0, 0, 0}, width[3] = {1, 1, 1};
  unsigned int              count[3] = {1, 1, 1};
  std::vector<unsigned int> bucket_start, bucket_cell;
  double                    tolerance = 0;
};
} // namespace ricochet::fv

#endif
