#ifndef ricochet_fluid_gas_rezone_h
#define ricochet_fluid_gas_rezone_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <map>
#include <vector>

namespace ricochet
{
/**
 * The rezone step of arbitrary Lagrangian–Eulerian gas (issue 34 item 6;
 * the classic third step after the Lagrangian and the mesh-motion ones:
 * Hirt, Amsden & Cook 1974, Margolin 1997): when the moving mesh's worst
 * open cell falls below a quality, its vertices are relaxed to a better
 * mesh of the same domain and topology, and CompressibleFV remaps the
 * state onto it conservatively.
 *
 * The relaxation is quality-guarded Laplacian smoothing (Freitag & Ollivier
 * Gooch 1997's "smart" Laplacian): a free vertex of a cell below the target
 * quality, and of the cells up to `rings` vertex rings around it, moves
 * to where the mesh motion alone would have it, or else towards the mean
 * of its edge neighbours by the largest of the fractions 1, 1/2, 1/4,
 * whichever first raises the smallest scaled Jacobian of its cells. The
 * sweeps are Jacobi's: all vertices propose from the same mesh, move
 * together, and one whose cells the others' moves made worse goes back, so
 * the worst cell never gets worse and the result does not depend on an
 * order of the vertices (a mirror-symmetric mesh stays so to round-off). The
 * vertices on the gas boundary (walls, holes: the particles' surfaces) and
 * those the mesh motion does not move stay; closed cells (gap closure)
 * count in a vertex's worst cell like open ones, but only the open ones
 * must stay convex. Every rank
 * gathers the moving cells of all ranks and relaxes the same vertices in the
 * same order (sorted by their reference position), so a vertex shared between
 * ranks moves identically and the result does not depend on the partition.
 */
template <int dim> class GasRezone
{
public:
  struct Parameters
  {
    /// A step that would take an open moving cell's smallest scaled
    /// Jacobian below this rezones the mesh first (0: never).
    double threshold = 0;
    /// Cells below this quality are relaxed (with `rings` rings of
    /// vertices around them).
    double       target = 0.5;
    unsigned int rings  = 2;
    unsigned int sweeps = 20;
    /// The remap's sub-steps: the volume the faces of a cell sweep out of
    /// it in one sub-step stays below this fraction of the cell's volume.
    double courant = 0.5;

    bool
    active () const
    {
      return threshold > 0;
    }
    static void
    declare_parameters (dealii::ParameterHandler &prm);
    /// Reads subsection Gas/Rezone (call inside subsection Gas);
    /// `minimum_jacobian` is the run's stopping limit (Gas/Mesh motion),
    /// which the threshold must exceed.
    void
    parse_parameters (dealii::ParameterHandler &prm, double minimum_jacobian);
  };

  /// The relaxed mesh of one rezone.
  struct Result
  {
    /// Smallest scaled Jacobian of the open moving cells before and after.
    double worst_before = 1, worst_after = 1;
    /// Vertices moved (all ranks, each once).
    unsigned int n_moved = 0;
  };

  /**
   * Relaxes `position` [local vertex][dim] in place. `reference` holds the
   * vertices' positions at t = 0 (the key that identifies a vertex on all
   * ranks), `cell_vertex` the 2^dim local vertices of each local cell
   * (deal.II order), of which the first n_owned are owned; `moving_cell`
   * lists the local cells with a moving vertex, `fixed` [local vertex]
   * marks the vertices that must stay, `closed` [local cell] (empty:
   * none) the closed cells and `home` [local vertex][dim] where the mesh
   * motion alone would put each vertex (before earlier rezones): a vertex
   * tries its home first, so that a mesh the rezones moved away from the
   * motion returns to it where the motion's own mesh is the better one
   * (two particles separating). Collective.
   */
  static Result
  relax (MPI_Comm                          comm,
         const Parameters                 &parameters,
         const std::vector<double>        &reference,
         const std::vector<unsigned int>  &cell_vertex,
         unsigned int                      n_owned,
         const std::vector<unsigned int>  &moving_cell,
         const std::vector<unsigned char> &fixed,
         const std::vector<unsigned char> &closed,
         const std::vector<double>        &home,
         std::vector<double>              &position);
};
} // namespace ricochet

#endif
