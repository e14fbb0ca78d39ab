#include <ricochet/base/checkpoint_archive.h>
#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/heat/particle_heat.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace ricochet
{
using namespace dealii;

namespace
{
template <int dim>
const Choice<typename ParticleHeat<dim>::Parameters::Surface> &
surface_choice ()
{
  using S = typename ParticleHeat<dim>::Parameters::Surface;
  static const Choice<S> c{{"insulated", S::insulated},
                           {"fixed temperature", S::fixed_temperature}};
  return c;
}
} // namespace

template <int dim>
void
ParticleHeat<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Heat");
  prm.declare_entry ("Enabled",
                     "false",
                     Patterns::Bool (),
                     "Temperature of the finite-element particles: "
                     "conduction on their meshes, the Taylor-Quinney share "
                     "of the plastic work as heat, optional thermal "
                     "softening (Materials/<name>: Thermal conductivity, "
                     "Specific heat, Taylor-Quinney factor, Thermal "
                     "softening). false: no temperature.");
  prm.declare_entry ("Initial temperature",
                     "293.15",
                     Patterns::Double (),
                     "T_0 [K] of every particle, > 0.");
  surface_choice<dim> ().declare (
      prm,
      "Surface condition",
      Surface::insulated,
      "The particles' surfaces: insulated (no heat flux); fixed "
      "temperature (held at 'Surface temperature', the heat that takes "
      "is booked as surface heat).");
  prm.declare_entry ("Surface temperature",
                     "293.15",
                     Patterns::Double (),
                     "[K] of Surface condition = fixed temperature, > 0.");
  prm.declare_entry ("Time step safety factor",
                     "0.5",
                     Patterns::Double (),
                     "Conduction step over 2 / lambda, lambda the "
                     "Gershgorin bound of the largest eigenvalue of C^-1 K, "
                     "in (0, 1]; 0.5 keeps every nodal update a positive "
                     "combination (no overshoot).");
  prm.declare_entry ("Update interval",
                     "10",
                     Patterns::Integer (1),
                     "Solid steps between updates of the temperature "
                     "(sources, conduction, softening) at most; an update "
                     "also comes when a conduction step is due and before "
                     "every output row.");
  prm.leave_subsection ();
}

template <int dim>
void
ParticleHeat<dim>::Parameters::parse_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Heat");
  const std::string where = "Heat";
  enabled                 = prm.get_bool ("Enabled");
  initial_temperature =
      parameters::get_positive (prm, where, "Initial temperature");
  surface = surface_choice<dim> ().get (prm, where, "Surface condition");
  surface_temperature =
      parameters::get_positive (prm, where, "Surface temperature");
  safety_factor = prm.get_double ("Time step safety factor");
  parameters::require (safety_factor > 0 && safety_factor <= 1,
                       where,
                       "Time step safety factor",
                       prm.get ("Time step safety factor"),
                       "a number in (0, 1]");
  update_interval = prm.get_integer ("Update interval");
  prm.leave_subsection ();
}

template <int dim>
ParticleHeat<dim>::ParticleHeat (MPI_Comm                          comm,
                                 const Parameters                 &parameters,
                                 const std::vector<SolidMaterial> &materials,
                                 ExplicitSolid<dim>               &solid,
                                 const unsigned int                degree,
                                 const bool                        axisymmetric)
    : comm (comm), parameters (parameters), materials (materials),
      solid (solid), axisymmetric (axisymmetric), fe (degree)
{
}

