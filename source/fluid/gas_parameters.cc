#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/fluid/gas_choices.h>
#include <ricochet/fluid/gas_mesh.h>
#include <ricochet/fluid/gas_parameters.h>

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

template <int dim>
void
GasParameters<dim>::declare_parameters (ParameterHandler &prm)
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
  gas_choices::flux ().declare (
      prm,
      "Flux",
      euler::FluxType::hllc,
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
  GasRezone<dim>::Parameters::declare_parameters (prm);
  prm.enter_subsection ("Partition");
  prm.declare_entry (
      "Moving cell weight",
      "1.3",
      Patterns::Double (1, 100),
      "On several ranks, the cost of a cell that the particles' motion "
      "moves (its mesh motion, swept volumes and metrics every step) "
      "relative to a fixed one: 1.3 measured on "
      "parameter_files/coupled-collision-3d.prm (gas 43 us, mesh motion "
      "13 us per cell over 33 steps). The mesh is first split by cell "
      "count; when the ranks' summed weights then differ by more than "
      "Imbalance threshold, it is split again by weight (particles "
      "clustered in one part of the domain). 1: by count only.");
  prm.declare_entry ("Imbalance threshold",
                     "1.05",
                     Patterns::Double (1),
                     "The largest rank's summed weight over the mean above "
                     "which the gas mesh is split again by weight.");
  prm.leave_subsection ();
  prm.declare_entry ("Order",
                     "2",
                     Patterns::Integer (1, 2),
                     "1: piecewise constant; 2: MUSCL with limited "
                     "least-squares gradients of rho, u, p.");
  gas_choices::limiter ().declare (
      prm,
      "Limiter",
      fv::Limiter::characteristic,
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
  gas_choices::domain ().declare (
      prm,
      "Domain",
      gas_choices::Domain::channel,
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
  gas_choices::viscosity_law ().declare (
      prm,
      "Viscosity law",
      fv::ViscosityLaw::constant,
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
  gas_choices::turbulence_model ().declare (
      prm,
      "Model",
      false,
      "none: laminar (or a resolved flow); k-epsilon: the "
      "standard model of Launder & Spalding (1974) for the "
      "Favre-averaged equations (needs Viscosity > 0 and "
      "Order = 2), with Sarkar's compressibility dissipation "
      "and standard wall functions at no-slip walls.");
  gas_choices::near_wall_treatment ().declare (
      prm,
      "Near-wall treatment",
      false,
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
  for (const auto &name : boundary_slot_names ())
  {
    prm.enter_subsection ("Boundary " + name);
    gas_choices::boundary_type ().declare (
        prm,
        "Type",
        fv::Boundary::transmissive,
        "Condition on this side (left/right: x min/max, bottom/top: y, "
        "front/back: z; hole: the hole of a plate with hole). "
        "transmissive: zero-gradient extrapolation; slip wall, symmetry: "
        "zero normal velocity, no viscous traction or heat flux; no-slip "
        "wall: the gas moves with 'Velocity', at 'Wall temperature'; "
        "supersonic inflow: Density, Velocity, Pressure; subsonic inflow: "
        "Total pressure, Total temperature, Flow direction (static "
        "pressure from inside); subsonic outflow: static Pressure "
        "(extrapolation where the outflow is supersonic); velocity "
        "inflow: Density and Velocity (a prescribed mass flux, e.g. a "
        "fluidized bed's distributor; pressure from inside).");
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
                       "No-slip wall: 'adiabatic' (no heat flux), the "
                       "temperature [K] of an isothermal wall, or (Boundary "
                       "hole of a coupled scene with Heat/Enabled) "
                       "'particle': the particles' surface temperature, "
                       "and the heat the gas conducts into them heats them "
                       "(the conjugate exchange).");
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
GasParameters<dim>::place_box_around_holes ()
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
GasParameters<dim>::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection gas (prm, "Gas");
  const std::string           &where = gas.path ();
  gamma = prm.get_double ("Ratio of specific heats");
  parameters::require (gamma > 1,
                       where,
                       "Ratio of specific heats",
                       prm.get ("Ratio of specific heats"),
                       "a number > 1");
  gas_constant = parameters::get_positive (prm, where, "Specific gas constant");
  flux         = gas_choices::flux ().get (prm, where, "Flux");
  order        = prm.get_integer ("Order");
  shock_switch_ratio  = prm.get_double ("Shock switch pressure ratio");
  low_mach_correction = prm.get_bool ("Low Mach correction");
  shock_switch_layers = prm.get_integer ("Shock switch layers");
  limiter             = gas_choices::limiter ().get (prm, where, "Limiter");
  runge_kutta         = prm.get_integer ("Runge-Kutta stages");
  motion.parse_parameters (prm);
  rezone.parse_parameters (prm, motion.minimum_scaled_jacobian ());
  {
    const parameters::Subsection partition (prm, "Partition", gas);
    moving_cell_weight  = prm.get_double ("Moving cell weight");
    imbalance_threshold = prm.get_double ("Imbalance threshold");
  }
  positivity_retries   = prm.get_integer ("Positivity retries");
  const auto cfl_entry = gas.entry ("CFL number");
  cfl                  = cfl_entry.number ();
  cfl_entry.require (cfl > 0 && cfl <= 1, "a number in (0, 1]");
  // With Box margins the corners come from the holes (below) and must not
  // be given: they keep their declared defaults.
  const bool corners_given =
      Utilities::trim (prm.get ("Lower corner")) != "0, 0, 0" ||
      Utilities::trim (prm.get ("Upper corner")) != "1, 0.1, 0.1";
  const auto box_margins_entry  = gas.entry ("Box margins");
  const auto hole_centers_entry = gas.entry ("Hole centers");
  const auto hole_radius_entry  = gas.entry ("Hole radius");
  const bool box_from_margins =
      !Utilities::trim (box_margins_entry.text ()).empty ();
  box_margins_entry.require (
      !(box_from_margins && corners_given),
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
  const auto domain  = gas_choices::domain ().get (prm, where, "Domain");
  plate_with_hole    = domain == gas_choices::Domain::plate_with_hole;
  gmsh               = domain == gas_choices::Domain::gmsh;
  channel_with_holes = domain == gas_choices::Domain::channel_with_holes;
  mesh_file          = prm.get ("Mesh file");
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
        std::find (boundary_slot_names ().begin (),
                   boundary_slot_names ().end (),
                   parts.empty () ? std::string () : parts[0]);
    parameters::require (parts.size () == 2 &&
                             slot_name != boundary_slot_names ().end (),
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
      boundary_ids[value] = slot_name - boundary_slot_names ().begin ();
      if (boundary_ids[value] == slot_index (BoundarySlot::hole))
        hole_ids.push_back (value);
    }
  }
  hole_centers.clear ();
  hole_radii.clear ();
  holes_from_particles =
      (channel_with_holes || gmsh) &&
      Utilities::trim (hole_centers_entry.text ()) == "particles";
  if (!holes_from_particles &&
      !Utilities::trim (hole_centers_entry.text ()).empty ())
    for (const auto &x : parameters::points_of (
             hole_centers_entry.text (), where, hole_centers_entry.name, dim))
    {
      Point<dim> c;
      for (unsigned int d = 0; d < dim; ++d)
        c[d] = x[d];
      hole_centers.push_back (c);
    }
  hole_centers_entry.require (
      holes_from_particles || (!hole_centers.empty () &&
                               (!plate_with_hole || hole_centers.size () == 1)),
      "one point for a plate with hole, one or more for a "
      "channel with holes");
  if (!holes_from_particles)
    hole_center = hole_centers[0];
  for (const auto &r :
       holes_from_particles
           ? std::vector<std::string> ()
           : Utilities::split_string_list (hole_radius_entry.text (), ','))
  {
    const double value = Utilities::string_to_double (r);
    hole_radius_entry.require (value > 0, "radii > 0");
    hole_radii.push_back (value);
  }
  hole_radius_entry.require (
      holes_from_particles || hole_radii.size () == 1 ||
          (channel_with_holes && hole_radii.size () == hole_centers.size ()),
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
  const std::string margins = Utilities::trim (box_margins_entry.text ());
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
    box_margins_entry.require (
        ok && channel_with_holes,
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
      hole_radius_entry.require (
          hole_center[d] - 2 * hole_radii[0] > lower[d] &&
              hole_center[d] + 2 * hole_radii[0] < upper[d],
          "a hole whose square of half width 2 radii lies "
          "inside the box");
  }
  density   = prm.get ("Initial density");
  velocity  = prm.get ("Initial velocity");
  pressure  = prm.get ("Initial pressure");
  viscosity = prm.get_double ("Viscosity");
  viscosity_law =
      gas_choices::viscosity_law ().get (prm, where, "Viscosity law");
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
    const parameters::Subsection section (prm, "Turbulence", gas);
    const std::string           &here = section.path ();
    turbulence.active =
        gas_choices::turbulence_model ().get (prm, here, "Model");
    turbulence.low_reynolds = gas_choices::near_wall_treatment ().get (
        prm, here, "Near-wall treatment");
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
  }
  moment_point = Point<dim> (
      parameters::get_vector<dim> (prm, where, "Moment reference point"));
  const auto &names = boundary_slot_names ();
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
    const parameters::Subsection section (prm, "Boundary " + name, gas);
    const std::string           &here = section.path ();
    fv::BoundaryCondition        bc;
    bc.type = gas_choices::boundary_type ().get (prm, here, "Type");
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
    if (bc.type == fv::Boundary::velocity_inflow)
    {
      bc.rho = parameters::get_positive (prm, here, "Density");
      parameters::require (velocity.norm () > 0,
                           here,
                           "Velocity",
                           prm.get ("Velocity"),
                           "a nonzero velocity into the gas (a velocity "
                           "inflow brings gas in)");
      // A side of a box domain (left, right, bottom, top, front, back:
      // x, y, z low and high) knows its inward normal; a Gmsh boundary's
      // is not known here.
      const unsigned int slot =
          std::find (names.begin (), names.end (), name) - names.begin ();
      if (!gmsh && slot < 2 * dim)
      {
        const double inward = (slot % 2 == 0 ? 1. : -1.) * velocity[slot / 2];
        parameters::require (inward > 0,
                             here,
                             "Velocity",
                             prm.get ("Velocity"),
                             std::string ("a velocity into the gas: a ") +
                                 (slot % 2 == 0 ? "positive " : "negative ") +
                                 "xyz"[slot / 2] + " component on the " + name +
                                 " side");
      }
    }
    if (bc.type == fv::Boundary::no_slip_wall)
    {
      const std::string t = prm.get ("Wall temperature");
      bc.isothermal       = t != "adiabatic";
      bc.conjugate        = t == "particle";
      parameters::require (!bc.conjugate || name == "hole",
                           here,
                           "Wall temperature",
                           t,
                           "'particle' only on Boundary hole (the "
                           "particles' surfaces)");
      if (bc.conjugate)
        // Until the coupling sets the particles' surface temperatures.
        bc.wall_temperature = 293.15;
      else if (bc.isothermal)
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
                              bc.type == fv::Boundary::subsonic_inflow ||
                              bc.type == fv::Boundary::velocity_inflow))
    {
      bc.turbulence_intensity =
          parameters::get_positive (prm, here, "Turbulence intensity");
      bc.turbulence_length =
          parameters::get_positive (prm, here, "Turbulence length scale");
    }
    boundaries.push_back (bc);
  }
  check_axisymmetric ();
}

template <int dim>
void
GasParameters<dim>::check_axisymmetric () const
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
template struct GasParameters<2>;
template struct GasParameters<3>;
} // namespace ricochet
