#ifndef ricochet_fluid_gas_parameters_h
#define ricochet_fluid_gas_parameters_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <ricochet/fluid/fv_kernel.h>
#include <ricochet/fluid/gas_rezone.h>
#include <ricochet/fluid/mesh_motion.h>

#include <map>
#include <string>
#include <vector>

namespace ricochet
{
/**
 * The entries of subsection Gas (issue 4 and after): the gas model, its
 * discretisation, the domain, the initial state, the boundary conditions,
 * turbulence and the mesh motion. CompressibleFV builds and steps the gas
 * they describe; declare_parameters and parse_parameters are the only
 * places these entries are named.
 */
template <int dim> struct GasParameters
{
  double          gamma               = 1.4;
  double          gas_constant        = 287.05;
  euler::FluxType flux                = euler::FluxType::hllc;
  double          shock_switch_ratio  = 0;
  bool            low_mach_correction = false;
  unsigned int    shock_switch_layers = 0;
  unsigned int    order               = 2;
  fv::Limiter     limiter             = fv::Limiter::characteristic;
  unsigned int    runge_kutta         = 3;
  double          cfl                 = 0.5;
  /// Order 2: retries of a step that lost positivity with
  /// its troubled cells at first order (0: stop at once).
  unsigned int positivity_retries = 3;
  /// 2D: the mesh is the meridian plane of an axisymmetric flow (x the
  /// axis, y = r >= 0; Simulation/Two-dimensional model, set by the
  /// scene, not a Gas entry): ring volumes and areas, the hoop pressure
  /// source; the faces on the axis must be a symmetry boundary.
  bool axisymmetric = false;
  /// A plate with a circular hole (2D) instead of a plain channel.
  bool plate_with_hole = false;
  /// A Gmsh .msh mesh instead (physical ids of its boundary lines /
  /// surfaces -> boundary slots through boundary_ids).
  bool                                 gmsh = false;
  std::string                          mesh_file;
  std::map<unsigned int, unsigned int> boundary_ids;
  /// The ids named 'hole' in the order given: with Hole centers =
  /// particles, hole h (around particle h) is the id hole_ids[h].
  std::vector<unsigned int> hole_ids;
  dealii::Point<dim>        hole_center;
  /// A channel/box with holes at block centres, one radius per hole.
  bool channel_with_holes = false;
  /// Hole centers = particles: the coupled scene puts one hole at each
  /// particle (its centre and radius) before setup.
  bool                            holes_from_particles = false;
  std::vector<dealii::Point<dim>> hole_centers;
  std::vector<double>             hole_radii;
  double                          block_size = 0;
  /// Channel with holes, 'Box margins' given: whole blocks beyond the
  /// holes' blocks on each side (left, right, bottom, top, front, back);
  /// place_box_around_holes() then sets lower and upper.
  std::vector<unsigned int> box_margins;
  /// Lower and upper corner from the hole centres, the block size and
  /// the box margins (no-op without margins); called once the hole
  /// centres are known (at parse time, or by a coupled scene after it
  /// placed the holes at the particles).
  void
  place_box_around_holes ();
  /// Channel with holes: radial growth of the O-grid cells (1: uniform).
  double       hole_grading      = 1;
  unsigned int global_refinement = 3;
  /// Channel or box [lower, upper] with subdivisions per direction.
  dealii::Point<dim>        lower, upper;
  std::vector<unsigned int> subdivisions;
  /// Initial primitive state: expressions in x, y (, z).
  std::string density, velocity, pressure;
  /// Per boundary slot (left, right, bottom, top, front, back, hole).
  std::vector<fv::BoundaryCondition> boundaries;
  /// Navier–Stokes: viscosity law, mu_ref (0: Euler), Sutherland's
  /// reference temperature and constant, Prandtl number.
  fv::ViscosityLaw viscosity_law = fv::ViscosityLaw::constant;
  double           viscosity = 0, reference_temperature = 273.15,
         sutherland_constant = 110.4, prandtl = 0.72;
  /// k–epsilon turbulence (subsection Gas/Turbulence; active: Model =
  /// k-epsilon): the model's constants, and the initial k = 3/2 (I
  /// max(|u|, U_ref))^2, epsilon = C_mu^(3/4) k^(3/2) / l.
  fv::Turbulence turbulence;
  double         initial_intensity = 0.01, initial_length = 1e-3,
         initial_reference_speed = 1;
  /// Body acceleration g [m/s^2] (Gas/Body acceleration).
  dealii::Tensor<1, dim> body_acceleration;
  /// Boundary slots whose force and moment go to the time series, and
  /// the moment's reference point (the hole's centre for the hole).
  std::vector<unsigned int> force_slots;
  dealii::Point<dim>        moment_point;
  /// Prescribed motion of the mesh (subsection Gas/Mesh motion).
  GasMeshMotion<dim> motion;
  /// The rezone of the moving mesh (subsection Gas/Rezone).
  typename GasRezone<dim>::Parameters rezone;
  /// Gas/Partition: the cost of a moving cell relative to a fixed one, and
  /// the weighted imbalance above which the mesh is split by weight.
  double moving_cell_weight  = 1.3;
  double imbalance_threshold = 1.05;

  static void
  declare_parameters (dealii::ParameterHandler &prm);
  /// Reads subsection Gas; with `axisymmetric` set before, also checks it
  /// (check_axisymmetric).
  void
  parse_parameters (dealii::ParameterHandler &prm);
  /// Axisymmetric: refuses what the mode does not cover (3D, a
  /// plate with a hole, a box below the axis) before any work
  /// (ExcInputError).
  void
  check_axisymmetric () const;
};
} // namespace ricochet

#endif