template <int dim>
void
ParticleHeat<dim>::setup ()
{
  dof_handler.reinit (solid.get_triangulation ());
  dof_handler.distribute_dofs (fe);
  IndexSet relevant;
  DoFTools::extract_locally_relevant_dofs (dof_handler, relevant);
  constraints.clear ();
  constraints.reinit (relevant);
  DoFTools::make_hanging_node_constraints (dof_handler, constraints);
  constraints.close ();
  const IndexSet ghosts =
      LocalConstraints::cell_ghosts (dof_handler, constraints);
  T.reinit (dof_handler.locally_owned_dofs (), ghosts, comm);
  work.reinit (T);
  capacity.reinit (T);
  local_constraints.reinit (constraints, *T.get_partitioner ());
  const auto &partitioner = *T.get_partitioner ();

  // Element conduction matrices (Gauss rule) and lumped capacities (nodal
  // Gauss–Lobatto rule, positive for every degree) on the solid's
  // reference geometry. Axisymmetric: int ... 2 pi r dA; the capacity's
  // ring uses the cell's centroid radius, as the solid's mass does.
  const Mapping<dim> &mapping = solid.get_mapping ();
  FEValues<dim>       values (mapping,
                        fe,
                        QGauss<dim> (fe.degree + 1),
                        update_gradients | update_JxW_values |
                            update_quadrature_points);
  FEValues<dim>       nodal (mapping,
                       fe,
                       QGaussLobatto<dim> (fe.degree + 1),
                       update_values | update_JxW_values |
                           update_quadrature_points);
  nodes_per_cell        = fe.n_dofs_per_cell ();
  const unsigned int n  = nodes_per_cell;
  const auto        &tr = solid.get_triangulation ();
  std::vector<int>   cell_of_active (tr.n_active_cells (), -1);
  std::vector<types::global_dof_index> dofs (n);
  cell_dofs.clear ();
  cell_share.clear ();
  cell_conduction.clear ();
  cell_particle.clear ();
  capacity               = 0;
  any_conduction         = false;
  const unsigned int  np = materials.size ();
  std::vector<double> cell_capacity (n);
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      cell_of_active[cell->active_cell_index ()] = cell_particle.size ();
      const unsigned int   p                     = cell->material_id ();
      const SolidMaterial &m                     = materials[p];
      const double         rc = m.density * m.thermal.specific_heat;
      const double         k  = m.thermal.conductivity;
      any_conduction          = any_conduction || k > 0;
      cell_particle.push_back (p);
      cell->get_dof_indices (dofs);
      for (const auto i : dofs)
        cell_dofs.push_back (partitioner.global_to_local (i));
      values.reinit (cell);
      nodal.reinit (cell);
      double ring = 1;
      if (axisymmetric)
      {
        double area = 0, moment = 0;
        for (unsigned int q = 0; q < nodal.n_quadrature_points; ++q)
        {
          area += nodal.JxW (q);
          moment += nodal.JxW (q) * nodal.quadrature_point (q)[1];
        }
        ring = 2 * numbers::PI * moment / area;
      }
      double volume = 0;
      for (unsigned int i = 0; i < n; ++i)
      {
        double v = 0;
        for (unsigned int q = 0; q < nodal.n_quadrature_points; ++q)
          v += nodal.shape_value (i, q) * nodal.JxW (q);
        cell_capacity[i] = ring * v;
        volume += ring * v;
      }
      for (unsigned int i = 0; i < n; ++i)
      {
        cell_share.push_back (cell_capacity[i] / volume);
        capacity.local_element (cell_dofs[cell_dofs.size () - n + i]) +=
            rc * cell_capacity[i];
      }
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j < n; ++j)
        {
          double kij = 0;
          for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
            kij +=
                values.shape_grad (i, q) * values.shape_grad (j, q) *
                values.JxW (q) *
                (axisymmetric ? 2 * numbers::PI * values.quadrature_point (q)[1]
                              : 1.);
          cell_conduction.push_back (k * kij);
        }
    }
  local_constraints.condense (capacity);
  capacity.compress (VectorOperation::add);
  inverse_capacity.assign (capacity.locally_owned_size (), 0.);
  for (unsigned int i = 0; i < capacity.locally_owned_size (); ++i)
    if (capacity.local_element (i) > 0)
      inverse_capacity[i] = 1. / capacity.local_element (i);
  any_conduction = Utilities::MPI::logical_or (any_conduction, comm);

  // Gershgorin: every eigenvalue of C^{-1} K_c (K_c the condensed
  // matrix) is at most max_i sum_j |K_c,ij| / C_i <= max_i (|C|^T |K| |C|
  // 1)_i / C_i, |C| the constraint matrix with |weights|.
  work.zero_out_ghost_values ();
  local_constraints.absolute_weight_sums (work);
  VectorType row_sum (T);
  row_sum = 0;
  add_cell_products (work.begin (), row_sum.begin (), 1., true);
  local_constraints.condense_absolute (row_sum);
  row_sum.compress (VectorOperation::add);
  double lambda = 0;
  for (unsigned int i = 0; i < row_sum.locally_owned_size (); ++i)
    lambda = std::max (lambda, row_sum.local_element (i) * inverse_capacity[i]);
  lambda          = Utilities::MPI::max (lambda, comm);
  conduction_step = lambda > 0 ? 2. * parameters.safety_factor / lambda
                               : std::numeric_limits<double>::infinity ();

  // Owned entries: their particle; the surface nodes (not the axis of an
  // axisymmetric meridian).
  owned_particle.assign (T.locally_owned_size (), -1);
  surface_entries.clear ();
  std::vector<types::global_dof_index> face_dofs (fe.n_dofs_per_face ());
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      cell->get_dof_indices (dofs);
      for (const auto i : dofs)
        if (partitioner.in_local_range (i))
          owned_particle[partitioner.global_to_local (i)] =
              cell->material_id ();
      if (parameters.surface != Parameters::Surface::fixed_temperature)
        continue;
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
        {
          if (axisymmetric && on_symmetry_axis (cell->face (f)))
            continue;
          cell->face (f)->get_dof_indices (face_dofs);
          for (const auto i : face_dofs)
            if (partitioner.in_local_range (i) &&
                !constraints.is_constrained (i))
              surface_entries.push_back (partitioner.global_to_local (i));
        }
    }
  std::sort (surface_entries.begin (), surface_entries.end ());
  surface_entries.erase (
      std::unique (surface_entries.begin (), surface_entries.end ()),
      surface_entries.end ());

  // The solid's kernel lanes: their cells here.
  const auto &lanes = solid.lane_cells ();
  lane_cell.assign (lanes.size (), -1);
  lane_softening.assign (lanes.size (), 1.);
  for (std::size_t l = 0; l < lanes.size (); ++l)
    if (lanes[l] != solid.get_dof_handler ().end ())
      lane_cell[l] = cell_of_active[lanes[l]->active_cell_index ()];
  lane_work = solid.cell_plastic_work ();
  AssertThrow (lane_work.empty () || lane_work.size () == lanes.size (),
               ExcInternalError ());
  any_softening = false;
  for (const auto &m : materials)
    any_softening = any_softening ||
                    (m.plastic &&
                     m.thermal.softening != ThermalProperties::Softening::none);

  // T holds the rise over T_0 (so that the heat content sum C_i T_i has
  // the round-off of the rise, not of T_0).
  const double held =
      parameters.surface_temperature - parameters.initial_temperature;
  T = 0;
  for (const auto i : surface_entries)
    T.local_element (i) = held;
  T.update_ghost_values ();
  local_constraints.distribute (T);
  plastic_heat_local.assign (np, 0.);
  for (auto &local : source_heat_local)
    local.assign (np, 0.);
  surface_heat_local.assign (np, 0.);
  // Heat put in by holding the surface at its temperature from the start.
  for (const auto i : surface_entries)
    surface_heat_local[owned_particle[i]] +=
        capacity.local_element (i) *
        (parameters.surface_temperature - parameters.initial_temperature);
  heat_time        = solid.time ();
  steps_since      = 0;
  conduction_steps = 0;
  setup_solid_layout ();
  update_solid_layout_temperature ();
  update_softening ();
}

