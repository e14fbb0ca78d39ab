#ifndef ricochet_coupling_particle_gas_coupling_h
#define ricochet_coupling_particle_gas_coupling_h

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/heat/particle_heat.h>
#include <ricochet/solid/explicit_solid.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * Two-way coupling of finite-element particles with the ALE gas (issue 15):
 * the interface maps between the particles' surfaces and the gas holes
 * around them, the transfer of loads and motion, and the subcycling.
 *
 * Geometry. Particle p sits in gas hole p (a channel with holes whose
 * centres and radii are the particles'). Every gas vertex on hole p is a
 * point of particle p's reference surface (the gas hole is a coarsening of
 * the particle's surface mesh, checked: a vertex the solid does not hold is
 * an error), found once in the reference configuration with deal.II's
 * RemotePointEvaluation; the solid and the gas are each partitioned on their
 * own.
 *
 * Motion (solid -> gas). A gas vertex at X moves by x = X + sum_p w_p(X)
 * u_p(xi_p(X)) / max(1, sum_p w_p): u_p the particle's displacement at xi_p,
 * the point where the ray from its centre through X meets the gas hole's
 * (reference) surface, and w_p 1 within the rigid zone (Rigid zone ratio x
 * radius), 0 beyond the blend zone, linear between. On the hole, x is the
 * particle's surface point itself. At the start of a gas step of size dt
 * the surface is predicted at its end, u + dt v, and the gas's stages
 * interpolate linearly between the two (CompressibleFV::advance).
 *
 * Loads (gas -> solid). The gas's step-averaged force on each hole face,
 * sum_k b_k F_k (the impulse the gas cells received), is split equally to
 * the face's vertices (the face centroid is their mean, so the moment is
 * kept) and integrated into the solid's nodes with the transpose of the
 * displacement map, f_i = sum_v N_i(xi_v) F_v: per particle the solid gets
 * exactly the force and moment the gas exerts. Load exchange `every gas
 * step` holds these nodal forces over the subcycles (momentum exchanged to
 * round-off); `every subcycle` holds each face's step-averaged normal
 * stress (the gas's sum_k b_k t_k . n_k, each stage on its own normal) and
 * its tangential (viscous) force, and re-evaluates the normal force on the
 * face's current area and normal (Nanson: the face's vertices where the
 * solid has moved them) at every subcycle.
 *
 * Time. One gas step (its CFL step), then the solid subcycles through it
 * with equal steps no larger than its own stable step.
 *
 * Touching particles (Minimum gap > 0). The gas cannot follow two surfaces
 * into contact. Where two particles' centre spheres (the particle's
 * centroid motion, its radius) come closer than the minimum gap, the gas
 * sees both shifted apart along their line of centres by the shortfall
 * (an offset o_p added to every displacement of particle p in the motion
 * map), and the cells whose centre lies in a gap narrower than the closed
 * gap (the sum of its distances to the two nearest centre spheres) are
 * closed (CompressibleFV::set_gap_source): they keep their mass, momentum
 * and energy, carry no flux and load no surface, and reopen when the gap
 * widens. The loads still go to the particles' surfaces through the
 * reference map.
 */
