#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/fv_geometry.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/fluid/k_epsilon_kernel.h>
#include <ricochet/fluid/laplacian_mesh_motion.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

namespace
{

// Cell blocks of `block` values on the cells' partitioner: owned indices
// [begin, end) * block, ghosts the blocks of the ghost cells.
std::shared_ptr<const Utilities::MPI::Partitioner>
blocked (const Utilities::MPI::Partitioner &cells,
         const unsigned int                 block,
         MPI_Comm                           comm)
{
  const auto range = cells.local_range ();
  IndexSet   owned (cells.size () * block), ghosts (cells.size () * block);
  owned.add_range (range.first * block, range.second * block);
  for (const auto g : cells.ghost_indices ())
    ghosts.add_range (g * block, (g + 1) * block);
  return std::make_shared<Utilities::MPI::Partitioner> (owned, ghosts, comm);
}
} // namespace

// Index = our boundary slot; deal.II boundary ids are mapped to it.
template <int dim>
const std::vector<std::string> &
CompressibleFV<dim>::boundary_names ()
{
  static const std::vector<std::string> names{
      "left", "right", "bottom", "top", "front", "back", "hole"};
  return names;
}

template <int dim>
void
CompressibleFV<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Gas");
  prm.declare_entry ("Ratio of specific heats",
                     "1.4",
                     Patterns::Double (),
                     "gamma = c_p / c_v of the ideal gas, > 1.");
  prm.declare_entry ("Specific gas constant",
                     "287.05",
                     Patterns::Double (),
                     "R [J/(kg K)], > 0: T = p / (rho R).");
  prm.declare_entry ("Flux",
                     "hllc",
                     Patterns::Selection ("hllc|hlle|rusanov"),
                     "Approximate Riemann solver at the faces. hllc resolves "
                     "contacts and shear; alone it can form a carbuncle at "
                     "strong bow shocks aligned with the mesh (an asymmetric "
                     "shock too far from a blunt body: Mach 3 cylinder), "
                     "which the 'Shock switch pressure ratio' (default 2) "
                     "prevents. hlle smears contacts; rusanov is the most "
                     "diffusive.");
  prm.declare_entry (
      "Shock switch pressure ratio",
      "2",
      Patterns::Double (0),
      "With Flux = hllc: the faces of cells whose neighbours' pressures "
      "differ by this factor s or more use HLLE (blended in linearly from "
      "the ratio 1 + (s - 1)/2), which prevents the carbuncle of HLLC at "
      "strong shocks (an asymmetric bow shock too far from a blunt body; 2 "
      "removes it at the Mach 3 cylinder) and keeps HLLC's sharp contacts "
      "and shear layers elsewhere. Below 1: HLLC everywhere.");
  prm.declare_entry (
      "Shock switch layers",
      "1",
      Patterns::Integer (0, 3),
      "With the shock switch: HLLE is also blended in this many cell "
      "layers beyond the cells it flags (each layer: a cell takes the "
      "largest weight of its neighbours). At Mach 20 the carbuncle grows "
      "in the layer just behind the flagged cells: 0 leaves a blunt "
      "body's shock layer 8.5 % asymmetric, 1 symmetric to 2e-6.");
  prm.declare_entry (
      "Low Mach correction",
      "false",
      Patterns::Bool (),
      "Order 2: the jump between the two reconstructed face velocities is "
      "scaled by z = min(1, max(M_L, M_R)), the face's Mach number "
      "(Thornber, Mosedale, Drikakis, Youngs, Williams 2008, J. Comput. "
      "Phys. 227: 4873). Upwind fluxes dissipate like O(1/M) too much in "
      "low-Mach flow (the pressure jumps they keep scale with M, not M^2), "
      "which acts as extra viscosity: a sphere at M = 0.3, Re = 300 takes "
      "a drag too high. Unchanged at and above Mach 1 (shocks). Turn it on "
      "for subsonic viscous flow (drag, wakes, boundary layers).");
  GasMeshMotion<dim>::declare_parameters (prm);
  prm.declare_entry ("Order",
                     "2",
                     Patterns::Integer (1, 2),
                     "1: piecewise constant; 2: MUSCL with limited "
                     "least-squares gradients of rho, u, p.");
  prm.declare_entry (
      "Limiter",
      "characteristic",
      Patterns::Selection (
          "barth-jespersen|venkatakrishnan|minmod|characteristic|none"),
      "Gradient limiter of the second-order reconstruction. "
      "characteristic: per face, in the wave strengths along the face "
      "normal (two acoustic waves, entropy, shear): MC on the acoustic "
      "waves, superbee on the entropy and shear waves at captured "
      "contacts and slip lines, which keeps them sharp (Barth–Jespersen "
      "at the cells of open boundaries, and everywhere with 'Low Mach "
      "correction', which per-wave limiting does not suit).");
  prm.declare_entry ("Runge-Kutta stages",
                     "3",
                     Patterns::Integer (2, 3),
                     "SSP Runge–Kutta of 2 or 3 stages (Shu & Osher).");
  prm.declare_entry (
      "Positivity retries",
      "3",
      Patterns::Integer (0, 20),
      "Order 2: a step whose update leaves a cell with "
      "density or pressure <= 0 is taken again with the troubled cells and "
      "their neighbours reconstructed at first order (which is positive), "
      "up to this many times, each time adding the cells that failed; then "
      "the run stops with the failure report. 0: stop at once. Steps and "
      "cells retried are reported (summary: first_order_retries, "
      "first_order_cells).");
  prm.declare_entry ("CFL number",
                     "0.5",
                     Patterns::Double (),
                     "dt = CFL * min_i V_i / sum_f |lambda_f| A_f, in (0, 1].");
  prm.declare_entry (
      "Domain",
      "channel",
      Patterns::Selection ("channel|plate with hole|channel with holes|gmsh"),
      "channel: the box [Lower corner, Upper corner] with "
      "Subdivisions. plate with hole: the same box with a "
      "circular (2D) hole of radius 'Hole radius' at 'Hole "
      "center' (deal.II's plate_with_a_hole: a square of half "
      "width 2 radii around the hole, padded to the box), "
      "refined 'Global refinement' times; its boundary "
      "condition is 'Boundary hole'. channel with holes: "
      "the box tiled by cubic blocks of edge 'Block size', "
      "circular (2D) / spherical (3D) holes of 'Hole "
      "radius' at 'Hole centers' (block centres), each "
      "block with a hole an O-grid of 2 dim cells, refined "
      "'Global refinement' times on the curved surfaces; "
      "every hole's force is reported (force_hole1_x, ...). "
      "gmsh: the quad/hex mesh "
      "of 'Mesh file' (any number of holes; refined 'Global "
      "refinement' times with straight faces), its boundary "
      "ids mapped to the boundary names by 'Boundary ids'.");
  prm.declare_entry ("Mesh file",
                     "",
                     Patterns::Anything (),
                     "Gmsh .msh file (format 2.2 or 4) of Domain = gmsh; the "
                     "physical ids of its boundary lines (2D) / surfaces "
                     "(3D) are deal.II boundary ids.");
  prm.declare_entry ("Boundary ids",
                     "left: 0; right: 1; bottom: 2; top: 3; front: 4; back: "
                     "5; hole: 6",
                     Patterns::Anything (),
                     "Domain = gmsh: which boundary ids (Gmsh physical ids) "
                     "form each boundary name, 'name: id, id; name: id'. "
                     "Every boundary face's id must be listed; several ids "
                     "may share a name (e.g. all holes). With Hole centers "
                     "= particles (a coupled scene), the ids under hole "
                     "are the particles' holes in order: the first id is "
                     "the surface of particle 0, the next of particle 1, "
                     "...");
  prm.declare_entry ("Hole centers",
                     "0, 0, 0",
                     Patterns::Anything (),
                     "[m]: one point (plate with hole) or several separated "
                     "by ';' (channel with holes), e.g. '-2e-3, 0; 2e-3, 0'. "
                     "particles (a coupled channel with holes or gmsh "
                     "domain): one hole at each particle, of its radius "
                     "(Hole radius is then not used); with gmsh the mesh "
                     "file holds the holes (Boundary ids) and their "
                     "surfaces are refined on the particles' spheres.");
  prm.declare_entry ("Block size",
                     "0",
                     Patterns::Double (0),
                     "Channel with holes: edge of the cubic blocks [m]; 0: "
                     "four hole radii.");
  prm.declare_entry (
      "Box margins",
      "",
      Patterns::Anything (),
      "Channel with holes: build the box around the holes instead of "
      "giving its corners: whole blocks beyond the blocks of the holes on "
      "each side, 'left, right, bottom, top' (2D) or 'left, right, bottom, "
      "top, front, back' (3D), e.g. '1, 3, 1, 1' (with Hole centers = "
      "particles: a box around the particles). Empty: Lower corner and "
      "Upper corner give the box; with margins they must keep their "
      "defaults.");
  prm.declare_entry ("Hole grading",
                     "1",
                     Patterns::Double (1),
                     "Channel with holes: the radial cells of each hole's "
                     "block grow geometrically away from the hole, the "
                     "outermost about this many times the innermost (to "
                     "resolve a boundary layer; 1: uniform). The hole's and "
                     "the block faces' vertices stay.");
  prm.declare_entry ("Hole radius",
                     "0.1",
                     Patterns::List (Patterns::Double (), 1),
                     "[m], > 0: one value for every hole, or (channel with "
                     "holes) one per entry of 'Hole centers', separated by "
                     "','.");
  prm.declare_entry ("Global refinement",
                     "3",
                     Patterns::Integer (0, 12),
                     "Uniform refinements of the plate with hole.");
  prm.declare_entry ("Lower corner",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "Lower corner of the channel (2D) or box (3D) [m].");
  prm.declare_entry ("Upper corner",
                     "1, 0.1, 0.1",
                     parameters::vector_pattern (),
                     "Upper corner [m].");
  prm.declare_entry ("Subdivisions",
                     "100, 1, 1",
                     Patterns::List (Patterns::Integer (1), 2, 3),
                     "Cells per direction.");
  prm.declare_entry ("Initial density",
                     "1.2",
                     Patterns::Anything (),
                     "rho(x, y, z) [kg/m^3]: a muparser expression, e.g. "
                     "'x < 0.5 ? 1 : 0.125'.");
  prm.declare_entry ("Initial velocity",
                     "0; 0; 0",
                     Patterns::Anything (),
                     "u(x, y, z) [m/s]: dim expressions separated by ';'.");
  prm.declare_entry (
      "Initial pressure", "101325", Patterns::Anything (), "p(x, y, z) [Pa].");
  prm.declare_entry ("Viscosity",
                     "0",
                     Patterns::Double (0),
                     "Dynamic viscosity mu [Pa s] (at the reference "
                     "temperature for Sutherland's law); 0: Euler equations, "
                     "> 0: Navier–Stokes with heat conduction.");
  prm.declare_entry ("Viscosity law",
                     "constant",
                     Patterns::Selection ("constant|sutherland"),
                     "sutherland: mu(T) = Viscosity (T/T_ref)^(3/2) (T_ref + "
                     "S) / (T + S).");
  prm.declare_entry ("Sutherland reference temperature",
                     "273.15",
                     Patterns::Double (),
                     "T_ref [K], > 0");
  prm.declare_entry (
      "Sutherland constant", "110.4", Patterns::Double (), "S [K], >= 0");
  prm.declare_entry ("Prandtl number",
                     "0.72",
                     Patterns::Double (),
                     "Pr = mu c_p / k, > 0: the heat conductivity k.");
  prm.declare_entry ("Body acceleration",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "g [m/s^2]: a uniform body force rho g on the gas "
                     "(gravity; or the mean pressure gradient per density "
                     "that drives a channel with transmissive ends, "
                     "-dp/dx / rho). Axisymmetric: along the axis only.");
  prm.enter_subsection ("Turbulence");
  prm.declare_entry ("Model",
                     "none",
                     Patterns::Selection ("none|k-epsilon"),
                     "none: laminar (or a resolved flow); k-epsilon: the "
                     "standard model of Launder & Spalding (1974) for the "
                     "Favre-averaged equations (needs Viscosity > 0 and "
                     "Order = 2), with Sarkar's compressibility dissipation "
                     "and standard wall functions at no-slip walls.");
  prm.declare_entry (
      "Near-wall treatment",
      "wall functions",
      Patterns::Selection ("wall functions|low reynolds"),
      "wall functions: the log law u+ = ln(E y*) / kappa at the wall cells "
      "(y* reported; valid for 30 < y* < 300), the linear law below y* = "
      "11; low reynolds: the model of Launder & Sharma (1974) integrated to "
      "the wall (k = epsilon = 0 there; damping functions f_mu, f_2 and the "
      "terms D, E), which needs the wall cells in the viscous sublayer (y+ "
      "~ 1, reported) and costs many more cells.");
  prm.declare_entry ("C_mu",
                     "0.09",
                     Patterns::Double (0),
                     "mu_t = C_mu rho k^2 / epsilon (Launder & Spalding "
                     "1974).");
  prm.declare_entry ("C_epsilon1",
                     "1.44",
                     Patterns::Double (0),
                     "Production coefficient of the epsilon equation.");
  prm.declare_entry ("C_epsilon2",
                     "1.92",
                     Patterns::Double (0),
                     "Destruction coefficient of the epsilon equation "
                     "(decaying turbulence: k ~ t^(-1/(C_epsilon2 - 1))).");
  prm.declare_entry ("sigma_k",
                     "1.0",
                     Patterns::Double (0),
                     "Turbulent Prandtl number of k: diffusivity mu + mu_t / "
                     "sigma_k.");
  prm.declare_entry ("sigma_epsilon",
                     "1.3",
                     Patterns::Double (0),
                     "Turbulent Prandtl number of epsilon.");
  prm.declare_entry ("Turbulent Prandtl number",
                     "0.9",
                     Patterns::Double (0),
                     "Pr_t: the turbulent heat flux c_p mu_t / Pr_t grad T.");
  prm.declare_entry ("Compressibility correction",
                     "1",
                     Patterns::Double (0),
                     "alpha of Sarkar's dilatation dissipation Y_M = 2 alpha "
                     "rho epsilon M_t^2, M_t^2 = k / c^2 (0: off).");
  prm.declare_entry ("Von Karman constant",
                     "0.41",
                     Patterns::Double (0),
                     "kappa of the wall functions' log law.");
  prm.declare_entry ("Log-law constant",
                     "5.2",
                     Patterns::Double (),
                     "B of u+ = ln(y+) / kappa + B (E = exp(kappa B)).");
  prm.declare_entry ("Initial intensity",
                     "0.01",
                     Patterns::Double (0),
                     "I of the initial k = 3/2 (I max(|u|, U_ref))^2.");
  prm.declare_entry ("Initial length scale",
                     "1e-3",
                     Patterns::Double (0),
                     "l [m] of the initial epsilon = C_mu^(3/4) k^(3/2) / l.");
  prm.declare_entry ("Initial reference speed",
                     "1",
                     Patterns::Double (0),
                     "U_ref [m/s]: the smallest speed of the initial k "
                     "(gas at rest keeps some turbulence).");
  prm.leave_subsection ();
  prm.declare_entry ("Report forces on",
                     "hole",
                     Patterns::Anything (),
                     "Comma-separated boundary names (left, right, bottom, "
                     "top, front, back, hole) whose gas force and moment "
                     "are written to the time series (columns "
                     "force_<name>_x, ..., moment_<name>[_x..]); the hole "
                     "only for a plate with hole.");
  prm.declare_entry ("Moment reference point",
                     "0, 0, 0",
                     parameters::vector_pattern (),
                     "Point of the moments [m] (the hole's moment is about "
                     "its centre).");
  for (const auto &name : boundary_names ())
  {
    prm.enter_subsection ("Boundary " + name);
    prm.declare_entry (
        "Type",
        "transmissive",
        Patterns::Selection ("transmissive|slip wall|symmetry|no-slip "
                             "wall|supersonic inflow|subsonic "
                             "inflow|subsonic outflow"),
        "Condition on this side (left/right: x min/max, bottom/top: y, "
        "front/back: z; hole: the hole of a plate with hole). "
        "transmissive: zero-gradient extrapolation; slip wall, symmetry: "
        "zero normal velocity, no viscous traction or heat flux; no-slip "
        "wall: the gas moves with 'Velocity', at 'Wall temperature'; "
        "supersonic inflow: Density, Velocity, Pressure; subsonic inflow: "
        "Total pressure, Total temperature, Flow direction (static "
        "pressure from inside); subsonic outflow: static Pressure "
        "(extrapolation where the outflow is supersonic).");
    prm.declare_entry ("Density", "1.2", Patterns::Double (), "[kg/m^3]");
    prm.declare_entry ("Velocity",
                       "0, 0, 0",
                       parameters::vector_pattern (),
                       "[m/s]: the inflow velocity, or the no-slip wall's "
                       "(its part along the wall: a wall moves normal to "
                       "itself only with the gas mesh).");
    prm.declare_entry ("Pressure", "101325", Patterns::Double (), "[Pa]");
    prm.declare_entry ("Wall temperature",
                       "adiabatic",
                       Patterns::Anything (),
                       "No-slip wall: 'adiabatic' (no heat flux) or the "
                       "temperature [K] of an isothermal wall.");
    prm.declare_entry ("Total pressure", "101325", Patterns::Double (), "[Pa]");
    prm.declare_entry ("Total temperature", "300", Patterns::Double (), "[K]");
    prm.declare_entry ("Flow direction",
                       "1, 0, 0",
                       parameters::vector_pattern (),
                       "Direction of the subsonic inflow (normalised).");
    prm.declare_entry ("Turbulence intensity",
                       "0.01",
                       Patterns::Double (0),
                       "k-epsilon, inflows: I of the entering k = 3/2 (I "
                       "|u|)^2.");
    prm.declare_entry ("Turbulence length scale",
                       "1e-3",
                       Patterns::Double (0),
                       "k-epsilon, inflows: l [m] of the entering epsilon = "
                       "C_mu^(3/4) k^(3/2) / l.");
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
}