template <int dim>
void
ParticleHeat<dim>::take_friction_heat (PenaltyContact<dim> &contact)
{
  std::vector<double> weights;
  for (const auto &m : materials)
    weights.push_back (std::sqrt (m.thermal.conductivity * m.density *
                                  m.thermal.specific_heat));
  contact.set_friction_heat (nodal_heat (Source::friction), weights);
}

template <int dim>
void
ParticleHeat<dim>::setup_solid_layout ()
{
  for (auto &input : inputs)
  {
    input.reinit (solid.displacement ());
    input = 0;
  }
  solid_layout_temperature.reinit (solid.displacement ());
  // The x component of each solid node is the temperature's node: the
  // same base element on the same cells.
  const auto &solid_dofs = solid.get_dof_handler ();
  const auto &fe_system  = solid_dofs.get_fe ();
  const auto &from       = *solid_layout_temperature.get_partitioner ();
  const auto &to         = *T.get_partitioner ();
  std::vector<types::global_dof_index> system_dofs (
      fe_system.n_dofs_per_cell ()),
      dofs (fe.n_dofs_per_cell ());
  solid_to_heat.clear ();
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      const typename DoFHandler<dim>::active_cell_iterator solid_cell (
          &solid.get_triangulation (),
          cell->level (),
          cell->index (),
          &solid_dofs);
      solid_cell->get_dof_indices (system_dofs);
      cell->get_dof_indices (dofs);
      for (unsigned int i = 0; i < system_dofs.size (); ++i)
      {
        const auto [component, node] = fe_system.system_to_component_index (i);
        if (component != 0 || !from.in_local_range (system_dofs[i]))
          continue;
        AssertThrow (to.in_local_range (dofs[node]),
                     ExcMessage ("a solid node and its temperature node "
                                 "are owned by different ranks"));
        solid_to_heat.emplace_back (from.global_to_local (system_dofs[i]),
                                    to.global_to_local (dofs[node]));
      }
    }
  std::sort (solid_to_heat.begin (), solid_to_heat.end ());
  solid_to_heat.erase (
      std::unique (solid_to_heat.begin (), solid_to_heat.end ()),
      solid_to_heat.end ());
}

