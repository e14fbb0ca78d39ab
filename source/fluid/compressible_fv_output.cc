#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>

#include <deal.II/base/mpi.h>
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
    if (has_voidage ())
      local.push_back (cell_voidage.local_element (i));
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
  // With the voidage in the gas: volume is the open one, eps V.
  out << ",p,volume" << (has_voidage () ? ",voidage" : "")
      << (turbulent () ? ",k,epsilon,mu_t" : "") << "\n"
      << std::setprecision (std::numeric_limits<double>::max_digits10);
  const unsigned int row =
      dim + nc + 1 + (has_voidage () ? 1 : 0) + (turbulent () ? 3 : 0);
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