template <int dim>
void
CompressibleFV<dim>::Parameters::place_box_around_holes ()
{
  if (box_margins.empty () || hole_centers.empty ())
    return;
  // The box: every hole's block (the hole at its centre) and the margins'
  // blocks beyond them; make_channel_with_holes checks that the holes sit
  // on one lattice of blocks.
  for (unsigned int d = 0; d < dim; ++d)
  {
    double low = hole_centers[0][d], high = hole_centers[0][d];
    for (const auto &c : hole_centers)
    {
      low  = std::min (low, c[d]);
      high = std::max (high, c[d]);
    }
    lower[d] = low - (0.5 + box_margins[2 * d]) * block_size;
    upper[d] = high + (0.5 + box_margins[2 * d + 1]) * block_size;
  }
  // Axisymmetric: holes on the axis are half holes, the box starts there.
  if (axisymmetric && lower[1] < 0)
  {
    for (const auto &c : hole_centers)
      AssertThrow (c[1] == 0,
                   ExcInputError ("Box margins in an axisymmetric gas need "
                                  "every hole on the axis (y = 0); a hole is "
                                  "at y = " +
                                  std::to_string (c[1])));
    AssertThrow (
        box_margins[2] == 0,
        ExcBadParameter ("Gas",
                         "Box margins",
                         "bottom margin " + std::to_string (box_margins[2]),
                         "0 in an axisymmetric gas: the bottom of "
                         "the box is the axis y = 0"));
    lower[1] = 0;
    upper[1] = (0.5 + box_margins[3]) * block_size;
  }
}