template <int dim>
void
ParticleHeat<dim>::add_nodal_heat ()
{
  for (unsigned int s = 0; s < inputs.size (); ++s)
  {
    solid.sum_nodal_load (inputs[s]);
    for (const auto &[from, to] : solid_to_heat)
    {
      const double h = inputs[s].local_element (from);
      if (h == 0)
        continue;
      T.local_element (to) += h * inverse_capacity[to];
      if (owned_particle[to] >= 0)
        source_heat_local[s][owned_particle[to]] += h;
    }
    inputs[s] = 0;
  }
}

template <int dim>
void
ParticleHeat<dim>::after_step ()
{
  ++steps_since;
  if (steps_since >= parameters.update_interval ||
      solid.time () - heat_time >= conduction_step)
    update ();
}

template <int dim>
void
ParticleHeat<dim>::update ()
{
  const auto start = std::chrono::steady_clock::now ();
  steps_since      = 0;
  add_plastic_heat ();
  add_nodal_heat ();
  const double span = solid.time () - heat_time;
  if (any_conduction && span > 0)
  {
    const double       steps = std::ceil (span / conduction_step * (1 - 1e-12));
    const unsigned int n     = std::max (1., steps);
    for (unsigned int s = 0; s < n; ++s)
      conduct (span / n);
  }
  heat_time = solid.time ();
  T.update_ghost_values ();
  local_constraints.distribute (T);
  update_solid_layout_temperature ();
  update_softening ();
  wall_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template <int dim>
void
ParticleHeat<dim>::update_solid_layout_temperature ()
{
  for (const auto &[from, to] : solid_to_heat)
    solid_layout_temperature.local_element (from) =
        parameters.initial_temperature + T.local_element (to);
  solid_layout_temperature.update_ghost_values ();
}

template <int dim>
void
ParticleHeat<dim>::add_plastic_heat ()
{
  const auto &now = solid.cell_plastic_work ();
  if (now.empty ())
    return;
  const unsigned int n = nodes_per_cell;
  work.zero_out_ghost_values ();
  work     = 0;
  bool any = false;
  for (std::size_t l = 0; l < now.size (); ++l)
  {
    const double dW = now[l] - lane_work[l];
    if (dW == 0 || lane_cell[l] < 0)
      continue;
    lane_work[l]         = now[l];
    const unsigned int c = lane_cell[l];
    const double q = materials[cell_particle[c]].thermal.taylor_quinney * dW;
    plastic_heat_local[cell_particle[c]] += q;
    for (unsigned int i = 0; i < n; ++i)
      work.local_element (cell_dofs[std::size_t (c) * n + i]) +=
          q * cell_share[std::size_t (c) * n + i];
    any = true;
  }
  // Collective: every rank takes part when any has heat to add.
  if (!Utilities::MPI::logical_or (any, comm))
    return;
  local_constraints.condense (work);
  work.compress (VectorOperation::add);
  for (unsigned int i = 0; i < T.locally_owned_size (); ++i)
    T.local_element (i) += work.local_element (i) * inverse_capacity[i];
}

template <int dim>
void
ParticleHeat<dim>::conduct (const double h)
{
  T.update_ghost_values ();
  local_constraints.distribute (T);
  work.zero_out_ghost_values ();
  work = 0;
  add_cell_products (T.begin (), work.begin (), -h, false);
  local_constraints.condense (work);
  work.compress (VectorOperation::add);
  for (unsigned int i = 0; i < T.locally_owned_size (); ++i)
    T.local_element (i) += work.local_element (i) * inverse_capacity[i];
  const double held =
      parameters.surface_temperature - parameters.initial_temperature;
  for (const auto i : surface_entries)
  {
    surface_heat_local[owned_particle[i]] +=
        capacity.local_element (i) * (held - T.local_element (i));
    T.local_element (i) = held;
  }
  ++conduction_steps;
}

template <int dim>
void
ParticleHeat<dim>::add_cell_products (const double *x,
                                      double       *y,
                                      const double  scale,
                                      const bool    absolute) const
{
  const unsigned int n = nodes_per_cell;
  for (unsigned int c = 0; c < cell_particle.size (); ++c)
  {
    const unsigned int *d  = &cell_dofs[std::size_t (c) * n];
    const double       *Kc = &cell_conduction[std::size_t (c) * n * n];
    for (unsigned int i = 0; i < n; ++i)
    {
      double sum = 0;
      for (unsigned int j = 0; j < n; ++j)
        sum += (absolute ? std::abs (Kc[i * n + j]) : Kc[i * n + j]) * x[d[j]];
      y[d[i]] += scale * sum;
    }
  }
}

template <int dim>
void
ParticleHeat<dim>::update_softening ()
{
  if (!any_softening)
    return;
  const unsigned int n = nodes_per_cell;
  for (std::size_t l = 0; l < lane_cell.size (); ++l)
  {
    if (lane_cell[l] < 0)
      continue;
    const unsigned int c    = lane_cell[l];
    double             mean = 0;
    for (unsigned int i = 0; i < n; ++i)
      mean += cell_share[std::size_t (c) * n + i] *
              T.local_element (cell_dofs[std::size_t (c) * n + i]);
    lane_softening[l] = materials[cell_particle[c]].thermal.softening_factor (
        parameters.initial_temperature + mean);
  }
  solid.set_thermal_softening (lane_softening);
}

template <int dim>
std::vector<typename ParticleHeat<dim>::ParticleTemperature>
ParticleHeat<dim>::particle_temperatures () const
{
  const unsigned int     np = materials.size ();
  const double           T0 = parameters.initial_temperature;
  constexpr unsigned int S  = 6;
  std::vector<double> sums (S * np, 0.), lows (np, 1e300), highs (np, -1e300);
  for (unsigned int i = 0; i < T.locally_owned_size (); ++i)
  {
    const int p = owned_particle[i];
    if (p < 0 || inverse_capacity[i] == 0)
      continue;
    const double Ti = T0 + T.local_element (i);
    const double Ci = capacity.local_element (i);
    sums[S * p] += Ci * T.local_element (i);
    sums[S * p + 1] += Ci;
    lows[p]  = std::min (lows[p], Ti);
    highs[p] = std::max (highs[p], Ti);
  }
  for (unsigned int p = 0; p < np; ++p)
  {
    sums[S * p + 2] = plastic_heat_local[p];
    sums[S * p + 3] = surface_heat_local[p];
    sums[S * p + 4] = source_heat_local[0][p];
    sums[S * p + 5] = source_heat_local[1][p];
  }
  Utilities::MPI::sum (sums, comm, sums);
  Utilities::MPI::min (lows, comm, lows);
  Utilities::MPI::max (highs, comm, highs);
  std::vector<ParticleTemperature> result (np);
  for (unsigned int p = 0; p < np; ++p)
  {
    auto &r         = result[p];
    r.heat          = sums[S * p];
    r.capacity      = sums[S * p + 1];
    r.friction_heat = sums[S * p + 4];
    r.gas_heat      = sums[S * p + 5];
    r.mean          = T0 + (r.capacity > 0 ? r.heat / r.capacity : 0.);
    r.min           = lows[p];
    r.max           = highs[p];
    r.plastic_heat  = sums[S * p + 2];
    r.surface_heat  = sums[S * p + 3];
  }
  return result;
}

template <int dim>
const typename ParticleHeat<dim>::VectorType &
ParticleHeat<dim>::temperature () const
{
  absolute.reinit (T, true);
  absolute.zero_out_ghost_values ();
  for (unsigned int i = 0; i < T.locally_owned_size (); ++i)
    absolute.local_element (i) =
        parameters.initial_temperature + T.local_element (i);
  absolute.update_ghost_values ();
  local_constraints.distribute (absolute);
  return absolute;
}

// The temperatures, the heat gathered since the last update and the
// bookkeeping of every source; the rest follows from the mesh.
template <int dim>
void
ParticleHeat<dim>::checkpoint (CheckpointArchive &archive)
{
  archive.io ("heat/T", T);
  archive.io ("heat/work", work);
  archive.io ("heat/capacity", capacity);
  archive.io ("heat/inverse_capacity", inverse_capacity);
  archive.io ("heat/lane_work", lane_work);
  archive.io ("heat/lane_softening", lane_softening);
  archive.io ("heat/any_softening", any_softening);
  archive.io ("heat/conduction_step", conduction_step);
  archive.io ("heat/time", heat_time);
  archive.io ("heat/steps_since", steps_since);
  archive.io ("heat/conduction_steps", conduction_steps);
  archive.io ("heat/friction_input", inputs[0]);
  archive.io ("heat/gas_input", inputs[1]);
  archive.io ("heat/surface_temperature", solid_layout_temperature);
  archive.io ("heat/plastic_heat", plastic_heat_local);
  archive.io ("heat/surface_heat", surface_heat_local);
  archive.io ("heat/friction_heat", source_heat_local[0]);
  archive.io ("heat/gas_heat", source_heat_local[1]);
}

template class ParticleHeat<2>;
template class ParticleHeat<3>;
} // namespace ricochet
