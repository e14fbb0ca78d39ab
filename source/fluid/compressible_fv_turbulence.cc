#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/k_epsilon_kernel.h>

#include <deal.II/base/mpi.h>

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
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
