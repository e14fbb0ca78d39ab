#include <ricochet/base/exceptions.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/full_matrix.h>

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
    // A rigid body's nodes follow its free flight (move_rigid_bodies).
    if (any_rigid && bodies[run.particle].rigid)
      continue;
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
  if (any_rigid)
    move_rigid_bodies (dt);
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
      plastic_state (),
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
    if (any_rigid && bodies[run.particle].rigid)
      continue;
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
template class ExplicitSolid<2>;
template class ExplicitSolid<3>;
} // namespace ricochet