template <int dim>
void
CompressibleFV<dim>::Parameters::parse_parameters (ParameterHandler &prm)
{
  const std::string where = "Gas";
  prm.enter_subsection ("Gas");
  gamma = prm.get_double ("Ratio of specific heats");
  parameters::require (gamma > 1,
                       where,
                       "Ratio of specific heats",
                       prm.get ("Ratio of specific heats"),
                       "a number > 1");
  gas_constant = parameters::get_positive (prm, where, "Specific gas constant");
  const std::string f = prm.get ("Flux");
  flux                = f == "hlle"      ? euler::FluxType::hlle
                        : f == "rusanov" ? euler::FluxType::rusanov
                                         : euler::FluxType::hllc;
  order               = prm.get_integer ("Order");
  shock_switch_ratio  = prm.get_double ("Shock switch pressure ratio");
  low_mach_correction = prm.get_bool ("Low Mach correction");
  shock_switch_layers = prm.get_integer ("Shock switch layers");
  const std::string l = prm.get ("Limiter");
  limiter             = l == "venkatakrishnan"  ? fv::Limiter::venkatakrishnan
                        : l == "minmod"         ? fv::Limiter::minmod
                        : l == "none"           ? fv::Limiter::none
                        : l == "characteristic" ? fv::Limiter::characteristic
                                                : fv::Limiter::barth_jespersen;
  runge_kutta         = prm.get_integer ("Runge-Kutta stages");
  motion.parse_parameters (prm);
  positivity_retries = prm.get_integer ("Positivity retries");
  cfl                = prm.get_double ("CFL number");
  parameters::require (cfl > 0 && cfl <= 1,
                       where,
                       "CFL number",
                       prm.get ("CFL number"),
                       "a number in (0, 1]");
  // With Box margins the corners come from the holes (below) and must not
  // be given: they keep their declared defaults.
  const bool corners_given =
      Utilities::trim (prm.get ("Lower corner")) != "0, 0, 0" ||
      Utilities::trim (prm.get ("Upper corner")) != "1, 0.1, 0.1";
  const bool box_from_margins =
      !Utilities::trim (prm.get ("Box margins")).empty ();
  parameters::require (!(box_from_margins && corners_given),
                       where,
                       "Box margins",
                       prm.get ("Box margins"),
                       "either the margins or the corners: with Box margins "
                       "the box is built around the holes, so Lower corner "
                       "and Upper corner must not be set");
  if (!box_from_margins)
  {
    lower =
        Point<dim> (parameters::get_vector<dim> (prm, where, "Lower corner"));
    upper =
        Point<dim> (parameters::get_vector<dim> (prm, where, "Upper corner"));
  }
  for (unsigned int d = 0; d < dim && !box_from_margins; ++d)
    parameters::require (upper[d] > lower[d],
                         where,
                         "Upper corner",
                         prm.get ("Upper corner"),
                         "each coordinate above the lower corner's");
  subdivisions.clear ();
  for (const auto &s : Utilities::split_string_list (prm.get ("Subdivisions")))
    subdivisions.push_back (std::stoi (s));
  parameters::require (subdivisions.size () >= dim,
                       where,
                       "Subdivisions",
                       prm.get ("Subdivisions"),
                       "one number per direction");
  subdivisions.resize (dim);
  plate_with_hole = prm.get ("Domain") == "plate with hole";
  gmsh            = prm.get ("Domain") == "gmsh";
  mesh_file       = prm.get ("Mesh file");
  if (gmsh)
    parameters::require (!mesh_file.empty () &&
                             std::ifstream (mesh_file).good (),
                         where,
                         "Mesh file",
                         mesh_file,
                         "the path of a readable Gmsh .msh file (Domain = "
                         "gmsh)");
  boundary_ids.clear ();
  hole_ids.clear ();
  for (const auto &group :
       Utilities::split_string_list (prm.get ("Boundary ids"), ';'))
  {
    const auto parts = Utilities::split_string_list (group, ':');
    const auto slot_name =
        std::find (boundary_names ().begin (),
                   boundary_names ().end (),
                   parts.empty () ? std::string () : parts[0]);
    parameters::require (parts.size () == 2 &&
                             slot_name != boundary_names ().end (),
                         where,
                         "Boundary ids",
                         prm.get ("Boundary ids"),
                         "'name: id, id; name: id' with names among left, "
                         "right, bottom, top, front, back, hole");
    for (const auto &id : Utilities::split_string_list (parts[1]))
    {
      int value = -1;
      try
      {
        value = std::stoi (id);
      }
      catch (...)
      {
      }
      parameters::require (value >= 0 && boundary_ids.count (value) == 0,
                           where,
                           "Boundary ids",
                           prm.get ("Boundary ids"),
                           "non-negative integer ids, each under one name");
      boundary_ids[value] = slot_name - boundary_names ().begin ();
      if (boundary_ids[value] == slot_index (BoundarySlot::hole))
        hole_ids.push_back (value);
    }
  }
  channel_with_holes = prm.get ("Domain") == "channel with holes";
  hole_centers.clear ();
  hole_radii.clear ();
  holes_from_particles =
      (channel_with_holes || gmsh) &&
      Utilities::trim (prm.get ("Hole centers")) == "particles";
  for (const auto &text :
       holes_from_particles
           ? std::vector<std::string> ()
           : Utilities::split_string_list (prm.get ("Hole centers"), ';'))
  {
    const auto values = Utilities::split_string_list (text);
    Point<dim> c;
    bool       ok = values.size () >= dim;
    for (unsigned int d = 0; d < dim && ok; ++d)
      try
      {
        c[d] = std::stod (values[d]);
      }
      catch (...)
      {
        ok = false;
      }
    parameters::require (ok,
                         where,
                         "Hole centers",
                         prm.get ("Hole centers"),
                         "points of dim coordinates separated by ';'");
    hole_centers.push_back (c);
  }
  parameters::require (holes_from_particles ||
                           (!hole_centers.empty () &&
                            (!plate_with_hole || hole_centers.size () == 1)),
                       where,
                       "Hole centers",
                       prm.get ("Hole centers"),
                       "one point for a plate with hole, one or more for a "
                       "channel with holes");
  if (!holes_from_particles)
    hole_center = hole_centers[0];
  for (const auto &r : holes_from_particles ? std::vector<std::string> ()
                                            : Utilities::split_string_list (
                                                  prm.get ("Hole radius"), ','))
  {
    const double value = Utilities::string_to_double (r);
    parameters::require (
        value > 0, where, "Hole radius", prm.get ("Hole radius"), "radii > 0");
    hole_radii.push_back (value);
  }
  parameters::require (
      holes_from_particles || hole_radii.size () == 1 ||
          (channel_with_holes && hole_radii.size () == hole_centers.size ()),
      where,
      "Hole radius",
      prm.get ("Hole radius"),
      "one radius, or one per hole centre (channel with "
      "holes)");
  if (!holes_from_particles)
    hole_radii.resize (hole_centers.size (), hole_radii[0]);
  global_refinement = prm.get_integer ("Global refinement");
  block_size        = prm.get_double ("Block size");
  hole_grading      = prm.get_double ("Hole grading");
  // (Holes from particles: the scene sets the default once it has them.)
  if (block_size == 0 && !holes_from_particles)
    block_size = 4 * *std::max_element (hole_radii.begin (), hole_radii.end ());
  box_margins.clear ();
  const std::string margins = Utilities::trim (prm.get ("Box margins"));
  if (!margins.empty ())
  {
    const auto values = Utilities::split_string_list (margins);
    bool       ok     = values.size () == 2 * dim;
    for (const auto &v : values)
      try
      {
        std::size_t end = 0;
        const int   n   = std::stoi (v, &end);
        ok              = ok && n >= 0 && end == v.size ();
        box_margins.push_back (n);
      }
      catch (...)
      {
        ok = false;
      }
    parameters::require (ok && channel_with_holes,
                         where,
                         "Box margins",
                         margins,
                         std::to_string (2 * dim) +
                             " whole numbers of blocks >= 0 (left, right, "
                             "bottom, top" +
                             (dim == 3 ? ", front, back" : "") +
                             ") with Domain = channel with holes");
    if (!holes_from_particles)
      place_box_around_holes ();
  }
  if (plate_with_hole)
  {
    AssertThrow (dim == 2,
                 ExcBadParameter (where,
                                  "Domain",
                                  "plate with hole",
                                  "channel in 3D (the hole is 2D so far)"));
    for (unsigned int d = 0; d < dim; ++d)
      parameters::require (hole_center[d] - 2 * hole_radii[0] > lower[d] &&
                               hole_center[d] + 2 * hole_radii[0] < upper[d],
                           where,
                           "Hole radius",
                           prm.get ("Hole radius"),
                           "a hole whose square of half width 2 radii lies "
                           "inside the box");
  }
  density       = prm.get ("Initial density");
  velocity      = prm.get ("Initial velocity");
  pressure      = prm.get ("Initial pressure");
  viscosity     = prm.get_double ("Viscosity");
  viscosity_law = prm.get ("Viscosity law") == "sutherland"
                      ? fv::ViscosityLaw::sutherland
                      : fv::ViscosityLaw::constant;
  reference_temperature =
      parameters::get_positive (prm, where, "Sutherland reference temperature");
  sutherland_constant = prm.get_double ("Sutherland constant");
  parameters::require (sutherland_constant >= 0,
                       where,
                       "Sutherland constant",
                       prm.get ("Sutherland constant"),
                       "a number >= 0");
  prandtl = parameters::get_positive (prm, where, "Prandtl number");
  body_acceleration =
      parameters::get_vector<dim> (prm, where, "Body acceleration");
  parameters::require (!axisymmetric || body_acceleration[1] == 0,
                       where,
                       "Body acceleration",
                       prm.get ("Body acceleration"),
                       "an acceleration along the axis (x) in an "
                       "axisymmetric model");
  {
    const std::string here = where + "/Turbulence";
    prm.enter_subsection ("Turbulence");
    turbulence.active       = prm.get ("Model") == "k-epsilon";
    turbulence.low_reynolds = prm.get ("Near-wall treatment") == "low reynolds";
    parameters::require (!turbulence.active || viscosity > 0,
                         here,
                         "Model",
                         prm.get ("Model"),
                         "'none' for the Euler equations (k-epsilon needs "
                         "Gas/Viscosity > 0)");
    parameters::require (!turbulence.active || order == 2,
                         here,
                         "Model",
                         prm.get ("Model"),
                         "'none' at Gas/Order = 1 (k-epsilon needs the "
                         "second-order gradients)");
    turbulence.c_mu       = parameters::get_positive (prm, here, "C_mu");
    turbulence.c_epsilon1 = parameters::get_positive (prm, here, "C_epsilon1");
    turbulence.c_epsilon2 = parameters::get_positive (prm, here, "C_epsilon2");
    turbulence.sigma_k    = parameters::get_positive (prm, here, "sigma_k");
    turbulence.sigma_epsilon =
        parameters::get_positive (prm, here, "sigma_epsilon");
    turbulence.prandtl =
        parameters::get_positive (prm, here, "Turbulent Prandtl number");
    turbulence.sarkar = prm.get_double ("Compressibility correction");
    turbulence.kappa =
        parameters::get_positive (prm, here, "Von Karman constant");
    turbulence.B = prm.get_double ("Log-law constant");
    initial_intensity =
        parameters::get_positive (prm, here, "Initial intensity");
    initial_length =
        parameters::get_positive (prm, here, "Initial length scale");
    initial_reference_speed = prm.get_double ("Initial reference speed");
    prm.leave_subsection ();
  }
  moment_point = Point<dim> (
      parameters::get_vector<dim> (prm, where, "Moment reference point"));
  const auto &names = boundary_names ();
  force_slots.clear ();
  for (const auto &name :
       Utilities::split_string_list (prm.get ("Report forces on")))
  {
    const auto it = std::find (names.begin (), names.end (), name);
    parameters::require (it != names.end (),
                         where,
                         "Report forces on",
                         prm.get ("Report forces on"),
                         "boundary names among left, right, bottom, top, "
                         "front, back, hole");
    const unsigned int slot   = it - names.begin ();
    const bool         exists = gmsh ? true
                                : slot == slot_index (BoundarySlot::hole)
                                    ? plate_with_hole
                                    : slot < 2 * dim;
    if (exists)
      force_slots.push_back (slot);
  }
  boundaries.clear ();
  for (const auto &name : names)
  {
    const std::string here = where + "/Boundary " + name;
    prm.enter_subsection ("Boundary " + name);
    fv::BoundaryCondition bc;
    const std::string     type = prm.get ("Type");
    bc.type                    = type == "slip wall"  ? fv::Boundary::slip_wall
                                 : type == "symmetry" ? fv::Boundary::symmetry
                                 : type == "no-slip wall" ? fv::Boundary::no_slip_wall
                                 : type == "supersonic inflow" ? fv::Boundary::supersonic_inflow
                                 : type == "subsonic inflow" ? fv::Boundary::subsonic_inflow
                                 : type == "subsonic outflow" ? fv::Boundary::subsonic_outflow
                                                              : fv::Boundary::transmissive;
    // Values are checked only where the condition uses them.
    const auto velocity = parameters::get_vector<dim> (prm, here, "Velocity");
    for (unsigned int d = 0; d < dim; ++d)
      bc.u[d] = velocity[d];
    if (bc.type == fv::Boundary::supersonic_inflow)
    {
      bc.rho = parameters::get_positive (prm, here, "Density");
      bc.p   = parameters::get_positive (prm, here, "Pressure");
    }
    if (bc.type == fv::Boundary::subsonic_outflow)
      bc.p = parameters::get_positive (prm, here, "Pressure");
    if (bc.type == fv::Boundary::no_slip_wall)
    {
      const std::string t = prm.get ("Wall temperature");
      bc.isothermal       = t != "adiabatic";
      if (bc.isothermal)
      {
        double value = -1;
        try
        {
          value = std::stod (t);
        }
        catch (...)
        {
        }
        parameters::require (value > 0,
                             here,
                             "Wall temperature",
                             t,
                             "'adiabatic' or a temperature > 0 [K]");
        bc.wall_temperature = value;
      }
    }
    if (bc.type == fv::Boundary::subsonic_inflow)
    {
      bc.total_pressure =
          parameters::get_positive (prm, here, "Total pressure");
      bc.total_temperature =
          parameters::get_positive (prm, here, "Total temperature");
      const Tensor<1, dim> direction =
          parameters::get_direction<dim> (prm, here, "Flow direction");
      for (unsigned int d = 0; d < dim; ++d)
        bc.direction[d] = direction[d];
    }
    if (turbulence.active && (bc.type == fv::Boundary::supersonic_inflow ||
                              bc.type == fv::Boundary::subsonic_inflow))
    {
      bc.turbulence_intensity =
          parameters::get_positive (prm, here, "Turbulence intensity");
      bc.turbulence_length =
          parameters::get_positive (prm, here, "Turbulence length scale");
    }
    boundaries.push_back (bc);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();
  check_axisymmetric ();
}

template <int dim>
CompressibleFV<dim>::CompressibleFV (MPI_Comm          comm,
                                     const Parameters &parameters)
    : comm (comm), parameters (parameters), triangulation (comm)
{
  settings.flux                  = parameters.flux;
  settings.second_order          = parameters.order == 2;
  settings.limiter               = parameters.limiter;
  settings.gamma                 = parameters.gamma;
  settings.gas_constant          = parameters.gas_constant;
  settings.shock_switch_ratio    = parameters.shock_switch_ratio;
  settings.low_mach_correction   = parameters.low_mach_correction;
  settings.viscous               = parameters.viscosity > 0;
  settings.viscosity_law         = parameters.viscosity_law;
  settings.viscosity             = parameters.viscosity;
  settings.reference_temperature = parameters.reference_temperature;
  settings.sutherland_constant   = parameters.sutherland_constant;
  settings.prandtl               = parameters.prandtl;
  settings.turbulence            = parameters.turbulence;
  for (unsigned int d = 0; d < dim; ++d)
  {
    settings.body_acceleration[d] = parameters.body_acceleration[d];
    settings.body_force =
        settings.body_force || parameters.body_acceleration[d] != 0;
  }
  parameters.check_axisymmetric ();
}

template <int dim>
void
CompressibleFV<dim>::Parameters::check_axisymmetric () const
{
  if (!axisymmetric)
    return;
  AssertThrow (dim == 2,
               ExcInputError ("an axisymmetric gas needs Dimension = 2 (the "
                              "meridian plane)"));
  AssertThrow (!plate_with_hole,
               ExcInputError ("an axisymmetric gas cannot use the plate with "
                              "a hole (its hole is not on the axis): use "
                              "Domain = channel with holes with the holes' "
                              "centres on y = 0, or a Gmsh mesh"));
  AssertThrow (lower[1] >= 0 || gmsh,
               ExcBadParameter ("Gas",
                                "Lower corner",
                                std::to_string (lower[1]) + " (its y)",
                                "y >= 0 in an axisymmetric scene: y is the "
                                "radius, the axis is y = 0"));
}

template <int dim>
void
CompressibleFV<dim>::check_axisymmetric_mesh ()
{
  axis_vertex.clear ();
  if (!parameters.axisymmetric)
    return;
  // Vertices within a round-off of the axis are put on it.
  double extent = 0;
  for (const double x : mesh.vertex_position)
    extent = std::max (extent, std::abs (x));
  extent                 = Utilities::MPI::max (extent, comm);
  const double tolerance = 1e-12 * extent;
  double       lowest    = 0;
  for (unsigned int v = 0; v < mesh.vertex_position.size () / dim; ++v)
  {
    double &y = mesh.vertex_position[v * dim + 1];
    lowest    = std::min (lowest, y);
    if (std::abs (y) <= tolerance)
    {
      y = 0;
      axis_vertex.push_back (v);
    }
  }
  lowest = Utilities::MPI::min (lowest, comm);
  AssertThrow (lowest >= -tolerance,
               ExcInputError ("the axisymmetric gas mesh reaches y = " +
                              std::to_string (lowest) +
                              " < 0: y is the radius, the mesh must lie in "
                              "y >= 0 with the axis y = 0 as its boundary"));
  // A face on the axis carries no flux (no area), but its boundary must
  // say so: a symmetry plane.
  std::string bad;
  for (unsigned int f = 0; f < mesh.boundary_cell.size () && bad.empty (); ++f)
  {
    const unsigned int *v = &mesh.boundary_face_vertex[f * 2];
    if (mesh.vertex_position[v[0] * dim + 1] == 0 &&
        mesh.vertex_position[v[1] * dim + 1] == 0 &&
        mesh.conditions[mesh.boundary_condition[f]].type !=
            fv::Boundary::symmetry)
      bad = boundary_names ()[boundary_slot[f]];
  }
  for (const auto &slot : Utilities::MPI::all_gather (comm, bad))
    AssertThrow (slot.empty (),
                 ExcBadParameter ("Gas/Boundary " + slot,
                                  "Type",
                                  "(not symmetry)",
                                  "symmetry: its faces lie on the axis y = 0 "
                                  "of the axisymmetric gas"));
}

template <int dim>
double
CompressibleFV<dim>::cell_size (const unsigned int i) const
{
  return std::pow (parameters.axisymmetric
                       ? mesh.meridian_area[i] / (2 * numbers::PI)
                       : mesh.volume[i],
                   1. / dim);
}

template <int dim>
void
CompressibleFV<dim>::setup ()
{
  if (parameters.plate_with_hole)
  {
    // Boundary ids (colorize): 0-3 the box sides, 4 the hole.
    const double r = parameters.hole_radii[0], outer = 2 * r;
    const auto  &c = parameters.hole_center;
    GridGenerator::plate_with_a_hole (triangulation,
                                      r,
                                      outer,
                                      c[1] - outer - parameters.lower[1],
                                      parameters.upper[1] - c[1] - outer,
                                      c[0] - outer - parameters.lower[0],
                                      parameters.upper[0] - c[0] - outer,
                                      c,
                                      0,
                                      1,
                                      1.,
                                      2,
                                      true);
    triangulation.refine_global (parameters.global_refinement);
  }
  else if (parameters.channel_with_holes)
  {
    make_channel_with_holes (triangulation,
                             parameters.lower,
                             parameters.upper,
                             parameters.block_size,
                             parameters.hole_centers,
                             parameters.hole_radii);
    triangulation.refine_global (parameters.global_refinement);
    grade_hole_blocks (triangulation,
                       parameters.block_size,
                       parameters.hole_centers,
                       parameters.hole_radii,
                       parameters.hole_grading);
  }
  else if (parameters.gmsh)
  {
    GridIn<dim> grid_in;
    grid_in.attach_triangulation (triangulation);
    std::ifstream file (parameters.mesh_file);
    AssertThrow (file.good (),
                 ExcInputError ("cannot open the gas mesh file <" +
                                parameters.mesh_file +
                                "> (subsection Gas, Mesh file)"));
    grid_in.read_msh (file);
    triangulation.set_all_manifold_ids (numbers::flat_manifold_id);
    // Holes around particles: refined on the particles' spheres.
    if (parameters.holes_from_particles)
      fit_holes_to_spheres (triangulation,
                            parameters.hole_ids,
                            parameters.hole_centers,
                            parameters.hole_radii,
                            "Gas/Mesh file " + parameters.mesh_file);
    triangulation.refine_global (parameters.global_refinement);
  }
  else
    GridGenerator::subdivided_hyper_rectangle (triangulation,
                                               parameters.subdivisions,
                                               parameters.lower,
                                               parameters.upper,
                                               true);
  build_geometry ();
  setup_motion ();

  // Initial state from the expressions.
  constexpr unsigned int        nc        = dim + 2;
  const std::string             variables = dim == 2 ? "x,y" : "x,y,z";
  std::map<std::string, double> constants{{"pi", numbers::PI}};
  FunctionParser<dim>           density (1), velocity (dim), pressure (1);
  auto                          parse = [&] (FunctionParser<dim> &function,
                    const std::string   &expression,
                    const std::string   &entry)
  {
    try
    {
      function.initialize (variables, expression, constants);
    }
    catch (...)
    {
      AssertThrow (false,
                   ExcBadParameter ("Gas",
                                    entry,
                                    expression,
                                    "an expression in " + variables +
                                        " (muparser syntax; vector "
                                        "components separated by ';')"));
    }
  };
  parse (density, parameters.density, "Initial density");
  parse (velocity, parameters.velocity, "Initial velocity");
  parse (pressure, parameters.pressure, "Initial pressure");
  U.assign (std::size_t (mesh.n_owned) * nc, 0.);
  // The first bad cell of this rank, named by its entry; all ranks stop
  // together (a throw on one rank alone would leave the others waiting).
  std::string bad;
  for (unsigned int i = 0; i < mesh.n_owned && bad.empty (); ++i)
  {
    Point<dim> x;
    for (unsigned int d = 0; d < dim; ++d)
      x[d] = mesh.centroid[i * dim + d];
    euler::Primitive<dim> w;
    w.rho = density.value (x);
    for (unsigned int d = 0; d < dim; ++d)
      w.u[d] = velocity.value (x, d);
    w.p = pressure.value (x);
    std::ostringstream where;
    where << " at x = (" << x << ")";
    bool finite_velocity = true;
    for (unsigned int d = 0; d < dim; ++d)
      finite_velocity = finite_velocity && std::isfinite (w.u[d]);
    if (!std::isfinite (w.rho))
      bad = "Initial density = " + parameters.density + " is " +
            std::to_string (w.rho) + where.str () +
            ": the initial state must be finite";
    else if (!finite_velocity)
      bad = "Initial velocity = " + parameters.velocity + " is not finite" +
            where.str ();
    else if (!std::isfinite (w.p))
      bad = "Initial pressure = " + parameters.pressure + " is " +
            std::to_string (w.p) + where.str () +
            ": the initial state must be finite";
    else if (!(w.rho > 0 && w.p > 0))
    {
      std::ostringstream state;
      state << "the initial state must have positive density and "
               "pressure;"
            << where.str () << ": rho = " << w.rho << ", p = " << w.p;
      bad = state.str ();
    }
    else
      euler::conserved<dim> (w, parameters.gamma, &U[i * nc]);
  }
  for (const auto &message : Utilities::MPI::all_gather (comm, bad))
    AssertThrow (message.empty (),
                 ExcInputError ("subsection Gas: " + message));
  U0           = U;
  residual     = U;
  current_time = 0;
  step_count   = 0;
  if (settings.turbulence.active)
    initialise_turbulence ();
}

template <int dim>
void
CompressibleFV<dim>::initialise_turbulence ()
{
  constexpr unsigned int nc = dim + 2;
  const auto             cells =
      triangulation.global_active_cell_index_partitioner ().lock ();
  turbulence_state.reinit (blocked (*cells, 2, comm));
  const fv::Turbulence &model      = settings.turbulence;
  double                smallest_k = std::numeric_limits<double>::max ();
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const double *u     = &U[std::size_t (i) * nc];
    double        speed = 0;
    for (unsigned int d = 0; d < dim; ++d)
      speed += u[1 + d] * u[1 + d];
    speed =
        std::max (std::sqrt (speed) / u[0], parameters.initial_reference_speed);
    const double v = parameters.initial_intensity * speed, k = 1.5 * v * v;
    smallest_k                                 = std::min (smallest_k, k);
    turbulence_state.local_element (2 * i)     = k;
    turbulence_state.local_element (2 * i + 1) = std::pow (model.c_mu, 0.75) *
                                                 k * std::sqrt (k) /
                                                 parameters.initial_length;
  }
  AssertThrow (
      Utilities::MPI::min (smallest_k, comm) > 0,
      ExcBadParameter ("Gas/Turbulence",
                       "Initial reference speed",
                       std::to_string (parameters.initial_reference_speed),
                       "a speed > 0 where the gas starts at rest "
                       "(the initial k must be positive)"));
  turbulence_state.update_ghost_values ();
  mesh.turbulence      = turbulence_state.begin ();
  const std::size_t nf = mesh.left.size (), nb = mesh.boundary_cell.size ();
  mesh.face_mass_flux.assign (nf, 0.);
  mesh.boundary_mass_flux.assign (nb, 0.);
  mesh.wall_y_star.assign (nb, 0.);
  step_face_flux.assign (nf, 0.);
  step_boundary_flux.assign (nb, 0.);
  turbulence_next.assign (2 * std::size_t (mesh.n_owned), 0.);
  turbulence_work.assign (2 * std::size_t (mesh.n_owned), 0.);
  mass_before.assign (mesh.n_owned, 0.);
  mass_after.assign (mesh.n_owned, 0.);
}

