#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/base/units.h>
#include <ricochet/contact/contact_sizing.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/scene/solid_part.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace ricochet
{
using namespace dealii;

template <int dim>
SolidPart<dim>::SolidPart (MPI_Comm                    comm,
                           ParameterHandler           &prm,
                           const InputLayout          &layout,
                           const SimulationParameters &simulation)
    : coupled (layout.gas), comm (comm), simulation (simulation)
{
  solid_parameters.parse_parameters (prm);
  solid_parameters.axisymmetric = simulation.axisymmetric;
  fidelity_parameters.parse_parameters (prm);
  heat_parameters.parse_parameters (prm);
  if (fidelity_parameters.enabled)
  {
    parameters::require (!coupled,
                         "Mixed fidelity",
                         "Enabled",
                         "true",
                         "false in a scene with a gas (the coupling moves "
                         "the gas with the particles' finite-element "
                         "surfaces; mixed fidelity in the gas is not "
                         "implemented)");
    parameters::require (solid_parameters.mass_damping == 0,
                         "Mixed fidelity",
                         "Enabled",
                         "true",
                         "false with Solid/Mass damping > 0 (mass damping "
                         "slows the rigid motion of finite-element bodies, "
                         "which rigid ones would not follow)");
    solid_parameters.batches_by_particle = true;
  }

  std::map<std::string, SolidMaterial> by_name;
  prm.enter_subsection ("Materials");
  for (const auto &name : layout.material_names)
  {
    prm.enter_subsection (name);
    SolidMaterial material;
    material.name = name;
    material.parse_parameters (prm, "Materials/" + name);
    by_name[name] = material;
    prm.leave_subsection ();
  }
  prm.leave_subsection ();

  prm.enter_subsection ("Particles");
  prm.enter_subsection ("Bed");
  AssertThrow (prm.get_integer ("Count") == 0,
               ExcBadParameter ("Particles/Bed",
                                "Count",
                                prm.get ("Count"),
                                "0 for finite element particles (a bed is "
                                "rigid: Particles/Model = rigid)"));
  prm.leave_subsection ();
  descriptions.resize (layout.n_particles);
  for (unsigned int p = 0; p < layout.n_particles; ++p)
  {
    const std::string where = "Particles/Particle " + std::to_string (p);
    prm.enter_subsection ("Particle " + std::to_string (p));
    descriptions[p].parse_parameters (prm, where);
    AssertThrow (descriptions[p].shape !=
                     ParticleDescription<dim>::Shape::ellipsoid,
                 ExcBadParameter (where,
                                  "Shape",
                                  "ellipsoid",
                                  "sphere, disk, box or mesh file for "
                                  "finite element particles (ellipsoids are "
                                  "rigid: Particles/Model = rigid)"));
    AssertThrow (descriptions[p].orientation_angle == 0,
                 ExcBadParameter (where,
                                  "Orientation angle",
                                  prm.get ("Orientation angle"),
                                  "0 for finite element particles (a "
                                  "turned body is a mesh file)"));
    const auto  m = by_name.find (descriptions[p].material);
    std::string names;
    for (const auto &n : layout.material_names)
      names += (names.empty () ? "" : ", ") + n;
    AssertThrow (m != by_name.end (),
                 ExcBadParameter (where,
                                  "Material",
                                  descriptions[p].material,
                                  "one of the names in Materials/Names (" +
                                      names + ")"));
    materials.push_back (m->second);
    prm.leave_subsection ();
  }
  prm.leave_subsection ();

  check_no_initial_overlap (descriptions);
  if (simulation.axisymmetric)
    check_axisymmetric_particles ();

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
    for (unsigned int p = 0; p < descriptions.size (); ++p)
    {
      const double distance =
          distance_above_plane (descriptions[p], wall.point, wall.normal);
      std::ostringstream message;
      message << "particle " << p << " starts inside wall " << w
              << ": its lowest point is " << -distance
              << " m behind the plane (subsection " << where
              << ", entries Point and Normal)";
      AssertThrow (distance >= 0, ExcInputError (message.str ()));
    }
  }
  prm.leave_subsection ();

  // 'auto' refinement entries, from the predicted contacts.
  // (One prediction serves the sizing, the warnings and the report.)
  const auto touches = predict_touches (descriptions,
                                        materials,
                                        walls,
                                        contact_parameters.particle_contact,
                                        simulation.axisymmetric);
  predicted          = largest_contacts (touches, descriptions.size ());
  std::ostringstream sizing;
  size_contact_zones (descriptions, predicted, simulation.axisymmetric, sizing);
  contact_sizing_log = sizing.str ();
  contact_warnings   = severity_warnings (descriptions, materials, touches);
}

