#ifndef ricochet_fluid_compressible_fv_h
#define ricochet_fluid_compressible_fv_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <ricochet/fluid/cell_locator.h>
#include <ricochet/fluid/fv_kernel.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/fluid/gas_parameters.h>
#include <ricochet/fluid/mesh_motion.h>

#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

template <int dim> class LaplacianMeshMotion;

/**
 * Cell-centred finite volumes for the compressible Euler equations of an
 * ideal gas on a distributed quad/hex mesh (issue 4, first part): HLLC /
 * HLLE / Rusanov fluxes, MUSCL with limited least-squares gradients of the
 * primitive variables, SSP Runge–Kutta 2 or 3, CFL-limited step,
 * boundary conditions of fv::Boundary, loads on boundaries, initial states
 * from expressions. The hot loops run in fv_kernel.cc over flat arrays;
 * deal.II provides the mesh, the partition and the ghost exchange (cells of
 * the ghost layer, one vector entry per cell and component).
 */
template <int dim> class CompressibleFV
{
public:
  using Parameters = GasParameters<dim>;

  CompressibleFV (MPI_Comm comm, const Parameters &parameters);
  ~CompressibleFV ();

  /// Mesh, geometry arrays, initial state.
  void
  setup ();

  /// One Runge–Kutta step of the CFL-limited size, at most max_dt;
  /// returns the step taken (collective). Throws ExcSolverFailure naming
  /// the cell and time when a density or pressure becomes non-positive or
  /// NaN, or (moving mesh) a cell volume non-positive.
  ///
  /// Moving mesh (ALE): the vertices move on straight lines from their
  /// positions at t to those of the mesh motion at t + dt; stage k sees
  /// the geometry at its time (SSP-RK3: t, t + dt, t + dt/2), the faces
  /// move at the speed of their swept volume over the step, and each
  /// cell's volume advances with the same Runge–Kutta weights by the sum
  /// of its faces' swept volumes (discrete geometric conservation law:
  /// a uniform flow stays uniform to round-off). The step size comes from
  /// the largest stage rate of the previous step (the faces' speeds
  /// depend on dt).
  double
  advance (double max_dt);

  /// The step the CFL condition allows next, from the largest stage rate
  /// of the last step (before the first: of the current state); advance
  /// never takes more than its max_dt, and less only if the first stage's
  /// rate (fixed mesh) exceeds the estimate. Collective.
  double
  stable_step ();

  /// A source of the vertex positions [local vertex][dim] at time t,
  /// replacing Gas/Mesh motion (e.g. the coupling's predicted particle
  /// surfaces at the end of the gas step): called at the start of each
  /// step with t + dt; the stages interpolate linearly.
  using PositionSource =
      std::function<void (double t, std::vector<double> &position)>;
  /// Which vertices a source may move, from their position at t = 0; the
  /// others keep it (their cells keep their metrics: no work for them).
  using MovingVertexTest = std::function<bool (const dealii::Point<dim> &)>;
  /// Sets the source; call before setup(). Without a test every vertex
  /// may move.
  void
  set_position_source (PositionSource   source,
                       MovingVertexTest moves = MovingVertexTest ());
  /// The local vertices at t = 0 [vertex][dim] (the order of the
  /// positions a source fills; after setup()).
  const std::vector<double> &
  reference_positions () const
  {
    return reference_position;
  }

  /// Gap closure for a position source: gap(x) is the width of the gas gap
  /// at the point x (e.g. the sum of its distances to the two nearest
  /// particle surfaces) where the last position-source call put the
  /// vertices; cells whose centre lies in a gap narrower than closed_gap at
  /// the end of a step are closed for it (as with Gas/Mesh motion/Closed
  /// gap). Call before setup().
  using GapSource = std::function<double (const double *x)>;
  void
  set_gap_source (GapSource source, double closed_gap);

  /// Called after each Runge–Kutta stage's residual with the stage index
  /// and time (SSP-RK3: t, t + dt, t + dt / 2): boundary_load (...,
  /// Load::last_stage) is then that stage's load.
  using StageHook = std::function<void (unsigned int stage, double time)>;
  void
  set_stage_hook (StageHook hook)
  {
    stage_hook = std::move (hook);
  }

  /// Moving mesh: the smallest scaled Jacobian and the largest aspect ratio
  /// of any cell so far (fv::cell_quality; 1 and 1 for a fixed mesh).
  std::pair<double, double>
  mesh_quality () const
  {
    return {worst_jacobian, worst_aspect};
  }

  /// Interior motion = laplacian: solves, CG iterations (all components)
  /// and wall time [s] of the mesh-motion solves so far (zeros otherwise).
  std::array<double, 3>
  mesh_motion_solver_cost () const;

  /// Gap closure: the area of the walls between closed and open cells
  /// (2D: per unit depth) at the last step (collective).
  double
  closed_area () const;

  /// The largest acoustic impedance rho c and the largest density of the
  /// cells next to the boundary faces of `slot` (a hole: 6; all holes) on
  /// all ranks: what the added-mass ratios of a coupling need (collective).
  std::array<double, 2>
  max_boundary_impedance_and_density (unsigned int slot) const;

  /// Moving mesh: the fraction of the cells the motion moves (those with
  /// a moving vertex; collective).
  double
  moving_cell_fraction () const;

  /// Sum over the owned cells of |volume - exact volume of the current
  /// vertex positions| / volume: the geometric conservation error (all
  /// ranks, largest).
  double
  volume_error () const;

  double
  time () const
  {
    return current_time;
  }

  /// advance() with a moving mesh held where it is (its vertices and walls
  /// at rest): the step of a fixed mesh (Coupling/Hold time).
  double
  advance_at_rest (double max_dt);

  /**
   * Remaps the state conservatively from the current vertex positions to
   * `target` [local vertex][dim] (the same mesh; only the vertices the
   * motion moves may differ, those on the gas boundary must not): the
   * vertices move on straight lines in sub-steps (Gas/Rezone/Remap Courant
   * number), each cell exchanging with its neighbour the reconstructed
   * state (limited least-squares gradients of the conserved variables and
   * of k and epsilon, at the middle of the swept region) in the volume
   * their face sweeps (exact, fv::compute_swept_volumes), so that the mass,
   * momentum, energy and turbulent energy totals change by round-off and
   * each cell's volume is that of its new shape. Closed cells (gap closure)
   * exchange like open ones: the remap is geometry, not flux. The rezone's
   * second half, public for its verification.
   * Collective.
   */
  void
  remap_to (const std::vector<double> &target);

  /// The rezones of the moving mesh so far (Gas/Rezone).
  struct RezoneStatistics
  {
    unsigned long rezones = 0, substeps = 0, moved_vertices = 0;
    /// Wall time of the relaxations and of the remaps [s] (this rank).
    double relax_seconds = 0, remap_seconds = 0;
    /// The smallest scaled Jacobian of the open moving cells before and
    /// after a rezone, over all rezones.
    double worst_before = 1, worst_after = 1;
  };
  const RezoneStatistics &
  rezone_statistics () const
  {
    return rezone_stats;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

  /// The clock, the step counts and all that is integrated since the
  /// start (boundary work, heat and outflows, the closed walls' work,
  /// point-particle impulses, voidage work, costs) back to zero; the
  /// state and the mesh stay. A developed flow becomes the start of the
  /// run (Coupling/Hold time). Not with a prescribed mesh motion (its
  /// functions of t would jump).
  void
  restart_clock ();
  unsigned long
  n_steps () const
  {
    return step_count;
  }
  dealii::types::global_cell_index
  n_cells () const
  {
    return triangulation.n_global_active_cells ();
  }
  /// Wall time per owned cell and Runge–Kutta stage spent in advance(),
  /// the slowest rank's [ns] (collective).
  double
  ns_per_cell_stage () const;
  /// Wall time spent on the mesh motion inside the steps (vertex
  /// positions, including a position source's own time, quality checks,
  /// swept volumes, metrics, face speeds) [s], this rank.
  double
  mesh_motion_seconds () const
  {
    return motion_seconds;
  }
  /// Wall time of all steps [s], this rank.
  double
  step_wall_seconds () const
  {
    return step_seconds;
  }

  /// Steps taken again with cells at first order (Positivity retries), and
  /// the cells so treated, summed over those steps (all ranks).
  unsigned long
  first_order_retries () const
  {
    return retried_steps;
  }
  unsigned long
  first_order_cell_count () const
  {
    return retried_cells;
  }

  /// k–epsilon with wall functions: the smallest, the area-weighted mean
  /// and the largest y* = rho C_mu^(1/4) k^(1/2) y / mu of the cells next
  /// to no-slip walls at the last residual (all ranks; zeros without walls
  /// or turbulence). Collective.
  std::array<double, 3>
  wall_y_plus () const;
  bool
  turbulent () const
  {
    return settings.turbulence.active;
  }
  /// k–epsilon: the turbulent kinetic energy int rho k dV of the gas [J]
  /// (per unit depth in 2D). Collective.
  double
  turbulent_kinetic_energy () const;
  /// k–epsilon: the no-slip wall faces (centroid, area, the traction the
  /// gas exerts on the wall at the last residual, its shear part's
  /// magnitude, y*) in a CSV on rank 0 (collective).
  void
  write_walls_csv (const std::string &filename) const;

  /// Faces where the reconstruction fell back to first order (all ranks).
  unsigned long
  n_fallbacks () const;

  /// Which gas load: that of the last residual evaluation (the last
  /// Runge–Kutta stage), or the step's average sum_k b_k F_k with the
  /// stages' weights, the load whose impulse dt sum_k b_k F_k the cells
  /// received exactly (what a coupling must transfer to conserve momentum).
  enum class Load
  {
    last_stage,
    step_average
  };

  /// Force of the gas on the boundary slot (pressure and viscous traction)
  /// and its moment about the slot's reference point (a hole: its centre
  /// where the mesh motion has taken it): dim force components, then the
  /// moment (1 component in 2D, 3 in 3D); moments use the face centroids
  /// at the end of the step. Collective.
  std::vector<double>
  boundary_load (unsigned int slot, Load kind = Load::last_stage) const;

  /// The same for hole h alone (about its centre) of a channel with holes.
  std::vector<double>
  hole_load (unsigned int h, Load kind = Load::last_stage) const;

  /// The momentum that has left the gas through its boundary faces since
  /// the start: the time integral of the force the gas exerts on them
  /// (walls) and of the momentum flux out (open ends), with the stages'
  /// weights. Without a body force or point particles the gas's momentum
  /// is its initial momentum minus this to round-off. Collective.
  std::array<double, dim>
  boundary_momentum_outflow () const;

  /// The mass that has left the gas through its boundary faces since the
  /// start (negative: net inflow), from each step's Runge–Kutta-weighted
  /// mass fluxes: the gas's mass is its initial mass minus this to
  /// round-off. Collective.
  double
  boundary_mass_outflow () const;

  /**
   * The boundary faces of this rank as a coupling reads them (after
   * setup(); the loads after each step): each face's slot and hole, its
   * vertices (local indices into reference_positions() and the current
   * positions), its outward unit normal at the end of the step and the
   * step-averaged loads of the gas on it:
   * - step_force: sum_k b_k t_k A_k, the force whose impulse the cells
   *   received exactly (what a coupling integrates onto a solid surface);
   * - step_normal_stress: sum_k b_k t_k . n_k (pressure less the normal
   *   viscous stress, each stage on its own unit normal n_k), and
   *   step_tangential_force: sum_k b_k A_k (t_k - (t_k . n_k) n_k), the
   *   part of the step force not normal to its stage's face (zero in an
   *   inviscid gas). A coupling that applies the normal stress on a face's
   *   current geometry needs these: splitting the step force along the
   *   end-of-step normal instead turns the face's rotation within the step
   *   into a tangential force (issue 29).
   */
  class BoundaryFaces
  {
  public:
    explicit BoundaryFaces (const CompressibleFV &gas) : gas (gas) {}
    unsigned int
    n_faces () const
    {
      return gas.boundary_slot.size ();
    }
    BoundarySlot
    slot (const unsigned int f) const
    {
      return BoundarySlot (gas.boundary_slot[f]);
    }
    /// The hole of a face on slot hole (0 .. n_holes () - 1).
    unsigned int
    hole (const unsigned int f) const
    {
      return gas.boundary_hole[f];
    }
    static constexpr unsigned int vertices_per_face = 1 << (dim - 1);
    /// Vertex k (0 .. vertices_per_face - 1) of face f.
    unsigned int
    vertex (const unsigned int f, const unsigned int k) const
    {
      return gas.mesh.boundary_face_vertex[f * vertices_per_face + k];
    }
    /// Where the mesh has vertex v now (the end of the last step).
    dealii::Point<dim>
    vertex_position (const unsigned int v) const
    {
      dealii::Point<dim> x;
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = gas.mesh.vertex_position[v * dim + d];
      return x;
    }
    dealii::Tensor<1, dim>
    normal (const unsigned int f) const
    {
      return tensor (gas.mesh.boundary_normal, f);
    }
    dealii::Tensor<1, dim>
    step_force (const unsigned int f) const
    {
      return tensor (gas.step_force, f);
    }
    double
    step_normal_stress (const unsigned int f) const
    {
      return gas.step_normal_stress[f];
    }
    /// sum_k b_k A_k q_k: the heat the gas conducted out through the face
    /// over the last step, per dt [W] (part of the energy it gave away).
    double
    step_heat (const unsigned int f) const
    {
      return gas.step_heat[f];
    }
    dealii::Tensor<1, dim>
    step_tangential_force (const unsigned int f) const
    {
      return tensor (gas.step_tangential_force, f);
    }

  private:
    static dealii::Tensor<1, dim>
    tensor (const std::vector<double> &values, const unsigned int f)
    {
      dealii::Tensor<1, dim> t;
      for (unsigned int d = 0; d < dim; ++d)
        t[d] = values[f * dim + d];
      return t;
    }
    const CompressibleFV &gas;
  };
  BoundaryFaces
  boundary_faces () const
  {
    return BoundaryFaces (*this);
  }

  /// Energy the gas has given away through the boundary faces since the
  /// start, the time integral of the energy flux with the stages' weights
  /// (work on moving walls, enthalpy through outlets; negative: received):
  /// all faces (slot < 0, with the walls of closed cells) or those of one
  /// slot, or of one hole (hole >= 0).
  /// The gas's total energy changes by minus this to round-off. Collective.
  double
  boundary_work (int slot = -1, int hole = -1) const;

  /// Of boundary_work, the heat conducted out of the gas through no-slip
  /// walls since the start (same selection; collective).
  double
  boundary_heat (int slot = -1, int hole = -1) const;

  /// The heat conducted out of the gas through hole h over the last step
  /// per dt [W] (sum of BoundaryFaces::step_heat; collective).
  double
  hole_heat_rate (unsigned int h) const;

  /// The wall temperature of boundary face f (local index, as
  /// BoundaryFaces) of a conjugate wall (Wall temperature = particle).
  void
  set_wall_temperature (unsigned int f, double temperature);

  const Parameters &
  get_parameters () const
  {
    return parameters;
  }

  unsigned int
  n_holes () const
  {
    return parameters.channel_with_holes ||
                   (parameters.gmsh && parameters.holes_from_particles)
               ? parameters.hole_centers.size ()
               : 0;
  }

  /// The owned cell with the largest rate (sum_f |lambda_f| A_f + the
  /// viscous part) / V of the last residual evaluation, i.e. the cell that
  /// sets the step: its centroid, state and the acoustic h / (|u| + c) and
  /// viscous h^2 / (2 dim nu) step estimates, as a sentence for a warning
  /// (collective; the same text on every rank).
  std::string
  step_limit_report () const;

  /**
   * Point particles in the gas (issue 32): a coupling that reads the gas
   * at particle positions and returns the reaction of their forces.
   * enable_point_particles() (before setup()) keeps the primitive
   * variables and their ghost layer at each step's end state, which
   * cell_state() reads. The gas receives the impulses added with
   * add_impulse() with its next step, in full (the Runge–Kutta stages
   * share them with weights that sum to 1), whatever the step's size.
   * A fixed mesh only.
   */
  void
  enable_point_particles ();
  /// Smooths a field of the owned cells (`values`, one per owned cell) by
  /// diffusion over the cells' faces for the pseudo-time length^2 / 2,
  /// i.e. with a Gaussian kernel of standard deviation `length` in each
  /// direction (Sun & Xiao 2015's diffusion-based coarse graining): the
  /// fluxes A_f (phi_j - phi_i) / |x_j - x_i| in explicit steps of at
  /// most half the most restrictive cell's stable step, none through the
  /// boundary, so sum V phi is kept to round-off. The geometry is the
  /// cells' own (without voidage). Collective.
  void
  smooth_cell_field (std::vector<double> &values, double length) const;
  /// Box gas domains (Lower corner, Upper corner, Subdivisions): the
  /// volumes `volume[p]` at the points `xyz[dim p ...]` (each in a cell
  /// this rank owns) spread over the 2^dim cells around each point with
  /// the trilinear (cloud-in-cell) weights of its offset from their
  /// centres, a wall's share kept in the cell next to it; the sum per
  /// owned cell into `solid` (collective: ghost cells' shares go to their
  /// owners). Continuous in the points' positions, and exact in total.
  void
  deposit_trilinear (const std::vector<double> &xyz,
                     const std::vector<double> &volume,
                     std::vector<double>       &solid) const;
  /// Box gas domains: the 2^dim cells (local indices, owned or ghost)
  /// whose centres surround x (in or next to an owned cell) and their
  /// trilinear weights (sum 1), as deposit_trilinear() uses them.
  void
  box_corners (const double *x, unsigned int *cells, double *weights) const;
  /// A field of the owned cells extended to the ghost cells (`local`,
  /// n_local values). Collective.
  void
  with_ghosts (const std::vector<double> &owned,
               std::vector<double>       &local) const;
  /// Whether the gas domain is a box (deposit_trilinear() applies).
  bool
  is_box () const
  {
    return !parameters.gmsh && !parameters.channel_with_holes &&
           !parameters.plate_with_hole;
  }
  /// Owned cell `cell`'s own volume (without voidage).
  double
  cell_volume (const unsigned int cell) const
  {
    return has_voidage () ? base_volume[cell] : mesh.volume[cell];
  }
  /// The owned cell holding x ([dim]; -1: none on this rank; a point
  /// inside the domain is held by exactly one rank), trying `hint` and
  /// its neighbours first (fv::CellLocator).
  int
  locate (const double *x, int hint = -1) const;
  /// The cells this rank owns (local indices 0 .. n - 1).
  unsigned int
  n_owned_cells () const
  {
    return mesh.n_owned;
  }
  /// Ghost entries of the primitive state (all components) on this rank:
  /// what one halo exchange of the state receives.
  unsigned int
  n_ghost_entries () const
  {
    return W.get_partitioner ()->n_ghost_indices ();
  }
  /// The largest rank's summed cell weight over the mean (Gas/Partition)
  /// of the split by cell count, and of the split the run uses (the same
  /// unless the first exceeded the threshold); 1 on one rank.
  std::array<double, 2>
  partition_imbalance () const
  {
    return {{imbalance_by_count, imbalance_used}};
  }
  /// The gas of an owned cell at the end of the last step.
  struct CellState
  {
    double                 rho = 0, p = 0, T = 0, mu = 0, c = 0;
    dealii::Tensor<1, dim> u, grad_p;
    /// Volume and size V^(1/dim).
    double volume = 0, size = 0;
  };
  /// The state of owned cell `cell`; grad_p is the unlimited least-squares
  /// gradient of the pressure over the face neighbours.
  CellState
  cell_state (unsigned int cell) const;
  /// Adds the impulse of momentum [N s] (dim values) and energy [J] that
  /// owned cell `cell` receives with the next step.
  void
  add_impulse (unsigned int cell, const double *momentum, double energy);
  /// The momentum (dim) and energy that the impulses gave the gas since
  /// the start (collective): with them the totals balance to round-off.
  std::array<double, dim + 1>
  received_impulse () const;
  /**
   * The voidage eps (gas volume fraction) of each owned cell, for the
   * locally averaged equations of the gas among particles (issue 32, the
   * "model A" form of Zhou et al. 2010 / seed 001): the cells hold eps V U,
   * face fluxes pass through the open area eps_f A (eps_f the mean of the
   * two cells', a boundary face its cell's), the rest (1 - eps_f) A of
   * each face passes the pressure of the face (the particles' share:
   * add_solid_pressure_flux), and the coupling gives the gas the reaction
   * of the particles' pressure force -V_p grad p, so that the pressure
   * force on the gas is eps grad p (a gas at rest stays at rest across a
   * change of eps) and momentum is conserved to round-off. The boundary
   * impulse (boundary_momentum_outflow) includes the particles' share of
   * the boundary faces. A change of eps between steps keeps each cell's gas
   * mass and momentum and does the work -p (eps_new - eps_old) V on its energy
   * (the gas compressed by particles entering the cell). Call between
   * steps (after setup()); eps in (0, 1].
   */
  void
  set_voidage (const std::vector<double> &voidage);
  /// Whether set_voidage() was called.
  bool
  has_voidage () const
  {
    return !base_volume.empty ();
  }
  /// The energy the voidage changes did on the gas since the start
  /// (collective): energy + boundary work - received impulses - this
  /// stays constant.
  double
  voidage_work () const;

  /// The conserved state of the owned cells [cell][dim + 2] (rho, rho u,
  /// rho E per volume) and their volumes, in the order of the local cells.
  const std::vector<double> &
  conserved_state () const
  {
    return U;
  }
  const std::vector<double> &
  cell_volumes () const
  {
    return mesh.volume;
  }
  /// [local cell][dim]: the cells' centroids (vertex averages) now.
  const std::vector<double> &
  cell_centroids () const
  {
    return mesh.centroid;
  }

  /// Totals over the domain: mass, momentum (dim), total energy.
  std::array<double, dim + 2>
  conserved_totals () const;

  /// All cells (centroid, rho, u, p, volume) in a CSV on rank 0
  /// (collective).
  void
  write_cells_csv (const std::string &filename) const;

  /// Fields rho, u, p, T, Mach as VTU/PVTU (returns the .pvtu name, else
  /// "") and/or as parallel HDF5 gas_NNNN.h5 listed with its time in
  /// directory/gas.xdmf (rewritten each call). Collective.
  std::string
  write_fields (const std::string &directory,
                unsigned int       index,
                bool               vtu,
                bool               hdf5);

private:
  using Vector = dealii::LinearAlgebra::distributed::Vector<double>;
  /// Cell blocks of `block` values on the cells' partitioner: owned
  /// indices [begin, end) * block, ghosts the blocks of the ghost cells.
  static std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
  blocked (const dealii::Utilities::MPI::Partitioner &cells,
           unsigned int                               block,
           MPI_Comm                                   comm);
  void
  build_geometry ();
  /// Orders the interior faces by the CellIds of their cells (the same
  /// summation order on every partition).
  void
  sort_faces_globally ();
  /// Primitive variables and (second order) limited gradients of the owned
  /// cells, with the ghost layer updated, then the residual.
  double
  evaluate_residual ();
  [[noreturn]] void
  report_failure (int local_cell) const;
  /// advance() on a moving mesh.
  double
  advance_moving (double max_dt);
  /// Axisymmetric: refuses a vertex below the axis or an axis face that is
  /// not a symmetry boundary (after the geometry is built; collective), and
  /// lists the vertices on the axis.
  void
  check_axisymmetric_mesh ();
  /// Axisymmetric: the local vertices on the axis (y = 0 at t = 0), which
  /// every motion keeps on it.
  std::vector<unsigned int> axis_vertex;
  /// The cell size h of owned cell i: V^(1/dim), axisymmetric of its
  /// meridian area.
  double
  cell_size (unsigned int i) const;
  /// Time, counters and timing after a step of size dt; returns dt.
  double
  finish_step (double                                       dt,
               unsigned int                                 stages,
               const std::chrono::steady_clock::time_point &start);
  /// Stops the run (ExcSolverFailure naming the cell) when a cell at the
  /// vertex positions `position` of time `time` falls below the quality
  /// limits of the mesh motion; records the worst values.
  /// Checks the owned cells the motion moves (all of them: `all`).
  void
  check_mesh_quality (const std::vector<double> &position,
                      double                     time,
                      bool                       all = false);
  /// Gap closure: marks the cells in gaps narrower than the closing gap at
  /// the vertex positions `position` (the end of the step) closed and lists
  /// their faces.
  void
  close_cells (const std::vector<double> &position);
  /// The vertex positions of the mesh motion at time t (the Laplace solve
  /// for the interior with Interior motion = laplacian).
  void
  mesh_positions (double t, std::vector<double> &position);
  /// Moving mesh: the moving vertices at (1 - tau) old + tau new.
  void
  place_vertices (double tau);
  /// Moving mesh, first step: the rate of the mesh at rest, then that of
  /// the faces sweeping over the step it allows (rate_estimate).
  void
                                            estimate_first_rate (double max_dt);
  std::unique_ptr<LaplacianMeshMotion<dim>> laplacian;
  PositionSource                            position_source;
  MovingVertexTest                          source_moves;
  /// Splits the mesh again by cost when the particles' moving cells
  /// crowd some ranks (Gas/Partition); before the mesh arrays are built.
  void
                      partition_by_cost ();
  double              imbalance_by_count = 1, imbalance_used = 1;
  GapSource           gap_source;
  double              source_closed_gap = 0;
  StageHook           stage_hook;
  std::vector<double> reference_position;
  /// Face speeds of the moving faces that sweep their step volumes in dt
  /// (the other faces stay at rest).
  void
  set_face_speeds (double dt);
  /// Gas/Rezone: before a step whose predicted mesh has an open cell
  /// below the rezone threshold, relaxes the mesh and remaps the state
  /// (rezone); otherwise keeps the prediction in new_position for the step
  /// size it returns in `dt` (true).
  bool
  rezone_if_needed (double max_dt, double &dt);
  void
  rezone ();
  /// The smallest scaled Jacobian of the open moving owned cells at the
  /// positions `position` (all ranks).
  double
  worst_open_quality (const std::vector<double> &position) const;
  /// Rezone: what the relaxations added to the motion's positions
  /// [vertex][dim], the flags of the vertices on the gas boundary and of
  /// those the motion moves, the quality under which the next rezone
  /// starts, scratch of the remap (allocated at the first rezone).
  std::vector<double>        rezone_offset;
  std::vector<unsigned char> boundary_vertex, moving_vertex_flag;
  double                     rezone_floor = 1;
  RezoneStatistics           rezone_stats;
  std::vector<double>        remap_start, remap_previous, remap_centroid,
      remap_face_centroid, remap_extensive, remap_turbulent;
  Vector remap_state, remap_gradient, remap_turbulence,
      remap_turbulence_gradient;
  /// Vertex bookkeeping for the mesh motion (after build_geometry).
  void
  setup_motion ();
  bool
  uses_shock_switch () const
  {
    return settings.flux == euler::FluxType::hllc &&
           settings.shock_switch_ratio >= 1;
  }

  MPI_Comm                                          comm;
  Parameters                                        parameters;
  dealii::parallel::distributed::Triangulation<dim> triangulation;
  fv::Mesh                                          mesh;
  fv::Settings                                      settings;
  /// Conserved state of the owned cells [cell][nc] and the Runge–Kutta
  /// copy; residual [cell][nc].
  std::vector<double> U, U0, residual;
  /// Primitive variables [cell][nc], gradients [cell][nc][dim] and (for
  /// Navier–Stokes) limiter factors [cell][nc] of the owned and ghost
  /// cells: vectors on blocked cell partitioners.
  Vector W, gradient, limiter_factor;
  /// HLLC shock switch: 1 per flagged cell (owned and ghosts).
  Vector shock_flags;
  /// Scratch of the widened shock weights (Shock switch layers > 0).
  Vector wide_flags;
  /// k–epsilon: specific k and epsilon [cell][2] of the owned and ghost
  /// cells; the step-averaged mass fluxes per area of the interior and the
  /// boundary faces; scratch [owned cell][2] of the update, and the cells'
  /// masses before and after the step.
  Vector              turbulence_state;
  std::vector<double> step_face_flux, step_boundary_flux, turbulence_next,
      turbulence_work, mass_before, mass_after;
  /// Initial k and epsilon (setup).
  void
  initialise_turbulence ();
  /// One step dt of the k–epsilon equations after the mean flow's step
  /// (throws ExcSolverFailure naming the cell if k or epsilon is lost).
  void
  advance_turbulence (double dt);
  /// Slot of each boundary face of mesh and the hole it belongs to (for
  /// the loads).
  std::vector<unsigned char> boundary_slot;
  std::vector<unsigned int>  boundary_hole;
  std::vector<double>
  load_of (unsigned int              slot,
           int                       hole,
           const dealii::Point<dim> &origin,
           Load                      kind) const;
  /// Adds stage `stage`'s boundary loads with its Runge–Kutta weight to
  /// step_force and step_power.
  void
  add_stage_loads (unsigned int stage);
  /// [boundary face][dim]: the step's weighted force; [boundary face]: its
  /// weighted power and the energy given away since the start.
  std::vector<double> step_force, step_power, boundary_work_done;
  /// [boundary face]: sum_k b_k A_k q_k, the heat conducted out of the gas
  /// over the step per dt, and its time integral since the start.
  std::vector<double> step_heat, boundary_heat_done;
  /// [boundary face]: the step's weighted normal stress; [face][dim]: its
  /// weighted tangential force (step_boundary_normal_stress).
  std::vector<double> step_normal_stress, step_tangential_force;
  /// The mass that left through the boundary faces of this rank's cells.
  double mass_outflow = 0;
  /// The momentum that left through them.
  std::array<double, dim> momentum_outflow{};
  /// Gap closure: the step's weighted power on the closed walls and the
  /// work done on them since the start.
  double step_closed_power = 0, closed_wall_work = 0;
  /// Local index -> active cell (owned, then ghosts by global index).
  std::vector<typename dealii::Triangulation<dim>::active_cell_iterator>
                local_cells;
  double        current_time   = 0;
  unsigned long step_count     = 0;
  unsigned long fallback_count = 0;
  /// The positivity retry (advance): cells at first order in this step,
  /// their flags, whether a failed check may retry, and the counts.
  struct RetryStep
  {
  };
  std::vector<unsigned int>  first_order_cells;
  std::vector<unsigned char> first_order_flag;
  bool                       retry_allowed = false, retried_step = false;
  unsigned long              retried_steps = 0, retried_cells = 0;
  /// Marks `cell` and its owned neighbours for first order.
  void
  mark_first_order (unsigned int cell);
  /// Marks the owned cells whose state after the step is not positive;
  /// true when any rank has one (collective).
  bool
  mark_non_positive_cells ();
  /// Runs attempt(k) (a step's stages) for k = 0, 1, ... until its state
  /// is positive or the retries are used up; between attempts U = U^n
  /// and restore() (e.g. the starting geometry).
  template <typename Attempt, typename Restore>
  void
  take_with_retries (const Attempt &attempt, const Restore &restore);
  /// Order 2 with Positivity retries > 0.
  bool
  may_retry () const
  {
    return settings.second_order && parameters.positivity_retries > 0;
  }
  /// After a step's last stage: a cell that is not positive throws
  /// RetryStep while `attempt` is below the retries, else is reported.
  void
  check_step_positivity (unsigned int attempt);
  /// Books a retried step and clears its marks (end of a step).
  void
  finish_retries ();

  unsigned long stage_count    = 0;
  double        step_seconds   = 0;
  double        motion_seconds = 0;
  /// Moving mesh: vertex positions at the start and the end of the step,
  /// volumes at the start, the largest stage rate of the last step.
  std::vector<double> old_position, new_position, volume0;
  double              rate_estimate  = 0;
  double              worst_jacobian = 1, worst_aspect = 1;
  /// Point particles: the locator (built at the first locate()), the
  /// impulses [owned cell][nc] the next step takes, whether any is
  /// pending, and what this rank's cells received so far.
  bool                                     point_particles = false;
  mutable std::unique_ptr<fv::CellLocator> locator;
  std::vector<double>                      impulse;
  bool                                     impulse_pending = false;
  std::array<double, dim + 1>              impulse_received{};
  /// Voidage: the cells' own volumes and the faces' own areas, the
  /// voidage of the owned and ghost cells, the work of the voidage
  /// changes.
  std::vector<double> base_volume, base_area, base_boundary_area;
  Vector              cell_voidage;
  double              voidage_work_done = 0;
  /// smooth_cell_field's ghosted field, its faces' A_f / d_f and its
  /// largest stable pseudo-step, set at its first call.
  mutable Vector              smoothing_field;
  mutable std::vector<double> smoothing_conductance;
  mutable double              smoothing_step = 0;
  /// deposit_trilinear: local cell index (owned and ghost) of each box
  /// cell (i + n_x (j + n_y k)) this rank holds, built at its first call.
  mutable std::unordered_map<unsigned int, unsigned int> box_cell;
  /// Adds the pressure flux through the particles' share (1 - eps_f) A_f
  /// of the faces to the momentum residual of the owned cells.
  void
  add_solid_pressure_flux ();
  /// The particles' share (1 - eps) A of boundary face f (0 without
  /// voidage).
  double
  solid_boundary_area (const std::size_t f) const
  {
    return has_voidage () ? base_boundary_area[f] - mesh.boundary_area[f] : 0.;
  }
  /// After a step: the impulses booked as received and cleared; the
  /// primitive variables and ghosts at the step's end.
  void
  finish_point_particle_step ();
  /// The HDF5 outputs so far (the XDMF time collection).
  std::vector<dealii::XDMFEntry> xdmf_entries;
};
} // namespace ricochet

#endif
