#include <ricochet/base/exceptions.h>
#include <ricochet/base/progress.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/postprocess/contact_statistics.h>
#include <ricochet/scene/scene.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
Scene<dim>::Scene (MPI_Comm           comm,
                   ParameterHandler  &prm,
                   const InputLayout &layout)
    : comm (comm),
      pcout (std::cout, Utilities::MPI::this_mpi_process (comm) == 0)
{
  simulation.parse_parameters (prm);
  AssertThrow (simulation.dimension == dim, ExcInternalError ());
  solid_parameters.parse_parameters (prm);
  solid_parameters.axisymmetric = simulation.axisymmetric;

  std::map<std::string, SolidMaterial> materials;
  prm.enter_subsection ("Materials");
  for (const auto &name : layout.material_names)
  {
    prm.enter_subsection (name);
    SolidMaterial material;
    material.name = name;
    material.parse_parameters (prm, "Materials/" + name);
    materials[name] = material;
    prm.leave_subsection ();
  }
  prm.leave_subsection ();

  prm.enter_subsection ("Particles");
  particles.resize (layout.n_particles);
  for (unsigned int p = 0; p < layout.n_particles; ++p)
  {
    const std::string where = "Particles/Particle " + std::to_string (p);
    prm.enter_subsection ("Particle " + std::to_string (p));
    particles[p].parse_parameters (prm, where);
    const auto  m = materials.find (particles[p].material);
    std::string names;
    for (const auto &n : layout.material_names)
      names += (names.empty () ? "" : ", ") + n;
    AssertThrow (m != materials.end (),
                 ExcBadParameter (where,
                                  "Material",
                                  particles[p].material,
                                  "one of the names in Materials/Names (" +
                                      names + ")"));
    particle_materials.push_back (m->second);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();

  check_no_initial_overlap (particles);
  if (simulation.axisymmetric)
    check_axisymmetric_particles ();

  coupled = layout.gas;
  if (coupled)
  {
    AssertThrow (!simulation.axisymmetric,
                 ExcBadParameter ("Simulation",
                                  "Two-dimensional model",
                                  "axisymmetric",
                                  "plane (the gas has no axisymmetric mode "
                                  "yet, so coupled scenes are planar 2D or "
                                  "3D)"));
    gas_parameters.parse_parameters (prm);
    if (gas_parameters.holes_from_particles)
    {
      // Gas/Hole centers = particles: hole p at particle p.
      for (const auto &particle : particles)
      {
        gas_parameters.hole_centers.push_back (particle.center);
        gas_parameters.hole_radii.push_back (particle.radius);
      }
      if (gas_parameters.block_size == 0)
        gas_parameters.block_size =
            4 * *std::max_element (gas_parameters.hole_radii.begin (),
                                   gas_parameters.hole_radii.end ());
    }
    AssertThrow (!gas_parameters.motion.moving (),
                 ExcBadParameter ("Gas/Mesh motion",
                                  "Type",
                                  "(not none)",
                                  "none in a coupled scene: the particles "
                                  "move the gas mesh (subsection Coupling)"));
    coupling_parameters.parse_parameters (prm);
    ParticleGasCoupling<dim>::check_scene (particles, gas_parameters);
  }

  contact_parameters.parse_parameters (prm);
  prm.enter_subsection ("Contact");
  for (unsigned int w = 0; w < layout.n_walls; ++w)
  {
    const std::string where = "Contact/Wall " + std::to_string (w);
    prm.enter_subsection ("Wall " + std::to_string (w));
    RigidWall<dim> wall;
    wall.parse_parameters (prm, where);
    AssertThrow (!simulation.axisymmetric ||
                     std::abs (wall.normal[dim - 1]) < 1e-12,
                 ExcBadParameter (where,
                                  "Normal",
                                  prm.get ("Normal"),
                                  "a normal along the axis (y component 0) "
                                  "in an axisymmetric scene"));
    wall.parse_friction (prm, where, contact_parameters);
    walls.push_back (wall);
    prm.leave_subsection ();
    // No particle may start inside a wall.
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      const double distance =
          distance_above_plane (particles[p], wall.point, wall.normal);
      std::ostringstream message;
      message << "particle " << p << " starts inside wall " << w
              << ": its lowest point is " << -distance
              << " m behind the plane (subsection " << where
              << ", entries Point and Normal)";
      AssertThrow (distance >= 0, ExcInputError (message.str ()));
    }
  }
  prm.leave_subsection ();
}