template <int dim> class ParticleGasCoupling
{
public:
  struct Parameters
  {
    enum class LoadExchange
    {
      every_subcycle,
      every_gas_step
    };
    LoadExchange load_exchange = LoadExchange::every_subcycle;
    /// two-way: the surfaces move the gas; one-way: only the particles'
    /// translations do (their deformation does not reach the gas).
    enum class Mode
    {
      two_way,
      one_way
    };
    Mode mode = Mode::two_way;
    /// Radii of the rigid and the blend zone of the gas mesh motion, in
    /// particle radii.
    double rigid_zone_ratio = 1.5, blend_zone_ratio = 4;
    /// Gap closure [m]: particles closer than the minimum gap are held that
    /// far apart in the gas (their gas images are shifted apart along the
    /// line of centres), and the gas cells in gaps narrower than the closed
    /// gap are closed (0: off; auto: set by fit_to_scene).
    double minimum_gap = 0, closed_gap = 0;
    bool   automatic_minimum_gap = true, automatic_closed_gap = true;
    /// The largest added-mass ratio a run may reach (added_mass_ratio()).
    double maximum_added_mass_ratio = 0.1;
    /// A developed flow before the collision [s]: the gas runs this long
    /// with the particles held in place at rest (hold_step()), then the
    /// clock restarts and they are released (release()); 0: no hold.
    double hold_time = 0;

    static void
    declare_parameters (dealii::ParameterHandler &prm);
    void
    parse_parameters (dealii::ParameterHandler &prm);
    /// Sets the gaps given as auto from the particles (0.1 and 0.6 times
    /// the smallest radius with two or more particles, else 0) and fails
    /// with ExcInputError, naming values that work, when a pair closing at
    /// its initial speeds would fold the gas between them before
    /// end_time: it would touch without gap closure, or the particles'
    /// rigid zones reach past their surfaces by more than the minimum gap.
    void
    fit_to_scene (const std::vector<ParticleDescription<dim>> &particles,
                  double                                       end_time);
  };

  /// Registers the coupling with both sides (before their setup()): the
  /// gas's vertex positions come from the particles, the solid's surface
  /// loads from the gas.
  ParticleGasCoupling (MPI_Comm                                     comm,
                       const Parameters                            &parameters,
                       const std::vector<ParticleDescription<dim>> &particles,
                       const std::vector<double>                   &densities,
                       ExplicitSolid<dim>                          &solid,
                       CompressibleFV<dim>                         &gas);

  /// Fails with ExcInputError unless the gas is a channel with one hole
  /// per particle and hole p is ball particle p (centre and radius): what a
  /// parameter file can be checked for before any work.
  static void
  check_scene (const std::vector<ParticleDescription<dim>>    &particles,
               const typename CompressibleFV<dim>::Parameters &gas);

  /// Checks the scene, builds the maps (after both setup()s). Throws
  /// ExcInputError naming what does not fit (a gas hole vertex that is not
  /// a point of its particle's surface).
  void
  setup ();

  /// One coupled step: a gas step (at most max_dt), then the solid's
  /// subcycles to the same time, equal steps of at most solid_step, each
  /// followed by after_solid_step(h) if given. Returns the step taken.
  double
  advance (double                                max_dt,
           double                                solid_step,
           const std::function<void (double h)> &after_solid_step = {});

  /// The hold before the collision (Coupling/Hold time): one gas step of
  /// at most max_dt with the particles held where they start, at rest (the
  /// holes are fixed walls; the solid does not step, a conjugate wall
  /// keeps the particles' initial temperature). Returns the step taken.
  double
  hold_step (double max_dt);

  /// Ends the hold: the gas keeps its developed state, its clock and what
  /// it integrated since the start restart at 0 (CompressibleFV::
  /// restart_clock), and the particles move from the next advance() on,
  /// from their initial state.
  void
  release ();

  /**
   * The conjugate heat exchange (Gas/Boundary hole/Wall temperature =
   * particle, after setup()): before each gas step every hole face takes
   * the mean of the particle's surface temperature at its vertices as its
   * wall temperature; after it the heat the gas conducted out through the
   * face over the step, dt sum_k b_k A_k q_k (exactly what the gas cells
   * lost), is split equally to the face's vertices and integrated into
   * the particle's nodes with the load map (its shape functions sum to 1,
   * so the particles receive that heat to round-off).
   */
  void
  couple_heat (ParticleHeat<dim> &heat);

  /// Heat given to the particles by the conjugate exchange since the start
  /// (collective).
  double
  heat_to_particles () const;

  /// Solid steps of the last coupled step.
  unsigned int
  last_subcycles () const
  {
    return n_subcycles;
  }

  /// Per particle: force (dim) and moment about the particle's current
  /// centroid (2D: 1, 3D: 3 components) that the transfer applied to the
  /// solid's nodes at the last solid step (all particles in one collective
  /// pass), and the gas's own step-averaged hole load
  /// (CompressibleFV::hole_load: face forces at the face centroids) about
  /// the same point; `states` are the solid's current particle states.
  std::vector<std::vector<double>>
  applied_loads () const;
  std::vector<double>
  gas_load (unsigned int                           particle,
            const std::vector<ParticleState<dim>> &states) const;

  /// Work the gas did on the particles as the solid books it (sum of
  /// ParticleState::external_work of the current `states`) minus the work
  /// the gas gave away through the holes (CompressibleFV::boundary_work of
  /// the holes less the heat it conducted there, boundary_heat): the
  /// energy the transfer created (collective).
  double
  transfer_energy_error (const std::vector<ParticleState<dim>> &states) const;

  /// The largest added-mass ratio rho_f c_f dt / (rho_s h_s) of the last
  /// gas step over the particles: the gas's impedance next to the holes,
  /// the gas step, the particle's density and smallest cell size (how much
  /// the gas a surface node pushes in one step weighs against the node).
  /// The explicit exchange is unstable above about 0.1-0.2 (light particles
  /// in dense gas): advance() limits the gas step to keep the ratio below
  /// Maximum added-mass ratio, and stops if a step still ends above 1.5
  /// times it.
  double
  added_mass_ratio () const
  {
    return last_added_mass_ratio;
  }
  /// The last gas step was shortened by the added-mass limit.
  bool
  step_limited_by_added_mass () const
  {
    return added_mass_limited;
  }

  /// Wall time [s] spent in the transfer (maps, loads, positions).
  double
  transfer_seconds () const
  {
    return transfer_time;
  }
  /// Of transfer_seconds(), the part spent placing the gas vertices.
  double
  position_seconds () const
  {
    return position_time;
  }
  /// Wall time [s] of the solid subcycles, contact included, transfer not.
  double
  solid_seconds () const
  {
    return solid_time;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1): the
  /// held loads, the predicted surface, the particles' last mean motion;
  /// the maps follow from the reference meshes.
  void
  checkpoint (CheckpointArchive &archive);

private:
  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  /// The gas vertex positions at time t (CompressibleFV position source).
  void
  gas_positions (double t, std::vector<double> &position);
  /// Weight of particle p's motion at the gas point x (reference
  /// positions): 1 in its rigid zone, falling linearly to 0 at the edge of
  /// its blend zone; negative outside it (x does not follow particle p).
  double
  blend_weight (const dealii::Point<dim> &x, unsigned int p) const;
  /// The solid's surface load at a solid step (ExplicitSolid surface load).
  void
  surface_load (double time, const VectorType &u, VectorType &force);
  /// The solid's local dof indices and shape values at the points a map
  /// hands to this rank, [point][cell dof], built on the map's first use.
  struct PointTable
  {
    bool                      built  = false;
    unsigned int              n_dofs = 0;
    std::vector<unsigned int> component, local_dof;
    std::vector<double>       shape;
    /// One rank: the table row of each point of the map (in the map's
    /// point order), so that evaluation and integration bypass
    /// RemotePointEvaluation's communication, which allocates its buffers
    /// at every call (empty on several ranks).
    std::vector<unsigned int> row_of_point, point_of_row;
    void
    build (const typename dealii::Utilities::MPI::RemotePointEvaluation<
               dim>::CellData       &cells,
           const ExplicitSolid<dim> &solid);
  };
  /// On one rank: builds `table` and its row_of_point for `rpe`.
  void
  make_local (const dealii::Utilities::MPI::RemotePointEvaluation<dim> &rpe,
              PointTable                                               &table);
  PointTable motion_table, load_table;
  /// The conjugate exchange (couple_heat; null: none): surface
  /// temperatures at the load map's points, heat per point, and the heat
  /// given (this rank).
  ParticleHeat<dim>                  *heat = nullptr;
  std::vector<dealii::Tensor<1, dim>> point_temperature, point_heat;
  double                              heat_given = 0;
  /// Wall temperatures of the hole faces from the particles.
  void
  set_wall_temperatures ();
  /// The heat of the gas step dt into the particles.
  void
  give_heat (double dt);
  /// RemotePointEvaluation's work vectors, kept between calls.
  std::vector<dealii::Tensor<1, dim>> evaluation_output, evaluation_buffer;
  /// Values of `field` at the points of `rpe` (its evaluate_and_process).
  void
  evaluate (const dealii::Utilities::MPI::RemotePointEvaluation<dim> &rpe,
            PointTable                                               &table,
            const VectorType                                         &field,
            std::vector<dealii::Tensor<1, dim>>                      &values);
  /// Adds sum_v N_i(xi_v) F_v into `force` (process_and_evaluate).
  void
  integrate (const std::vector<dealii::Tensor<1, dim>> &point_force,
             VectorType                                &force);
  /// The face forces of the current step on the positions `x_face_vertex`
  /// (every subcycle) or as the gas gave them, split to the face vertices.
  void
  vertex_forces (const std::vector<dealii::Tensor<1, dim>> *current);

  MPI_Comm                              comm;
  Parameters                            parameters;
  std::vector<ParticleDescription<dim>> particles;
  ExplicitSolid<dim>                   &solid;
  CompressibleFV<dim>                  &gas;

  /// Gas vertices the motion moves, with their body, weight and point on the
  /// body's surface (xi), for the motion map.
  struct MovingVertex
  {
    unsigned int vertex, particle;
    double       weight;
  };
  std::vector<MovingVertex>                          moving;
  std::vector<double>                                vertex_weight_sum;
  dealii::Utilities::MPI::RemotePointEvaluation<dim> motion_map;
  std::vector<dealii::Tensor<1, dim>>                motion_values;
  /// Per particle: the gas's offset (gap closure) and the centre of its
  /// centre sphere in the gas, from the last gas_positions call.
  std::vector<dealii::Tensor<1, dim>> gas_offset, particle_u, particle_v;
  std::vector<dealii::Point<dim>>     gas_center;
  /// Per particle: its radius (gap closure's spheres).
  std::vector<double> particle_radii;
  /// Per particle: density and smallest cell size (added-mass ratio).
  std::vector<double> particle_density, particle_cell_size;
  double              last_added_mass_ratio = 0;
  bool                added_mass_limited    = false;
  /// Fails (ExcInputError) when a particle is more than twice lighter than
  /// C_a times the gas density next to it (the body's added mass).
  void
  check_body_added_mass (double gas_density) const;
  /// The gap at x between the two nearest centre spheres in the gas.
  double
  gap (const double *x) const;

  /// Local gas boundary faces on holes (one load-map point per face
  /// vertex).
  std::vector<unsigned int>                          hole_face;
  dealii::Utilities::MPI::RemotePointEvaluation<dim> load_map;
  std::vector<dealii::Tensor<1, dim>>                load_values, point_force;
  /// Per hole face: the gas's raw area vector at the end of the step, the
  /// normal stress p and the tangential force s held over the step (every
  /// gas step: F = p A + s exactly; every subcycle: the gas's step averages
  /// of t . n and of the force across each stage's normal).
  std::vector<dealii::Tensor<1, dim>> face_area, face_shear;
  std::vector<double>                 face_pressure;
  /// Nodal forces of the held load (every gas step).
  VectorType held_force, predicted;
  bool       held_valid = false;
  /// setup() has built the maps.
  bool mapped = false;
  /// During the hold (hold_step() until release()): the gas sees the
  /// particles where they start, at rest.
  bool         held          = false;
  unsigned int n_subcycles   = 0;
  double       transfer_time = 0;
  /// Of it, the gas vertex positions (inside the gas's mesh motion).
  double position_time = 0;
  /// The solid subcycles (contact included, the transfer excluded).
  double solid_time = 0;
};
} // namespace ricochet

#endif