template <int dim>
void
CompressibleFV<dim>::advance_turbulence (const double dt)
{
  constexpr unsigned int nc = dim + 2;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    mass_before[i] =
        U0[std::size_t (i) * nc] * (mesh.moving ? volume0[i] : mesh.volume[i]);
    mass_after[i] = U[std::size_t (i) * nc] * mesh.volume[i];
  }
  const int bad = fv::advance_k_epsilon (mesh,
                                         settings,
                                         W.begin (),
                                         gradient.begin (),
                                         step_face_flux.data (),
                                         step_boundary_flux.data (),
                                         mass_before.data (),
                                         mass_after.data (),
                                         dt,
                                         turbulence_state.begin (),
                                         turbulence_next.data (),
                                         turbulence_work.data ());
  // (A message is built and gathered only when a rank has a bad cell: no
  // allocation in the time loop.)
  if (Utilities::MPI::max (bad >= 0 ? 1 : 0, comm) > 0)
  {
    std::string where;
    if (bad >= 0)
    {
      std::ostringstream out;
      out << "k-epsilon: k or epsilon of the cell at (";
      for (unsigned int d = 0; d < dim; ++d)
        out << (d ? ", " : "") << mesh.centroid[bad * dim + d];
      out << ") became " << turbulence_next[2 * bad] << ", "
          << turbulence_next[2 * bad + 1] << " at t = " << current_time + dt
          << " s (they must stay positive; the update keeps them so "
             "within the mean flow's step, whose bound counts their "
             "diffusion): lower Gas/CFL number; model constants far from "
             "the standard ones (Gas/Turbulence) can cause it";
      where = out.str ();
    }
    for (const auto &message : Utilities::MPI::all_gather (comm, where))
      AssertThrow (message.empty (), ExcSolverFailure (message));
  }
  for (std::size_t k = 0; k < turbulence_next.size (); ++k)
    turbulence_state.local_element (k) = turbulence_next[k];
  turbulence_state.update_ghost_values ();
}

template <int dim>
double
CompressibleFV<dim>::turbulent_kinetic_energy () const
{
  constexpr unsigned int nc  = dim + 2;
  double                 sum = 0;
  if (turbulent ())
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      sum += U[std::size_t (i) * nc] * mesh.turbulence[2 * i] * mesh.volume[i];
  return Utilities::MPI::sum (sum, comm);
}

template <int dim>
void
CompressibleFV<dim>::write_walls_csv (const std::string &filename) const
{
  std::vector<double> local;
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
  {
    if (mesh.conditions[mesh.boundary_condition[f]].type !=
        fv::Boundary::no_slip_wall)
      continue;
    const double *t  = &mesh.boundary_traction[f * dim];
    const double *n  = &mesh.boundary_normal[f * dim];
    double        tn = 0, shear = 0;
    for (unsigned int d = 0; d < dim; ++d)
      tn += t[d] * n[d];
    for (unsigned int d = 0; d < dim; ++d)
      shear += (t[d] - tn * n[d]) * (t[d] - tn * n[d]);
    for (unsigned int d = 0; d < dim; ++d)
      local.push_back (mesh.boundary_face_centroid[f * dim + d]);
    local.push_back (boundary_slot[f]);
    local.push_back (mesh.boundary_area[f]);
    for (unsigned int d = 0; d < dim; ++d)
      local.push_back (t[d]);
    local.push_back (std::sqrt (shear));
    local.push_back (mesh.wall_y_star.empty () ? 0. : mesh.wall_y_star[f]);
  }
  const auto all = Utilities::MPI::gather (comm, local, 0);
  if (Utilities::MPI::this_mpi_process (comm) != 0)
    return;
  std::ofstream out (filename);
  AssertThrow (out.good (), ExcInputError ("cannot write <" + filename + ">"));
  const char *axes[3] = {"x", "y", "z"};
  for (unsigned int d = 0; d < dim; ++d)
    out << axes[d] << ",";
  out << "slot,area";
  for (unsigned int d = 0; d < dim; ++d)
    out << ",traction_" << axes[d];
  out << ",shear,y_star\n"
      << std::setprecision (std::numeric_limits<double>::max_digits10);
  const unsigned int row = 2 * dim + 4;
  for (const auto &part : all)
    for (std::size_t k = 0; k + row <= part.size (); k += row)
      for (unsigned int c = 0; c < row; ++c)
        out << part[k + c] << (c + 1 < row ? "," : "\n");
}

template <int dim>
std::array<double, 3>
CompressibleFV<dim>::wall_y_plus () const
{
  double smallest = std::numeric_limits<double>::max (), largest = 0, sum = 0,
         area = 0;
  for (unsigned int f = 0; f < mesh.wall_y_star.size (); ++f)
    if (mesh.conditions[mesh.boundary_condition[f]].type ==
            fv::Boundary::no_slip_wall &&
        (mesh.closed.empty () || !mesh.closed[mesh.boundary_cell[f]]))
    {
      const double y = mesh.wall_y_star[f], A = mesh.boundary_area[f];
      smallest = std::min (smallest, y);
      largest  = std::max (largest, y);
      sum += A * y;
      area += A;
    }
  smallest = Utilities::MPI::min (smallest, comm);
  largest  = Utilities::MPI::max (largest, comm);
  sum      = Utilities::MPI::sum (sum, comm);
  area     = Utilities::MPI::sum (area, comm);
  if (area == 0)
    return {{0., 0., 0.}};
  return {{smallest, sum / area, largest}};
}

