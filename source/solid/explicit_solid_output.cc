#include <ricochet/base/exceptions.h>
#include <ricochet/geometry/particle_mesh.h>
#include <ricochet/material/jaumann_update.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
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
    state.discarded_energy     = discarded_energy[p];
    state.rigid                = is_rigid (p);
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
ExplicitSolid<dim>::write_fields (
    const std::string                                       &directory,
    const unsigned int                                       index,
    const std::function<void (dealii::DataOut<dim, dim> &)> &add_fields,
    const bool                                               vtu,
    std::vector<dealii::XDMFEntry>                          *xdmf) const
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
  if (add_fields)
    add_fields (data_out);
  data_out.build_patches (mapping, parameters.degree);
  std::string pvtu;
  if (vtu)
    pvtu = data_out.write_vtu_with_pvtu_record (
        directory + "/", "solid", index, comm, 4);
  if (xdmf)
  {
    // One file for all ranks; vertices not merged, so that the cell data
    // (stresses, particle id) keep one value per cell.
    DataOutBase::DataOutFilter filter (
        DataOutBase::DataOutFilterFlags (false, true));
    data_out.write_filtered_data (filter);
    const std::string h5 =
        "solid_" + Utilities::int_to_string (index, 4) + ".h5";
    data_out.write_hdf5_parallel (filter, directory + "/" + h5, comm);
    xdmf->push_back (
        data_out.create_xdmf_entry (filter, h5, current_time, comm));
    data_out.write_xdmf_file (*xdmf, directory + "/solid.xdmf", comm);
  }
  return pvtu;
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
