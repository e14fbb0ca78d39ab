#ifndef ricochet_heat_particle_heat_h
#define ricochet_heat_particle_heat_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <ricochet/base/local_constraints.h>
#include <ricochet/contact/penalty_contact.h>
#include <ricochet/material/solid_material.h>
#include <ricochet/solid/explicit_solid.h>

#include <array>
#include <vector>

namespace ricochet
{
class CheckpointArchive;

/**
 * The temperature of the finite-element particles (issue 34 item 4): a
 * scalar FE_Q field of the solid's degree on the solid's mesh, advanced by
 * explicit conduction with a lumped heat capacity,
 *
 *   C dT/dt = -K T + q_plastic + q_surface,
 *
 * C_i = rho c int N_i dV (nodal Gauss–Lobatto rule), K_ij = int k grad N_i
 * . grad N_j dV, both on the reference configuration (total Lagrangian:
 * conduction in the deformed body differs by the strain, and over a
 * collision's microseconds heat diffuses a few micrometres). Sources: the
 * Taylor–Quinney fraction beta of each cell's plastic work (laid on the
 * cell's nodes in proportion to their lumped volumes, so that a uniform
 * heating gives a uniform temperature), and at a fixed-temperature surface
 * the heat that holds it there. With Johnson–Cook softening each plastic
 * cell's flow curve is scaled at its mean temperature
 * (ExplicitSolid::set_thermal_softening).
 *
 * The solid's step is far shorter than the conduction's stable step
 * (steel, 10 µm cells: ~2 ns against ~1 µs), so the heat is updated every
 * 'Update interval' solid steps or when a conduction step is due, taking
 * as many equal forward-Euler steps as the stable step asks for over the
 * time since the last update. Conduction conserves the heat content to
 * round-off (the rows of K sum to zero), so heat content = plastic heat +
 * surface heat is a round-off check (heat_balance_error).
 */
template <int dim> class ParticleHeat
{
public:
  using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

  struct Parameters
  {
    bool   enabled             = false;
    double initial_temperature = 293.15;
    enum class Surface
    {
      insulated,
      fixed_temperature
    };
    Surface      surface             = Surface::insulated;
    double       surface_temperature = 293.15;
    double       safety_factor       = 0.5;
    unsigned int update_interval     = 10;

    static void
    declare_parameters (dealii::ParameterHandler &prm);
    void
    parse_parameters (dealii::ParameterHandler &prm);
  };

  /// One particle's heat at one instant.
  struct ParticleTemperature
  {
    /// sum C_i (T_i - T_0) [J] and the capacity sum C_i [J/K].
    double heat = 0, capacity = 0;
    /// Capacity-weighted mean, smallest and largest nodal temperature [K].
    double mean = 0, min = 0, max = 0;
    /// Heat from plastic work, from friction at contacts, through a
    /// surface held at a temperature, and from the gas (into the body).
    double plastic_heat = 0, friction_heat = 0, surface_heat = 0, gas_heat = 0;
  };

  /// The materials are the solid's (one per particle), `degree` its
  /// finite-element degree.
  ParticleHeat (MPI_Comm                          comm,
                const Parameters                 &parameters,
                const std::vector<SolidMaterial> &materials,
                ExplicitSolid<dim>               &solid,
                unsigned int                      degree,
                bool                              axisymmetric);

  /// After the solid's setup(): dofs, capacity, conduction matrices, the
  /// stable step, the initial temperature.
  void
  setup ();

  /// Heat that other modules put into the particles' nodes.
  enum class Source
  {
    friction, ///< the contact's friction heat
    gas       ///< the gas's wall heat flux (the conjugate exchange)
  };

  /// After setup(): the contact's friction heat becomes a source (split
  /// between two particles by their effusivities sqrt(k rho c), at walls
  /// all into the particle).
  void
  take_friction_heat (PenaltyContact<dim> &contact);

  /// After setup(): the vector a source adds its nodal heat [J] into, laid
  /// out like the solid's displacement (the x entries of the nodes; owned
  /// and ghost entries, not condensed). The next update() takes it in.
  VectorType &
  nodal_heat (const Source source)
  {
    return inputs[static_cast<unsigned int> (source)];
  }

  /// The temperature laid out like the solid's displacement (x entries,
  /// ghosts current; as of the last update()): for maps built on the
  /// solid's field (the coupling's).
  const VectorType &
  surface_temperature () const
  {
    return solid_layout_temperature;
  }

  /// After every solid step: updates the heat when due.
  void
  after_step ();

  /// Brings the temperature to the solid's time (collective).
  void
  update ();

  /// The stable conduction step 2 safety / lambda, lambda the Gershgorin
  /// bound of the largest eigenvalue of C^{-1} K (infinite without
  /// conduction).
  double
  stable_step () const
  {
    return conduction_step;
  }

  unsigned long
  n_conduction_steps () const
  {
    return conduction_steps;
  }

  /// Wall time spent in update() on this rank [s] (sources, conduction,
  /// softening): the heat's share of the step.
  double
  wall_seconds () const
  {
    return wall_time;
  }

  /// Per particle, at the last update (collective).
  std::vector<ParticleTemperature>
  particle_temperatures () const;

  /// Nodal temperature [K] (ghosts current; collective).
  const VectorType &
  temperature () const;

  const dealii::DoFHandler<dim> &
  get_dof_handler () const
  {
    return dof_handler;
  }

  /// Writes or reads the state a restart needs (issue 35 item 1).
  void
  checkpoint (CheckpointArchive &archive);

private:
  /// Adds the plastic heat since the last update to the temperature.
  void
  add_plastic_heat ();
  /// Adds the heat the sources put into `inputs` since the last update.
  void
  add_nodal_heat ();
  /// n forward-Euler conduction steps of size h.
  void
  conduct (double h);
  /// y[d_i] += scale sum_j K_c,ij x[d_j] over the owned cells (local
  /// storage; |K_c,ij| where `absolute`).
  void
  add_cell_products (const double *x,
                     double       *y,
                     double        scale,
                     bool          absolute) const;
  /// The u-layout inputs and temperature, and their map to T (setup()).
  void
  setup_solid_layout ();
  void
  update_solid_layout_temperature ();
  /// Thermal softening of the plastic cells at their mean temperature.
  void
  update_softening ();

  MPI_Comm                          comm;
  Parameters                        parameters;
  std::vector<SolidMaterial>        materials;
  ExplicitSolid<dim>               &solid;
  bool                              axisymmetric;
  dealii::FE_Q<dim>                 fe;
  dealii::DoFHandler<dim>           dof_handler;
  dealii::AffineConstraints<double> constraints;
  LocalConstraints                  local_constraints;

  /// T: the rise over Initial temperature (its heat content sum C_i T_i
  /// then carries the round-off of the rise); `absolute` the temperature
  /// for output.
  VectorType         T, work, capacity;
  mutable VectorType absolute;
  /// 1 / C_i at owned unconstrained entries, else 0.
  std::vector<double> inverse_capacity;

  /// Locally owned cells, flat: [cell][node] local dof index, [cell][node]
  /// node's share of the cell's lumped volume, [cell][i][j] conduction
  /// matrix, [cell] particle.
  unsigned int              nodes_per_cell = 0;
  std::vector<unsigned int> cell_dofs;
  std::vector<double>       cell_share, cell_conduction;
  std::vector<unsigned int> cell_particle;
  /// [batch][lane] of the solid's kernel: the cell (index above) or -1,
  /// and its plastic work at the last update.
  std::vector<int>    lane_cell;
  std::vector<double> lane_work;
  /// [batch][lane]: softening factors handed to the solid.
  std::vector<double> lane_softening;
  bool                any_softening  = false;
  bool                any_conduction = false;
  /// Owned entries: the particle, and whether the entry is a surface node
  /// held at the surface temperature.
  std::vector<int>          owned_particle;
  std::vector<unsigned int> surface_entries;

  double        conduction_step  = 0;
  double        heat_time        = 0;
  double        wall_time        = 0;
  unsigned int  steps_since      = 0;
  unsigned long conduction_steps = 0;
  /// Per Source: the heat it gathered, laid out like u (x entries); the
  /// temperature in that layout; and the owned pairs (entry of u's
  /// layout, entry of T) of the same nodes.
  std::array<VectorType, 2>                          inputs;
  VectorType                                         solid_layout_temperature;
  std::vector<std::pair<unsigned int, unsigned int>> solid_to_heat;
  /// Per particle, this rank's share; per Source in source_heat_local.
  std::vector<double>                plastic_heat_local, surface_heat_local;
  std::array<std::vector<double>, 2> source_heat_local;
};
} // namespace ricochet

#endif