template <int dim>
void
CompressibleFV<dim>::build_geometry ()
{
  constexpr unsigned int nc = dim + 2;
  const auto             cells =
      triangulation.global_active_cell_index_partitioner ().lock ();
  W.reinit (blocked (*cells, nc, comm));
  gradient.reinit (blocked (*cells, nc * dim, comm));
  if (settings.stores_limiter_factors ())
    limiter_factor.reinit (
        blocked (*cells, settings.limiter_values (nc), comm));
  if (uses_shock_switch ())
    shock_flags.reinit (cells);
  if (uses_shock_switch () && parameters.shock_switch_layers > 0)
    wide_flags.reinit (cells);

  mesh = fv::Mesh ();
  boundary_slot.clear ();
  boundary_hole.clear ();
  mesh.dim     = dim;
  mesh.n_owned = cells->locally_owned_size ();
  mesh.n_local = mesh.n_owned + cells->n_ghost_indices ();
  local_cells.assign (mesh.n_local,
                      typename Triangulation<dim>::active_cell_iterator ());
  auto local = [&] (const typename Triangulation<dim>::active_cell_iterator &c)
  { return cells->global_to_local (c->global_active_cell_index ()); };
  for (const auto &cell : triangulation.active_cell_iterators ())
    if (cell->is_locally_owned () || cell->is_ghost ())
      local_cells[local (cell)] = cell;

  // Topology of the geometry: the local vertices of the owned and ghost
  // cells, each cell's and each face's vertices; the metrics follow from
  // the positions (fv_geometry.h), so that a moving mesh can recompute them.
  constexpr unsigned int    nfv = GeometryInfo<dim>::vertices_per_face;
  std::vector<unsigned int> local_vertex (triangulation.n_vertices (),
                                          numbers::invalid_unsigned_int);
  mesh.vertex_position.clear ();
  mesh.cell_vertex.clear ();
  for (unsigned int i = 0; i < mesh.n_local; ++i)
    for (const auto v : local_cells[i]->vertex_indices ())
    {
      const unsigned int global = local_cells[i]->vertex_index (v);
      if (local_vertex[global] == numbers::invalid_unsigned_int)
      {
        local_vertex[global] = mesh.vertex_position.size () / dim;
        for (unsigned int d = 0; d < dim; ++d)
          mesh.vertex_position.push_back (local_cells[i]->vertex (v)[d]);
      }
      mesh.cell_vertex.push_back (local_vertex[global]);
    }
  auto face_vertices = [&] (const auto &face, std::vector<unsigned int> &out)
  {
    for (unsigned int k = 0; k < nfv; ++k)
      out.push_back (local_vertex[face->vertex_index (k)]);
  };
  mesh.volume.assign (mesh.n_owned, 0.);
  mesh.centroid.assign (std::size_t (mesh.n_local) * dim, 0.);
  for (unsigned int i = 0; i < mesh.n_local; ++i)
  {
    const Point<dim> x = local_cells[i]->center ();
    for (unsigned int d = 0; d < dim; ++d)
      mesh.centroid[i * dim + d] = x[d];
  }

  // Faces: each interior face once per rank that owns one of its cells,
  // oriented from the smaller CellId, so that every rank computes
  // bit-identical fluxes.
  mesh.neighbour_start.assign (1, 0);
  mesh.boundary_start.assign (1, 0);
  int                                    unnamed_id = -1;
  std::vector<std::vector<unsigned int>> neighbours (mesh.n_owned);
  auto face_geometry = [] (const auto &face, Tensor<1, dim> &area_normal)
  {
    // Area-weighted normal of a straight edge (2D) or of the bilinear quad
    // through its diagonals (3D), in the face's vertex order (as
    // fv_geometry.cc); orientation fixed by the caller.
    if constexpr (dim == 2)
    {
      const Tensor<1, dim> t = face->vertex (1) - face->vertex (0);
      area_normal[0]         = t[1];
      area_normal[1]         = -t[0];
    }
    else
    {
      const Tensor<1, 3> a = face->vertex (3) - face->vertex (0);
      const Tensor<1, 3> b = face->vertex (2) - face->vertex (1);
      area_normal          = 0.5 * cross_product_3d (a, b);
    }
  };
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const auto cell = local_cells[i];
    for (const auto f : cell->face_indices ())
    {
      const auto     face = cell->face (f);
      Tensor<1, dim> an;
      face_geometry (face, an);
      const Point<dim> xf = face->center ();
      // +1 when the raw normal points out of this cell.
      const double outward = (xf - cell->center ()) * an < 0 ? -1. : 1.;
      if (face->at_boundary ())
      {
        mesh.boundary_cell.push_back (i);
        face_vertices (face, mesh.boundary_face_vertex);
        mesh.boundary_face_sign.push_back (outward);
        mesh.boundary_of_cell.push_back (mesh.boundary_cell.size () - 1);
        for (unsigned int d = 0; d < dim; ++d)
        {
          mesh.boundary_normal.push_back (0);
          mesh.boundary_face_centroid.push_back (0);
        }
        mesh.boundary_area.push_back (0);
        // deal.II ids: 0-3 x/y sides, 4 the hole of a plate (else
        // front), 5, 6 the z sides of a plate.
        const unsigned int     id   = face->boundary_id ();
        constexpr unsigned int hole = slot_index (BoundarySlot::hole);
        unsigned int           slot;
        if (parameters.gmsh)
        {
          // Unnamed ids are reported after the loop, on all ranks.
          const auto it = parameters.boundary_ids.find (id);
          slot          = it != parameters.boundary_ids.end () ? it->second : 0;
          if (it == parameters.boundary_ids.end ())
            unnamed_id = id;
        }
        else if (parameters.plate_with_hole)
          slot = id == 4 ? hole : id > 4 ? id - 1 : id;
        else
          slot = std::min (id, hole);
        // Hole h of a channel with holes has the id hole_boundary_id (h);
        // of a Gmsh mesh the h-th id named hole.
        unsigned int nearest = 0;
        if (parameters.channel_with_holes && id >= hole_boundary_id (0))
          nearest = id - hole_boundary_id (0);
        else if (parameters.gmsh && slot == hole)
          nearest = std::find (parameters.hole_ids.begin (),
                               parameters.hole_ids.end (),
                               id) -
                    parameters.hole_ids.begin ();
        boundary_hole.push_back (nearest);
        mesh.boundary_condition.push_back (slot);
        boundary_slot.push_back (slot);
        continue;
      }
      AssertThrow (!cell->neighbor (f)->has_children (),
                   ExcNotImplemented ("hanging faces in the gas mesh"));
      const auto         other = cell->neighbor (f);
      const unsigned int j     = local (other);
      neighbours[i].push_back (j);
      // Oriented by CellId (coarse cell, then child indices): the same on
      // every partition, unlike the global active cell index, which
      // numbers each rank's cells in turn.
      const bool i_left = cell->id () < other->id ();
      // Each face once per rank: from its left cell, or from the right one
      // when the left is a ghost.
      if (!i_left && j < mesh.n_owned)
        continue;
      mesh.left.push_back (i_left ? i : j);
      mesh.right.push_back (i_left ? j : i);
      mesh.left_owned.push_back (i_left ? 1 : (j < mesh.n_owned));
      mesh.right_owned.push_back (i_left ? (j < mesh.n_owned) : 1);
      // The normal points from the left cell to the right one.
      face_vertices (face, mesh.face_vertex);
      mesh.face_sign.push_back (i_left ? outward : -outward);
      for (unsigned int d = 0; d < dim; ++d)
      {
        mesh.normal.push_back (0);
        mesh.face_centroid.push_back (0);
      }
      mesh.area.push_back (0);
    }
    mesh.boundary_start.push_back (mesh.boundary_cell.size ());
  }
  sort_faces_globally ();
  unnamed_id = Utilities::MPI::max (unnamed_id, comm);
  AssertThrow (unnamed_id < 0,
               ExcInputError ("the gas mesh <" + parameters.mesh_file +
                              "> has boundary faces of id " +
                              std::to_string (unnamed_id) +
                              ", which 'Boundary ids' (subsection Gas) does "
                              "not name"));
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    for (const auto j : neighbours[i])
      mesh.neighbour.push_back (j);
    mesh.neighbour_start.push_back (mesh.neighbour.size ());
  }
  mesh.lsq_inverse.assign (std::size_t (mesh.n_owned) * dim * dim, 0.);
  mesh.venkatakrishnan_threshold.assign (mesh.n_owned, 0.);
  mesh.conditions   = parameters.boundaries;
  mesh.axisymmetric = parameters.axisymmetric;
  check_axisymmetric_mesh ();
  fv::compute_metrics (mesh, true, settings.venkat_k);
  mesh.boundary_traction.assign (mesh.boundary_cell.size () * dim, 0.);
  mesh.boundary_energy_flux.assign (mesh.boundary_cell.size (), 0.);
  mesh.boundary_mass_flux.assign (mesh.boundary_cell.size (), 0.);
  step_boundary_flux.assign (mesh.boundary_cell.size (), 0.);
  step_force.assign (mesh.boundary_cell.size () * dim, 0.);
  step_power.assign (mesh.boundary_cell.size (), 0.);
  step_normal_stress.assign (mesh.boundary_cell.size (), 0.);
  step_tangential_force.assign (mesh.boundary_cell.size () * dim, 0.);
  boundary_work_done.assign (mesh.boundary_cell.size (), 0.);
  mesh.rate.assign (mesh.n_owned, 0.);
}

template <int dim>
void
CompressibleFV<dim>::sort_faces_globally ()
{
  // A cell's residual is the sum of its faces' fluxes in the order of the
  // face list. Built per rank, that order depends on the partition (a face
  // with a ghost left cell comes at its right cell); sorted by the CellIds
  // of its two cells it is the same on every partition, so 1 and N ranks
  // add the same numbers in the same order: bit-identical results even
  // where limiters amplify round-off. (Not by global active cell index:
  // deal.II numbers each rank's cells in turn, so on 3 ranks two faces of
  // a cell can swap places against 1 rank.)
  const unsigned int                     nf = mesh.left.size ();
  std::vector<std::pair<CellId, CellId>> key;
  key.reserve (nf);
  std::vector<unsigned int> order (nf);
  for (unsigned int f = 0; f < nf; ++f)
  {
    key.emplace_back (local_cells[mesh.left[f]]->id (),
                      local_cells[mesh.right[f]]->id ());
    order[f] = f;
  }
  std::sort (order.begin (),
             order.end (),
             [&] (const unsigned int a, const unsigned int b)
             { return key[a] < key[b]; });
  auto permute = [&] (auto &values, const unsigned int per_face)
  {
    auto sorted = values;
    for (unsigned int f = 0; f < nf; ++f)
      for (unsigned int k = 0; k < per_face; ++k)
        sorted[f * per_face + k] = values[order[f] * per_face + k];
    values.swap (sorted);
  };
  permute (mesh.left, 1);
  permute (mesh.right, 1);
  permute (mesh.left_owned, 1);
  permute (mesh.right_owned, 1);
  permute (mesh.area, 1);
  permute (mesh.normal, dim);
  permute (mesh.face_centroid, dim);
  permute (mesh.face_vertex, GeometryInfo<dim>::vertices_per_face);
  permute (mesh.face_sign, 1);
}

template <int dim>
double
CompressibleFV<dim>::evaluate_residual ()
{
  constexpr unsigned int nc = dim + 2;
  double                *w  = W.begin ();
  fv::compute_primitive (mesh, settings, U.data (), w);
  // A cell that lost positivity stops the run (the reconstruction keeps
  // face states positive; the update itself may not).
  int bad = -1;
  for (unsigned int i = 0; i < mesh.n_owned && bad < 0; ++i)
    if (!(w[i * nc] > 0 && w[i * nc + nc - 1] > 0))
      bad = i;
  if (Utilities::MPI::max (bad >= 0 ? 1 : 0, comm) > 0)
  {
    if (retry_allowed)
    {
      for (unsigned int i = 0; i < mesh.n_owned; ++i)
        if (!(w[i * nc] > 0 && w[i * nc + nc - 1] > 0))
          mark_first_order (i);
      throw RetryStep ();
    }
    report_failure (bad);
  }
  W.update_ghost_values ();
  if (uses_shock_switch ())
  {
    fv::compute_shock_flags (mesh, settings, w, shock_flags.begin ());
    shock_flags.update_ghost_values ();
    for (unsigned int layer = 0; layer < parameters.shock_switch_layers;
         ++layer)
    {
      fv::widen_shock_flags (mesh, shock_flags.begin (), wide_flags.begin ());
      wide_flags.update_ghost_values ();
      shock_flags.swap (wide_flags);
    }
  }
  if (settings.second_order || settings.viscous)
  {
    fv::compute_gradients (
        mesh, settings, w, gradient.begin (), limiter_factor.begin ());
    // A retried step: first order in the troubled cells (the viscous
    // fluxes keep their gradients; the limiter factors drop them, and the
    // characteristic limiter's flag sends all faces to those factors).
    const unsigned int values = settings.limiter_values (nc);
    for (const unsigned int i : first_order_cells)
      if (settings.stores_limiter_factors ())
      {
        double *phi = limiter_factor.begin () + std::size_t (i) * values;
        std::fill (phi, phi + nc, 0.);
        if (values > nc)
          phi[nc] = 1;
      }
      else
        std::fill (gradient.begin () + std::size_t (i) * nc * dim,
                   gradient.begin () + std::size_t (i + 1) * nc * dim,
                   0.);
    gradient.update_ghost_values ();
    if (settings.stores_limiter_factors ())
      limiter_factor.update_ghost_values ();
  }
  unsigned long fallbacks = 0;
  const double  rate      = fv::compute_residual (
      mesh,
      settings,
      w,
      gradient.begin (),
      limiter_factor.begin (),
      uses_shock_switch () ? shock_flags.begin () : nullptr,
      residual.data (),
      fallbacks);
  fallback_count += fallbacks;
  return rate;
}

template <int dim>
void
CompressibleFV<dim>::report_failure (const int local_cell) const
{
  constexpr unsigned int nc           = dim + 2;
  static const char     *type_names[] = {"transmissive",
                                         "slip wall",
                                         "symmetry",
                                         "no-slip wall",
                                         "supersonic inflow",
                                         "subsonic inflow",
                                         "subsonic outflow"};
  // What the cell is and touches: the facts that tell the causes apart.
  std::ostringstream where;
  bool               finite = true, at_boundary = false;
  if (local_cell >= 0)
  {
    const double rho = W.local_element (local_cell * nc);
    const double p   = W.local_element (local_cell * nc + nc - 1);
    finite           = std::isfinite (rho) && std::isfinite (p);
    // Where the cell is now (the metrics follow a moving mesh; the
    // triangulation's vertices only when fields are written).
    Point<dim> centroid;
    for (unsigned int d = 0; d < dim; ++d)
      centroid[d] = mesh.centroid[local_cell * dim + d];
    where << "cell at (" << centroid << ") has rho = " << rho << ", p = " << p;
    for (unsigned int k = mesh.boundary_start[local_cell];
         k < mesh.boundary_start[local_cell + 1];
         ++k)
    {
      const unsigned int f    = mesh.boundary_of_cell[k];
      const unsigned int slot = boundary_slot[f];
      where << (at_boundary ? ", " : "; it touches the boundary ")
            << boundary_names ()[std::min<std::size_t> (
                   slot, boundary_names ().size () - 1)]
            << " ("
            << type_names[static_cast<int> (
                   mesh.conditions[mesh.boundary_condition[f]].type)]
            << ")";
      at_boundary = true;
    }
    if (mesh.moving)
    {
      // How fast the cell's faces move, and whether one of its boundary
      // faces pulls away from the gas faster than the gas can follow: the
      // gas's escape speed into vacuum is u_n + 2 c / (gamma - 1) (Toro
      // 4.6), so such a wall opens a vacuum, which no positive update
      // follows. The gas state is its neighbours' (its own is the failed
      // one).
      double face_speed = 0, escape = 0, pull = 0;
      auto   escape_speed = [&] (const unsigned int j)
      {
        const double r = W.local_element (j * nc),
                     q = W.local_element (j * nc + nc - 1);
        if (!(r > 0 && q > 0))
          return;
        double u2 = 0;
        for (unsigned int d = 0; d < dim; ++d)
          u2 += W.local_element (j * nc + 1 + d) *
                W.local_element (j * nc + 1 + d);
        escape =
            std::max (escape,
                      std::sqrt (u2) + 2 * std::sqrt (settings.gamma * q / r) /
                                           (settings.gamma - 1));
      };
      for (unsigned int f = 0; f < mesh.left.size (); ++f)
        if (int (mesh.left[f]) == local_cell ||
            int (mesh.right[f]) == local_cell)
        {
          face_speed = std::max (face_speed, std::abs (mesh.face_speed[f]));
          escape_speed (int (mesh.left[f]) == local_cell ? mesh.right[f]
                                                         : mesh.left[f]);
        }
      for (unsigned int k = mesh.boundary_start[local_cell];
           k < mesh.boundary_start[local_cell + 1];
           ++k)
      {
        // Along the outward normal: > 0 moves away from the gas.
        const double w = mesh.boundary_speed[mesh.boundary_of_cell[k]];
        face_speed     = std::max (face_speed, std::abs (w));
        pull           = std::max (pull, w);
      }
      where << "; its faces move at up to " << face_speed << " m/s";
      if (escape > 0 && pull > escape)
        where << ", and its boundary pulls away from the gas at " << pull
              << " m/s, faster than the gas can follow (escape speed u + 2 "
                 "c / (gamma - 1) = "
              << escape
              << " m/s next to it): the wall opens a vacuum, which the "
                 "update cannot follow; slow the wall down";
    }
  }
  const auto all          = Utilities::MPI::all_gather (comm, where.str ());
  const bool any_boundary = Utilities::MPI::max (at_boundary ? 1 : 0, comm) > 0;
  const bool all_finite   = Utilities::MPI::min (finite ? 1 : 0, comm) > 0;
  std::ostringstream message;
  message << "the gas solution lost positivity at step " << step_count
          << ", t = " << current_time << " s";
  if (!first_order_cells.empty ())
    message << " (after " << parameters.positivity_retries
            << " retries of the step with troubled cells at first order, "
               "Gas/Positivity retries)";
  message << ": ";
  for (const auto &w : all)
    if (!w.empty ())
    {
      message << w;
      break;
    }
  message << ". The face states were positive (the reconstruction falls "
             "back to first order where one is not); the cell's update "
             "took more mass or energy than it held. ";
  if (!all_finite)
    message << "A value is not finite: look for an input that overflows "
               "(boundary data, a viscosity or state many orders from the "
               "rest) or a mesh cell that collapsed. ";
  if (any_boundary)
    message << "The cell is at a boundary: check that boundary's data "
               "against the flow arriving there (an outflow pressure or an "
               "inflow state far from the interior's), or make it "
               "transmissive to see whether it is the cause. ";
  if (mesh.moving)
    message << "The mesh moves: check its quality in summary.json "
               "(min_scaled_jacobian; gas_min_scaled_jacobian with "
               "particles) and the mesh motion's speed against the gas's. ";
  message << "Otherwise lower 'CFL number' (the second-order update is "
             "positive for CFL <= 0.5 in 1D and about 0.5 / dim on skewed "
             "cells) or run 'Order = 1' to confirm that the reconstruction "
             "is the cause (subsection Gas); a case that fails at CFL 0.25 "
             "is a solver defect worth reporting with its .prm.";
  AssertThrow (false, ExcSolverFailure (message.str ()));
}

