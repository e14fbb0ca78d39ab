#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/numerics/vector_tools.h>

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
template <int dim>
const Choice<typename ExplicitSolid<dim>::Parameters::MeanDilatation> &
mean_dilatation_choice ()
{
  using MeanDilatation =
      typename ExplicitSolid<dim>::Parameters::MeanDilatation;
  static const Choice<MeanDilatation> c{{"auto", MeanDilatation::automatic},
                                        {"on", MeanDilatation::on},
                                        {"off", MeanDilatation::off}};
  return c;
}
} // namespace

template <int dim>
void
ExplicitSolid<dim>::Parameters::declare_parameters (ParameterHandler &prm)
{
  prm.enter_subsection ("Solid");
  prm.declare_entry ("Finite element degree",
                     "1",
                     Patterns::Integer (1, 2),
                     "Polynomial degree of the FE_Q elements of all "
                     "finite-element particles (1 or 2).");
  prm.declare_entry ("Time step safety factor",
                     "0.8",
                     Patterns::Double (),
                     "The time step is this factor times the critical step "
                     "2/omega_max of central differences, with omega_max the "
                     "largest element eigenfrequency; in (0, 1].");
  prm.declare_entry ("Mass damping",
                     "0",
                     Patterns::Double (),
                     "Mass-proportional damping alpha [1/s], >= 0: a force "
                     "-alpha m v on every node. For quasi-static loading "
                     "(dynamic relaxation); it also slows rigid-body motion, "
                     "so keep 0 in collision studies. The dissipated work "
                     "enters the energy balance.");
  prm.declare_entry ("Time step update interval",
                     "10",
                     Patterns::Integer (0),
                     "Every this many steps the time step is recomputed for "
                     "the deformed mesh (cells compressed in a contact zone "
                     "shorten the critical step); it never exceeds the step "
                     "of the undeformed mesh. 0: keep the initial step.");
  mean_dilatation_choice<dim> ().declare (
      prm,
      "Mean dilatation",
      MeanDilatation::automatic,
      "Replace the volumetric strain rate at the quadrature "
      "points by its cell average (mean dilatation / B-bar), "
      "against volumetric locking of Q1 elements in "
      "isochoric plastic flow. auto: on for Q1 cells of J2 "
      "plasticity materials, off otherwise.");
  prm.leave_subsection ();
}

template <int dim>
void
ExplicitSolid<dim>::Parameters::parse_parameters (ParameterHandler &prm)
{
  const parameters::Subsection section (prm, "Solid");
  const std::string           &where = section.path ();
  degree        = prm.get_integer ("Finite element degree");
  safety_factor = prm.get_double ("Time step safety factor");
  AssertThrow (safety_factor > 0 && safety_factor <= 1,
               ExcBadParameter (where,
                                "Time step safety factor",
                                prm.get ("Time step safety factor"),
                                "a number in (0, 1]"));
  mean_dilatation =
      mean_dilatation_choice<dim> ().get (prm, where, "Mean dilatation");
  mass_damping              = prm.get_double ("Mass damping");
  time_step_update_interval = prm.get_integer ("Time step update interval");
  AssertThrow (
      mass_damping >= 0,
      ExcBadParameter (
          where, "Mass damping", prm.get ("Mass damping"), "a number >= 0"));
}

template <int dim>
ExplicitSolid<dim>::ExplicitSolid (
    MPI_Comm                                     comm,
    const Parameters                            &parameters,
    const std::vector<ParticleDescription<dim>> &particles,
    const std::vector<SolidMaterial>            &materials)
    : comm (comm), parameters (parameters), particles (particles),
      materials (materials),
      triangulation (comm,
                     Triangulation<dim>::limit_level_difference_at_vertices),
      fe (FE_Q<dim> (parameters.degree), dim), mapping (parameters.degree),
      dof_handler (triangulation)
{
  AssertThrow (materials.size () == particles.size (),
               ExcInputError ("one material per particle expected"));
  AssertThrow (!parameters.axisymmetric || dim == 2,
               ExcInputError ("axisymmetric bodies need Dimension = 2"));
}

