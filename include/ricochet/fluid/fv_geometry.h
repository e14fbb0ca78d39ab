#ifndef ricochet_fluid_fv_geometry_h
#define ricochet_fluid_fv_geometry_h

#include <ricochet/fluid/fv_kernel.h>

namespace ricochet
{
namespace fv
{
/**
 * The metrics of the flat gas mesh from its vertex positions
 * (mesh.vertex_position, topology in mesh.cell_vertex, face_vertex, ...):
 * cell centroids (vertex averages, as deal.II's center()), face unit
 * normals, areas (exact vector area of the bilinear face: half the cross
 * product of its diagonals) and centroids, the least-squares inverses and,
 * when `volumes` is set, the cell volumes (exact for bilinear and trilinear
 * cells: 2x2x2 Gauss on det J, whose degree per direction is 2) and the
 * Venkatakrishnan thresholds. A moving mesh recomputes it every
 * Runge–Kutta stage without `volumes` (its volumes follow the geometric
 * conservation law instead); nothing is allocated once the arrays are
 * sized.
 */
void
compute_metrics (Mesh &mesh, bool volumes, double venkat_k);

/**
 * Fills the lists of moving entities of the mesh (mesh.moving_cell, ...)
 * from a flag per local vertex (1: the motion moves it).
 */
void
set_moving_vertices (Mesh &mesh, const std::vector<unsigned char> &moves);

/**
 * compute_metrics without the volumes for the moving entities only: the
 * centroids of mesh.moving_cell, the faces of moving_face and
 * moving_boundary_face, the least-squares inverses of moving_lsq_cell.
 * The same values as a full call when nothing else moved.
 */
void
update_moving_metrics (Mesh &mesh);

/**
 * Volumes swept by the faces while every vertex moves on a straight line
 * from `old_position` to mesh.vertex_position, along each face's stored
 * normal: in 2D the signed area of the quadrilateral between the old and
 * the new edge, in 3D the volume of the trilinear hexahedron between the
 * old and the new face (exact). Fills mesh.face_swept, boundary_swept and
 * cell_swept of the moving entities (the others are zero: call
 * set_moving_vertices first) (per owned cell over its outward normals), so that
 * a cell's volume at the new positions is its old volume plus cell_swept to
 * round-off (the discrete geometric conservation law; Thomas & Lombard
 * 1979).
 */
void
compute_swept_volumes (Mesh &mesh, const double *old_position);

/**
 * Shape quality of local cell `c` at the positions `position`: the smallest
 * scaled Jacobian over its corners (det of the corner's edge vectors over
 * the product of their lengths: 1 for a right-angled cell, 0 for a corner
 * folded flat, negative when inverted), and in `aspect_ratio` its longest
 * over its shortest edge.
 */
double
cell_quality (const Mesh   &mesh,
              unsigned int  c,
              const double *position,
              double       &aspect_ratio);

/// cell_quality of a cell given by its 2^dim vertex positions x
/// [vertex][dim] in deal.II order.
double
corner_quality (unsigned int dim, const double *x, double &aspect_ratio);

/// Exact volume of local cell `c` at the positions `position`.
double
cell_volume (const Mesh &mesh, unsigned int c, const double *position);
} // namespace fv
} // namespace ricochet

#endif
