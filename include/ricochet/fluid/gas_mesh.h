#ifndef ricochet_fluid_gas_mesh_h
#define ricochet_fluid_gas_mesh_h

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace ricochet
{
/**
 * The boundary slots of a gas domain: one per side of its box (the
 * boundary ids 0 .. 2 dim - 1 of make_channel_with_holes, and the sides of
 * the other domains) and one for all its holes. The Boundary subsections,
 * the boundary conditions and the reported loads are per slot; hole h of
 * a channel with holes has the boundary id hole_boundary_id (h).
 */
enum class BoundarySlot : unsigned int
{
  left,
  right,
  bottom,
  top,
  front,
  back,
  hole
};

/// The slot's index (into the conditions and the boundary names).
constexpr unsigned int
slot_index (const BoundarySlot slot)
{
  return static_cast<unsigned int> (slot);
}

/// The slots' names in the input (the Boundary subsections, Gmsh
/// boundary ids, messages), indexed by slot_index.
inline const std::vector<std::string> &
boundary_slot_names ()
{
  static const std::vector<std::string> names{
      "left", "right", "bottom", "top", "front", "back", "hole"};
  return names;
}

/// The boundary id of hole h of make_channel_with_holes.
constexpr unsigned int
hole_boundary_id (const unsigned int h)
{
  return slot_index (BoundarySlot::hole) + h;
}

/**
 * A channel (2D) or box (3D) [lower, upper] with circular / spherical
 * holes (radii[h] for centers[h]): the box is tiled by cubic blocks of edge
 * `block`; each hole sits at the centre of a block, which is meshed as 2 dim
 * cells between the hole and the block's faces (an O-grid: the inner faces on
 * the sphere, the outer ones flat), every other block is one cell. Blocks
 * share whole faces, so the mesh stays conforming when refined. Boundary
 * ids: 0..2 dim-1 the box sides (x min, x max, y min, ...), hole_boundary_id
 * (h) hole h.
 * In 2D holes may instead be centred on the lower side y = lower[1] (half
 * holes: the meridian plane of spheres on the axis of an axisymmetric gas):
 * the lattice of blocks then starts half a block below that side and is cut
 * there, so the bottom row has blocks of b by b/2 and a half hole's block
 * is the upper half of its O-grid (3 cells, hole vertices at 0, 45, 135 and
 * 180 degrees, as the particle's half disk); the extent in y is then b/2
 * plus whole blocks.
 * In 2D a hole may instead sit on the channel's lower side y = lower[1], at
 * the middle of a bottom block's lower edge: a half hole (the meridian
 * plane of a sphere on the axis of an axisymmetric gas), meshed as the
 * upper half of an O-grid, 3 cells whose lower edges lie on that side.
 * Manifolds: a spherical manifold per hole on its surface, transfinite
 * interpolation inside its block, so refinement (done by the caller)
 * follows the curved surface.
 *
 * Throws ExcInputError when the box is not a whole number of blocks, a
 * centre is not at a block centre, two holes share a block, or a hole does
 * not fit inside its block (radius >= block / 2), or the numbers of radii
 * and centres differ.
 */
template <int dim>
void
make_channel_with_holes (dealii::Triangulation<dim>            &triangulation,
                         const dealii::Point<dim>              &lower,
                         const dealii::Point<dim>              &upper,
                         double                                 block,
                         const std::vector<dealii::Point<dim>> &centers,
                         const std::vector<double>             &radii);

/**
 * Grades the O-grids of a refined channel with holes radially (to resolve
 * boundary layers): every vertex of a hole's block moves along the ray
 * from the hole's centre, its radial coordinate s in [0, 1] (0 on the
 * hole, 1 on the block's faces) mapped to (e^{k s} - 1)/(e^k - 1), k =
 * ln(grading): the radial cells then grow geometrically from the hole
 * outwards, the outermost about `grading` times the innermost. The hole and
 * the block faces keep their vertices (the mesh stays conforming and the
 * hole's vertices stay on the sphere). grading = 1 changes nothing.
 */
template <int dim>
void
grade_hole_blocks (dealii::Triangulation<dim>            &triangulation,
                   double                                 block,
                   const std::vector<dealii::Point<dim>> &centers,
                   const std::vector<double>             &radii,
                   double                                 grading);

/**
 * A read (Gmsh) coarse mesh whose holes are the surfaces of given spheres:
 * the boundary faces of id ids[h] must have every vertex on the sphere of
 * radii[h] around centers[h] (to 1e-6 radii), else ExcInputError names the
 * id, the sphere and the distances found (an id without faces, or a count
 * of ids other than of spheres, is an error too). Those faces then get a
 * spherical manifold (id 10 + h), so that refinement puts the new hole
 * vertices on the sphere (the particle's surface) rather than on its
 * chords. `source` names the file in the messages.
 */
template <int dim>
void
fit_holes_to_spheres (dealii::Triangulation<dim>            &triangulation,
                      const std::vector<unsigned int>       &ids,
                      const std::vector<dealii::Point<dim>> &centers,
                      const std::vector<double>             &radii,
                      const std::string                     &source);
} // namespace ricochet

#endif