template <int dim>
void
ExplicitSolid<dim>::setup ()
{
  local_levels_used = create_particle_triangulation (
      particles, triangulation, parameters.axisymmetric);
  mapping.initialize (MappingQ<dim> (parameters.degree), triangulation);
  dof_handler.distribute_dofs (fe);
  owned_dofs = dof_handler.locally_owned_dofs ();

  IndexSet relevant;
  DoFTools::extract_locally_relevant_dofs (dof_handler, relevant);
  constraints.clear ();
  constraints.reinit (relevant);
  DoFTools::make_hanging_node_constraints (dof_handler, constraints);
  constraints.close ();

  const IndexSet ghosts =
      LocalConstraints::cell_ghosts (dof_handler, constraints);
  u.reinit (owned_dofs, ghosts, comm);
  v.reinit (u);
  force.reinit (u);
  mass.reinit (u);
  inverse_mass.reinit (u);

  local_constraints.reinit (constraints, *u.get_partitioner ());
  setup_reference_geometry ();
  setup_kernel_data ();
  setup_mass ();
  setup_node_tables ();
  if (has_springs)
    setup_surface_points ();

  // Rigid-body initial velocity of every particle, at the owned nodes.
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
  {
    const auto w =
        particles[node_particle[n]].rigid_velocity (node_position[n]);
    for (unsigned int d = 0; d < dim; ++d)
      v.local_element (node_dofs[n][d]) = w[d];
  }
  u = 0;
  stress.assign (elements.stress_size (), 0.);
  bool any_plastic = false;
  for (const auto &m : materials)
    any_plastic = any_plastic || m.plastic;
  plastic_strain.assign (any_plastic ? elements.point_state_size () : 0, 0.);
  flow_stress.assign (plastic_strain.size (),
                      std::numeric_limits<double>::infinity ());
  if (any_plastic)
    for (unsigned int b = 0; b < elements.n_batches; ++b)
      for (unsigned int l = 0; l < kernel::simd_width; ++l)
      {
        const int curve =
            elements.flow_curve[std::size_t (b) * kernel::simd_width + l];
        if (curve >= 0)
          for (unsigned int q = 0; q < elements.n_q_points; ++q)
            flow_stress[(std::size_t (b) * elements.n_q_points + q) *
                            kernel::simd_width +
                        l] =
                elements.flow_curves[curve].initial_yield_stress ();
      }
  plastic_work.assign (
      any_plastic ? std::size_t (elements.n_batches) * kernel::simd_width : 0,
      0.);
  point_det.assign (elements.point_state_size (), 1.);
  min_det_per_lane.assign (
      std::size_t (elements.n_batches) * kernel::simd_width, 1.);
  force = 0;
  bodies.assign (particles.size (), RigidBody ());
  any_rigid = false;
  discarded_energy.assign (particles.size (), 0.);
  particle_nodes.assign (particles.size (), {});
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
    particle_nodes[node_particle[n]].push_back (n);
  internal_energy_local.assign (particles.size (), 0.);
  damping_work_local.assign (particles.size (), 0.);
  external_work_local.assign (particles.size (), 0.);
  if (has_tractions)
  {
    external_force.reinit (u);
    external_force = 0;
  }
  current_time = 0;
  step_count   = 0;
  u.update_ghost_values ();
  v.update_ghost_values ();
}

template <int dim>
void
ExplicitSolid<dim>::set_thermal_softening (const std::vector<double> &factor)
{
  constexpr unsigned int W = kernel::simd_width;
  AssertThrow (factor.empty () ||
                   factor.size () == std::size_t (elements.n_batches) * W,
               ExcInternalError ());
  thermal_softening = factor;
  if (plastic_strain.empty ())
    return;
  for (unsigned int b = 0; b < elements.n_batches; ++b)
    for (unsigned int l = 0; l < W; ++l)
    {
      const int curve = elements.flow_curve[std::size_t (b) * W + l];
      if (curve < 0)
        continue;
      const double scale =
          factor.empty () ? 1. : factor[std::size_t (b) * W + l];
      for (unsigned int q = 0; q < elements.n_q_points; ++q)
      {
        const std::size_t i =
            (std::size_t (b) * elements.n_q_points + q) * W + l;
        flow_stress[i] =
            scale * elements.flow_curves[curve].flow_stress (plastic_strain[i]);
      }
    }
}

template <int dim>
void
ExplicitSolid<dim>::set_velocity (const Function<dim> &velocity)
{
  v.zero_out_ghost_values ();
  VectorTools::interpolate (mapping, dof_handler, velocity, v);
  v.update_ghost_values ();
  distribute_constraints (v);
}

namespace
{
template <int dim> class Position : public Function<dim>
{
public:
  Position () : Function<dim> (dim) {}
  double
  value (const Point<dim> &p, const unsigned int component) const override
  {
    return p[component];
  }
};
} // namespace