template <int dim>
template <typename Attempt, typename Restore>
void
CompressibleFV<dim>::take_with_retries (const Attempt &attempt,
                                        const Restore &restore)
{
  // A step that loses positivity at second order is taken again from U^n
  // with its troubled cells at first order (Positivity retries): the check
  // at the start of stages 2, 3 (evaluate_residual, while retry_allowed)
  // and after the last stage throws RetryStep. (A state that is bad at
  // the start of a step is reported: there is nothing to go back to.)
  for (unsigned int k = 0;; ++k)
    try
    {
      attempt (k);
      retry_allowed = false;
      if (may_retry ())
        check_step_positivity (k);
      break;
    }
    catch (const RetryStep &)
    {
      std::copy (U0.begin (), U0.end (), U.begin ());
      restore ();
      retried_step = true;
    }
  retry_allowed = false;
  finish_retries ();
}

template <int dim>
double
CompressibleFV<dim>::advance (const double max_dt)
{
  if (mesh.moving)
    return advance_moving (max_dt);
  // SSP Runge–Kutta in Shu–Osher form (Shu & Osher 1988): U^(k) = a_k U^n +
  // (1 - a_k)(U^(k-1) + dt L(U^(k-1))). The first stage's residual also
  // gives the CFL step, so no residual is evaluated twice.
  static constexpr double rk2[] = {0., 0.5}, rk3[] = {0., 0.75, 1. / 3.};
  static constexpr double tau[]  = {0., 1., 0.5};
  const double           *a      = parameters.runge_kutta == 2 ? rk2 : rk3;
  const unsigned int      stages = parameters.runge_kutta;
  constexpr unsigned int  nc     = dim + 2;
  const auto              start  = std::chrono::steady_clock::now ();
  std::copy (U.begin (), U.end (), U0.begin ());
  double dt = 0, largest = 0;
  take_with_retries (
      [&] (const unsigned int attempt)
      {
        largest = 0;
        for (unsigned int stage = 0; stage < stages; ++stage)
        {
          retry_allowed = may_retry () && stage > 0 &&
                          attempt < parameters.positivity_retries;
          const double rate = evaluate_residual ();
          add_stage_loads (stage);
          if (stage == 0)
            dt = std::min (max_dt,
                           parameters.cfl / Utilities::MPI::max (rate, comm));
          largest = std::max (largest, rate);
          if (stage_hook)
            stage_hook (stage, current_time + tau[stage] * dt);
          for (unsigned int i = 0; i < mesh.n_owned; ++i)
          {
            const double factor = dt / mesh.volume[i];
            for (unsigned int c = 0; c < nc; ++c)
            {
              const std::size_t k = std::size_t (i) * nc + c;
              U[k]                = a[stage] * U0[k] +
                     (1 - a[stage]) * (U[k] + factor * residual[k]);
            }
          }
        }
      },
      [&] () {});
  // The next step's estimate (stable_step).
  rate_estimate = Utilities::MPI::max (largest, comm);
  if (settings.turbulence.active)
    advance_turbulence (dt);
  return finish_step (dt, stages, start);
}

template <int dim> CompressibleFV<dim>::~CompressibleFV () = default;

template <int dim>
void
CompressibleFV<dim>::set_gap_source (GapSource source, const double closed_gap)
{
  AssertThrow (mesh.vertex_position.empty (),
               ExcInternalError ("set_gap_source() must come before "
                                 "setup()"));
  gap_source        = std::move (source);
  source_closed_gap = closed_gap;
}

template <int dim>
void
CompressibleFV<dim>::set_position_source (PositionSource   source,
                                          MovingVertexTest moves)
{
  AssertThrow (mesh.vertex_position.empty (),
               ExcInternalError ("set_position_source() must come before "
                                 "setup()"));
  position_source = std::move (source);
  source_moves    = std::move (moves);
}

template <int dim>
double
CompressibleFV<dim>::stable_step ()
{
  if (rate_estimate <= 0)
  {
    if (mesh.moving)
      estimate_first_rate (std::numeric_limits<double>::max ());
    else
      rate_estimate = Utilities::MPI::max (evaluate_residual (), comm);
  }
  return parameters.cfl / rate_estimate;
}

template <int dim>
void
CompressibleFV<dim>::place_vertices (const double tau)
{
  // The vertices the motion moves: x = (1 - tau) x_old + tau x_new (the
  // others never leave their place).
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      mesh.vertex_position[v * dim + d] =
          (1 - tau) * old_position[v * dim + d] +
          tau * new_position[v * dim + d];
}

template <int dim>
void
CompressibleFV<dim>::estimate_first_rate (const double max_dt)
{
  // The rate of the mesh at rest gives a trial step, the rate with the
  // faces moving over it the estimate (a body that starts impulsively
  // sweeps the gas at its full speed in the first step). The geometry
  // stays at the start.
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      old_position[v * dim + d] = mesh.vertex_position[v * dim + d];
  std::fill (mesh.face_speed.begin (), mesh.face_speed.end (), 0.);
  std::fill (mesh.boundary_speed.begin (), mesh.boundary_speed.end (), 0.);
  const double at_rest = Utilities::MPI::max (evaluate_residual (), comm);
  const double trial   = std::min (max_dt, parameters.cfl / at_rest);
  mesh_positions (current_time + trial, new_position);
  place_vertices (1);
  fv::compute_swept_volumes (mesh, old_position.data ());
  place_vertices (0);
  set_face_speeds (trial);
  rate_estimate =
      std::max (at_rest, Utilities::MPI::max (evaluate_residual (), comm));
}

template <int dim>
std::array<double, 3>
CompressibleFV<dim>::mesh_motion_solver_cost () const
{
  if (!laplacian)
    return {{0, 0, 0}};
  return {{double (laplacian->n_solves),
           double (laplacian->n_iterations),
           laplacian->seconds}};
}

template <int dim>
void
CompressibleFV<dim>::mesh_positions (const double t, std::vector<double> &x)
{
  if (position_source)
    position_source (t, x);
  else
  {
    parameters.motion.positions (t, x);
    if (laplacian)
      laplacian->solve (x);
  }
  // Axisymmetric: the axis stays the axis (a vertex on it slides along x).
  for (const unsigned int v : axis_vertex)
    x[v * dim + 1] = 0;
}

template <int dim>
void
CompressibleFV<dim>::close_cells (const std::vector<double> &position)
{
  if (mesh.closed.empty ())
    return;
  // A cell is closed for the step when the gap at its centre at the end
  // of the step is below the closing gap; the same on every rank that
  // holds it (the positions are).
  constexpr unsigned int nv = GeometryInfo<dim>::vertices_per_cell;
  const double           gap =
      gap_source ? source_closed_gap : parameters.motion.closing_gap ();
  for (unsigned int c = 0; c < mesh.n_local; ++c)
  {
    double x[dim] = {};
    for (unsigned int k = 0; k < nv; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        x[d] += position[mesh.cell_vertex[c * nv + k] * dim + d] / nv;
    mesh.closed[c] =
        (gap_source ? gap_source (x) : parameters.motion.gap (x)) < gap;
  }
  mesh.closed_face.clear ();
  for (unsigned int f = 0; f < mesh.left.size (); ++f)
    if (mesh.closed[mesh.left[f]] || mesh.closed[mesh.right[f]])
      mesh.closed_face.push_back (f);
  mesh.closed_face_area.resize (mesh.closed_face.size ());
  mesh.closed_face_energy_flux.assign (mesh.closed_face.size (), 0.);
}

template <int dim>
std::array<double, 2>
CompressibleFV<dim>::max_boundary_impedance_and_density (
    const unsigned int slot) const
{
  constexpr unsigned int nc      = dim + 2;
  const double           gamma   = parameters.gamma;
  double                 largest = 0, densest = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if (boundary_slot[f] == slot)
    {
      const double *u   = &U[std::size_t (mesh.boundary_cell[f]) * nc];
      double        ke2 = 0;
      for (unsigned int d = 0; d < dim; ++d)
        ke2 += u[1 + d] * u[1 + d];
      const double p = (gamma - 1) * (u[dim + 1] - 0.5 * ke2 / u[0]);
      largest        = std::max (largest, std::sqrt (gamma * p * u[0]));
      densest        = std::max (densest, u[0]);
    }
  return {{Utilities::MPI::max (largest, comm),
           Utilities::MPI::max (densest, comm)}};
}

template <int dim>
void
CompressibleFV<dim>::mark_first_order (const unsigned int cell)
{
  // The cell and its owned neighbours (a ghost neighbour that fails is
  // marked by its owner in the next attempt).
  if (first_order_flag.size () != mesh.n_owned)
    first_order_flag.assign (mesh.n_owned, 0);
  auto mark = [&] (const unsigned int i)
  {
    if (i < mesh.n_owned && !first_order_flag[i])
    {
      first_order_flag[i] = 1;
      first_order_cells.push_back (i);
    }
  };
  mark (cell);
  for (unsigned int k = mesh.neighbour_start[cell];
       k < mesh.neighbour_start[cell + 1];
       ++k)
    mark (mesh.neighbour[k]);
}

template <int dim>
void
CompressibleFV<dim>::check_step_positivity (const unsigned int attempt)
{
  if (!mark_non_positive_cells ())
    return;
  if (attempt < parameters.positivity_retries)
    throw RetryStep ();
  // Retries exhausted: report the state the step left.
  constexpr unsigned int nc = dim + 2;
  fv::compute_primitive (mesh, settings, U.data (), W.begin ());
  int bad = -1;
  for (unsigned int i = 0; i < mesh.n_owned && bad < 0; ++i)
    if (!(W.local_element (i * nc) > 0 &&
          W.local_element (i * nc + nc - 1) > 0))
      bad = i;
  report_failure (bad);
}

template <int dim>
void
CompressibleFV<dim>::finish_retries ()
{
  // After a step: count a retried step and its first-order cells, clear
  // the marks (they hold for one step).
  if (!retried_step)
    return;
  ++retried_steps;
  retried_cells +=
      Utilities::MPI::sum ((unsigned long)(first_order_cells.size ()), comm);
  for (const unsigned int i : first_order_cells)
    first_order_flag[i] = 0;
  first_order_cells.clear ();
  retried_step = false;
}

template <int dim>
bool
CompressibleFV<dim>::mark_non_positive_cells ()
{
  // The conserved state after the last stage: rho > 0 and p > 0 (and
  // finite), as compute_primitive will require at the next step.
  constexpr unsigned int nc  = dim + 2;
  bool                   any = false;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const double *u       = &U[std::size_t (i) * nc];
    double        kinetic = 0;
    for (unsigned int d = 0; d < dim; ++d)
      kinetic += 0.5 * u[1 + d] * u[1 + d] / u[0];
    const double p = (parameters.gamma - 1) * (u[dim + 1] - kinetic);
    if (!(u[0] > 0 && p > 0))
    {
      mark_first_order (i);
      any = true;
    }
  }
  return Utilities::MPI::max (any ? 1 : 0, comm) > 0;
}

template <int dim>
std::string
CompressibleFV<dim>::step_limit_report () const
{
  // The limiting cell of this rank, then the lowest rank holding the
  // global one writes the sentence.
  double       local = -1;
  unsigned int cell  = 0;
  for (unsigned int i = 0; i < mesh.n_owned && i < mesh.rate.size (); ++i)
    if (mesh.rate[i] / mesh.volume[i] > local)
    {
      local = mesh.rate[i] / mesh.volume[i];
      cell  = i;
    }
  const double       global  = Utilities::MPI::max (local, comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes (comm);
  const unsigned int root    = Utilities::MPI::min (
      local == global && local >= 0 ? Utilities::MPI::this_mpi_process (comm)
                                    : n_ranks,
      comm);
  std::string text;
  if (root < n_ranks && Utilities::MPI::this_mpi_process (comm) == root)
  {
    constexpr unsigned int nc      = dim + 2;
    const double          *u       = &U[std::size_t (cell) * nc];
    const double           rho     = u[0];
    double                 kinetic = 0, speed2 = 0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      kinetic += 0.5 * u[1 + d] * u[1 + d] / rho;
      speed2 += u[1 + d] * u[1 + d] / (rho * rho);
    }
    const double p = (parameters.gamma - 1) * (u[dim + 1] - kinetic);
    const double c = std::sqrt (std::max (0., parameters.gamma * p / rho));
    const double h = cell_size (cell);
    const double T = p / (rho * parameters.gas_constant);
    const double nu =
        settings.viscous
            ? std::max (4. / 3., parameters.gamma / parameters.prandtl) *
                  settings.viscosity_at (T) / rho
            : 0.;
    const double       acoustic = h / (std::sqrt (speed2) + c);
    const double       viscous  = nu > 0 ? h * h / (2 * dim * nu) : 0;
    std::ostringstream out;
    out << "the step is set at (";
    for (unsigned int d = 0; d < dim; ++d)
      out << (d ? ", " : "") << mesh.centroid[cell * dim + d];
    out << "): rho = " << rho << ", |u| = " << std::sqrt (speed2)
        << ", c = " << c << ", p = " << p << ", cell size " << h
        << "; acoustic step h/(|u| + c) = " << acoustic;
    if (nu > 0)
      out << ", viscous step h^2/(2 dim nu) = " << viscous << " (nu = " << nu
          << " m^2/s)";
    if (nu > 0 && viscous < acoustic)
      out << ": the viscous limit, which grows as 1/rho: a near-vacuum "
             "cell of a Navier-Stokes run";
    text = out.str ();
  }
  return root < n_ranks ? Utilities::MPI::broadcast (comm, text, root)
                        : std::string ();
}