template <int dim>
void
Scene<dim>::check_axisymmetric_particles () const
{
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    const auto       &particle = particles[p];
    const std::string where    = "Particles/Particle " + std::to_string (p);
    auto              fail     = [&] (const std::string &entry,
                     const double       value,
                     const std::string &expected)
    {
      AssertThrow (false,
                   ExcBadParameter (where,
                                    entry,
                                    std::to_string (value),
                                    expected +
                                        " in an axisymmetric scene (x is "
                                        "the axis, y the radius)"));
    };
    if (particle.center[dim - 1] != 0)
      fail ("Center", particle.center[dim - 1], "a center on the axis (y = 0)");
    if (particle.velocity[dim - 1] != 0)
      fail ("Velocity",
            particle.velocity[dim - 1],
            "a velocity along the axis (y component 0)");
    if (particle.angular_velocity.norm () != 0)
      fail ("Angular velocity",
            particle.angular_velocity.norm (),
            "no spin (0, 0, 0)");
    if (particle.local_refinement_direction[dim - 1] != 0)
      fail ("Local refinement direction",
            particle.local_refinement_direction[dim - 1],
            "a direction along the axis (y component 0)");
  }
}

template <int dim>
std::vector<std::string>
Scene<dim>::time_series_columns () const
{
  const char              *axes[3] = {"x", "y", "z"};
  std::vector<std::string> columns{"step", "time", "dt"};
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    const std::string pre = "p" + std::to_string (p) + "_";
    for (unsigned int d = 0; d < dim; ++d)
      columns.push_back (pre + axes[d]);
    for (unsigned int d = 0; d < dim; ++d)
      columns.push_back (pre + "v" + axes[d]);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      columns.push_back (pre + "w" + axes[d]);
    columns.push_back (pre + "kinetic_energy");
    columns.push_back (pre + "internal_energy");
    columns.push_back (pre + "contact_energy");
    columns.push_back (pre + "plastic_work");
  }
  for (const auto name : {"total_kinetic_energy",
                          "total_internal_energy",
                          "total_energy",
                          "total_damping_work",
                          "energy_balance_error"})
    columns.push_back (name);
  for (unsigned int d = 0; d < dim; ++d)
    columns.push_back (std::string ("momentum_") + axes[d]);
  for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
    columns.push_back (std::string ("angular_momentum_") + axes[d]);
  columns.push_back ("max_von_mises_stress");
  for (unsigned int w = 0; w < walls.size (); ++w)
    for (unsigned int p = 0; p < particles.size (); ++p)
      for (const auto part : {"_normal_force", "_tangential_force"})
        columns.push_back ("wall" + std::to_string (w) + "_p" +
                           std::to_string (p) + part);
  if (contact_parameters.particle_contact && particles.size () > 1)
    for (unsigned int p = 0; p < particles.size (); ++p)
      for (unsigned int q = p + 1; q < particles.size (); ++q)
        columns.push_back ("pair" + std::to_string (p) + "_" +
                           std::to_string (q) + "_force");
  if (!walls.empty () ||
      (contact_parameters.particle_contact && particles.size () > 1))
    columns.push_back ("max_penetration");
  if (coupled)
  {
    // The gas, the work exchanged and the gas loads on the particles (as
    // the transfer applied them to the solid's nodes).
    for (const auto name : {"gas_dt", "subcycles", "gas_mass"})
      columns.push_back (name);
    for (unsigned int d = 0; d < dim; ++d)
      columns.push_back (std::string ("gas_momentum_") + axes[d]);
    for (const auto name : {"gas_energy",
                            "gas_boundary_work",
                            "gas_closed_area",
                            "external_work",
                            "transfer_energy_error",
                            "total_energy_balance_error"})
      columns.push_back (name);
    // Per particle: the load as the transfer applied it to the solid's
    // nodes (gas_), and as the gas integrated it on the hole (gas_side_),
    // both about the particle's centroid.
    for (unsigned int p = 0; p < particles.size (); ++p)
      for (const std::string side : {"_gas_", "_gas_side_"})
      {
        const std::string pre = "p" + std::to_string (p) + side;
        for (unsigned int d = 0; d < dim; ++d)
          columns.push_back (pre + "force_" + axes[d]);
        if (dim == 2)
          columns.push_back (pre + "moment");
        else
          for (unsigned int d = 0; d < dim; ++d)
            columns.push_back (pre + "moment_" + axes[d]);
      }
  }
  return columns;
}

template <int dim>
double
Scene<dim>::energy_balance_error (
    const std::vector<ParticleState<dim>> &states) const
{
  // Relative to the initial energy; absolute when that is zero.
  double energy = 0;
  for (const auto &s : states)
    energy += s.kinetic_energy + s.internal_energy + s.contact_energy +
              s.damping_work - s.external_work;
  return initial_energy > 0 ? (energy - initial_energy) / initial_energy
                            : energy;
}

template <int dim>
double
Scene<dim>::total_initial_energy () const
{
  return initial_energy + initial_gas_energy;
}

template <int dim>
double
Scene<dim>::total_energy_balance_error (
    const std::vector<ParticleState<dim>> &states) const
{
  // Gas + particles + what the gas gave away through the channel's sides
  // (not the holes: that is the particles' external work) against the
  // start: the energy the coupling created, relative.
  double energy = gas->conserved_totals ()[dim + 1] + gas->boundary_work () -
                  gas->boundary_work (6);
  for (const auto &s : states)
    energy += s.kinetic_energy + s.internal_energy + s.contact_energy +
              s.damping_work;
  return (energy - total_initial_energy ()) / total_initial_energy ();
}