template <int dim>
void
ExplicitSolid<dim>::setup_reference_geometry ()
{
  // The reference geometry as a field of the FE space itself: the support
  // points from the manifolds, with hanging nodes moved to where their
  // constraints put them. Then the mesh is watertight and every rigid
  // motion u = (R - I) X lies in the constrained FE space, which is what
  // makes the discrete update objective on locally refined curved meshes.
  reference_position.reinit (u);
  VectorType &position = reference_position;
  position.zero_out_ghost_values ();
  VectorTools::interpolate (mapping, dof_handler, Position<dim> (), position);
  position.update_ghost_values ();
  distribute_constraints (position);
  mapping.initialize (
      MappingQ<dim> (parameters.degree), dof_handler, position, false);
}

template <int dim>
void
ExplicitSolid<dim>::setup_kernel_data ()
{
  constexpr unsigned int W      = kernel::simd_width;
  const unsigned int     degree = parameters.degree;
  const QGauss<dim>      quadrature (degree + 1);
  const auto            &base = fe.base_element (0);

  elements                = kernel::ElementData ();
  elements.dim            = dim;
  elements.degree         = degree;
  elements.nodes_per_cell = base.n_dofs_per_cell ();
  elements.n_q_points     = quadrature.size ();
  elements.n_stress       = jaumann::n_stress_components<dim>;
  elements.axisymmetric   = parameters.axisymmetric;
  const unsigned int nn   = elements.nodes_per_cell;
  const unsigned int nq   = elements.n_q_points;
  const bool         axi  = parameters.axisymmetric;
  if (axi)
    for (unsigned int q = 0; q < nq; ++q)
      for (unsigned int a = 0; a < nn; ++a)
        elements.shape_values.push_back (
            base.shape_value (a, quadrature.point (q)));

  elements.shape_gradients.resize (nq * nn * dim);
  for (unsigned int q = 0; q < nq; ++q)
    for (unsigned int a = 0; a < nn; ++a)
    {
      const auto g = base.shape_grad (a, quadrature.point (q));
      for (unsigned int k = 0; k < dim; ++k)
        elements.shape_gradients[(q * nn + a) * dim + k] = g[k];
    }

  // Cells in batches of W, packed in mesh order, or (mixed fidelity) one
  // particle per batch, so that a particle's batches can be skipped;
  // padding lanes (end ()) fill the last batch of each.
  batch_cells.clear ();
  {
    std::vector<typename DoFHandler<dim>::active_cell_iterator> owned;
    for (const auto &cell : dof_handler.active_cell_iterators ())
      if (cell->is_locally_owned ())
        owned.push_back (cell);
    if (parameters.batches_by_particle)
      std::stable_sort (owned.begin (),
                        owned.end (),
                        [] (const auto &a, const auto &b)
                        { return a->material_id () < b->material_id (); });
    for (unsigned int c = 0; c < owned.size (); ++c)
    {
      const bool new_particle =
          parameters.batches_by_particle && c > 0 &&
          owned[c]->material_id () != owned[c - 1]->material_id ();
      if (new_particle)
        batch_cells.resize ((batch_cells.size () + W - 1) / W * W,
                            dof_handler.end ());
      batch_cells.push_back (owned[c]);
    }
  }
  elements.n_batches = (batch_cells.size () + W - 1) / W;
  batch_cells.resize (std::size_t (elements.n_batches) * W, dof_handler.end ());

  const unsigned int nb = elements.n_batches;
  particle_batches.assign (particles.size (), {});
  elements.dof_index.resize (std::size_t (nb) * dim * nn * W);
  elements.inverse_jacobian.resize (std::size_t (nb) * nq * dim * dim * W);
  elements.jxw.resize (std::size_t (nb) * nq * W);
  if (axi)
    elements.inverse_radius.resize (std::size_t (nb) * nq * W);
  elements.lambda.resize (std::size_t (nb) * W);
  elements.two_mu.resize (std::size_t (nb) * W);
  elements.n_lanes.resize (nb);
  elements.flow_curve.assign (std::size_t (nb) * W, -1);
  elements.mean_dilatation.assign (std::size_t (nb) * W, 0.);
  elements.batch_plastic.assign (nb, 0);
  elements.batch_mean_dilatation.assign (nb, 0);
  // One flow curve per particle of a J2 material (index = particle id).
  for (const auto &m : materials)
    elements.flow_curves.push_back (m.plasticity.flow_curve);

  FEValues<dim>                        fe_values (mapping,
                           fe,
                           quadrature,
                           update_inverse_jacobians | update_JxW_values |
                               update_quadrature_points);
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  const auto                          &partitioner = *u.get_partitioner ();
  for (unsigned int b = 0; b < nb; ++b)
  {
    elements.n_lanes[b] = 0;
    while (elements.n_lanes[b] < W &&
           batch_cells[std::size_t (b) * W + elements.n_lanes[b]] !=
               dof_handler.end ())
      ++elements.n_lanes[b];
    if (parameters.batches_by_particle)
      particle_batches[batch_cells[std::size_t (b) * W]->material_id ()]
          .push_back (b);
    for (unsigned int l = 0; l < W; ++l)
    {
      // Padding lanes repeat lane 0 with zero weight.
      const bool  real = l < elements.n_lanes[b];
      const auto &cell = batch_cells[std::size_t (b) * W + (real ? l : 0)];
      fe_values.reinit (cell);
      cell->get_dof_indices (dofs);
      for (unsigned int i = 0; i < dofs.size (); ++i)
      {
        const auto ci = fe.system_to_component_index (i);
        elements.dof_index
            [((std::size_t (b) * dim + ci.first) * nn + ci.second) * W + l] =
            partitioner.global_to_local (dofs[i]);
      }
      for (unsigned int q = 0; q < nq; ++q)
      {
        const auto       &jinv = fe_values.inverse_jacobian (q);
        const std::size_t qp   = std::size_t (b) * nq + q;
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int i = 0; i < dim; ++i)
            elements.inverse_jacobian[(qp * dim * dim + k * dim + i) * W + l] =
                jinv[k][i];
        elements.jxw[qp * W + l] = real ? fe_values.JxW (q) : 0.;
        if (axi)
        {
          // The ring of radius Y: dV = 2 pi Y dA (Gauss points are never
          // on the axis).
          const double radius = fe_values.quadrature_point (q)[dim - 1];
          AssertThrow (radius > 0, ExcInternalError ());
          elements.jxw[qp * W + l] *= 2 * numbers::PI * radius;
          elements.inverse_radius[qp * W + l] = 1. / radius;
        }
      }
      const auto &material = materials[cell->material_id ()];
      elements.lambda[std::size_t (b) * W + l] = material.lame_lambda ();
      elements.two_mu[std::size_t (b) * W + l] = 2. * material.shear_modulus ();
      using MD      = typename Parameters::MeanDilatation;
      const bool md = parameters.mean_dilatation == MD::on ||
                      (parameters.mean_dilatation == MD::automatic &&
                       material.plastic && degree == 1);
      if (real && material.plastic)
      {
        elements.flow_curve[std::size_t (b) * W + l] = cell->material_id ();
        elements.batch_plastic[b]                    = 1;
      }
      if (real && md)
      {
        elements.mean_dilatation[std::size_t (b) * W + l] = 1.;
        elements.batch_mean_dilatation[b]                 = 1;
      }
    }
  }
}