template <int dim>
void
SolidPart<dim>::check_report (std::ostream &out) const
{
  out << contact_sizing_log << contact_warnings;
}

template <int dim>
unsigned int
SolidPart<dim>::n_deformable () const
{
  unsigned int n = 0;
  for (unsigned int p = 0; p < descriptions.size (); ++p)
    n += model->is_rigid (p) ? 0 : 1;
  return n;
}

template <int dim>
void
SolidPart<dim>::check_axisymmetric_particles () const
{
  for (unsigned int p = 0; p < descriptions.size (); ++p)
  {
    const auto       &particle = descriptions[p];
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
std::vector<double>
SolidPart<dim>::densities () const
{
  std::vector<double> result;
  for (const auto &m : materials)
    result.push_back (m.density);
  return result;
}

template <int dim>
void
SolidPart<dim>::build ()
{
  model = std::make_unique<ExplicitSolid<dim>> (
      comm, solid_parameters, descriptions, materials);
  // Contact is a surface load of the solid, like the gas's tractions.
  if (!walls.empty () || has_pairs ())
  {
    contact = std::make_shared<PenaltyContact<dim>> (comm,
                                                     contact_parameters,
                                                     walls,
                                                     has_pairs (),
                                                     descriptions.size (),
                                                     solid_parameters.degree,
                                                     simulation.axisymmetric);
    model->add_surface_load (contact);
  }
  if (heat_parameters.enabled)
    heat = std::make_unique<ParticleHeat<dim>> (comm,
                                                heat_parameters,
                                                materials,
                                                *model,
                                                solid_parameters.degree,
                                                simulation.axisymmetric);
}

template <int dim>
void
SolidPart<dim>::setup ()
{
  model->setup ();
  if (heat)
  {
    heat->setup ();
    if (contact)
      heat->take_friction_heat (*contact);
  }
}

template <int dim>
void
SolidPart<dim>::start (std::ostream &log)
{
  step_report     = model->compute_time_step ();
  const double dt = step_report.step ();
  step_control.emplace (dt,
                        solid_parameters.safety_factor,
                        solid_parameters.time_step_update_interval);
  const auto &report = step_report;
  log << "Ricochet: " << dim << "D"
      << (simulation.axisymmetric ? " axisymmetric" : "") << ", "
      << descriptions.size () << " particle(s), " << model->n_cells ()
      << " cells, " << model->n_dofs () << " dofs, Q" << solid_parameters.degree
      << ", " << Utilities::MPI::n_mpi_processes (comm) << " MPI rank(s)\n"
      << "  time step " << dt << " s = " << report.safety_factor
      << " x critical " << report.critical_step
      << " s (2/omega_max, omega_max = " << report.omega_max << " rad/s)\n"
      << "  elements: stiffest in particle " << report.particle << " at ("
      << report.location << "), smallest vertex distance "
      << report.min_vertex_distance << " m, P-wave speed " << report.wave_speed
      << " m/s: omega_elements = " << report.omega_elements << " rad/s\n";
  log << contact_warnings;
  // How many surface elements the predicted contact radius spans where the
  // contact is predicted (auto sizing asks 'Elements per contact radius';
  // below 2 the Hertz scene is off by 2 % or more, doc/contact-sizing.md).
  {
    std::vector<Point<dim>> points (descriptions.size ());
    for (unsigned int p = 0; p < descriptions.size (); ++p)
      points[p] = descriptions[p].center +
                  descriptions[p].radius * predicted[p].direction;
    const auto elements =
        surface_elements_near (model->get_triangulation (), points);
    contact_resolution.assign (descriptions.size (), 0.);
    for (unsigned int p = 0; p < descriptions.size (); ++p)
    {
      if (!predicted[p].found || elements[p] <= 0)
        continue;
      contact_resolution[p] = predicted[p].contact_radius / elements[p];
      log << "  contact resolution, particle " << p
          << ": the predicted contact radius " << predicted[p].contact_radius
          << " m spans " << contact_resolution[p]
          << " surface elements at the predicted contact point\n";
      if (contact_resolution[p] < 2)
        log << "WARNING: particle " << p << "'s predicted contact radius "
            << "spans only " << contact_resolution[p]
            << " surface elements: expect its contact force and time off "
               "by 2 % or more (2 elements: up to 2.1 % on the Hertz "
               "scene, 3: 0.7 %, 6: 0.6 %); Local refinement levels = auto "
               "sizes the mesh for it (doc/contact-sizing.md)\n";
    }
  }
  if (!contact_sizing_log.empty ())
  {
    log << contact_sizing_log;
    for (unsigned int p = 0; p < descriptions.size (); ++p)
      if (descriptions[p].auto_levels)
        log << "  contact sizing, particle " << p << ": "
            << model->local_levels ()[p].levels
            << " local levels, surface element at the contact point "
            << model->local_levels ()[p].contact_element << " m\n";
  }
  if (report.omega_penalty > 0)
    // Penalty contact (k = factor E* / h) adds a surface node on its
    // spring, omega_penalty = sqrt(k / m_node); omega_max holds both. Stated
    // as information: with the default factor the penalty sets the step by
    // design (shallow penetration), and the trade is the user's to make.
    log << "  contact penalty (Contact/Penalty factor = "
        << contact_parameters.penalty_factor
        << "): omega_penalty = " << report.omega_penalty << " rad/s, "
        << report.omega_penalty / report.omega_elements
        << " x omega_elements, so the step is "
        << report.omega_elements / report.omega_max
        << " of what the elements alone allow; a smaller factor gives a "
           "larger step and deeper penetration (max_penetration in "
           "timeseries.csv)\n";
  if (report.omega_penalty > 0 && report.damping_ratio > 0)
    log << "  normal contact damping (Contact/Normal damping ratio = "
        << report.damping_ratio << " of critical): the critical step is "
        << report.critical_step * report.omega_max / 2
        << " of the undamped one\n";
  if (!coupled)
    log << "  " << std::ceil (simulation.end_time / dt)
        << " steps to t = " << simulation.end_time << " s" << std::endl;

  if (heat)
  {
    log << "  heat: conduction step " << heat->stable_step ()
        << " s = " << heat->stable_step () / dt
        << " solid steps (Heat/Time step safety factor = "
        << heat_parameters.safety_factor << " of the Gershgorin bound), "
        << "updated every " << heat_parameters.update_interval
        << " solid steps at most; surface "
        << (heat_parameters.surface ==
                    ParticleHeat<dim>::Parameters::Surface::insulated
                ? "insulated"
                : "held at 'Surface temperature'")
        << std::endl;
    current_temperatures = heat->particle_temperatures ();
    peak_temperature.assign (descriptions.size (), 0.);
    for (unsigned int p = 0; p < descriptions.size (); ++p)
      peak_temperature[p] = current_temperatures[p].max;
  }
  current_states  = model->particle_states ();
  energy_at_start = 0;
  for (const auto &s : current_states)
    energy_at_start += s.kinetic_energy + s.internal_energy;
  initial_states = current_states;
  monitor.emplace (energy_at_start);
  report_body_errors (log);
  if (fidelity_parameters.enabled)
  {
    std::vector<typename MixedFidelity<dim>::Plane> planes;
    for (const auto &wall : walls)
      planes.push_back ({wall.point, wall.normal, wall.velocity});
    fidelity =
        std::make_unique<MixedFidelity<dim>> (fidelity_parameters, planes);
    fidelity->update (*model, dt, log);
    log << "  mixed fidelity: " << n_deformable () << " of "
        << descriptions.size ()
        << " particles start as finite-element bodies, the others rigid"
        << std::endl;
  }

  // Time constant of the contact-force filter: 100 initial steps unless
  // given (the ringing of surface nodes on their penalty springs has a
  // period of that order; it shrinks with the mesh like the step).
  filter_time = contact_parameters.force_filter_time >= 0
                    ? contact_parameters.force_filter_time
                    : 100 * dt;
  if (!walls.empty ())
  {
    std::vector<Tensor<1, dim>> normals;
    for (unsigned int p = 0; p < descriptions.size (); ++p)
      for (const auto &wall : walls)
        normals.push_back (wall.normal);
    wall_statistics =
        std::make_unique<ContactStatistics<dim>> (normals, filter_time);
  }
  // Pair normal: from q's centre to p's at t = 0.
  const unsigned int np = descriptions.size ();
  if (has_pairs ())
  {
    std::vector<Tensor<1, dim>> normals (np * np);
    for (unsigned int p = 0; p < np; ++p)
      for (unsigned int q = 0; q < np; ++q)
        if (p != q)
        {
          normals[p * np + q] = descriptions[p].center - descriptions[q].center;
          normals[p * np + q] /= normals[p * np + q].norm ();
        }
    pair_statistics =
        std::make_unique<ContactStatistics<dim>> (normals, filter_time);
  }
}

template <int dim>
void
SolidPart<dim>::after_step (const double step)
{
  sample_contact (step);
  if (heat)
    heat->after_step ();
}

template <int dim>
double
SolidPart<dim>::heat_balance_error () const
{
  // Relative to the heat put in, or, while that is smaller, to the heat
  // of a rise of the mean temperature by 1e-6 T_0 (the round-off of sum
  // C_i (T_i - T_0) is about 1e-16 C T_0 per update).
  double content = 0, put_in = 0, scale = 0;
  for (const auto &t : current_temperatures)
  {
    scale = std::max (scale,
                      1e-6 * t.capacity * heat_parameters.initial_temperature);
    content += t.heat;
    put_in += t.plastic_heat + t.friction_heat + t.surface_heat + t.gas_heat;
    scale += std::abs (t.plastic_heat) + std::abs (t.friction_heat) +
             std::abs (t.surface_heat) + std::abs (t.gas_heat);
  }
  return scale > 0 ? (content - put_in) / scale : content - put_in;
}

template <int dim>
void
SolidPart<dim>::checkpoint (CheckpointArchive &archive)
{
  model->checkpoint (archive);
  if (contact)
    contact->checkpoint (archive);
  bool with_heat = heat != nullptr;
  archive.io ("solid_part/heat", with_heat);
  AssertThrow (with_heat == (heat != nullptr),
               ExcCheckpointMismatch ("Heat/Enabled differs"));
  if (heat)
    heat->checkpoint (archive);
  if (fidelity)
    fidelity->checkpoint (archive);
  step_control->checkpoint (archive);
  monitor->checkpoint (archive);
  if (wall_statistics)
    wall_statistics->checkpoint (archive);
  if (pair_statistics)
    pair_statistics->checkpoint (archive);
  archive.io ("solid_part/step_report", step_report);
  archive.io ("solid_part/initial_states", initial_states);
  archive.io ("solid_part/current_states", current_states);
  archive.io ("solid_part/energy_at_start", energy_at_start);
  archive.io ("solid_part/max_energy_error", max_energy_error);
  archive.io ("solid_part/current_temperatures", current_temperatures);
  archive.io ("solid_part/peak_temperature", peak_temperature);
  archive.io ("solid_part/max_heat_balance_error", max_heat_balance_error);
  archive.io ("solid_part/pvd", pvd);
  archive.io ("solid_part/xdmf", xdmf);
}

template <int dim>
void
SolidPart<dim>::sample_contact (const double step)
{
  if (!pair_statistics && !wall_statistics)
    return;
  // (One reduction for both.)
  const auto &totals = contact->totals ();
  if (pair_statistics)
    pair_statistics->update (
        model->time (), step, totals.pair_forces, totals.pair_areas);
  if (wall_statistics)
    wall_statistics->update (
        model->time (), step, totals.wall_forces, totals.wall_areas);
}

template <int dim>
void
SolidPart<dim>::report_body_errors (std::ostream &log)
{
  // The FE mass against the body each mesh models (masses are integrated
  // over the curved reference geometry, ExplicitSolid::setup_mass), and for
  // balls the moment of inertia about the centre (z in 2D, the mean of the
  // diagonal in 3D): lumped masses sit at the nodes, so it converges at
  // second order in the cell size (Q1: +4.7 % at 2 global refinements of a
  // sphere, +1.2 % at 3; Q2: 4e-5).
  const auto &states = current_states;
  mass_error.assign (descriptions.size (), 0.);
  inertia_error.assign (descriptions.size (), 0.);
  double largest_mass = -1, largest_inertia = -1;
  for (unsigned int p = 0; p < descriptions.size (); ++p)
  {
    const double body = materials[p].density *
                        descriptions[p].body_volume (simulation.axisymmetric);
    if (body <= 0)
      continue;
    mass_error[p] = states[p].mass / body - 1;
    largest_mass  = std::max (largest_mass, std::abs (mass_error[p]));
    if (descriptions[p].shape != ParticleDescription<dim>::Shape::ball)
      continue;
    const double R2    = descriptions[p].radius * descriptions[p].radius;
    const bool   disk  = dim == 2 && !simulation.axisymmetric;
    const double exact = (disk ? 0.5 : 0.4) * body * R2;
    const double fe =
        dim == 2 ? states[p].inertia[2][2] : trace (states[p].inertia) / 3;
    inertia_error[p] = fe / exact - 1;
    largest_inertia  = std::max (largest_inertia, std::abs (inertia_error[p]));
  }
  if (largest_mass >= 0)
    log << "  FE masses within " << largest_mass
        << " (relative) of the modelled bodies";
  if (largest_inertia >= 0)
    log << "; moments of inertia of balls within " << largest_inertia
        << " (lumped at the nodes: second order in the cell size)";
  if (largest_mass >= 0)
    log << std::endl;
}

template <int dim>
double
SolidPart<dim>::energy_balance_error () const
{
  // Relative to the initial energy; absolute when that is zero.
  double energy = 0;
  for (const auto &s : current_states)
    energy += s.kinetic_energy + s.internal_energy + s.contact_energy +
              s.damping_work - s.external_work + s.discarded_energy;
  return energy_at_start > 0 ? (energy - energy_at_start) / energy_at_start
                             : energy;
}

template <int dim>
void
SolidPart<dim>::sample ()
{
  current_states = model->particle_states ();
  monitor->update (current_states, model->n_steps (), model->time ());
  if (heat)
  {
    heat->update ();
    current_temperatures = heat->particle_temperatures ();
  }
}

template <int dim>
void
SolidPart<dim>::add_row (TimeSeriesRow &row)
{
  const auto    &states = current_states;
  double         ke = 0, ie = 0, damping = 0;
  Tensor<1, dim> momentum;
  Tensor<1, 3>   angular;
  for (unsigned int p = 0; p < states.size (); ++p)
  {
    const auto       &s   = states[p];
    const std::string pre = "p" + std::to_string (p) + "_";
    for (unsigned int d = 0; d < dim; ++d)
      row.add (pre + axis_names[d], s.centroid[d]);
    for (unsigned int d = 0; d < dim; ++d)
      row.add (pre + "v" + axis_names[d], s.velocity[d]);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      row.add (pre + "w" + axis_names[d], s.angular_velocity[d]);
    row.add (pre + "kinetic_energy", s.kinetic_energy);
    row.add (pre + "internal_energy", s.internal_energy);
    row.add (pre + "contact_energy", s.contact_energy);
    row.add (pre + "plastic_work", s.plastic_work);
    ke += s.kinetic_energy;
    ie += s.internal_energy;
    damping += s.damping_work;
    momentum += s.mass * s.velocity;
    angular += s.angular_momentum;
  }
  row.add ("total_kinetic_energy", ke);
  row.add ("total_internal_energy", ie);
  row.add ("total_energy", ke + ie);
  row.add ("total_damping_work", damping);
  if (fidelity)
  {
    double discarded = 0;
    for (const auto &s : states)
      discarded += s.discarded_energy;
    row.add ("n_deformable", double (n_deformable ()));
    row.add ("discarded_energy", discarded);
  }
  const double balance = energy_balance_error ();
  row.add ("energy_balance_error", balance);
  max_energy_error = std::max (max_energy_error, std::abs (balance));
  for (unsigned int d = 0; d < dim; ++d)
    row.add (std::string ("momentum_") + axis_names[d], momentum[d]);
  for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
    row.add (std::string ("angular_momentum_") + axis_names[d], angular[d]);
  row.add ("max_von_mises_stress", model->max_von_mises_stress ());
  if (heat)
  {
    double content = 0;
    for (unsigned int p = 0; p < descriptions.size (); ++p)
    {
      const auto       &t   = current_temperatures[p];
      const std::string pre = "p" + std::to_string (p) + "_";
      row.add (pre + "mean_temperature", t.mean);
      row.add (pre + "max_temperature", t.max);
      row.add (pre + "heat", t.heat);
      row.add (pre + "plastic_heat", t.plastic_heat);
      row.add (pre + "friction_heat", t.friction_heat);
      row.add (pre + "gas_heat", t.gas_heat);
      row.add (pre + "surface_heat", t.surface_heat);
      content += t.heat;
      peak_temperature[p] = std::max (peak_temperature[p], t.max);
    }
    row.add ("total_heat", content);
    const double balance = heat_balance_error ();
    row.add ("heat_balance_error", balance);
    max_heat_balance_error =
        std::max (max_heat_balance_error, std::abs (balance));
  }
  if (!walls.empty ())
  {
    const auto forces = contact->wall_forces ();
    for (unsigned int w = 0; w < walls.size (); ++w)
      for (unsigned int p = 0; p < descriptions.size (); ++p)
      {
        const auto       &f      = forces[p * walls.size () + w];
        const double      normal = f * walls[w].normal;
        const std::string pre =
            "wall" + std::to_string (w) + "_p" + std::to_string (p);
        row.add (pre + "_normal_force", normal);
        row.add (pre + "_tangential_force",
                 (f - normal * walls[w].normal).norm ());
      }
  }
  if (has_pairs ())
  {
    const unsigned int np     = descriptions.size ();
    const auto         forces = contact->particle_pair_forces ();
    for (unsigned int p = 0; p < np; ++p)
      for (unsigned int q = p + 1; q < np; ++q)
        row.add ("pair" + std::to_string (p) + "_" + std::to_string (q) +
                     "_force",
                 forces[p * np + q].norm ());
  }
  if (!walls.empty () || has_pairs ())
    row.add ("max_penetration", contact->max_penetration ());
}

template <int dim>
double
SolidPart<dim>::field_values () const
{
  // Patches of degree^dim subcells, their vertices not merged: per vertex
  // the coordinates, displacement, velocity, stresses, von Mises stress,
  // particle id, plastic strain (and temperature).
  const unsigned int k        = solid_parameters.degree;
  const double       vertices = model->n_cells () * std::pow (k + 1., dim);
  const unsigned int n_stress = dim == 2 ? 4 : 6;
  return vertices * (3 * dim + n_stress + 3 + (heat ? 1 : 0));
}

template <int dim>
void
SolidPart<dim>::write_fields (const std::string &directory,
                              const unsigned int index)
{
  if (!walls.empty () || has_pairs ())
    contact->write_contact_points (directory + "/contact-points-" +
                                   Utilities::int_to_string (index, 4) +
                                   ".csv");
  std::function<void (DataOut<dim> &)> add_temperature;
  if (heat)
    add_temperature = [this] (DataOut<dim> &data_out)
    {
      data_out.add_data_vector (
          heat->get_dof_handler (), heat->temperature (), "temperature");
    };
  const std::string pvtu =
      model->write_fields (directory,
                           index,
                           add_temperature,
                           simulation.write_vtu,
                           simulation.write_hdf5 ? &xdmf : nullptr);
  if (!simulation.write_vtu)
    return;
  pvd.emplace_back (model->time (), pvtu);
  if (Utilities::MPI::this_mpi_process (comm) == 0)
  {
    std::ofstream out (directory + "/solid.pvd");
    DataOutBase::write_pvd_record (out, pvd);
  }
}

template <int dim>
void
SolidPart<dim>::add_summary (Summary &summary) const
{
  const auto &states = current_states;
  summary.add ("axisymmetric", simulation.axisymmetric ? 1. : 0.);
  summary.add ("n_particles", double (descriptions.size ()));
  summary.add ("n_cells", double (model->n_cells ()));
  summary.add ("n_dofs", double (model->n_dofs ()));
  // The partition (issue 35 item 5): load balance, halo size, and the
  // contact exchange's traffic per step.
  summary.add (
      "solid_cells_per_rank_max",
      Utilities::MPI::max (
          double (model->get_triangulation ().n_locally_owned_active_cells ()),
          comm));
  summary.add ("solid_cells_per_rank_mean",
               double (model->n_cells ()) /
                   Utilities::MPI::n_mpi_processes (comm));
  summary.add (
      "solid_ghost_entries_max",
      Utilities::MPI::max (
          double (
              model->displacement ().get_partitioner ()->n_ghost_indices ()),
          comm));
  if (has_pairs ())
  {
    const auto   traffic = contact->exchange_statistics ();
    const double calls   = std::max (1., double (traffic.calls));
    summary.add ("contact_bytes_per_step_max",
                 Utilities::MPI::max (traffic.bytes / calls, comm));
    summary.add ("contact_box_bytes_per_step_max",
                 Utilities::MPI::max (traffic.box_bytes / calls, comm));
    summary.add ("contact_messages_per_step",
                 Utilities::MPI::sum (double (traffic.messages) / calls, comm));
  }
  summary.add ("fe_degree", double (solid_parameters.degree));
  for (unsigned int p = 0; p < descriptions.size (); ++p)
    summary.add ("p" + std::to_string (p) + "_local_levels",
                 double (model->local_levels ()[p].levels));
  for (unsigned int p = 0; p < descriptions.size (); ++p)
    summary.add ("p" + std::to_string (p) + "_contact_element",
                 model->local_levels ()[p].contact_element);
  for (unsigned int p = 0; p < descriptions.size (); ++p)
    if (predicted[p].found)
    {
      summary.add ("p" + std::to_string (p) + "_predicted_contact_radius",
                   predicted[p].contact_radius);
      summary.add ("p" + std::to_string (p) + "_contact_elements_per_radius",
                   contact_resolution[p]);
    }
  summary.add ("time_step", step_control->current_step ());
  summary.add ("critical_time_step", step_report.critical_step);
  summary.add ("min_time_step", step_control->min_step ());
  summary.add ("n_steps", double (model->n_steps ()));
  summary.add ("solid_kernel_time",
               Utilities::MPI::max (model->kernel_seconds (), comm));
  summary.add ("initial_energy", energy_at_start);
  summary.add ("energy_balance_error_max", max_energy_error);
  summary.add ("instability_detected", unstable () ? 1. : 0.);
  summary.add ("force_filter_time", filter_time);
  summary.add ("max_energy_created", monitor->max_relative_creation ());
  if (fidelity)
  {
    double discarded = 0;
    for (const auto &s : states)
      discarded += s.discarded_energy;
    summary.add ("mixed_fidelity_to_deformable",
                 double (fidelity->switches_to_deformable ()));
    summary.add ("mixed_fidelity_to_rigid",
                 double (fidelity->switches_to_rigid ()));
    summary.add ("mixed_fidelity_deformable_fraction",
                 fidelity->deformable_fraction ());
    summary.add ("mixed_fidelity_discarded_energy", discarded);
  }
  if (heat)
  {
    summary.add ("heat_time_step", heat->stable_step ());
    summary.add ("n_conduction_steps", double (heat->n_conduction_steps ()));
    summary.add ("heat_balance_error_max", max_heat_balance_error);
    for (unsigned int p = 0; p < descriptions.size (); ++p)
    {
      const auto       &t   = current_temperatures[p];
      const std::string pre = "p" + std::to_string (p) + "_";
      summary.add (pre + "final_mean_temperature", t.mean);
      summary.add (pre + "final_max_temperature", t.max);
      summary.add (pre + "final_min_temperature", t.min);
      summary.add (pre + "peak_temperature", peak_temperature[p]);
      summary.add (pre + "heat_capacity", t.capacity);
      summary.add (pre + "final_heat", t.heat);
      summary.add (pre + "plastic_heat", t.plastic_heat);
      summary.add (pre + "friction_heat", t.friction_heat);
      summary.add (pre + "gas_heat", t.gas_heat);
      summary.add (pre + "surface_heat", t.surface_heat);
    }
  }
  const auto extents = model->particle_extents ();
  for (unsigned int p = 0; p < descriptions.size (); ++p)
  {
    const std::string pre = "p" + std::to_string (p) + "_";
    summary.add (pre + "mass", states[p].mass);
    summary.add (pre + "mass_error", mass_error[p]);
    summary.add (pre + "inertia_error", inertia_error[p]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "final_extent_" + axis_names[d], extents[p][d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "initial_v" + axis_names[d],
                   initial_states[p].velocity[d]);
    for (unsigned int d = 0; d < dim; ++d)
      summary.add (pre + "final_v" + axis_names[d], states[p].velocity[d]);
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
      summary.add (pre + "inertia_" + axis_names[d] + axis_names[d],
                   states[p].inertia[d][d]);
    for (unsigned int d = (dim == 2 ? 2 : 0); d < 3; ++d)
      summary.add (pre + "final_w" + axis_names[d],
                   states[p].angular_velocity[d]);
    summary.add (pre + "rebound_ratio",
                 states[p].velocity.norm () /
                     initial_states[p].velocity.norm ());
  }
  // Collision statistics of each pair (ContactStatistics::add_summary).
  const auto         add_pair = &ContactStatistics<dim>::add_summary;
  const unsigned int np       = descriptions.size ();
  for (unsigned int p = 0; pair_statistics && p < np; ++p)
    for (unsigned int q = p + 1; q < np; ++q)
    {
      const auto &pair = pair_statistics->pairs ()[p * np + q];
      add_pair (summary,
                "pair" + std::to_string (p) + "_" + std::to_string (q) + "_",
                pair,
                (initial_states[p].velocity - initial_states[q].velocity) *
                    pair.normal,
                (states[p].velocity - states[q].velocity) * pair.normal);
    }
  for (unsigned int p = 0; wall_statistics && p < np; ++p)
    for (unsigned int w = 0; w < walls.size (); ++w)
      add_pair (summary,
                "wall" + std::to_string (w) + "_p" + std::to_string (p) + "_",
                wall_statistics->pairs ()[p * walls.size () + w],
                initial_states[p].velocity * walls[w].normal,
                states[p].velocity * walls[w].normal);
}

template <int dim>
void
SolidPart<dim>::report (std::ostream &out) const
{
  const auto &states = current_states;
  out << "  solid: " << model->n_steps () << " steps, "
      << 1e9 * Utilities::MPI::max (model->kernel_seconds (), comm) /
             (double (model->n_steps ()) * model->n_cells () /
              Utilities::MPI::n_mpi_processes (comm))
      << " ns per element-step in the solid kernel\n";
  // Plane strain: per metre of depth.
  const std::string joule =
      units::per_depth (dim, simulation.axisymmetric, "J");
  const std::string newton =
      units::per_depth (dim, simulation.axisymmetric, "N");
  for (unsigned int p = 0; p < descriptions.size (); ++p)
    out << "  particle " << p << ": speed "
        << initial_states[p].velocity.norm () << " -> "
        << states[p].velocity.norm () << " m/s, kinetic energy "
        << states[p].kinetic_energy << " " << joule << ", plastic work "
        << states[p].plastic_work << " " << joule << ", internal energy "
        << states[p].internal_energy << " " << joule << "\n";
  // The collisions: every particle pair that touched.
  const unsigned int np = descriptions.size ();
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
      out << "  collision of particles " << p << " and " << q << " ("
          << materials[p].name << ", " << materials[q].name
          << "): rebound ratio " << (before != 0 ? -after / before : 0.)
          << ", peak force " << pair.peak_filtered_force << " " << newton
          << " (filtered; sampled " << pair.peak_force << " " << newton
          << "), contact " << 1e6 * pair.duration ()
          << " us, largest plastic strain "
          << std::max (states[p].max_plastic_strain,
                       states[q].max_plastic_strain)
          << (pair.in_contact ? " (still in contact)" : "") << "\n";
      if (pair.in_contact && before != 0)
        out << "WARNING: contact pair " << p << "_" << q
            << " still touches at the end time: its rebound ratios are not "
               "final values (increase Simulation/End time)\n";
    }
  for (unsigned int p = 0; wall_statistics && p < np; ++p)
    for (unsigned int w = 0; w < walls.size (); ++w)
    {
      const auto &pair = wall_statistics->pairs ()[p * walls.size () + w];
      if (pair.in_contact && initial_states[p].velocity * walls[w].normal != 0)
        out << "WARNING: particle " << p << " still touches wall " << w
            << " at the end time: its rebound ratios are not final values "
               "(increase Simulation/End time)\n";
    }
  if (fidelity)
    out << "  mixed fidelity: " << fidelity->switches_to_deformable ()
        << " switches to finite-element bodies, "
        << fidelity->switches_to_rigid ()
        << " to rigid ones (those at the start included); "
        << 100 * fidelity->deformable_fraction ()
        << " % of the particle-steps were finite-element ones\n";
  for (unsigned int p = 0; heat && p < np; ++p)
    out << "  particle " << p << " heat: mean temperature "
        << current_temperatures[p].mean << " K, peak " << peak_temperature[p]
        << " K, plastic heat " << current_temperatures[p].plastic_heat << " "
        << joule << ", friction heat " << current_temperatures[p].friction_heat
        << " " << joule << ", from the gas " << current_temperatures[p].gas_heat
        << " " << joule << ", through the surface "
        << current_temperatures[p].surface_heat << " " << joule << "\n";
  if (heat)
    out << "  heat balance error " << max_heat_balance_error
        << " (relative, largest)\n";
  out << "  largest energy balance error " << max_energy_error
      << " (relative)\n";
}

template class SolidPart<2>;
template class SolidPart<3>;
} // namespace ricochet