template <int dim>
std::vector<double>
Scene<dim>::time_series_row (const std::vector<ParticleState<dim>> &states,
                             const double                           dt) const
{
  std::vector<double> row{double (solid->n_steps ()), solid->time (), dt};
  double              ke = 0, ie = 0;
  Tensor<1, dim>      momentum;
  Tensor<1, 3>        angular;
  for (const auto &s : states)
  {
    for (unsigned int d = 0; d < dim; ++d)
      row.push_back (s.centroid[d]);
    for (unsigned int d = 0; d < dim; ++d)
      row.push_back (s.velocity[d]);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      row.push_back (s.angular_velocity[d]);
    row.push_back (s.kinetic_energy);
    row.push_back (s.internal_energy);
    row.push_back (s.contact_energy);
    row.push_back (s.plastic_work);
    ke += s.kinetic_energy;
    ie += s.internal_energy;
    momentum += s.mass * s.velocity;
    angular += s.angular_momentum;
  }
  row.push_back (ke);
  row.push_back (ie);
  row.push_back (ke + ie);
  double damping = 0;
  for (const auto &s : states)
    damping += s.damping_work;
  row.push_back (damping);
  row.push_back (energy_balance_error (states));
  for (unsigned int d = 0; d < dim; ++d)
    row.push_back (momentum[d]);
  for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
    row.push_back (angular[d]);
  row.push_back (solid->max_von_mises_stress ());
  if (!walls.empty ())
  {
    const auto forces = solid->wall_forces ();
    for (unsigned int w = 0; w < walls.size (); ++w)
      for (unsigned int p = 0; p < particles.size (); ++p)
      {
        const auto  &f      = forces[p * walls.size () + w];
        const double normal = f * walls[w].normal;
        row.push_back (normal);
        row.push_back ((f - normal * walls[w].normal).norm ());
      }
  }
  const bool pairs =
      contact_parameters.particle_contact && particles.size () > 1;
  if (pairs)
  {
    const unsigned int np     = particles.size ();
    const auto         forces = solid->particle_pair_forces ();
    for (unsigned int p = 0; p < np; ++p)
      for (unsigned int q = p + 1; q < np; ++q)
        row.push_back (forces[p * np + q].norm ());
  }
  if (!walls.empty () || pairs)
    row.push_back (solid->max_penetration ());
  if (coupled)
  {
    const auto totals = gas->conserved_totals ();
    row.push_back (dt);
    row.push_back (coupling->last_subcycles ());
    for (unsigned int c = 0; c < dim + 2; ++c)
      row.push_back (totals[c]);
    row.push_back (gas->boundary_work ());
    row.push_back (gas->closed_area ());
    double external = 0;
    for (const auto &s : states)
      external += s.external_work;
    row.push_back (external);
    row.push_back (coupling->transfer_energy_error (states) /
                   total_initial_energy ());
    row.push_back (total_energy_balance_error (states));
    const auto applied = coupling->applied_loads ();
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      for (const double v : applied[p])
        row.push_back (v);
      for (const double v : coupling->gas_load (p, states))
        row.push_back (v);
    }
  }
  return row;
}

template <int dim>
void
Scene<dim>::report_body_errors (const std::vector<ParticleState<dim>> &states,
                                std::vector<double> &mass_error,
                                std::vector<double> &inertia_error) const
{
  // The FE mass against the body each mesh models (masses are integrated
  // over the curved reference geometry, ExplicitSolid::setup_mass), and for
  // balls the moment of inertia about the centre (z in 2D, the mean of the
  // diagonal in 3D): lumped masses sit at the nodes, so it converges at
  // second order in the cell size (Q1: +4.7 % at 2 global refinements of a
  // sphere, +1.2 % at 3; Q2: 4e-5).
  mass_error.assign (particles.size (), 0.);
  inertia_error.assign (particles.size (), 0.);
  {
    double largest_mass = -1, largest_inertia = -1;
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      const double body = particle_materials[p].density *
                          particles[p].body_volume (simulation.axisymmetric);
      if (body <= 0)
        continue;
      mass_error[p] = states[p].mass / body - 1;
      largest_mass  = std::max (largest_mass, std::abs (mass_error[p]));
      if (particles[p].shape != ParticleDescription<dim>::Shape::ball)
        continue;
      const double R2    = particles[p].radius * particles[p].radius;
      const bool   disk  = dim == 2 && !simulation.axisymmetric;
      const double exact = (disk ? 0.5 : 0.4) * body * R2;
      const double fe =
          dim == 2 ? states[p].inertia[2][2] : trace (states[p].inertia) / 3;
      inertia_error[p] = fe / exact - 1;
      largest_inertia = std::max (largest_inertia, std::abs (inertia_error[p]));
    }
    if (largest_mass >= 0)
      pcout << "  FE masses within " << largest_mass
            << " (relative) of the modelled bodies";
    if (largest_inertia >= 0)
      pcout << "; moments of inertia of balls within " << largest_inertia
            << " (lumped at the nodes: second order in the cell size)";
    if (largest_mass >= 0)
      pcout << std::endl;
  }
}