template <int dim>
void
ExplicitSolid<dim>::lumped_cell_mass (const FEValues<dim> &nodal_values,
                                      const double         density,
                                      Vector<double>      &cell_mass) const
{
  // Nodal Gauss–Lobatto rule: diagonal and positive for any FE_Q degree.
  // Axisymmetric: the planar lumped mass times 2 pi r_c, r_c the cell's
  // centroid radius (area-weighted lumping: the ring's exact mass, and
  // positive on the axis, where 2 pi r at the node would give zero).
  double ring = 1;
  if (parameters.axisymmetric)
  {
    double area = 0, moment = 0;
    for (unsigned int q = 0; q < nodal_values.n_quadrature_points; ++q)
    {
      area += nodal_values.JxW (q);
      moment += nodal_values.JxW (q) * nodal_values.quadrature_point (q)[1];
    }
    ring = 2 * numbers::PI * moment / area;
  }
  for (unsigned int i = 0; i < cell_mass.size (); ++i)
  {
    double m = 0;
    for (unsigned int q = 0; q < nodal_values.n_quadrature_points; ++q)
      m += nodal_values.shape_value (i, q) * nodal_values.JxW (q);
    cell_mass (i) = density * ring * m;
  }
}

template <int dim>
void
ExplicitSolid<dim>::setup_mass ()
{
  const QGaussLobatto<dim>             quadrature (parameters.degree + 1);
  FEValues<dim>                        fe_values (mapping,
                           fe,
                           quadrature,
                           update_values | update_JxW_values |
                               update_quadrature_points);
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  Vector<double>                       cell_mass (fe.n_dofs_per_cell ());
  // The body's mass, not the polyhedron's: straight-sided Q1 cells cut a
  // sphere's volume (by 4.4 % at two global refinements). Each cell's
  // lumped masses are scaled so that they add up to the density times the
  // cell's volume on the curved reference geometry (the manifolds, mapped
  // at degree + 2, Gauss rule exact for it). The stiffness keeps the FE
  // geometry, where every rigid motion lies in the FE space (objectivity);
  // mass and momentum become those of the body (the moment of inertia is
  // that of masses at the nodes: second order in the cell size).
  // Axisymmetric: volumes of revolution, int 2 pi r dA.
  const MappingQ<dim> curved (parameters.degree + 2);
  const QGauss<dim>   volume_rule (parameters.degree + 3);
  FEValues<dim>       curved_values (
      curved, fe, volume_rule, update_JxW_values | update_quadrature_points);
  auto volume_of = [&] (const FEValues<dim> &values)
  {
    double v = 0;
    for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
      v += values.JxW (q) *
           (parameters.axisymmetric ? values.quadrature_point (q)[1] : 1.);
    return v;
  };
  mass = 0;
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      fe_values.reinit (cell);
      curved_values.reinit (cell);
      const double density = materials[cell->material_id ()].density;
      cell->get_dof_indices (dofs);
      lumped_cell_mass (fe_values, density, cell_mass);
      // Per node dim equal entries: the cell's mass is the sum over one
      // component's dofs.
      double lumped = 0;
      for (unsigned int i = 0; i < dofs.size (); ++i)
        if (fe.system_to_component_index (i).first == 0)
          lumped += cell_mass (i);
      const double to_body = density *
                             (parameters.axisymmetric ? 2 * numbers::PI : 1.) *
                             volume_of (curved_values) / lumped;
      for (unsigned int i = 0; i < dofs.size (); ++i)
        mass[dofs[i]] += to_body * cell_mass (i);
    }

  condense (mass);
  mass.compress (VectorOperation::add);
  for (unsigned int i = 0; i < mass.locally_owned_size (); ++i)
  {
    const bool constrained =
        constraints.is_constrained (owned_dofs.nth_index_in_set (i));
    inverse_mass.local_element (i) =
        constrained ? 0. : 1. / mass.local_element (i);
    if (constrained)
      mass.local_element (i) = 0;
    else
      AssertThrow (mass.local_element (i) > 0, ExcInternalError ());
  }
}

