#include <ricochet/base/exceptions.h>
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
#include <deal.II/numerics/data_out.h>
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
  prm.declare_entry ("Mean dilatation",
                     "auto",
                     Patterns::Selection ("auto|on|off"),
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
  prm.enter_subsection ("Solid");
  degree        = prm.get_integer ("Finite element degree");
  safety_factor = prm.get_double ("Time step safety factor");
  AssertThrow (safety_factor > 0 && safety_factor <= 1,
               ExcBadParameter ("Solid",
                                "Time step safety factor",
                                prm.get ("Time step safety factor"),
                                "a number in (0, 1]"));
  const std::string md      = prm.get ("Mean dilatation");
  mean_dilatation           = md == "on"    ? MeanDilatation::on
                              : md == "off" ? MeanDilatation::off
                                            : MeanDilatation::automatic;
  mass_damping              = prm.get_double ("Mass damping");
  time_step_update_interval = prm.get_integer ("Time step update interval");
  AssertThrow (
      mass_damping >= 0,
      ExcBadParameter (
          "Solid", "Mass damping", prm.get ("Mass damping"), "a number >= 0"));
  prm.leave_subsection ();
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
  create_particle_triangulation (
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

  // Ghosts: every dof of a locally owned cell, and the masters of the
  // constrained ones among them.
  IndexSet ghosts;
  DoFTools::extract_locally_active_dofs (dof_handler, ghosts);
  {
    std::vector<types::global_dof_index> masters;
    for (const auto i : ghosts)
      if (constraints.is_constrained (i))
        for (const auto &entry : *constraints.get_constraint_entries (i))
          masters.push_back (entry.first);
    std::sort (masters.begin (), masters.end ());
    masters.erase (std::unique (masters.begin (), masters.end ()),
                   masters.end ());
    ghosts.add_indices (masters.begin (), masters.end ());
  }
  u.reinit (owned_dofs, ghosts, comm);
  v.reinit (u);
  force.reinit (u);
  mass.reinit (u);
  inverse_mass.reinit (u);

  setup_constraint_tables ();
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
ExplicitSolid<dim>::setup_constraint_tables ()
{
  const auto &partitioner = *u.get_partitioner ();
  slave_index.clear ();
  master_index.clear ();
  master_weight.clear ();
  master_start.assign (1, 0);
  for (const auto &line : constraints.get_lines ())
  {
    if (!partitioner.in_local_range (line.index) &&
        !partitioner.is_ghost_entry (line.index))
      continue;
    slave_index.push_back (partitioner.global_to_local (line.index));
    for (const auto &entry : line.entries)
    {
      AssertThrow (partitioner.in_local_range (entry.first) ||
                       partitioner.is_ghost_entry (entry.first),
                   ExcInternalError ());
      master_index.push_back (partitioner.global_to_local (entry.first));
      master_weight.push_back (entry.second);
    }
    master_start.push_back (master_index.size ());
  }
}

template <int dim>
void
ExplicitSolid<dim>::distribute_constraints (VectorType &vector) const
{
  double *values = vector.begin ();
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    double sum = 0;
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      sum += master_weight[j] * values[master_index[j]];
    values[slave_index[s]] = sum;
  }
}

template <int dim>
void
ExplicitSolid<dim>::condense (VectorType &vector) const
{
  // Linear in the rank's partial sums, so it commutes with compress(add).
  double *values = vector.begin ();
  for (unsigned int s = 0; s < slave_index.size (); ++s)
  {
    const double slave_value = values[slave_index[s]];
    for (unsigned int j = master_start[s]; j < master_start[s + 1]; ++j)
      values[master_index[j]] += master_weight[j] * slave_value;
    values[slave_index[s]] = 0;
  }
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

  batch_cells.clear ();
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
      batch_cells.push_back (cell);
  const unsigned int n_cells = batch_cells.size ();
  elements.n_batches         = (n_cells + W - 1) / W;
  batch_cells.resize (std::size_t (elements.n_batches) * W, dof_handler.end ());

  const unsigned int nb = elements.n_batches;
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
    elements.n_lanes[b] = std::min (W, n_cells - b * W);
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

template <int dim>
TimeStepReport<dim>
ExplicitSolid<dim>::compute_time_step () const
{
  // Element eigenvalue theorem (Irons & Treharne 1971; Hughes, The Finite
  // Element Method, sec. 9.1): omega_max of the assembled system is
  // bounded by the largest eigenfrequency of the unassembled elements.
  // Candidates are the cells with the largest wave rate c sqrt(sum_a |grad
  // N_a|^2) at the centre (vertex shape functions; Flanagan & Belytschko
  // 1984), a better predictor of the element eigenvalue than h / c, which
  // missed the stiffest (distorted, not smallest) cell by 15 %. They are
  // chosen over all ranks, so every partition checks the same cells and
  // gets the same step; their exact element eigenproblem K x = omega^2 M x
  // (lumped M) decides.
  struct Candidate
  {
    double                                         rate;
    typename DoFHandler<dim>::active_cell_iterator cell;
  };
  std::vector<Candidate> candidates;
  {
    const FE_Q<dim> vertex_fe (1);
    FEValues<dim>   corners (
        mapping, vertex_fe, QGaussLobatto<dim> (2), update_gradients);
    for (const auto &cell : dof_handler.active_cell_iterators ())
      if (cell->is_locally_owned ())
      {
        corners.reinit (
            typename Triangulation<dim>::active_cell_iterator (cell));
        double largest = 0;
        for (unsigned int q = 0; q < corners.n_quadrature_points; ++q)
        {
          double sum = 0;
          for (unsigned int a = 0; a < vertex_fe.n_dofs_per_cell (); ++a)
            sum += corners.shape_grad (a, q).norm_square ();
          largest = std::max (largest, sum);
        }
        candidates.push_back (
            {parameters.degree *
                 materials[cell->material_id ()].p_wave_speed () *
                 std::sqrt (largest),
             cell});
      }
  }
  constexpr unsigned int n_global = 256;
  auto                   by_rate  = [] (const Candidate &a, const Candidate &b)
  { return a.rate > b.rate; };
  const unsigned int n_local =
      std::min<std::size_t> (n_global, candidates.size ());
  std::partial_sort (candidates.begin (),
                     candidates.begin () + n_local,
                     candidates.end (),
                     by_rate);
  std::vector<double> top;
  for (unsigned int c = 0; c < n_local; ++c)
    top.push_back (candidates[c].rate);
  std::vector<double> all_top;
  for (const auto &part : Utilities::MPI::all_gather (comm, top))
    all_top.insert (all_top.end (), part.begin (), part.end ());
  std::sort (all_top.begin (), all_top.end (), std::greater<double> ());
  const double threshold =
      all_top.empty ()
          ? 0.
          : all_top[std::min<std::size_t> (n_global, all_top.size ()) - 1];
  unsigned int n_check = 0;
  while (n_check < n_local && candidates[n_check].rate >= threshold)
    ++n_check;

  FEValues<dim>                    stiffness_values (mapping,
                                  fe,
                                  QGauss<dim> (parameters.degree + 1),
                                  update_values | update_gradients |
                                      update_JxW_values |
                                      update_quadrature_points);
  FEValues<dim>                    mass_values (mapping,
                             fe,
                             QGaussLobatto<dim> (parameters.degree + 1),
                             update_values | update_JxW_values |
                                 update_quadrature_points);
  const unsigned int               n = fe.n_dofs_per_cell ();
  FullMatrix<double>               K (n, n);
  Vector<double>                   m (n), x (n), y (n);
  const FEValuesExtractors::Vector displacement (0);

  double                                         local_omega = 0;
  typename DoFHandler<dim>::active_cell_iterator limiting;
  for (unsigned int c = 0; c < n_check; ++c)
  {
    const auto &cell     = candidates[c].cell;
    const auto &material = materials[cell->material_id ()];
    stiffness_values.reinit (cell);
    mass_values.reinit (cell);
    K = 0;
    for (unsigned int q = 0; q < stiffness_values.n_quadrature_points; ++q)
    {
      // Axisymmetric: the ring's volume 2 pi r dA and the hoop strain
      // u_r / r of the radial shape functions.
      const double r   = stiffness_values.quadrature_point (q)[dim - 1];
      const double jxw = stiffness_values.JxW (q) *
                         (parameters.axisymmetric ? 2 * numbers::PI * r : 1.);
      auto hoop_strain = [&] (const unsigned int i)
      {
        return parameters.axisymmetric &&
                       fe.system_to_component_index (i).first == dim - 1
                   ? stiffness_values.shape_value (i, q) / r
                   : 0.;
      };
      for (unsigned int i = 0; i < n; ++i)
      {
        const auto ei =
            stiffness_values[displacement].symmetric_gradient (i, q);
        const double hi = hoop_strain (i);
        for (unsigned int j = 0; j < n; ++j)
        {
          const auto ej =
              stiffness_values[displacement].symmetric_gradient (j, q);
          const double hj = hoop_strain (j);
          K (i, j) +=
              (material.lame_lambda () * (trace (ei) + hi) * (trace (ej) + hj) +
               2. * material.shear_modulus () *
                   (scalar_product (ei, ej) + hi * hj)) *
              jxw;
        }
      }
    }
    lumped_cell_mass (mass_values, material.density, m);
    // Power iteration on A = M^{-1/2} K M^{-1/2} from an alternating
    // start, which is close to the highest mode.
    for (unsigned int i = 0; i < n; ++i)
      x (i) = (i % 2 ? 1. : -1.) + 0.01 * i;
    x /= x.l2_norm ();
    double lambda = 0;
    for (unsigned int it = 0; it < 1000; ++it)
    {
      for (unsigned int i = 0; i < n; ++i)
        y (i) = x (i) / std::sqrt (m (i));
      K.vmult (x, y);
      for (unsigned int i = 0; i < n; ++i)
        x (i) /= std::sqrt (m (i));
      const double estimate = x.l2_norm (); // |A z| with |z| = 1
      x /= estimate;
      const bool converged = std::abs (estimate - lambda) < 1e-9 * estimate;
      lambda               = estimate;
      if (converged)
        break;
    }
    const double omega = std::sqrt (lambda);
    if (omega > local_omega)
    {
      local_omega = omega;
      limiting    = cell;
    }
  }

  // The rank with the largest omega reports the limiting element.
  struct
  {
    double value;
    int    rank;
  } in{local_omega, static_cast<int> (Utilities::MPI::this_mpi_process (comm))},
      out;
  MPI_Allreduce (&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);

  TimeStepReport<dim> report;
  if (in.rank == out.rank &&
      limiting != typename DoFHandler<dim>::active_cell_iterator ())
  {
    report.particle            = limiting->material_id ();
    report.location            = limiting->center ();
    report.min_vertex_distance = limiting->minimum_vertex_distance ();
    report.wave_speed = materials[limiting->material_id ()].p_wave_speed ();
  }
  report = Utilities::MPI::broadcast (comm, report, out.rank);
  // Penalty springs of the surface nodes: omega_a^2 = K_a / m_a. The bound
  // omega^2 <= omega_elements^2 + omega_penalty^2 holds for the sum of the
  // two stiffnesses (Weyl); the penalty is counted as if always in contact.
  // Each load says how its springs count (SurfaceLoad::
  // spring_frequency_multiplier: 2 where they join two moving surfaces).
  double multiplier = 0;
  for (const auto &load : surface_loads)
    multiplier = std::max (multiplier, load->spring_frequency_multiplier ());
  double omega_penalty_squared = 0;
  if (multiplier > 0)
    for (unsigned int i = 0; i < penalty_stiffness.locally_owned_size (); ++i)
      omega_penalty_squared = std::max (omega_penalty_squared,
                                        penalty_stiffness.local_element (i) *
                                            inverse_mass.local_element (i));
  omega_penalty_squared = Utilities::MPI::max (omega_penalty_squared, comm);
  if (multiplier != 1)
    omega_penalty_squared *= multiplier;
  report.omega_elements = out.value;
  report.omega_penalty  = std::sqrt (omega_penalty_squared);
  report.omega_max = std::sqrt (out.value * out.value + omega_penalty_squared);
  report.damping_ratio = contact_damping_ratio ();
  report.critical_step =
      damped_critical_step (report.omega_max, report.omega_penalty);
  report.safety_factor = parameters.safety_factor;
  omega_per_wave_rate  = report.omega_elements / largest_wave_rate ();
  omega_penalty_square = omega_penalty_squared;
  return report;
}

template <int dim>
double
ExplicitSolid<dim>::largest_wave_rate () const
{
  constexpr unsigned int W    = kernel::simd_width;
  constexpr unsigned int nv   = GeometryInfo<dim>::vertices_per_cell;
  const unsigned int     nn   = elements.nodes_per_cell;
  const double          *X    = reference_position.begin ();
  const double          *uu   = u.begin ();
  double                 rate = 0;
  for (unsigned int b = 0; b < elements.n_batches; ++b)
    for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
    {
      // FE_Q numbers the vertex nodes first.
      double x[nv][dim];
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int a = 0; a < nv; ++a)
        {
          const unsigned int i =
              elements
                  .dof_index[((std::size_t (b) * dim + c) * nn + a) * W + l];
          x[a][c] = X[i] + uu[i];
        }
      // Gradient of the vertex (trilinear) shape functions at the cell
      // centre on the current cell: sum_a |grad N_a|^2 grows like 1/h^2
      // for the smallest height h, also when the cell is sheared flat
      // (Flanagan & Belytschko 1984 use the same measure for the stable
      // step of hexahedra).
      double J[dim][dim] = {}, g[nv][dim];
      for (unsigned int a = 0; a < nv; ++a)
        for (unsigned int k = 0; k < dim; ++k)
        {
          g[a][k] = ((a >> k) & 1 ? 1. : -1.) * (dim == 2 ? 0.5 : 0.25);
          for (unsigned int c = 0; c < dim; ++c)
            J[c][k] += x[a][c] * g[a][k];
        }
      double inverse[dim][dim];
      if (dim == 2)
      {
        const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        inverse[0][0]    = J[1][1] / det;
        inverse[1][1]    = J[0][0] / det;
        inverse[0][1]    = -J[0][1] / det;
        inverse[1][0]    = -J[1][0] / det;
      }
      else
      {
        const auto m   = [&] (int i, int j) { return J[i % 3][j % 3]; };
        double     det = 0;
        for (int j = 0; j < 3; ++j)
          det += J[0][j] *
                 (m (1, j + 1) * m (2, j + 2) - m (1, j + 2) * m (2, j + 1));
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            inverse[j][i] = (m (i + 1, j + 1) * m (i + 2, j + 2) -
                             m (i + 1, j + 2) * m (i + 2, j + 1)) /
                            det;
      }
      double sum = 0; // sum_a |J^{-T} g_a|^2
      for (unsigned int a = 0; a < nv; ++a)
        for (unsigned int i = 0; i < dim; ++i)
        {
          double d = 0;
          for (unsigned int k = 0; k < dim; ++k)
            d += inverse[k][i] * g[a][k];
          sum += d * d;
        }
      const auto &material =
          materials[batch_cells[std::size_t (b) * W + l]->material_id ()];
      rate = std::max (
          rate, parameters.degree * material.p_wave_speed () * std::sqrt (sum));
    }
  return Utilities::MPI::max (rate, comm);
}

template <int dim>
double
ExplicitSolid<dim>::current_critical_step () const
{
  const double omega_elements = omega_per_wave_rate * largest_wave_rate ();
  return damped_critical_step (
      std::sqrt (omega_elements * omega_elements + omega_penalty_square),
      std::sqrt (omega_penalty_square));
}

template <int dim>
double
ExplicitSolid<dim>::contact_damping_ratio () const
{
  double ratio = 0;
  for (const auto &load : surface_loads)
    ratio = std::max (ratio, load->damping_ratio ());
  return ratio;
}

template <int dim>
double
ExplicitSolid<dim>::damped_critical_step (const double omega_max,
                                          const double omega_penalty) const
{
  // Central differences with a damper on the half-step velocity: a mode
  // omega with damping ratio z is stable for dt <= 2 (sqrt(1 + z^2) - z) /
  // omega = 2 / (sqrt(omega^2 + (z omega)^2) + z omega). The contact damper
  // C = 2 zeta K_penalty / omega_penalty gives every mode z omega <= zeta
  // omega_penalty, so dt <= 2 / (sqrt(omega_max^2 + (zeta omega_penalty)^2)
  // + zeta omega_penalty) bounds them all.
  const double z = contact_damping_ratio () * omega_penalty;
  return 2. / (std::sqrt (omega_max * omega_max + z * z) + z);
}

template <int dim>
void
ExplicitSolid<dim>::step (const double dt)
{
  double *const       uu   = u.begin ();
  double *const       vv   = v.begin ();
  double *const       ff   = force.begin ();
  const double *const invm = inverse_mass.begin ();

  // Half kick and drift: v^{n+1/2} = v^n + dt/2 (a^n - alpha v^n),
  // u^{n+1} = u^n + dt v^{n+1/2}.
  const double  beta = 0.5 * dt * parameters.mass_damping;
  const double *mm   = mass.begin ();
  for (const auto &run : dof_runs)
  {
    double power = 0; // f^n . v^{n+1/2}
    if (beta > 0)
    {
      double damping = 0; // alpha m v^n . v^{n+1/2}
      for (unsigned int i = run.begin; i < run.end; ++i)
      {
        const double old_v = vv[i];
        vv[i] += 0.5 * dt * ff[i] * invm[i] - beta * old_v;
        damping += mm[i] * old_v * vv[i];
      }
      damping_work_local[run.particle] += beta * damping;
    }
    else
      for (unsigned int i = run.begin; i < run.end; ++i)
        vv[i] += 0.5 * dt * ff[i] * invm[i];
    for (unsigned int i = run.begin; i < run.end; ++i)
    {
      uu[i] += dt * vv[i];
      power += ff[i] * vv[i];
    }
    internal_energy_local[run.particle] -= 0.5 * dt * power;
    // f_ext^n . v^{n+1/2}: the external share of the power above.
    add_external_work (run, dt);
  }
  u.update_ghost_values ();
  v.update_ghost_values ();
  distribute_constraints (u);
  distribute_constraints (v);

  std::fill (ff,
             ff + force.locally_owned_size () +
                 force.get_partitioner ()->n_ghost_indices (),
             0.);
  const auto   start         = std::chrono::steady_clock::now ();
  const double local_min_det = kernel::add_internal_forces (
      elements,
      uu,
      vv,
      dt,
      stress.data (),
      kernel::PlasticState{
          plastic_strain.data (), flow_stress.data (), plastic_work.data ()},
      ff,
      kernel::PointOutput{record_point_det ? point_det.data () : nullptr});
  record_point_det = false;
  kernel_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  // Surface loads: contact straight into the step's force, tractions into
  // their own vector (their work is booked below).
  const typename SurfaceLoad<dim>::State state{
      current_time + dt, dt, reference_position, u, v};
  const auto contact_start = std::chrono::steady_clock::now ();
  bool       self_booked   = false;
  for (const auto &load : surface_loads)
    if (load->books_own_energy ())
    {
      load->add_forces (state, force);
      self_booked = true;
    }
  if (self_booked)
    contact_time += std::chrono::duration<double> (
                        std::chrono::steady_clock::now () - contact_start)
                        .count ();
  if (has_tractions)
    evaluate_tractions (state);
  condense (force);
  force.compress (VectorOperation::add);
  if (has_tractions)
    force += external_force;

  // Second half kick, and the work of the new forces over the step.
  double check = 0;
  for (const auto &run : dof_runs)
  {
    double power = 0; // f^{n+1} . v^{n+1/2}
    add_external_work (run, dt);
    for (unsigned int i = run.begin; i < run.end; ++i)
    {
      power += ff[i] * vv[i];
      vv[i] += 0.5 * dt * ff[i] * invm[i];
    }
    if (beta > 0)
    {
      // Damping implicit in v^{n+1}: (1 + beta) v^{n+1} = v^{n+1/2} + dt/2
      // a^{n+1}, unconditionally stable.
      double damping = 0; // alpha m v^{n+1} . v^{n+1/2}
      for (unsigned int i = run.begin; i < run.end; ++i)
      {
        const double half = vv[i] - 0.5 * dt * ff[i] * invm[i];
        vv[i] /= 1 + beta;
        damping += mm[i] * vv[i] * half;
      }
      damping_work_local[run.particle] += beta * damping;
    }
    internal_energy_local[run.particle] -= 0.5 * dt * power;
    check += power;
  }
  current_time += dt;
  ++step_count;

  // One collective check per step: an inverted element or a NaN anywhere.
  const double status = std::isfinite (check) ? local_min_det : -1.;
  const double global_status =
      Utilities::MPI::min (std::isnan (status) ? -1. : status, comm);
  if (!(global_status > 0))
    report_failure (local_min_det);
}

template <int dim>
void
ExplicitSolid<dim>::report_failure (const double local_min_det) const
{
  std::ostringstream where;
  if (!(local_min_det > 0))
  {
    // Find the element: recompute det F cell by cell.
    FEValues<dim> fe_values (
        mapping, fe, QGauss<dim> (parameters.degree + 1), update_gradients);
    const FEValuesExtractors::Vector displacement (0);
    std::vector<Tensor<2, dim>>      grad (fe_values.n_quadrature_points);
    for (const auto &cell : dof_handler.active_cell_iterators ())
      if (cell->is_locally_owned ())
      {
        fe_values.reinit (cell);
        fe_values[displacement].get_function_gradients (u, grad);
        for (const auto &g : grad)
        {
          const double det = determinant (unit_symmetric_tensor<dim> () + g);
          if (!(det > 0))
          {
            where << "element " << cell->id () << " of particle "
                  << cell->material_id () << " at reference position ("
                  << cell->center () << ") has det F = " << det
                  << (std::isnan (det) ? " (NaN)" : " (inverted)");
            break;
          }
        }
        if (!where.str ().empty ())
          break;
      }
    if (where.str ().empty ())
      where << "NaN in the nodal forces";
  }
  const auto         all = Utilities::MPI::all_gather (comm, where.str ());
  std::ostringstream message;
  message << "the solid lost stability at step " << step_count
          << ", t = " << current_time << " s: ";
  bool first = true;
  for (const auto &w : all)
    if (!w.empty ())
    {
      message << (first ? "" : "; ") << w;
      first = false;
    }
  if (first)
    message << "a value became NaN";
  message << ". Reduce 'Time step safety factor' (subsection Solid) or the "
             "impact speed, or refine the mesh.";
  AssertThrow (false, ExcSolverFailure (message.str ()));
}

template <int dim>
std::vector<ParticleState<dim>>
ExplicitSolid<dim>::particle_states () const
{
  // Per particle: M, sum m x (3), sum m v (3), KE, sum m x cross v (3),
  // sum m x (x) x (6), internal energy, contact work, contact stored
  // energy, damping work, work of moving walls, plastic work, elastic
  // strain energy of the current stress.
  constexpr unsigned int n_sums = 26;
  const unsigned int     np     = particles.size ();
  std::vector<double>    sums (n_sums * np, 0.);
  const double          *uu = u.begin ();
  const double          *vv = v.begin ();
  const double          *mm = mass.begin ();
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
  {
    double      *s    = &sums[n_sums * node_particle[n]];
    const double m    = mm[node_dofs[n][0]];
    double       x[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    for (unsigned int d = 0; d < dim; ++d)
    {
      x[d] = node_position[n][d] + uu[node_dofs[n][d]];
      w[d] = vv[node_dofs[n][d]];
    }
    s[0] += m;
    for (unsigned int d = 0; d < 3; ++d)
    {
      s[1 + d] += m * x[d];
      s[4 + d] += m * w[d];
      s[7] += 0.5 * m * w[d] * w[d];
    }
    s[8] += m * (x[1] * w[2] - x[2] * w[1]);
    s[9] += m * (x[2] * w[0] - x[0] * w[2]);
    s[10] += m * (x[0] * w[1] - x[1] * w[0]);
    s[11] += m * x[0] * x[0];
    s[12] += m * x[1] * x[1];
    s[13] += m * x[2] * x[2];
    s[14] += m * x[0] * x[1];
    s[15] += m * x[1] * x[2];
    s[16] += m * x[0] * x[2];
  }
  for (unsigned int p = 0; p < np; ++p)
  {
    sums[n_sums * p + 17] = internal_energy_local[p];
    sums[n_sums * p + 20] = damping_work_local[p];
    sums[n_sums * p + 25] = external_work_local[p];
    for (const auto &load : surface_loads)
      if (load->books_own_energy ())
      {
        const auto e = load->energy (p);
        sums[n_sums * p + 18] += e.absorbed;
        sums[n_sums * p + 19] += e.stored;
        sums[n_sums * p + 21] += e.boundary_work;
        sums[n_sums * p + 24] += e.damping;
      }
  }
  // Plastic work and the largest equivalent plastic strain per particle.
  std::vector<double>    max_strain (np, 0.);
  constexpr unsigned int W  = kernel::simd_width;
  const unsigned int     nq = elements.n_q_points;
  if (!plastic_work.empty ())
    for (unsigned int b = 0; b < elements.n_batches; ++b)
      for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
      {
        const unsigned int p =
            batch_cells[std::size_t (b) * W + l]->material_id ();
        sums[n_sums * p + 22] += plastic_work[std::size_t (b) * W + l];
        for (unsigned int q = 0; q < nq; ++q)
          max_strain[p] =
              std::max (max_strain[p],
                        plastic_strain[(std::size_t (b) * nq + q) * W + l]);
      }
  // Elastic strain energy as a function of the current stress (the
  // complementary energy s:s/(4G) + p^2/(2K) per unit current volume): a
  // state function, unlike the work integrals, so that energy created by an
  // instability shows (Scene checks it). Hypoelasticity has no exact
  // energy: per reference volume its rate is sigma:D where the stress power
  // is J sigma:D, which counted 4 % of the impact energy as 'created' in
  // elastic collisions at 150 m/s (J < 1 in the contact zone); per current
  // volume the difference is J tr(D) w <= 0 in compression, so contact
  // never looks like an instability.
  {
    const unsigned int ns = elements.n_stress;
    for (unsigned int b = 0; b < elements.n_batches; ++b)
      for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
      {
        const unsigned int p =
            batch_cells[std::size_t (b) * W + l]->material_id ();
        const double two_mu = elements.two_mu[std::size_t (b) * W + l];
        const double K = elements.lambda[std::size_t (b) * W + l] + two_mu / 3;
        for (unsigned int q = 0; q < nq; ++q)
        {
          const std::size_t qp   = std::size_t (b) * nq + q;
          const double     *sq   = &stress[qp * ns * W + l];
          const double      mean = (sq[0] + sq[W] + sq[2 * W]) / 3;
          double            ss   = 0;
          for (unsigned int i = 0; i < ns; ++i)
          {
            const double d = sq[i * W] - (i < 3 ? mean : 0.);
            ss += (i < 3 ? 1. : 2.) * d * d;
          }
          sums[n_sums * p + 23] += elements.jxw[qp * W + l] *
                                   point_det[qp * W + l] *
                                   (ss / (2 * two_mu) + mean * mean / (2 * K));
        }
      }
  }
  Utilities::MPI::max (max_strain, comm, max_strain);
  Utilities::MPI::sum (sums, comm, sums);

  std::vector<ParticleState<dim>> states (np);
  for (unsigned int p = 0; p < np; ++p)
  {
    const double *s     = &sums[n_sums * p];
    auto         &state = states[p];
    state.mass          = s[0];
    Tensor<1, 3> xc, vc;
    for (unsigned int d = 0; d < 3; ++d)
    {
      xc[d] = s[1 + d] / s[0];
      vc[d] = s[4 + d] / s[0];
    }
    for (unsigned int d = 0; d < dim; ++d)
    {
      state.centroid[d] = xc[d];
      state.velocity[d] = vc[d];
    }
    state.kinetic_energy = s[7];
    // The solid accumulates the work of all forces; contact's share is
    // taken out of the strain energy.
    // (Its external share, the gas's work, too.)
    state.internal_energy      = s[17] - s[18] + s[25];
    state.external_work        = s[25];
    state.contact_energy       = s[18];
    state.contact_damping_work = s[24];
    state.friction_work        = s[18] + s[21] - s[19] - s[24];
    state.wall_work            = s[21];
    state.plastic_work         = s[22];
    state.strain_energy        = s[23];
    state.contact_stored       = s[19];
    state.max_plastic_strain   = max_strain[p];
    state.damping_work         = s[20];
    for (unsigned int d = 0; d < 3; ++d)
      state.angular_momentum[d] = s[8 + d];
    // About the centroid: H_c = H - M xc x vc, I_c = I - M (|xc|^2 1 - xc xc).
    const Tensor<1, 3> Hc =
        state.angular_momentum - s[0] * cross_product_3d (xc, vc);
    SymmetricTensor<2, 3> second; // sum m (x - xc)(x - xc)
    second[0][0]  = s[11] - s[0] * xc[0] * xc[0];
    second[1][1]  = s[12] - s[0] * xc[1] * xc[1];
    second[2][2]  = s[13] - s[0] * xc[2] * xc[2];
    second[0][1]  = s[14] - s[0] * xc[0] * xc[1];
    second[1][2]  = s[15] - s[0] * xc[1] * xc[2];
    second[0][2]  = s[16] - s[0] * xc[0] * xc[2];
    state.inertia = trace (second) * unit_symmetric_tensor<3> () - second;
    if (parameters.axisymmetric)
    {
      // Rings about the x axis: the centroid is on the axis, the radial
      // momentum and the spin vanish by symmetry; I_xx = sum m r^2 and
      // about a transverse axis sum m (r^2/2 + (x - xc)^2).
      state.centroid[1]      = 0;
      state.velocity[1]      = 0;
      state.angular_momentum = Tensor<1, 3> ();
      state.angular_velocity = Tensor<1, 3> ();
      state.inertia          = SymmetricTensor<2, 3> ();
      state.inertia[0][0]    = s[12];
      state.inertia[1][1] = state.inertia[2][2] = 0.5 * s[12] + second[0][0];
    }
    else if (dim == 2)
      state.angular_velocity[2] = Hc[2] / (second[0][0] + second[1][1]);
    else
    {
      const SymmetricTensor<2, 3> inertia =
          trace (second) * unit_symmetric_tensor<3> () - second;
      state.angular_velocity = invert (inertia) * Hc;
    }
  }
  return states;
}

namespace
{
template <int dim>
double
von_mises (const double *s, const unsigned int stride)
{
  const double xx = s[0], yy = s[stride], zz = s[2 * stride];
  const double xy    = s[3 * stride];
  double       shear = xy * xy;
  if (dim == 3)
    shear += s[4 * stride] * s[4 * stride] + s[5 * stride] * s[5 * stride];
  return std::sqrt (0.5 * ((xx - yy) * (xx - yy) + (yy - zz) * (yy - zz) +
                           (zz - xx) * (zz - xx)) +
                    3. * shear);
}
} // namespace

template <int dim>
double
ExplicitSolid<dim>::max_von_mises_stress () const
{
  constexpr unsigned int W      = kernel::simd_width;
  const unsigned int     ns     = elements.n_stress;
  double                 result = 0;
  for (unsigned int b = 0; b < elements.n_batches; ++b)
    for (unsigned int q = 0; q < elements.n_q_points; ++q)
      for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
        result = std::max (
            result,
            von_mises<dim> (
                &stress[((std::size_t (b) * elements.n_q_points + q) * ns) * W +
                        l],
                W));
  return Utilities::MPI::max (result, comm);
}

template <int dim>
std::string
ExplicitSolid<dim>::write_fields (const std::string &directory,
                                  const unsigned int index) const
{
  constexpr unsigned int      W       = kernel::simd_width;
  const unsigned int          ns      = elements.n_stress;
  const unsigned int          nq      = elements.n_q_points;
  const unsigned int          n_cells = triangulation.n_active_cells ();
  std::vector<Vector<double>> cell_stress (ns, Vector<double> (n_cells));
  Vector<double>              cell_von_mises (n_cells), cell_particle (n_cells);
  Vector<double>              cell_plastic_strain (n_cells);
  for (unsigned int b = 0; b < elements.n_batches; ++b)
    for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
    {
      const auto        &cell  = batch_cells[std::size_t (b) * W + l];
      const unsigned int c     = cell->active_cell_index ();
      double             total = 0;
      for (unsigned int q = 0; q < nq; ++q)
      {
        const std::size_t qp  = std::size_t (b) * nq + q;
        const double      jxw = elements.jxw[qp * W + l];
        total += jxw;
        for (unsigned int i = 0; i < ns; ++i)
          cell_stress[i][c] += jxw * stress[(qp * ns + i) * W + l];
        cell_von_mises[c] += jxw * von_mises<dim> (&stress[qp * ns * W + l], W);
        if (!plastic_strain.empty ())
          cell_plastic_strain[c] += jxw * plastic_strain[qp * W + l];
      }
      cell_plastic_strain[c] /= total;
      for (unsigned int i = 0; i < ns; ++i)
        cell_stress[i][c] /= total;
      cell_von_mises[c] /= total;
      cell_particle[c] = cell->material_id ();
    }

  VectorType u_out (u), v_out (v);
  u_out.update_ghost_values ();
  v_out.update_ghost_values ();
  distribute_constraints (u_out);
  distribute_constraints (v_out);

  DataOut<dim> data_out;
  data_out.attach_dof_handler (dof_handler);
  const std::vector<DataComponentInterpretation::DataComponentInterpretation>
      vector_field (dim,
                    DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector (u_out,
                            std::vector<std::string> (dim, "displacement"),
                            DataOut<dim>::type_dof_data,
                            vector_field);
  data_out.add_data_vector (v_out,
                            std::vector<std::string> (dim, "velocity"),
                            DataOut<dim>::type_dof_data,
                            vector_field);
  const std::vector<std::string> names =
      parameters.axisymmetric ? std::vector<std::string>{"stress_xx",
                                                         "stress_rr",
                                                         "stress_hoop",
                                                         "stress_xr"}
      : dim == 2              ? std::vector<std::string>{"stress_xx",
                                                         "stress_yy",
                                                         "stress_zz",
                                                         "stress_xy"}
                              : std::vector<std::string>{"stress_xx",
                                                         "stress_yy",
                                                         "stress_zz",
                                                         "stress_xy",
                                                         "stress_yz",
                                                         "stress_xz"};
  for (unsigned int i = 0; i < ns; ++i)
    data_out.add_data_vector (
        cell_stress[i], names[i], DataOut<dim>::type_cell_data);
  data_out.add_data_vector (
      cell_von_mises, "von_mises_stress", DataOut<dim>::type_cell_data);
  data_out.add_data_vector (
      cell_particle, "particle_id", DataOut<dim>::type_cell_data);
  data_out.add_data_vector (cell_plastic_strain,
                            "equivalent_plastic_strain",
                            DataOut<dim>::type_cell_data);
  data_out.build_patches (mapping, parameters.degree);
  return data_out.write_vtu_with_pvtu_record (
      directory + "/", "solid", index, comm, 4);
}

template <int dim>
void
ExplicitSolid<dim>::add_surface_load (std::shared_ptr<SurfaceLoad<dim>> load)
{
  AssertThrow (dof_handler.n_dofs () == 0,
               ExcInternalError ("add_surface_load() must come before "
                                 "setup()"));
  AssertThrow (load->penalty_factor () <= 0 || !has_springs,
               ExcInternalError ("one surface load with penalty springs "
                                 "(the solid builds its surface points "
                                 "with that load's penalty factor)"));
  has_tractions = has_tractions || !load->books_own_energy ();
  has_springs   = has_springs || load->penalty_factor () > 0;
  surface_loads.push_back (std::move (load));
}

template <int dim>
void
ExplicitSolid<dim>::evaluate_tractions (
    const typename SurfaceLoad<dim>::State &state)
{
  external_force = 0;
  for (const auto &load : surface_loads)
    if (!load->books_own_energy ())
      load->add_forces (state, external_force);
  condense (external_force);
  external_force.compress (VectorOperation::add);
}

template <int dim>
void
ExplicitSolid<dim>::add_external_work (const DofRun &run, const double dt)
{
  // Half a step of the external load's power on the half-step velocity.
  if (!has_tractions)
    return;
  const double *ee       = external_force.begin ();
  const double *vv       = v.begin ();
  double        external = 0;
  for (unsigned int i = run.begin; i < run.end; ++i)
    external += ee[i] * vv[i];
  external_work_local[run.particle] += 0.5 * dt * external;
}

template <int dim>
void
ExplicitSolid<dim>::refresh_surface_load ()
{
  if (!has_tractions)
    return;
  force -= external_force;
  evaluate_tractions ({current_time, 0., reference_position, u, v});
  force += external_force;
}

template <int dim>
void
ExplicitSolid<dim>::setup_surface_points ()
{
  // The penalty factor of the (one) load with springs.
  double penalty_factor = 0;
  for (const auto &load : surface_loads)
    penalty_factor = std::max (penalty_factor, load->penalty_factor ());
  // Gauss points of every boundary face of the owned cells, with the shape
  // values of the face's nodes and the reference area weights.
  const unsigned int    degree = parameters.degree;
  const QGauss<dim - 1> quadrature (degree + 1);
  FEFaceValues<dim>     face_values (mapping,
                                 fe,
                                 quadrature,
                                 update_values | update_JxW_values |
                                     update_quadrature_points);
  const auto           &base        = fe.base_element (0);
  const unsigned int    nn          = base.n_dofs_per_face ();
  const auto           &partitioner = *u.get_partitioner ();

  SurfacePoints points;
  points.dim            = dim;
  points.nodes_per_face = nn;
  SurfaceFaces faces;
  faces.nodes_per_face = nn;
  const FE_Q<dim - 1>                  face_fe (degree);
  FEFaceValues<dim>                    normals (mapping,
                             fe,
                             quadrature,
                             update_normal_vectors | update_quadrature_points);
  std::vector<types::global_dof_index> dofs (fe.n_dofs_per_cell ());
  penalty_stiffness.reinit (u);
  penalty_stiffness = 0;
  // Each surface node's share of the surface, sum_q |N_a| w_q.
  VectorType mass_per_area (u);
  mass_per_area = 0;
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
      for (const auto f : cell->face_indices ())
        if (cell->face (f)->at_boundary ())
        {
          face_values.reinit (cell, f);
          // Axisymmetric: the meridian's cut along the axis is not a
          // surface of the body.
          if (parameters.axisymmetric)
          {
            bool on_axis = true;
            for (const auto v : cell->face (f)->vertex_indices ())
              on_axis = on_axis && std::abs (cell->face (f)->vertex (v)[1]) <
                                       1e-9 * cell->face (f)->diameter ();
            if (on_axis)
              continue;
          }
          // Weight of a face quadrature point: its area, in axisymmetric
          // mode that of its ring (2 pi r times the meridian length).
          auto weight = [&] (const unsigned int q)
          {
            return face_values.JxW (q) *
                   (parameters.axisymmetric
                        ? 2 * numbers::PI * face_values.quadrature_point (q)[1]
                        : 1.);
          };
          cell->get_dof_indices (dofs);
          const auto  &material = materials[cell->material_id ()];
          const double e_star =
              material.youngs_modulus /
              (1. - material.poissons_ratio * material.poissons_ratio);
          double area = 0;
          for (unsigned int q = 0; q < quadrature.size (); ++q)
            area += face_values.JxW (q);
          const double h = dim == 3 ? std::sqrt (area) : area;
          const double k = penalty_factor * e_star / h;
          // The face's own parametrisation (FE_Q<dim-1> over its nodes):
          // check it reproduces the face, and orient its normal outward.
          normals.reinit (cell, f);
          Tensor<1, dim> d[2];
          for (unsigned int a = 0; a < nn; ++a)
          {
            const unsigned int node = base.face_to_cell_index (a, f);
            const auto grad = face_fe.shape_grad (a, quadrature.point (0));
            Point<dim> Xa;
            for (unsigned int c = 0; c < dim; ++c)
            {
              const unsigned int local = partitioner.global_to_local (
                  dofs[fe.component_to_system_index (c, node)]);
              faces.dof_index.push_back (local);
              Xa[c] = reference_position.local_element (local);
            }
            for (unsigned int i = 0; i < dim - 1; ++i)
              d[i] += grad[i] * Xa;
          }
          Tensor<1, dim> n;
          if (dim == 2)
          {
            n[0] = d[0][1];
            n[1] = -d[0][0];
          }
          else
            n = cross_product_3d (d[0], d[1]);
          faces.particle.push_back (cell->material_id ());
          faces.stiffness.push_back (k);
          faces.orientation.push_back (n * normals.normal_vector (0) > 0 ? 1.
                                                                         : -1.);
          faces.max_size =
              std::max (faces.max_size, cell->face (f)->diameter ());
          for (unsigned int q = 0; q < quadrature.size (); ++q)
          {
            for (unsigned int a = 0; a < nn; ++a)
            {
              const unsigned int node = base.face_to_cell_index (a, f);
              const double       N    = face_values.shape_value (
                  fe.component_to_system_index (0, node), q);
              points.shape.push_back (N);
              for (unsigned int d = 0; d < dim; ++d)
              {
                const unsigned int local = partitioner.global_to_local (
                    dofs[fe.component_to_system_index (d, node)]);
                points.dof_index.push_back (local);
                // Lumped penalty stiffness (always positive: N >= 0 at the
                // Gauss points for Q1; |N| bounds it for Q2).
                penalty_stiffness.local_element (local) +=
                    k * std::abs (N) * weight (q);
                mass_per_area.local_element (local) +=
                    std::abs (N) * weight (q);
              }
            }
            points.weight.push_back (weight (q));
            points.stiffness.push_back (k);
            points.particle.push_back (cell->material_id ());
          }
        }
  condense (penalty_stiffness);
  penalty_stiffness.compress (VectorOperation::add);
  // Mass per unit area of each surface node, m_a / A_a (0 off the surface
  // and at constrained nodes); a point's or face's layer is its lightest
  // node, so that the normal damping is never above the node's share.
  condense (mass_per_area);
  mass_per_area.compress (VectorOperation::add);
  for (unsigned int i = 0; i < mass_per_area.locally_owned_size (); ++i)
    if (mass_per_area.local_element (i) > 0)
      mass_per_area.local_element (i) =
          mass.local_element (i) / mass_per_area.local_element (i);
  mass_per_area.update_ghost_values ();
  auto lightest = [&] (const unsigned int *dof_index)
  {
    double mu = std::numeric_limits<double>::max ();
    for (unsigned int a = 0; a < nn; ++a)
    {
      const double m = mass_per_area.local_element (dof_index[a * dim]);
      if (m > 0)
        mu = std::min (mu, m);
    }
    AssertThrow (mu < std::numeric_limits<double>::max (), ExcInternalError ());
    return mu;
  };
  for (unsigned int q = 0; q < points.size (); ++q)
    points.mass_per_area.push_back (
        lightest (&points.dof_index[std::size_t (q) * nn * dim]));
  for (unsigned int f = 0; f < faces.size (); ++f)
    faces.mass_per_area.push_back (
        lightest (&faces.dof_index[std::size_t (f) * nn * dim]));
  faces.max_size = Utilities::MPI::max (faces.max_size, comm);
  for (const auto &load : surface_loads)
    if (load->penalty_factor () > 0)
      load->initialize (points, faces);
}

template <int dim>
void
ExplicitSolid<dim>::mean_motion (std::vector<Tensor<1, dim>> &displacement,
                                 std::vector<Tensor<1, dim>> &velocity) const
{
  const unsigned int  np = particles.size ();
  std::vector<double> sums (np * (2 * dim + 1), 0.);
  const double       *uu = u.begin ();
  const double       *vv = v.begin ();
  const double       *mm = mass.begin ();
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
  {
    double      *s = &sums[node_particle[n] * (2 * dim + 1)];
    const double m = mm[node_dofs[n][0]];
    s[0] += m;
    for (unsigned int d = 0; d < dim; ++d)
    {
      s[1 + d] += m * uu[node_dofs[n][d]];
      s[1 + dim + d] += m * vv[node_dofs[n][d]];
    }
  }
  Utilities::MPI::sum (sums, comm, sums);
  displacement.resize (np);
  velocity.resize (np);
  for (unsigned int p = 0; p < np; ++p)
  {
    const double *s = &sums[p * (2 * dim + 1)];
    for (unsigned int d = 0; d < dim; ++d)
    {
      displacement[p][d] = s[1 + d] / s[0];
      velocity[p][d]     = s[1 + dim + d] / s[0];
    }
  }
}

template <int dim>
std::vector<std::vector<double>>
ExplicitSolid<dim>::load_resultants (const VectorType &nodal_force) const
{
  const unsigned int     np     = particles.size ();
  constexpr unsigned int nm     = dim == 2 ? 1 : 3;
  const auto             states = particle_states ();
  std::vector<double>    sums (np * (dim + nm), 0.);
  const double          *uu = u.begin ();
  const double          *ff = nodal_force.begin ();
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
  {
    const unsigned int p = node_particle[n];
    double            *s = &sums[p * (dim + nm)];
    Tensor<1, 3>       r, f;
    for (unsigned int d = 0; d < dim; ++d)
    {
      f[d] = ff[node_dofs[n][d]];
      r[d] = node_position[n][d] + uu[node_dofs[n][d]] - states[p].centroid[d];
      s[d] += f[d];
    }
    const Tensor<1, 3> m = cross_product_3d (r, f);
    if (dim == 2)
      s[dim] += m[2];
    else
      for (unsigned int d = 0; d < 3; ++d)
        s[dim + d] += m[d];
  }
  Utilities::MPI::sum (sums, comm, sums);
  // Axisymmetric: nodal forces are those of rings, whose radial parts and
  // moments cancel about the axis; the body's load is the axial force.
  if (parameters.axisymmetric)
    for (unsigned int p = 0; p < np; ++p)
    {
      sums[p * (dim + nm) + 1]   = 0;
      sums[p * (dim + nm) + dim] = 0;
    }
  std::vector<std::vector<double>> loads (np);
  for (unsigned int p = 0; p < np; ++p)
    loads[p].assign (sums.begin () + p * (dim + nm),
                     sums.begin () + (p + 1) * (dim + nm));
  return loads;
}

template <int dim>
std::vector<Tensor<1, dim>>
ExplicitSolid<dim>::particle_extents () const
{
  const unsigned int  np = particles.size ();
  std::vector<double> high (np * dim, -std::numeric_limits<double>::max ());
  std::vector<double> low_negated = high;
  const double       *uu          = u.begin ();
  for (unsigned int n = 0; n < node_dofs.size (); ++n)
    for (unsigned int d = 0; d < dim; ++d)
    {
      const double       x = node_position[n][d] + uu[node_dofs[n][d]];
      const unsigned int i = node_particle[n] * dim + d;
      high[i]              = std::max (high[i], x);
      low_negated[i]       = std::max (low_negated[i], -x);
    }
  Utilities::MPI::max (high, comm, high);
  Utilities::MPI::max (low_negated, comm, low_negated);
  std::vector<Tensor<1, dim>> extents (np);
  for (unsigned int p = 0; p < np; ++p)
    for (unsigned int d = 0; d < dim; ++d)
      extents[p][d] = high[p * dim + d] + low_negated[p * dim + d];
  // Axisymmetric: the diameter across the axis.
  if (parameters.axisymmetric)
    for (unsigned int p = 0; p < np; ++p)
      extents[p][dim - 1] = 2 * high[p * dim + dim - 1];
  return extents;
}

template <int dim>
unsigned int
ExplicitSolid<dim>::n_boundary_faces () const
{
  unsigned int local = 0;
  for (const auto &cell : dof_handler.active_cell_iterators ())
    if (cell->is_locally_owned ())
      for (const auto f : cell->face_indices ())
        local += cell->at_boundary (f);
  return Utilities::MPI::sum (local, comm);
}

template class ExplicitSolid<2>;
template class ExplicitSolid<3>;
} // namespace ricochet