template <int dim>
void
Scene<dim>::run ()
{
  const auto wall_start = std::chrono::steady_clock::now ();
  const bool root       = Utilities::MPI::this_mpi_process (comm) == 0;
  solid                 = std::make_unique<ExplicitSolid<dim>> (
      comm, solid_parameters, particles, particle_materials);
  if (!walls.empty ())
    solid->set_walls (contact_parameters, walls);
  if (contact_parameters.particle_contact && particles.size () > 1)
    solid->set_particle_contact (contact_parameters);
  if (coupled)
  {
    gas = std::make_unique<CompressibleFV<dim>> (comm, gas_parameters);
    std::vector<double> densities;
    for (const auto &m : particle_materials)
      densities.push_back (m.density);
    coupling = std::make_unique<ParticleGasCoupling<dim>> (
        comm, coupling_parameters, particles, densities, *solid, *gas);
  }
  solid->setup ();
  if (coupled)
  {
    gas->setup ();
    coupling->setup ();
    initial_gas_energy = gas->conserved_totals ()[dim + 1];
    initial_gas_mass   = gas->conserved_totals ()[0];
  }
  // Only after the meshes are built: an input error found there leaves no
  // output behind.
  if (root)
    std::filesystem::create_directories (simulation.output_directory);
  MPI_Barrier (comm);
  const auto report = solid->compute_time_step ();
  double     dt     = report.step ();

  pcout << "Ricochet: " << dim << "D"
        << (simulation.axisymmetric ? " axisymmetric" : "") << ", "
        << particles.size () << " particle(s), " << solid->n_cells ()
        << " cells, " << solid->n_dofs () << " dofs, Q"
        << solid_parameters.degree << ", "
        << Utilities::MPI::n_mpi_processes (comm) << " MPI rank(s)\n"
        << "  time step " << dt << " s = " << report.safety_factor
        << " x critical " << report.critical_step
        << " s (2/omega_max, omega_max = " << report.omega_max << " rad/s)\n"
        << "  elements: stiffest in particle " << report.particle << " at ("
        << report.location << "), smallest vertex distance "
        << report.min_vertex_distance << " m, P-wave speed "
        << report.wave_speed
        << " m/s: omega_elements = " << report.omega_elements << " rad/s\n";
  if (report.omega_penalty > 0)
    // Penalty contact (k = factor E* / h) adds a surface node on its
    // spring, omega_penalty = sqrt(k / m_node); omega_max holds both. Stated
    // as information: with the default factor the penalty sets the step by
    // design (shallow penetration), and the trade is the user's to make.
    pcout << "  contact penalty (Contact/Penalty factor = "
          << contact_parameters.penalty_factor
          << "): omega_penalty = " << report.omega_penalty << " rad/s, "
          << report.omega_penalty / report.omega_elements
          << " x omega_elements, so the step is "
          << report.omega_elements / report.omega_max
          << " of what the elements alone allow; a smaller factor gives a "
             "larger step and deeper penetration (max_penetration in "
             "timeseries.csv)\n";
  if (report.omega_penalty > 0 && report.damping_ratio > 0)
    pcout << "  normal contact damping (Contact/Normal damping ratio = "
          << report.damping_ratio << " of critical): the critical step is "
          << report.critical_step * report.omega_max / 2
          << " of the undamped one\n";
  if (coupled)
    pcout << "  gas: " << gas->n_cells () << " cells, "
          << (gas_parameters.viscosity > 0 ? "Navier-Stokes" : "Euler")
          << ", CFL " << gas_parameters.cfl
          << (coupling_parameters.mode ==
                      ParticleGasCoupling<dim>::Parameters::Mode::one_way
                  ? "; one-way: the particles' translations move the gas "
                    "mesh (not their deformation), the gas loads them ("
                  : "; the particles move the gas mesh, the gas loads them (")
          << (coupling_parameters.load_exchange ==
                      ParticleGasCoupling<
                          dim>::Parameters::LoadExchange::every_gas_step
                  ? "held over each gas step"
                  : "re-evaluated at every solid subcycle")
          << ")\n";
  else
    pcout << "  " << std::ceil (simulation.end_time / dt)
          << " steps to t = " << simulation.end_time << " s" << std::endl;

  auto states    = solid->particle_states ();
  initial_energy = 0;
  for (const auto &s : states)
    initial_energy += s.kinetic_energy + s.internal_energy;
  const auto          initial_states = states;
  std::vector<double> mass_error, inertia_error;
  report_body_errors (states, mass_error, inertia_error);
  TimeSeriesWriter series (simulation.output_directory + "/timeseries.csv",
                           time_series_columns (),
                           root);
  double           max_energy_error = 0;
  // Coupled: the largest relative total energy balance error and the gas's
  // mass change.
  double max_total_balance = 0, max_gas_mass_change = 0;
  double max_closed_area = 0, max_added_mass = 0;
  // Gas steps shortened by the coupling's added-mass limit.
  unsigned long added_mass_steps   = 0;
  bool          unstable           = false;
  double        max_energy_created = 0;
  std::string   instability_message;
  auto          write_row = [&] (const double step_dt)
  {
    states         = solid->particle_states ();
    const auto row = time_series_row (states, step_dt);
    series.write_row (row);
    max_energy_error =
        std::max (max_energy_error, std::abs (energy_balance_error (states)));
    if (coupled)
    {
      max_total_balance = std::max (
          max_total_balance, std::abs (total_energy_balance_error (states)));
      max_gas_mass_change = std::max (
          max_gas_mass_change,
          std::abs (gas->conserved_totals ()[0] / initial_gas_mass - 1));
    }
    // Energy created by the scheme: the mechanical energy as a state
    // function (kinetic + elastic strain energy of the current stresses +
    // penalty springs) plus what was dissipated (plastic, friction,
    // damping) minus what moving walls put in, against the initial energy.
    // The work-integral energy balance closes even when the scheme is
    // unstable; this does not. More than 5 % created is an instability
    // (typically contact chatter or cells crushed below the stable step).
    double created = -initial_energy;
    for (const auto &st : states)
      created += st.kinetic_energy + st.strain_energy + st.contact_stored +
                 st.plastic_work + st.friction_work + st.damping_work +
                 st.contact_damping_work - st.wall_work - st.external_work;
    max_energy_created = std::max (max_energy_created, created);
    if (!unstable && initial_energy > 0 && created > 0.05 * initial_energy)
    {
      unstable = true;
      std::ostringstream message;
      message << "the solution became unstable at step " << solid->n_steps ()
              << ", t = " << solid->time () << " s: the scheme created "
              << created / initial_energy
              << " of the initial energy (kinetic + strain + penalty + "
                 "dissipated energy exceeds what was there). Reduce 'Time "
                 "step safety factor' (subsection Solid), e.g. to 0.4, and "
                 "keep 'Time step update interval' above 0.";
      instability_message = message.str ();
    }
  };
  std::vector<std::pair<double, std::string>> pvd, gas_pvd;
  unsigned int                                field_index  = 0;
  auto                                        write_fields = [&] ()
  {
    if (!walls.empty () ||
        (contact_parameters.particle_contact && particles.size () > 1))
      solid->write_contact_points (
          simulation.output_directory + "/contact-points-" +
          Utilities::int_to_string (field_index, 4) + ".csv");
    if (coupled)
    {
      // The gas on its moved mesh, same index (gas.pvd / gas.xdmf).
      const std::string pvtu = gas->write_fields (simulation.output_directory,
                                                  field_index,
                                                  simulation.write_vtu,
                                                  simulation.write_hdf5);
      if (simulation.write_vtu)
        gas_pvd.emplace_back (gas->time (), pvtu);
    }
    pvd.emplace_back (
        solid->time (),
        solid->write_fields (simulation.output_directory, field_index++));
    if (root)
    {
      std::ofstream out (simulation.output_directory + "/solid.pvd");
      DataOutBase::write_pvd_record (out, pvd);
      if (!gas_pvd.empty ())
      {
        std::ofstream gas_out (simulation.output_directory + "/gas.pvd");
        DataOutBase::write_pvd_record (gas_out, gas_pvd);
      }
    }
  };

  // Progress lines from rank 0 only (a stream without buffer drops output);
  // the estimate of the time left starts with the time loop.
  std::ostream     no_output (nullptr);
  ProgressReporter progress (root ? std::cout : no_output,
                             simulation.progress_interval);
  // Time constant of the contact-force filter: 100 initial steps unless
  // given (the ringing of surface nodes on their penalty springs has a
  // period of that order; it shrinks with the mesh like the step).
  const double filter_time = contact_parameters.force_filter_time >= 0
                                 ? contact_parameters.force_filter_time
                                 : 100 * dt;
  // Pairs particle-wall, [particle * n_walls + wall], normal = wall normal.
  std::unique_ptr<ContactStatistics<dim>> statistics;
  if (!walls.empty ())
  {
    std::vector<Tensor<1, dim>> normals;
    for (unsigned int p = 0; p < particles.size (); ++p)
      for (const auto &wall : walls)
        normals.push_back (wall.normal);
    statistics =
        std::make_unique<ContactStatistics<dim>> (normals, filter_time);
  }
  // Particle pairs p < q, [p * n + q]; normal = from q's center to p's at t =
  // 0.
  const unsigned int                      np = particles.size ();
  std::unique_ptr<ContactStatistics<dim>> pair_statistics;
  std::vector<Tensor<1, dim>>             pair_force_on_p;
  if (contact_parameters.particle_contact && np > 1)
  {
    std::vector<Tensor<1, dim>> normals (np * np);
    for (unsigned int p = 0; p < np; ++p)
      for (unsigned int q = 0; q < np; ++q)
        if (p != q)
        {
          normals[p * np + q] = particles[p].center - particles[q].center;
          normals[p * np + q] /= normals[p * np + q].norm ();
        }
    pair_statistics =
        std::make_unique<ContactStatistics<dim>> (normals, filter_time);
  }
  // On failure every rank arrives here together (the checks are
  // collective). Keep what the user needs to see where and why: one
  // time-series row and the fields of the failed state (the field output
  // before it is the last good state) and failure.txt with the message.
  auto write_failure = [&] (const std::string &message, const double step_dt)
  {
    pcout << "FAILURE: writing the failed state to "
          << simulation.output_directory << "/ (fields " << field_index
          << ", failure.txt)" << std::endl;
    write_row (step_dt);
    write_fields ();
    if (root)
    {
      std::ofstream out (simulation.output_directory + "/failure.txt");
      out << "time " << solid->time () << "\nlast good field output ";
      if (field_index >= 2)
        out << field_index - 2;
      else
        out << "none (Simulation/Field output interval = 0)";
      out << "\n" << message << std::endl;
    }
  };

  write_row (0.);
  if (simulation.field_output_interval > 0)
    write_fields ();
  const double initial_dt = dt;
  double       min_dt = dt, reported_dt = dt;
  // A time-series row follows step number n ending at time t.
  auto row_due = [&] (const unsigned long n, const double t)
  {
    return n % simulation.time_series_interval == 0 ||
           t >= simulation.end_time * (1. - 1e-12);
  };
  // Steps of the time loop: solid steps, or coupled (gas) steps.
  unsigned long n_loop         = 0;
  unsigned long next_update    = solid_parameters.time_step_update_interval;
  auto          sample_contact = [&] (const double step_dt)
  {
    if (pair_statistics)
      pair_statistics->update (solid->time (),
                               step_dt,
                               solid->particle_pair_forces (),
                               solid->particle_pair_areas ());
    if (statistics)
      statistics->update (solid->time (),
                          step_dt,
                          solid->wall_forces (),
                          solid->wall_contact_areas ());
  };
  while (solid->time () < simulation.end_time * (1. - 1e-12))
  {
    // Follow the deformed mesh: compressed cells shorten the critical step.
    const unsigned int update = solid_parameters.time_step_update_interval;
    if (update > 0 && solid->n_steps () >= next_update)
    {
      next_update = solid->n_steps () + update;
      // Hysteresis: keep the initial step until the deformed mesh needs at
      // least 5 % less (so that mildly deformed studies keep one step).
      const double candidate =
          solid_parameters.safety_factor * solid->current_critical_step ();
      dt     = candidate < 0.95 * initial_dt ? candidate : initial_dt;
      min_dt = std::min (min_dt, dt);
      if (std::abs (dt - reported_dt) > 0.1 * reported_dt)
      {
        pcout << "  step " << solid->n_steps () << ", t = " << solid->time ()
              << " s: time step " << dt << " s (" << dt / initial_dt
              << " of the initial one; deformed cells)" << std::endl;
        reported_dt = dt;
      }
    }
    double step_dt = std::min (dt, simulation.end_time - solid->time ());
    try
    {
      if (coupled)
      {
        // The row after this step evaluates the strain energy on the
        // volumes of the step's first subcycle.
        if (row_due (n_loop + 1, solid->time ()))
          solid->record_deformation_next_step ();
        step_dt = coupling->advance (
            simulation.end_time - solid->time (), dt, sample_contact);
        max_closed_area = std::max (max_closed_area, gas->closed_area ());
        max_added_mass =
            std::max (max_added_mass, coupling->added_mass_ratio ());
        added_mass_steps += coupling->step_limited_by_added_mass ();
      }
      else
      {
        // The time-series row after this step evaluates the strain energy
        // on current volumes (a failure row in between uses the last ones).
        if (row_due (n_loop + 1, solid->time () + step_dt))
          solid->record_deformation_next_step ();
        solid->step (step_dt);
        sample_contact (step_dt);
      }
    }
    catch (const ExcSolverFailure &failure)
    {
      write_failure (failure.what (), step_dt);
      throw;
    }
    ++n_loop;
    const bool last = solid->time () >= simulation.end_time * (1. - 1e-12);
    if (row_due (n_loop, solid->time ()))
      write_row (step_dt);
    if (unstable)
    {
      write_failure (instability_message, step_dt);
      AssertThrow (false, ExcSolverFailure (instability_message));
    }
    if (simulation.field_output_interval > 0 &&
        (n_loop % simulation.field_output_interval == 0 || last))
      write_fields ();
    progress.update (n_loop, solid->time (), step_dt, simulation.end_time);
  }

  const double wall = std::chrono::duration<double> (
                          std::chrono::steady_clock::now () - wall_start)
                          .count ();
  Summary summary;
  summary.add ("dimension", double (dim));
  summary.add ("axisymmetric", simulation.axisymmetric ? 1. : 0.);
  summary.add ("n_particles", double (particles.size ()));
  summary.add ("n_cells", double (solid->n_cells ()));
  summary.add ("n_dofs", double (solid->n_dofs ()));
  summary.add ("n_mpi_ranks", double (Utilities::MPI::n_mpi_processes (comm)));
  summary.add ("fe_degree", double (solid_parameters.degree));
  summary.add ("end_time", solid->time ());
  summary.add ("time_step", dt);
  summary.add ("critical_time_step", report.critical_step);
  summary.add ("min_time_step", min_dt);
  summary.add ("n_steps", double (solid->n_steps ()));
  summary.add ("wall_time", wall);
  summary.add ("solid_kernel_time",
               Utilities::MPI::max (solid->kernel_seconds (), comm));
  summary.add ("initial_energy", initial_energy);
  summary.add ("energy_balance_error_max", max_energy_error);
  summary.add ("instability_detected", unstable ? 1. : 0.);
  if (coupled)
  {
    summary.add ("gas_n_cells", double (gas->n_cells ()));
    summary.add ("gas_n_steps", double (gas->n_steps ()));
    summary.add ("gas_fallback_faces", double (gas->n_fallbacks ()));
    summary.add ("max_total_energy_balance_error", max_total_balance);
    summary.add ("max_relative_gas_mass_change", max_gas_mass_change);
    summary.add ("max_gas_closed_area", max_closed_area);
    summary.add ("transfer_energy_error",
                 coupling->transfer_energy_error (states) /
                     total_initial_energy ());
    summary.add ("min_scaled_jacobian", gas->mesh_quality ().first);
    summary.add ("gas_ns_per_cell_stage", gas->ns_per_cell_stage ());
    summary.add ("max_added_mass_ratio", max_added_mass);
    summary.add ("gas_steps_limited_by_added_mass", double (added_mass_steps));
    if (added_mass_steps > 0)
      pcout << "  the added-mass limit (Coupling/Maximum added-mass ratio = "
            << coupling_parameters.maximum_added_mass_ratio << ") shortened "
            << added_mass_steps << " of " << gas->n_steps ()
            << " gas steps (a light particle in dense gas)\n";
    summary.add ("transfer_time",
                 Utilities::MPI::max (coupling->transfer_seconds (), comm));
    // The cost split of the coupled step [s, largest over the ranks]:
    // solid (contact excluded), contact, gas (its mesh motion excluded),
    // mesh motion (the vertex positions excluded: the transfer has them),
    // transfer.
    const double contact = solid->contact_seconds ();
    summary.add (
        "coupled_solid_time",
        Utilities::MPI::max (coupling->solid_seconds () - contact, comm));
    summary.add ("coupled_contact_time", Utilities::MPI::max (contact, comm));
    summary.add ("coupled_gas_time",
                 Utilities::MPI::max (gas->step_wall_seconds () -
                                          gas->mesh_motion_seconds (),
                                      comm));
    summary.add ("coupled_mesh_motion_time",
                 Utilities::MPI::max (gas->mesh_motion_seconds () -
                                          coupling->position_seconds (),
                                      comm));
  }
  summary.add ("force_filter_time", filter_time);
  summary.add ("max_energy_created",
               initial_energy > 0 ? max_energy_created / initial_energy : 0.);
  const char *axes[3] = {"x", "y", "z"};
  const auto  extents = solid->particle_extents ();
  for (unsigned int p = 0; p < particles.size (); ++p)
  {
    const std::string pre = "p" + std::to_string (p) + "_";
    summary.add (pre + "mass", states[p].mass);
    summary.add (pre + "mass_error", mass_error[p]);
    summary.add (pre + "inertia_error", inertia_error[p]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "final_extent_" + axes[d], extents[p][d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "initial_v" + axes[d], initial_states[p].velocity[d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "final_v" + axes[d], states[p].velocity[d]);
    summary.add (pre + "final_speed", states[p].velocity.norm ());
    summary.add (pre + "final_kinetic_energy", states[p].kinetic_energy);
    summary.add (pre + "final_internal_energy", states[p].internal_energy);
    summary.add (pre + "final_contact_energy", states[p].contact_energy);
    summary.add (pre + "friction_work", states[p].friction_work);
    summary.add (pre + "contact_damping_work", states[p].contact_damping_work);
    summary.add (pre + "wall_work", states[p].wall_work);
    summary.add (pre + "damping_work", states[p].damping_work);
    summary.add (pre + "external_work", states[p].external_work);
    summary.add (pre + "plastic_work", states[p].plastic_work);
    summary.add (pre + "max_equivalent_plastic_strain",
                 states[p].max_plastic_strain);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      summary.add (pre + "inertia_" + axes[d] + axes[d],
                   states[p].inertia[d][d]);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      summary.add (pre + "final_w" + axes[d], states[p].angular_velocity[d]);
    summary.add (pre + "rebound_ratio",
                 states[p].velocity.norm () /
                     initial_states[p].velocity.norm ());
  }
  // Collision statistics of a pair; the relative normal velocity before and
  // after is taken from the initial and final states, which holds for a
  // free-flight scene with one collision per pair.
  auto add_pair = [&] (const std::string                           &pre,
                       const typename ContactStatistics<dim>::Pair &pair,
                       const double                                 vn_before,
                       const double                                 vn_after)
  {
    summary.add (pre + "contact_start", pair.start);
    summary.add (pre + "contact_end", pair.end);
    summary.add (pre + "contact_duration", pair.duration ());
    summary.add (pre + "peak_normal_force", pair.peak_force);
    summary.add (pre + "peak_normal_force_filtered", pair.peak_filtered_force);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "peak_force_direction_" + axes[d],
                   pair.peak_direction[d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "peak_filtered_force_direction_" + axes[d],
                   pair.peak_filtered_direction[d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "impulse_" + axes[d], pair.impulse[d]);
    summary.add (pre + "max_contact_area", pair.max_area);
    summary.add (pre + "normal_rebound_ratio",
                 vn_before != 0 ? -vn_after / vn_before : 0.);
    summary.add (pre + "in_contact_at_end", pair.in_contact ? 1. : 0.);
    if (pair.in_contact && vn_before != 0)
      pcout << "WARNING: contact pair " << pre
            << " still touches at the end time: its rebound ratios are not "
               "final values (increase Simulation/End time)\n";
  };
  for (unsigned int p = 0; pair_statistics && p < np; ++p)
    for (unsigned int q = p + 1; q < np; ++q)
    {
      const auto &pair = pair_statistics->pairs ()[p * np + q];
      add_pair ("pair" + std::to_string (p) + "_" + std::to_string (q) + "_",
                pair,
                (initial_states[p].velocity - initial_states[q].velocity) *
                    pair.normal,
                (states[p].velocity - states[q].velocity) * pair.normal);
    }
  for (unsigned int p = 0; statistics && p < particles.size (); ++p)
    for (unsigned int w = 0; w < walls.size (); ++w)
      add_pair ("wall" + std::to_string (w) + "_p" + std::to_string (p) + "_",
                statistics->pairs ()[p * walls.size () + w],
                initial_states[p].velocity * walls[w].normal,
                states[p].velocity * walls[w].normal);
  if (root)
    summary.write (simulation.output_directory + "/summary.json");

  pcout << "Done: " << solid->n_steps () << " steps in " << wall
        << " s wall time ("
        << 1e9 * Utilities::MPI::max (solid->kernel_seconds (), comm) /
               (double (solid->n_steps ()) * solid->n_cells () /
                Utilities::MPI::n_mpi_processes (comm))
        << " ns per element-step in the solid kernel)\n";
  for (unsigned int p = 0; p < particles.size (); ++p)
    pcout << "  particle " << p << ": speed "
          << initial_states[p].velocity.norm () << " -> "
          << states[p].velocity.norm () << " m/s, kinetic energy "
          << states[p].kinetic_energy << " J, plastic work "
          << states[p].plastic_work << " J, internal energy "
          << states[p].internal_energy << " J\n";
  // The collisions: every particle pair that touched.
  for (unsigned int p = 0; pair_statistics && p < np; ++p)
    for (unsigned int q = p + 1; q < np; ++q)
    {
      const auto &pair = pair_statistics->pairs ()[p * np + q];
      if (pair.start < 0)
        continue;
      const double before =
          (initial_states[p].velocity - initial_states[q].velocity) *
          pair.normal;
      const double after =
          (states[p].velocity - states[q].velocity) * pair.normal;
      pcout << "  collision of particles " << p << " and " << q << " ("
            << particle_materials[p].name << ", " << particle_materials[q].name
            << "): rebound ratio " << (before != 0 ? -after / before : 0.)
            << ", peak force " << pair.peak_filtered_force
            << " N (filtered; sampled " << pair.peak_force << " N), contact "
            << 1e6 * pair.duration () << " us, largest plastic strain "
            << std::max (states[p].max_plastic_strain,
                         states[q].max_plastic_strain)
            << (pair.in_contact ? " (still in contact)" : "") << "\n";
    }
  pcout << "  largest energy balance error " << max_energy_error
        << " (relative)\n"
        << "  results in " << simulation.output_directory << "/" << std::endl;
}

template class Scene<2>;
template class Scene<3>;
} // namespace ricochet