template <int dim>
void
ExplicitSolid<dim>::setup_node_tables ()
{
  node_dofs.clear ();
  node_position.clear ();
  node_particle.clear ();
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  std::vector<bool>                    seen (owned_dofs.n_elements (), false);
  std::vector<unsigned int> dof_particle (owned_dofs.n_elements (), 0);
  const auto               &partitioner = *u.get_partitioner ();
  const Quadrature<dim>     support (
      fe.base_element (0).get_unit_support_points ());
  FEValues<dim>      fe_values (mapping, fe, support, update_quadrature_points);
  const unsigned int nn = support.size ();
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
    {
      fe_values.reinit (cell);
      cell->get_dof_indices (dofs);
      for (unsigned int a = 0; a < nn; ++a)
      {
        std::array<unsigned int, dim> node;
        for (unsigned int i = 0; i < dofs.size (); ++i)
        {
          const auto ci = fe.system_to_component_index (i);
          if (ci.second == a)
            node[ci.first] = partitioner.global_to_local (dofs[i]);
        }
        if (node[0] >= owned_dofs.n_elements () || seen[node[0]])
          continue;
        for (unsigned int d = 0; d < dim; ++d)
        {
          seen[node[d]]         = true;
          dof_particle[node[d]] = cell->material_id ();
        }
        node_dofs.push_back (node);
        node_position.push_back (fe_values.quadrature_point (a));
        node_particle.push_back (cell->material_id ());
        // Axisymmetric: a node on the axis moves along it only (u_r = 0);
        // zero inverse mass keeps its radial velocity at zero.
        if (parameters.axisymmetric &&
            std::abs (node_position.back ()[dim - 1]) <
                1e-9 * cell->minimum_vertex_distance ())
          inverse_mass.local_element (node[dim - 1]) = 0;
      }
    }
  dof_runs.clear ();
  for (unsigned int i = 0; i < dof_particle.size (); ++i)
    if (dof_runs.empty () || dof_runs.back ().particle != dof_particle[i])
      dof_runs.push_back ({i, i + 1, dof_particle[i]});
    else
      dof_runs.back ().end = i + 1;
}
template class ExplicitSolid<2>;
template class ExplicitSolid<3>;
} // namespace ricochet
