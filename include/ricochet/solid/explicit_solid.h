#ifndef ricochet_solid_explicit_solid_h
#define ricochet_solid_explicit_solid_h

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/vector.h>

#include <ricochet/base/local_constraints.h>
#include <ricochet/geometry/particle_description.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/material/solid_material.h>
#include <ricochet/solid/internal_force_kernel.h>
#include <ricochet/solid/surface_load.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
template <int dim, int spacedim> class DataOut;
class XDMFEntry;
} // namespace dealii

namespace ricochet
{
class CheckpointArchive;

/// Rigid-body summary of one particle at one instant (SI units).
template <int dim> struct ParticleState
{
  double                 mass = 0;
  dealii::Point<dim>     centroid;
  dealii::Tensor<1, dim> velocity;
  /// Angular velocity I^{-1} H about the centroid (2D: z only).
  dealii::Tensor<1, 3> angular_velocity;
  /// Moment of inertia about the centroid, of the lumped FE mass.
  dealii::SymmetricTensor<2, 3> inertia;
  /// Angular momentum about the origin (2D: z only).
  dealii::Tensor<1, 3> angular_momentum;
  double               kinetic_energy = 0;
  /// Strain energy: work of the internal forces.
  double internal_energy = 0;
  /// Work taken out by contact: penalty energy plus friction work, minus
  /// the work moving walls put in.
  double contact_energy = 0;
  /// Work dissipated by friction (walls and particle pairs).
  double friction_work = 0;
  /// Work dissipated by the normal contact damping (Contact/Normal damping
  /// ratio); part of contact_energy.
  double contact_damping_work = 0;
  /// Plastic work (part of internal_energy) and the largest equivalent
  /// plastic strain at a quadrature point.
  double plastic_work       = 0;
  double max_plastic_strain = 0;
  /// Elastic strain energy of the current stress field (state function).
  double strain_energy = 0;
  /// Energy held in the contact penalty springs now.
  double contact_stored = 0;
  /// Work done on the particle by moving walls.
  double wall_work = 0;
  /// Work dissipated by mass damping (Solid/Mass damping).
  double damping_work = 0;
  /// Work done on the particle by the external surface loads (the gas).
  double external_work = 0;
  /// Kinetic energy of its deformation discarded when the particle became a
  /// rigid body (mixed fidelity, ExplicitSolid::freeze), summed over its
  /// switches.
  double discarded_energy = 0;
  /// The particle moves as a rigid body now (mixed fidelity).
  bool rigid = false;
};

/// Per particle: a sphere around its current nodes, its centroid and its
/// momentum (ExplicitSolid::bounding_spheres).
template <int dim> struct BoundingSphere
{
  /// Given: the sphere's centre (any point; near the centroid it is
  /// tight). Returned: the largest distance of a node from it.
  dealii::Point<dim> reference;
  double             radius = 0;
  /// The mass centroid and the momentum.
  dealii::Point<dim>     centroid;
  dealii::Tensor<1, dim> momentum;
};

/// What limits the explicit time step, for the start-up report.
template <int dim> struct TimeStepReport
{
  double             critical_step = 0; ///< 2 / omega_max
  double             omega_max     = 0; ///< largest element eigenfrequency
  double             safety_factor = 0;
  unsigned int       particle      = 0; ///< particle of the limiting element
  dealii::Point<dim> location;          ///< its center
  double             min_vertex_distance = 0;
  double             wave_speed          = 0;
  /// Largest frequency of a surface node on its contact penalty spring
  /// (0 without contact); omega_max^2 = omega_elements^2 + omega_penalty^2.
  double omega_penalty  = 0;
  double omega_elements = 0;
  /// Normal contact damping ratio (Contact/Normal damping ratio) the
  /// critical step includes.
  double damping_ratio = 0;

  double
  step () const
  {
    return safety_factor * critical_step;
  }
};

/**
 * All finite-element particles of a scene, moved by explicit dynamics.
 *
 * Total Lagrangian on the reference mesh; the Cauchy stress is updated with
 * the Jaumann rate (Hughes–Winget) from L = dF/dt F^{-1}; nodal forces come
 * from P = J sigma F^{-T}. Velocity Verlet (central difference) with a
 * lumped mass from Gauss–Lobatto quadrature. All particles are pieces of one
 * distributed triangulation; cell material id = particle id.
 */
template <int dim> class ExplicitSolid
{
public:
  struct Parameters
  {
    unsigned int degree        = 1;
    double       safety_factor = 0.8;
    /// Mass-proportional damping alpha [1/s]: force -alpha m v per node.
    double mass_damping = 0;
    /// Volumetric locking treatment: mean dilatation where on.
    enum class MeanDilatation
    {
      automatic, ///< on for Q1 cells of J2-plastic materials
      on,
      off
    };
    MeanDilatation mean_dilatation = MeanDilatation::automatic;
    /// Steps between updates of the time step to the deformed mesh (0:
    /// never, the step of the undeformed mesh throughout).
    unsigned int time_step_update_interval = 10;
    /// 2D only: bodies of revolution about the x axis, y = radius >= 0
    /// (set from Simulation/Two-dimensional model, not a Solid entry).
    bool axisymmetric = false;
    /// Kernel batches hold the cells of one particle each, so that a
    /// particle can leave the kernel (set where Mixed fidelity is on, not
    /// a Solid entry; off, the cells are packed in mesh order).
    bool batches_by_particle = false;

    static void
    declare_parameters (dealii::ParameterHandler &prm);
    void
    parse_parameters (dealii::ParameterHandler &prm);
  };

  /**
   * @param materials one entry per particle (the particle's material).
   */
  ExplicitSolid (MPI_Comm                                     comm,
                 const Parameters                            &parameters,
                 const std::vector<ParticleDescription<dim>> &particles,
                 const std::vector<SolidMaterial>            &materials);

  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  /**
   * Adds a load on the particles' surfaces (call before setup()): contact
   * (PenaltyContact) and gas tractions both come in through this slot
   * (SurfaceLoad says how each is booked). Loads are evaluated in the
   * order they were added.
   */
  void
  add_surface_load (std::shared_ptr<SurfaceLoad<dim>> load);

  /// Re-evaluates the traction loads (those the solid books: not contact)
  /// at the current time and state and
  /// makes it the force of the current step, f^n (e.g. when the gas has
  /// taken a step): the next step's first half kick then applies the new
  /// load, so that a load held over several steps gives exactly its
  /// impulse. Collective.
  void
  refresh_surface_load ();

  /// The traction loads' nodal forces of the last step (condensed, owned
  /// entries).
  const VectorType &
  external_forces () const
  {
    return external_force;
  }

  /**
   * Per particle, the resultant of a nodal force vector laid out like the
   * displacement: the force (dim components), then its moment about the
   * particle's current centroid (2D: 1 component, 3D: 3), the nodes at
   * their current positions (collective).
   */
  std::vector<std::vector<double>>
  load_resultants (const VectorType &nodal_force) const;

  /// Per particle, the mass-weighted mean displacement and velocity of its
  /// nodes (the centroid's motion; collective, one pass over the nodes).
  void
  mean_motion (std::vector<dealii::Tensor<1, dim>> &displacement,
               std::vector<dealii::Tensor<1, dim>> &velocity) const;

  /// Mesh, dofs, lumped mass, flat kernel data; velocities from the
  /// particles' rigid motion.
  void
  setup ();

  /// Overwrites the velocity with a field (for tests and special studies).
  void
  set_velocity (const dealii::Function<dim> &velocity);

  /// The stable step from the largest element eigenfrequency.
  TimeStepReport<dim>
  compute_time_step () const;

  /**
   * The critical step 2/omega_max of the current, deformed mesh (collective;
   * call compute_time_step first). The element part scales the exact
   * element eigenfrequency found by compute_time_step with the largest
   * p-wave rate degree c / h over all cells, h the smallest current vertex
   * distance: a cell compressed to half its size halves the step. The
   * penalty part is unchanged (its stiffness uses reference areas).
   */
  double
  current_critical_step () const;

  /// One velocity-Verlet step of size dt. Throws ExcSolverFailure when an
  /// element inverts or a value becomes NaN.
  void
  step (double dt);

  /// The next step() also stores det F at every quadrature point, which
  /// the strain energy of particle_states() uses (current volumes). Call it
  /// before the steps whose states are evaluated: the store costs about
  /// 10 % of the 3D kernel when done every step.
  void
  record_deformation_next_step ()
  {
    record_point_det = true;
  }

  /// Per-particle rigid-body state and energies (collective).
  std::vector<ParticleState<dim>>
  particle_states () const;

  /// Writes displacement, velocity, stress, von Mises stress and
  /// particle id, and what `add_fields` adds (fields of other modules on
  /// this mesh: the temperature): with `vtu` as VTU/PVTU pieces, returning
  /// the name of the .pvtu record (else empty); with `xdmf` given, as one
  /// parallel HDF5 file solid_NNNN.h5 (issue 35 item 4), its entry added
  /// to `xdmf` and solid.xdmf rewritten (collective).
  std::string
  write_fields (
      const std::string                                       &directory,
      unsigned int                                             index,
      const std::function<void (dealii::DataOut<dim, dim> &)> &add_fields = {},
      bool                                                     vtu = true,
      std::vector<dealii::XDMFEntry> *xdmf = nullptr) const;

  /// Largest von Mises stress over all quadrature points (collective).
  double
  max_von_mises_stress () const;

  double
  time () const
  {
    return current_time;
  }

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

  /// What each particle's contact zone received (setup ()).
  const std::vector<LocalRefinement> &
  local_levels () const
  {
    return local_levels_used;
  }

  dealii::types::global_dof_index
  n_dofs () const
  {
    return dof_handler.n_dofs ();
  }

  unsigned int
  n_particles () const
  {
    return particles.size ();
  }

  const dealii::parallel::distributed::Triangulation<dim> &
  get_triangulation () const
  {
    return triangulation;
  }

  const dealii::DoFHandler<dim> &
  get_dof_handler () const
  {
    return dof_handler;
  }

  const dealii::Mapping<dim> &
  get_mapping () const
  {
    return mapping;
  }

  const dealii::LinearAlgebra::distributed::Vector<double> &
  displacement () const
  {
    return u;
  }

  const dealii::LinearAlgebra::distributed::Vector<double> &
  velocity () const
  {
    return v;
  }

  /// The flat element data the kernel runs on (for tests and benchmarks).
  const kernel::ElementData &
  element_data () const
  {
    return elements;
  }

  /// Cells behind each kernel lane (end() for padding lanes).
  const std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> &
  lane_cells () const
  {
    return batch_cells;
  }

  /// Stress at quadrature points, layout [batch][q][component][lane].
  const std::vector<double> &
  quadrature_stress () const
  {
    return stress;
  }

  /// Equivalent plastic strain at the quadrature points, [batch][q][lane]
  /// (empty when no material is plastic).
  const std::vector<double> &
  quadrature_plastic_strain () const
  {
    return plastic_strain;
  }

  /// Plastic work of each cell so far, [batch][lane] (empty when no
  /// material is plastic).
  const std::vector<double> &
  cell_plastic_work () const
  {
    return plastic_work;
  }

  /// A nodal load laid out like u, added into on owned and ghost entries
  /// (e.g. contact's friction heat): condensed onto the constrained
  /// space and summed over the ranks (collective).
  void
  sum_nodal_load (VectorType &vector) const
  {
    condense (vector);
    vector.compress (dealii::VectorOperation::add);
  }

  /// Thermal softening (ParticleHeat): from now on the flow curve of the
  /// cell behind each lane is multiplied by factor[batch * simd_width +
  /// lane], and the cached flow stresses follow. Empty: no softening.
  void
  set_thermal_softening (const std::vector<double> &factor);

  /// Cost split of the last steps, for the benchmark.
  double
  kernel_seconds () const
  {
    return kernel_time;
  }

  /// Time spent in the loads that book their own energy (contact search
  /// and forces: walls and particle pairs).
  double
  contact_seconds () const
  {
    return contact_time;
  }

  /// Number of boundary faces of all particles (collective).
  unsigned int
  n_boundary_faces () const;

  /// Per particle: the largest distance of its current nodes from
  /// spheres[p].reference, its centroid and its momentum (collective, one
  /// pass over the owned nodes of finite-element bodies; a rigid body's
  /// follow from its motion; allocates nothing once `spheres` has its size;
  /// a new entry's reference is the origin).
  void
  bounding_spheres (std::vector<BoundingSphere<dim>> &spheres) const;

  /**
   * Mixed fidelity (issue 33 item 4; MixedFidelity): particle p moves as a
   * rigid body from now on. Its nodes take the rigid velocity field of
   * `state` (particle_states () of now), which keeps the momentum and the
   * angular momentum about the centroid exactly (the lumped inertia
   * projection); the kinetic energy of the deformation is discarded and
   * booked (ParticleState::discarded_energy). Its current shape, stresses
   * and plastic state are kept; its cells leave the kernel. Free flight
   * only: nothing may touch it. Needs Parameters::batches_by_particle.
   * Collective.
   */
  void
  freeze (unsigned int p, const ParticleState<dim> &state);

  /**
   * Particle p is a finite-element body again, at its rigid motion's
   * current state: its nodes are already there, its kept stresses are
   * turned with the body (sigma <- R sigma R^T, R the rotation since
   * freeze), and its internal forces at this state become the step's f^n
   * so that velocity Verlet goes on as if it had never stopped.
   * Collective.
   */
  void
  thaw (unsigned int p);

  bool
  is_rigid (unsigned int p) const
  {
    return !bodies.empty () && bodies[p].rigid;
  }

  /// Per particle: extent (max - min) of its current node positions along
  /// each axis, [particle][axis] (collective). After a head-on collision
  /// along x, 2R - extent_x is the permanent flattening.
  std::vector<dealii::Tensor<1, dim>>
  particle_extents () const;

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  void
  setup_reference_geometry ();
  void
  setup_kernel_data ();
  void
  setup_mass ();
  /// Lumped mass of the cell the nodal (Gauss–Lobatto) values were reinit
  /// on, per cell dof.
  void
  lumped_cell_mass (const dealii::FEValues<dim> &nodal_values,
                    double                       density,
                    dealii::Vector<double>      &cell_mass) const;
  void
  setup_node_tables ();
  void
  setup_surface_points ();
  void
  distribute_constraints (VectorType &vector) const
  {
    local_constraints.distribute (vector);
  }
  void
  condense (VectorType &vector) const
  {
    local_constraints.condense (vector);
  }
  void
  report_failure (double min_det) const;
  /// Moves the rigid bodies by dt (free flight) and writes their owned
  /// nodes' u and v.
  void
  move_rigid_bodies (double dt);
  /// u and v of particle p's owned nodes from its rigid body.
  void
  set_rigid_field (unsigned int p);

  MPI_Comm                                          comm;
  Parameters                                        parameters;
  std::vector<ParticleDescription<dim>>             particles;
  std::vector<SolidMaterial>                        materials;
  dealii::parallel::distributed::Triangulation<dim> triangulation;
  std::vector<LocalRefinement>                      local_levels_used;
  dealii::FESystem<dim>                             fe;
  // Reference geometry of degree p from the manifolds, cached once.
  dealii::MappingQCache<dim>        mapping;
  dealii::DoFHandler<dim>           dof_handler;
  dealii::IndexSet                  owned_dofs;
  dealii::AffineConstraints<double> constraints;

  VectorType u, v, force, mass, inverse_mass;
  /// Reference support-point positions, laid out like u.
  VectorType reference_position;
  /// Lumped spring stiffness of the surface nodes, laid out like u (the
  /// spring load's, SurfaceLoad::add_spring_stiffness).
  VectorType penalty_stiffness;

  /// The surface loads (add_surface_load), and whether any is a traction
  /// the solid books (gets external_force) or has penalty springs.
  std::vector<std::shared_ptr<SurfaceLoad<dim>>> surface_loads;
  bool                                           has_tractions = false;
  bool                                           has_springs   = false;

  /// The hanging-node constraints on the vectors' local storage.
  LocalConstraints local_constraints;

  kernel::ElementData elements;
  std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator>
                      batch_cells;
  std::vector<double> stress;
  /// [batch][q][lane]: equivalent plastic strain and flow stress (empty
  /// when all elastic).
  std::vector<double> plastic_strain, flow_stress;
  /// [batch][lane]: plastic work of each cell.
  std::vector<double> plastic_work;
  /// [batch][lane]: factor on the flow curves (set_thermal_softening;
  /// empty: 1).
  std::vector<double> thermal_softening;
  /// The kernel's view of the plastic state.
  kernel::PlasticState
  plastic_state ()
  {
    return kernel::PlasticState{
        plastic_strain.data (),
        flow_stress.data (),
        plastic_work.data (),
        thermal_softening.empty () ? nullptr : thermal_softening.data ()};
  }
  std::vector<double> min_det_per_lane;
  /// [batch][q][lane]: det F at the last step that recorded it (current
  /// volumes; 1 before the first).
  std::vector<double> point_det;
  bool                record_point_det = false;

  // Owned nodes: local index of each component, reference position, particle.
  std::vector<std::array<unsigned int, dim>> node_dofs;
  std::vector<dealii::Point<dim>>            node_position;
  std::vector<unsigned int>                  node_particle;

  // Owned local dof ranges [begin, end) belonging to one particle.
  struct DofRun
  {
    unsigned int begin, end, particle;
  };
  std::vector<DofRun> dof_runs;
  /// Books 0.5 dt f_ext . v over the run's dofs (velocity Verlet's share
  /// of the external load's work in one half step).
  void
  add_external_work (const DofRun &run, double dt);
  /// external_force = the traction loads at `state` (condensed, summed).
  void
  evaluate_tractions (const typename SurfaceLoad<dim>::State &state);

  // Work of the internal forces, accumulated on this rank per particle.
  std::vector<double> internal_energy_local;
  /// Per particle: work dissipated by mass damping (this rank).
  std::vector<double> damping_work_local;
  /// Traction loads: their nodal forces of the last step and their work
  /// per particle (this rank).
  VectorType          external_force;
  std::vector<double> external_work_local;

  double        current_time = 0;
  unsigned long step_count   = 0;
  double        kernel_time  = 0;
  /// From compute_time_step: omega of the elements per unit of the largest
  /// p-wave rate degree c / h, and the penalty part of omega^2.
  mutable double omega_per_wave_rate  = 0;
  mutable double omega_penalty_square = 0;
  /// Largest degree c / h over the locally owned cells, h the smallest
  /// vertex distance at the current displacement.
  double
  largest_wave_rate () const;
  /// The largest damping ratio of the surface loads' springs.
  double
  contact_damping_ratio () const;
  /// Critical step with the contact damper (compute_time_step).
  double
         damped_critical_step (double omega_max, double omega_penalty) const;
  double contact_time = 0;

  /// Mixed fidelity: a particle moving as a rigid body (freeze, thaw).
  struct RigidBody
  {
    bool                   rigid = false;
    dealii::Point<dim>     centre;
    dealii::Tensor<1, dim> velocity;
    /// Angular momentum about the centre, angular velocity (world; 2D: z
    /// only), principal moments of the lumped inertia and the principal
    /// axes now and at freeze (world from body, 3D).
    dealii::Tensor<1, 3> momentum, angular_velocity, principal_inertia;
    dealii::Tensor<2, 3> axes, axes_at_freeze;
    /// 2D: angle turned since freeze.
    double angle = 0;
    /// Mass, and the largest distance of a node from the centre (the
    /// shape is fixed while rigid).
    double mass = 0, radius = 0;
    /// Rotation since freeze.
    dealii::Tensor<2, dim> rotation;
  };
  std::vector<RigidBody> bodies;
  bool                   any_rigid = false;
  /// Per particle: kinetic energy discarded at its freezes (the same on
  /// every rank).
  std::vector<double> discarded_energy;
  /// Per particle: its owned nodes (indices into node_dofs) and its kernel
  /// batches.
  std::vector<std::vector<unsigned int>> particle_nodes, particle_batches;
  /// Node positions relative to the centre at freeze, laid out like u
  /// (owned entries of rigid particles).
  VectorType shape_at_freeze;
  /// Scratch of bounding_spheres: per particle the largest squared
  /// distance and [sum m x, sum m v, sum m].
  mutable std::vector<double> sphere_radii, sphere_sums;
};
} // namespace ricochet

#endif