template <int dim>
double
CompressibleFV<dim>::closed_area () const
{
  // Without gap closure (the same on every rank) no cell closes: skip the
  // reduction, which a scene calls every gas step.
  if (mesh.closed.empty ())
    return 0;
  double area = 0;
  for (unsigned int k = 0; k < mesh.closed_face.size (); ++k)
  {
    const unsigned int f = mesh.closed_face[k];
    const bool l = mesh.closed[mesh.left[f]], r = mesh.closed[mesh.right[f]];
    if (l != r && (l ? mesh.right_owned[f] : mesh.left_owned[f]))
      area += mesh.area[f];
  }
  return Utilities::MPI::sum (area, comm);
}

template <int dim>
double
CompressibleFV<dim>::boundary_mass_outflow () const
{
  return Utilities::MPI::sum (mass_outflow, comm);
}

template <int dim>
double
CompressibleFV<dim>::moving_cell_fraction () const
{
  double owned = 0;
  for (const unsigned int c : mesh.moving_cell)
    owned += c < mesh.n_owned;
  return Utilities::MPI::sum (owned, comm) / n_cells ();
}

template <int dim>
void
CompressibleFV<dim>::set_face_speeds (const double dt)
{
  // A face on the axis of an axisymmetric mesh has no area and sweeps no
  // volume: it stays at rest.
  auto speed = [dt] (const double swept, const double area)
  { return area > 0 ? swept / (dt * area) : 0.; };
  for (const unsigned int f : mesh.moving_face)
    mesh.face_speed[f] = speed (mesh.face_swept[f], mesh.area[f]);
  for (const unsigned int f : mesh.moving_boundary_face)
    mesh.boundary_speed[f] =
        speed (mesh.boundary_swept[f], mesh.boundary_area[f]);
}

template <int dim>
void
CompressibleFV<dim>::add_stage_loads (const unsigned int stage)
{
  // Weight b_k of stage k's residual in the step: U^(n+1) = U^n + dt sum_k
  // b_k L(U^(k)), b_k = (1 - a_k) prod_{j > k} (1 - a_j) of the Shu–Osher
  // coefficients a_k (SSP-RK2: 1/2, 1/2; SSP-RK3: 1/6, 1/6, 2/3), so that
  // the step's impulse and work are exactly those the cells received.
  static constexpr double b2[] = {0.5, 0.5}, b3[] = {1. / 6, 1. / 6, 2. / 3};
  const double            b = (parameters.runge_kutta == 2 ? b2 : b3)[stage];
  if (stage == 0)
  {
    std::fill (step_force.begin (), step_force.end (), 0.);
    std::fill (step_power.begin (), step_power.end (), 0.);
    std::fill (step_normal_stress.begin (), step_normal_stress.end (), 0.);
    std::fill (
        step_tangential_force.begin (), step_tangential_force.end (), 0.);
    std::fill (step_face_flux.begin (), step_face_flux.end (), 0.);
    std::fill (step_boundary_flux.begin (), step_boundary_flux.end (), 0.);
  }
  // k–epsilon: the mass the cells received through each face over the
  // step per dt (each stage's flux through its stage's area).
  for (std::size_t f = 0; f < step_face_flux.size (); ++f)
    step_face_flux[f] += b * mesh.face_mass_flux[f] * mesh.area[f];
  for (std::size_t f = 0; f < step_boundary_flux.size (); ++f)
    step_boundary_flux[f] +=
        b * mesh.boundary_mass_flux[f] * mesh.boundary_area[f];
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
  {
    const double  A  = b * mesh.boundary_area[f];
    const double *t  = &mesh.boundary_traction[f * dim];
    const double *n  = &mesh.boundary_normal[f * dim];
    double        tn = 0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      step_force[f * dim + d] += A * t[d];
      tn += t[d] * n[d];
    }
    step_normal_stress[f] += b * tn;
    for (unsigned int d = 0; d < dim; ++d)
      step_tangential_force[f * dim + d] += A * (t[d] - tn * n[d]);
    step_power[f] += A * mesh.boundary_energy_flux[f];
  }
  if (stage == 0)
    step_closed_power = 0;
  for (unsigned int k = 0; k < mesh.closed_face.size (); ++k)
    step_closed_power +=
        b * mesh.area[mesh.closed_face[k]] * mesh.closed_face_energy_flux[k];
}

template <int dim>
double
CompressibleFV<dim>::finish_step (
    const double                                 dt,
    const unsigned int                           stages,
    const std::chrono::steady_clock::time_point &start)
{
  for (unsigned int f = 0; f < step_power.size (); ++f)
    boundary_work_done[f] += dt * step_power[f];
  // The mass that left through the boundary faces (of owned cells) over
  // the step, with the stages' weights: what the cells lost.
  for (const double flux : step_boundary_flux)
    mass_outflow += dt * flux;
  closed_wall_work += dt * step_closed_power;
  step_closed_power = 0;
  current_time += dt;
  ++step_count;
  stage_count += stages;
  step_seconds +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  return dt;
}

template <int dim>
void
CompressibleFV<dim>::setup_motion ()
{
  mesh.moving        = parameters.motion.moving () || position_source;
  reference_position = mesh.vertex_position;
  if (!mesh.moving)
    return;
  // Vertices on the domain boundary (from owned and ghost cells, so that
  // every rank flags a shared vertex alike), and the smallest cell size.
  const unsigned int         nv = GeometryInfo<dim>::vertices_per_cell;
  std::vector<unsigned char> on_boundary (mesh.vertex_position.size () / dim,
                                          0);
  double                     h = std::numeric_limits<double>::max ();
  for (unsigned int i = 0; i < mesh.n_local; ++i)
  {
    const auto cell = local_cells[i];
    if (i < mesh.n_owned)
      h = std::min (h, cell->minimum_vertex_distance ());
    for (const auto f : cell->face_indices ())
      if (cell->face (f)->at_boundary ())
        for (unsigned int k = 0; k < GeometryInfo<dim>::vertices_per_face; ++k)
          on_boundary[mesh.cell_vertex
                          [i * nv + GeometryInfo<dim>::face_to_cell_vertices (
                                        f, k)]] = 1;
  }
  h = Utilities::MPI::min (h, comm);
  parameters.motion.initialize (mesh.vertex_position,
                                on_boundary,
                                std::vector<double> (on_boundary.size (), h));
  if (position_source)
  {
    // The vertices the source may move (all without a test).
    std::vector<unsigned char> moves (on_boundary.size (), 1);
    if (source_moves)
      for (std::size_t v = 0; v < moves.size (); ++v)
      {
        Point<dim> x;
        for (unsigned int d = 0; d < dim; ++d)
          x[d] = mesh.vertex_position[v * dim + d];
        moves[v] = source_moves (x);
      }
    fv::set_moving_vertices (mesh, moves);
  }
  else
    fv::set_moving_vertices (mesh, parameters.motion.moving_vertices ());
  if (parameters.motion.laplacian ())
  {
    laplacian = std::make_unique<LaplacianMeshMotion<dim>> ();
    laplacian->setup (triangulation,
                      local_cells,
                      mesh.cell_vertex,
                      mesh.vertex_position,
                      parameters.motion.fixed_vertices (),
                      parameters.motion.stiffening (),
                      parameters.motion.solver_tolerance ());
  }
  if (gap_source)
    mesh.closed.assign (mesh.n_local, 0);
  else if (parameters.motion.closes_gaps ())
  {
    // Gap closure: each body is the hole at its centre.
    std::vector<double> radii;
    for (const auto &c : parameters.motion.body_centers ())
      for (unsigned int h = 0; h < parameters.hole_centers.size (); ++h)
        if (c.distance (parameters.hole_centers[h]) <=
            1e-9 * parameters.hole_radii[h])
          radii.push_back (parameters.hole_radii[h]);
    parameters.motion.set_body_radii (radii);
    mesh.closed.assign (mesh.n_local, 0);
  }
  const unsigned int nf = mesh.left.size (), nb = mesh.boundary_cell.size ();
  mesh.face_speed.assign (nf, 0.);
  mesh.face_swept.assign (nf, 0.);
  mesh.boundary_speed.assign (nb, 0.);
  mesh.boundary_swept.assign (nb, 0.);
  mesh.boundary_wall_velocity.assign (std::size_t (nb) * dim, 0.);
  mesh.cell_swept.assign (mesh.n_owned, 0.);
  old_position = mesh.vertex_position;
  new_position = mesh.vertex_position;
  volume0      = mesh.volume;
  // The mesh at t = 0 (the motion may displace it already).
  mesh_positions (0., mesh.vertex_position);
  worst_jacobian = 1;
  worst_aspect   = 1;
  check_mesh_quality (mesh.vertex_position, 0., true);
  fv::compute_metrics (mesh, true, settings.venkat_k);
  rate_estimate = 0;
}

template <int dim>
double
CompressibleFV<dim>::advance_moving (const double max_dt)
{
  static constexpr double rk2[] = {0., 0.5}, rk3[] = {0., 0.75, 1. / 3.};
  // The stage times as fractions of the step.
  static constexpr double tau2[] = {0., 1.}, tau3[] = {0., 1., 0.5};
  const bool              three  = parameters.runge_kutta == 3;
  const double           *a      = three ? rk3 : rk2;
  const double           *tau    = three ? tau3 : tau2;
  const unsigned int      stages = parameters.runge_kutta;
  constexpr unsigned int  nc     = dim + 2;
  constexpr unsigned int  nfv    = GeometryInfo<dim>::vertices_per_face;
  const auto              start  = std::chrono::steady_clock::now ();
  std::copy (U.begin (), U.end (), U0.begin ());
  std::copy (mesh.volume.begin (), mesh.volume.end (), volume0.begin ());
  for (const unsigned int v : mesh.moving_vertex)
    for (unsigned int d = 0; d < dim; ++d)
      old_position[v * dim + d] = mesh.vertex_position[v * dim + d];
  if (rate_estimate <= 0)
    estimate_first_rate (max_dt);
  const auto   place = [this] (const double tau) { place_vertices (tau); };
  const double dt    = std::min (max_dt, parameters.cfl / rate_estimate);
  // The mesh motion's share of the step (positions, quality, swept
  // volumes, metrics, face speeds), for the cost split of coupled runs.
  auto motion_start = std::chrono::steady_clock::now ();
  auto add_motion   = [&] ()
  {
    const auto now = std::chrono::steady_clock::now ();
    motion_seconds +=
        std::chrono::duration<double> (now - motion_start).count ();
    motion_start = now;
  };
  mesh_positions (current_time + dt, new_position);
  // Closed cells first: the quality limits are for the cells that stay open.
  close_cells (new_position);
  check_mesh_quality (new_position, current_time + dt);
  place (1);
  fv::compute_swept_volumes (mesh, old_position.data ());
  // No-slip walls move with their vertices.
  for (const unsigned int f : mesh.moving_boundary_face)
    for (unsigned int d = 0; d < dim; ++d)
    {
      double sum = 0;
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const unsigned int v = mesh.boundary_face_vertex[f * nfv + k];
        sum += new_position[v * dim + d] - old_position[v * dim + d];
      }
      mesh.boundary_wall_velocity[f * dim + d] = sum / (nfv * dt);
    }
  add_motion ();
  double largest  = 0;
  int    inverted = -1;
  take_with_retries (
      [&] (const unsigned int attempt)
      {
        largest  = 0;
        inverted = -1;
        for (unsigned int stage = 0; stage < stages; ++stage)
        {
          // The geometry at the stage's time (at tau = 0 that of the step's
          // start, current already).
          motion_start = std::chrono::steady_clock::now ();
          place (tau[stage]);
          if (tau[stage] > 0)
            fv::update_moving_metrics (mesh);
          // Each face moves at the speed that sweeps its step volume.
          set_face_speeds (dt);
          add_motion ();
          retry_allowed = may_retry () && stage > 0 &&
                          attempt < parameters.positivity_retries;
          largest = std::max (largest, evaluate_residual ());
          add_stage_loads (stage);
          if (stage_hook)
            stage_hook (stage, current_time + tau[stage] * dt);
          // Shu–Osher form for the extensive variables V U and the volume.
          for (unsigned int i = 0; i < mesh.n_owned; ++i)
          {
            const double V  = mesh.volume[i];
            const double Vk = a[stage] * volume0[i] +
                              (1 - a[stage]) * (V + mesh.cell_swept[i]);
            if (!(Vk > 0) && inverted < 0)
              inverted = i;
            for (unsigned int c = 0; c < nc; ++c)
            {
              const std::size_t k = std::size_t (i) * nc + c;
              U[k]                = (a[stage] * volume0[i] * U0[k] +
                      (1 - a[stage]) * (V * U[k] + dt * residual[k])) /
                     Vk;
            }
            mesh.volume[i] = Vk;
          }
        }
      },
      [&] ()
      {
        std::copy (volume0.begin (), volume0.end (), mesh.volume.begin ());
        place (0);
        fv::update_moving_metrics (mesh);
      });
  if (tau[stages - 1] != 1)
  {
    place (1);
    fv::update_moving_metrics (mesh);
  }
  if (Utilities::MPI::max (inverted, comm) >= 0)
  {
    std::ostringstream where;
    if (inverted >= 0)
      where << "a cell at (" << mesh.centroid[inverted * dim] << ", "
            << mesh.centroid[inverted * dim + 1]
            << (dim == 3
                    ? ", " + std::to_string (mesh.centroid[inverted * dim + 2])
                    : std::string ())
            << ")";
    const auto  all = Utilities::MPI::all_gather (comm, where.str ());
    std::string cell;
    for (const auto &w : all)
      if (!w.empty () && cell.empty ())
        cell = w;
    AssertThrow (
        false,
        ExcSolverFailure ("the moving gas mesh inverted " + cell +
                          " at t = " + std::to_string (current_time + dt) +
                          " s (its volume became non-positive): the "
                          "mesh motion (subsection Gas/Mesh motion) "
                          "moves vertices too far"));
  }
  rate_estimate = Utilities::MPI::max (largest, comm);
  if (settings.turbulence.active)
    advance_turbulence (dt);
  return finish_step (dt, stages, start);
}

template <int dim>
void
CompressibleFV<dim>::check_mesh_quality (const std::vector<double> &position,
                                         const double               time,
                                         const bool                 all)
{
  const double min_jacobian = parameters.motion.minimum_scaled_jacobian ();
  const double max_aspect   = parameters.motion.maximum_aspect_ratio ();
  int          bad          = -1;
  double       worst = 1, widest = 1, bad_jacobian = 0, bad_aspect = 0;
  const unsigned int n = all ? mesh.n_owned : mesh.moving_cell.size ();
  for (unsigned int k = 0; k < n; ++k)
  {
    const unsigned int i = all ? k : mesh.moving_cell[k];
    if (i >= mesh.n_owned)
      continue;
    double       aspect = 1;
    const double jacobian =
        fv::cell_quality (mesh, i, position.data (), aspect);
    // A closed cell (gap closure) carries no flux for the step: it need
    // not keep a good shape (not even convex corners), only a positive
    // volume, which holds its mass until it reopens.
    if (!mesh.closed.empty () && mesh.closed[i])
    {
      if (bad < 0 && !(fv::cell_volume (mesh, i, position.data ()) > 0))
      {
        bad          = i;
        bad_jacobian = jacobian;
        bad_aspect   = aspect;
      }
      continue;
    }
    worst  = std::min (worst, jacobian);
    widest = std::max (widest, aspect);
    if (bad < 0 && (jacobian < min_jacobian || aspect > max_aspect))
    {
      bad          = i;
      bad_jacobian = jacobian;
      bad_aspect   = aspect;
    }
  }
  worst_jacobian = std::min (worst_jacobian, Utilities::MPI::min (worst, comm));
  worst_aspect   = std::max (worst_aspect, Utilities::MPI::max (widest, comm));
  if (Utilities::MPI::max (bad, comm) < 0)
    return;
  std::ostringstream where;
  if (bad >= 0)
  {
    constexpr unsigned int nv = GeometryInfo<dim>::vertices_per_cell;
    where << "the cell at (";
    for (unsigned int d = 0; d < dim; ++d)
    {
      double x = 0;
      for (unsigned int k = 0; k < nv; ++k)
        x += position[mesh.cell_vertex[bad * nv + k] * dim + d] / nv;
      where << x << (d + 1 < dim ? ", " : ")");
    }
    if (!mesh.closed.empty () && mesh.closed[bad])
      where << " (closed by the gap closure) would reach a non-positive "
               "volume";
    else
      where << " would reach a scaled Jacobian of " << bad_jacobian
            << " and an aspect ratio of " << bad_aspect;
  }
  std::string cell;
  for (const auto &w : Utilities::MPI::all_gather (comm, where.str ()))
    if (cell.empty ())
      cell = w;
  std::ostringstream message;
  message << "the moving gas mesh degenerates at t = " << time << " s: " << cell
          << " (limits: Minimum scaled Jacobian " << min_jacobian
          << ", Maximum aspect ratio " << max_aspect
          << ", subsection Gas/Mesh motion). The state at t = " << current_time
          << " s is the last good one. Move the mesh less (a larger rigid or "
             "blend zone, a smaller displacement) or stop before this time.";
  AssertThrow (false, ExcSolverFailure (message.str ()));
}

template <int dim>
double
CompressibleFV<dim>::volume_error () const
{
  double error = 0;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    error = std::max (
        error,
        std::abs (mesh.volume[i] -
                  fv::cell_volume (mesh, i, mesh.vertex_position.data ())) /
            mesh.volume[i]);
  return Utilities::MPI::max (error, comm);
}

template <int dim>
double
CompressibleFV<dim>::ns_per_cell_stage () const
{
  const double local =
      stage_count > 0 ? 1e9 * step_seconds /
                            (double (stage_count) * std::max (1u, mesh.n_owned))
                      : 0.;
  return Utilities::MPI::max (local, comm);
}

template <int dim>
unsigned long
CompressibleFV<dim>::n_fallbacks () const
{
  return Utilities::MPI::sum (fallback_count, comm);
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::boundary_load (const unsigned int slot,
                                    const Load         kind) const
{
  return load_of (
      slot,
      -1,
      slot == slot_index (BoundarySlot::hole)
          ? parameters.motion.position_of (parameters.hole_center, current_time)
          : parameters.moment_point,
      kind);
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::hole_load (const unsigned int h, const Load kind) const
{
  // About the hole's centre where the mesh motion has taken it.
  return load_of (
      slot_index (BoundarySlot::hole),
      h,
      parameters.motion.position_of (parameters.hole_centers[h], current_time),
      kind);
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::load_of (const unsigned int slot,
                              const int          hole,
                              const Point<dim>  &origin,
                              const Load         kind) const
{
  constexpr unsigned int n_moment = dim == 2 ? 1 : 3;
  std::vector<double>    load (dim + n_moment, 0.);
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if (boundary_slot[f] == slot &&
        (hole < 0 || int (boundary_hole[f]) == hole))
    {
      Tensor<1, dim> force, r;
      for (unsigned int d = 0; d < dim; ++d)
      {
        force[d] =
            kind == Load::step_average
                ? step_force[f * dim + d]
                : mesh.boundary_traction[f * dim + d] * mesh.boundary_area[f];
        r[d] = mesh.boundary_face_centroid[f * dim + d] - origin[d];
      }
      // Axisymmetric: the ring's radial forces cancel about the axis and
      // so do their moments; only the axial force is a force of the body.
      if (parameters.axisymmetric)
        force[1] = 0;
      for (unsigned int d = 0; d < dim; ++d)
        load[d] += force[d];
      if constexpr (dim == 2)
        load[2] +=
            parameters.axisymmetric ? 0. : r[0] * force[1] - r[1] * force[0];
      else
      {
        const Tensor<1, 3> m = cross_product_3d (r, force);
        for (unsigned int d = 0; d < 3; ++d)
          load[3 + d] += m[d];
      }
    }
  std::vector<double> total (load.size ());
  Utilities::MPI::sum (ArrayView<const double> (load.data (), load.size ()),
                       comm,
                       ArrayView<double> (total.data (), total.size ()));
  return total;
}

template <int dim>
double
CompressibleFV<dim>::boundary_work (const int slot, const int hole) const
{
  double work = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if ((slot < 0 || boundary_slot[f] == slot) &&
        (hole < 0 || int (boundary_hole[f]) == hole))
      work += boundary_work_done[f];
  // All faces: with the walls of closed cells.
  if (slot < 0 && hole < 0)
    work += closed_wall_work;
  return Utilities::MPI::sum (work, comm);
}

template <int dim>
std::array<double, dim + 2>
CompressibleFV<dim>::conserved_totals () const
{
  constexpr unsigned int nc = dim + 2;
  std::array<double, nc> totals{};
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    for (unsigned int c = 0; c < nc; ++c)
      totals[c] += mesh.volume[i] * U[std::size_t (i) * nc + c];
  std::array<double, nc> result;
  Utilities::MPI::sum (ArrayView<const double> (totals.data (), nc),
                       comm,
                       ArrayView<double> (result.data (), nc));
  // Axisymmetric: the rings' radial momenta cancel about the axis (the
  // body of gas has axial momentum only).
  if (parameters.axisymmetric)
    result[2] = 0;
  return result;
}

template <int dim>
void
CompressibleFV<dim>::write_cells_csv (const std::string &filename) const
{
  constexpr unsigned int nc = dim + 2;
  std::vector<double>    local;
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    for (unsigned int d = 0; d < dim; ++d)
      local.push_back (mesh.centroid[i * dim + d]);
    const auto w =
        euler::primitive<dim> (&U[std::size_t (i) * nc], parameters.gamma);
    local.push_back (w.rho);
    for (unsigned int d = 0; d < dim; ++d)
      local.push_back (w.u[d]);
    local.push_back (w.p);
    local.push_back (mesh.volume[i]);
    if (turbulent ())
    {
      const double k = mesh.turbulence[2 * i], eps = mesh.turbulence[2 * i + 1];
      local.push_back (k);
      local.push_back (eps);
      local.push_back (settings.turbulence.c_mu * w.rho * k * k / eps);
    }
  }
  const auto all = Utilities::MPI::gather (comm, local, 0);
  if (Utilities::MPI::this_mpi_process (comm) != 0)
    return;
  std::ofstream out (filename);
  AssertThrow (out.good (), ExcInputError ("cannot write <" + filename + ">"));
  const char *axes[3] = {"x", "y", "z"};
  for (unsigned int d = 0; d < dim; ++d)
    out << axes[d] << ",";
  out << "rho";
  for (unsigned int d = 0; d < dim; ++d)
    out << ",u" << axes[d];
  out << ",p,volume" << (turbulent () ? ",k,epsilon,mu_t" : "") << "\n"
      << std::setprecision (std::numeric_limits<double>::max_digits10);
  const unsigned int row = dim + nc + 1 + (turbulent () ? 3 : 0);
  for (const auto &part : all)
    for (std::size_t k = 0; k + row <= part.size (); k += row)
      for (unsigned int c = 0; c < row; ++c)
        out << part[k + c] << (c + 1 < row ? "," : "\n");
}

template <int dim>
std::string
CompressibleFV<dim>::write_fields (const std::string &directory,
                                   const unsigned int index,
                                   const bool         vtu,
                                   const bool         hdf5)
{
  constexpr unsigned int              nc = dim + 2;
  const unsigned int                  n  = triangulation.n_active_cells ();
  std::vector<dealii::Vector<double>> fields (dim + 4 + (turbulent () ? 3 : 0),
                                              dealii::Vector<double> (n));
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
  {
    const auto w =
        euler::primitive<dim> (&U[std::size_t (i) * nc], parameters.gamma);
    const unsigned int c      = local_cells[i]->active_cell_index ();
    double             speed2 = 0;
    fields[0][c]              = w.rho;
    for (unsigned int d = 0; d < dim; ++d)
    {
      fields[1 + d][c] = w.u[d];
      speed2 += w.u[d] * w.u[d];
    }
    fields[dim + 1][c] = w.p;
    fields[dim + 2][c] = w.p / (w.rho * parameters.gas_constant);
    fields[dim + 3][c] =
        std::sqrt (speed2) / std::sqrt (parameters.gamma * w.p / w.rho);
    if (turbulent ())
    {
      const double k = mesh.turbulence[2 * i], eps = mesh.turbulence[2 * i + 1];
      fields[dim + 4][c] = k;
      fields[dim + 5][c] = eps;
      fields[dim + 6][c] = settings.turbulence.c_mu * w.rho * k * k / eps;
    }
  }
  // A moving mesh is written where it is now.
  if (mesh.moving)
    for (unsigned int i = 0; i < mesh.n_owned; ++i)
      for (const auto v : local_cells[i]->vertex_indices ())
        for (unsigned int d = 0; d < dim; ++d)
          local_cells[i]->vertex (v)[d] =
              mesh.vertex_position
                  [mesh.cell_vertex[i * GeometryInfo<dim>::vertices_per_cell +
                                    v] *
                       dim +
                   d];
  DataOut<dim> data_out;
  data_out.attach_triangulation (triangulation);
  const char *names[] = {"density", "velocity_x", "velocity_y", "velocity_z"};
  data_out.add_data_vector (fields[0], names[0], DataOut<dim>::type_cell_data);
  for (unsigned int d = 0; d < dim; ++d)
    data_out.add_data_vector (
        fields[1 + d], names[1 + d], DataOut<dim>::type_cell_data);
  data_out.add_data_vector (
      fields[dim + 1], "pressure", DataOut<dim>::type_cell_data);
  data_out.add_data_vector (
      fields[dim + 2], "temperature", DataOut<dim>::type_cell_data);
  data_out.add_data_vector (
      fields[dim + 3], "mach_number", DataOut<dim>::type_cell_data);
  if (turbulent ())
  {
    data_out.add_data_vector (fields[dim + 4],
                              "turbulent_kinetic_energy",
                              DataOut<dim>::type_cell_data);
    data_out.add_data_vector (
        fields[dim + 5], "dissipation_rate", DataOut<dim>::type_cell_data);
    data_out.add_data_vector (
        fields[dim + 6], "eddy_viscosity", DataOut<dim>::type_cell_data);
  }
  data_out.build_patches ();
  std::string pvtu;
  if (vtu)
    pvtu = data_out.write_vtu_with_pvtu_record (
        directory + "/", "gas", index, comm, 4);
  if (hdf5)
  {
    // Cell data: vertices are not merged (a shared vertex has one value
    // per cell).
    DataOutBase::DataOutFilter filter (
        DataOutBase::DataOutFilterFlags (false, true));
    data_out.write_filtered_data (filter);
    const std::string h5 = "gas_" + Utilities::int_to_string (index, 4) + ".h5";
    data_out.write_hdf5_parallel (filter, directory + "/" + h5, comm);
    xdmf_entries.push_back (
        data_out.create_xdmf_entry (filter, h5, current_time, comm));
    data_out.write_xdmf_file (xdmf_entries, directory + "/gas.xdmf", comm);
  }
  return pvtu;
}

template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
