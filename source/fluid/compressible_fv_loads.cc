#include <ricochet/base/exceptions.h>
#include <ricochet/fluid/compressible_fv.h>
#include <ricochet/fluid/ssp_runge_kutta.h>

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
std::array<double, 2>
CompressibleFV<dim>::max_boundary_impedance_and_density (
    const unsigned int slot) const
{
  constexpr unsigned int nc      = dim + 2;
  const double           gamma   = parameters.gamma;
  double                 largest = 0, densest = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if (boundary_slot[f] == slot)
    {
      const double *u   = &U[std::size_t (mesh.boundary_cell[f]) * nc];
      double        ke2 = 0;
      for (unsigned int d = 0; d < dim; ++d)
        ke2 += u[1 + d] * u[1 + d];
      const double p = (gamma - 1) * (u[dim + 1] - 0.5 * ke2 / u[0]);
      largest        = std::max (largest, std::sqrt (gamma * p * u[0]));
      densest        = std::max (densest, u[0]);
    }
  return {{Utilities::MPI::max (largest, comm),
           Utilities::MPI::max (densest, comm)}};
}

template <int dim>
double
CompressibleFV<dim>::closed_area () const
{
  // Without gap closure (the same on every rank) no cell closes: skip the
  // reduction, which a scene calls every gas step.
  if (mesh.closed.empty ())
    return 0;
  double area = 0;
  for (unsigned int k = 0; k < mesh.closed_face.size (); ++k)
  {
    const unsigned int f = mesh.closed_face[k];
    const bool l = mesh.closed[mesh.left[f]], r = mesh.closed[mesh.right[f]];
    if (l != r && (l ? mesh.right_owned[f] : mesh.left_owned[f]))
      area += mesh.area[f];
  }
  return Utilities::MPI::sum (area, comm);
}

template <int dim>
double
CompressibleFV<dim>::boundary_mass_outflow () const
{
  return Utilities::MPI::sum (mass_outflow, comm);
}

template <int dim>
std::array<double, dim>
CompressibleFV<dim>::boundary_momentum_outflow () const
{
  std::array<double, dim> total = momentum_outflow;
  Utilities::MPI::sum (ArrayView<const double> (total.data (), dim),
                       comm,
                       ArrayView<double> (total.data (), dim));
  return total;
}

template <int dim>
void
CompressibleFV<dim>::add_stage_loads (const unsigned int stage)
{
  // Weight b_k of stage k's residual in the step: U^(n+1) = U^n + dt sum_k
  // b_k L(U^(k)), b_k = (1 - a_k) prod_{j > k} (1 - a_j) of the Shu–Osher
  // coefficients a_k (SSP-RK2: 1/2, 1/2; SSP-RK3: 1/6, 1/6, 2/3), so that
  // the step's impulse and work are exactly those the cells received.
  const double b = SSPRungeKutta::of_order (parameters.runge_kutta).b[stage];
  if (stage == 0)
  {
    std::fill (step_force.begin (), step_force.end (), 0.);
    std::fill (step_power.begin (), step_power.end (), 0.);
    std::fill (step_heat.begin (), step_heat.end (), 0.);
    std::fill (step_normal_stress.begin (), step_normal_stress.end (), 0.);
    std::fill (
        step_tangential_force.begin (), step_tangential_force.end (), 0.);
    std::fill (step_face_flux.begin (), step_face_flux.end (), 0.);
    std::fill (step_boundary_flux.begin (), step_boundary_flux.end (), 0.);
  }
  // k–epsilon: the mass the cells received through each face over the
  // step per dt (each stage's flux through its stage's area).
  for (std::size_t f = 0; f < step_face_flux.size (); ++f)
    step_face_flux[f] += b * mesh.face_mass_flux[f] * mesh.area[f];
  for (std::size_t f = 0; f < step_boundary_flux.size (); ++f)
    step_boundary_flux[f] +=
        b * mesh.boundary_mass_flux[f] * mesh.boundary_area[f];
  for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
  {
    const double  A  = b * mesh.boundary_area[f];
    const double *t  = &mesh.boundary_traction[f * dim];
    const double *n  = &mesh.boundary_normal[f * dim];
    double        tn = 0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      step_force[f * dim + d] += A * t[d];
      tn += t[d] * n[d];
    }
    step_normal_stress[f] += b * tn;
    for (unsigned int d = 0; d < dim; ++d)
      step_tangential_force[f * dim + d] += A * (t[d] - tn * n[d]);
    step_power[f] += A * mesh.boundary_energy_flux[f];
    step_heat[f] += A * mesh.boundary_heat_flux[f];
  }
  // Voidage: the pressure on the particles' share of the boundary faces
  // (add_solid_pressure_flux) leaves through them as well.
  if (has_voidage ())
    for (unsigned int f = 0; f < mesh.boundary_cell.size (); ++f)
    {
      const double force =
          b * solid_boundary_area (f) *
          W.begin ()[std::size_t (mesh.boundary_cell[f]) * (dim + 2) + dim + 1];
      for (unsigned int d = 0; d < dim; ++d)
        step_force[f * dim + d] += force * mesh.boundary_normal[f * dim + d];
    }
  if (stage == 0)
    step_closed_power = 0;
  for (unsigned int k = 0; k < mesh.closed_face.size (); ++k)
    step_closed_power +=
        b * mesh.area[mesh.closed_face[k]] * mesh.closed_face_energy_flux[k];
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::boundary_load (const unsigned int slot,
                                    const Load         kind) const
{
  return load_of (
      slot,
      -1,
      slot == slot_index (BoundarySlot::hole)
          ? parameters.motion.position_of (parameters.hole_center, current_time)
          : parameters.moment_point,
      kind);
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::hole_load (const unsigned int h, const Load kind) const
{
  // About the hole's centre where the mesh motion has taken it.
  return load_of (
      slot_index (BoundarySlot::hole),
      h,
      parameters.motion.position_of (parameters.hole_centers[h], current_time),
      kind);
}

template <int dim>
std::vector<double>
CompressibleFV<dim>::load_of (const unsigned int slot,
                              const int          hole,
                              const Point<dim>  &origin,
                              const Load         kind) const
{
  constexpr unsigned int n_moment = dim == 2 ? 1 : 3;
  std::vector<double>    load (dim + n_moment, 0.);
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if (boundary_slot[f] == slot &&
        (hole < 0 || int (boundary_hole[f]) == hole))
    {
      Tensor<1, dim> force, r;
      for (unsigned int d = 0; d < dim; ++d)
      {
        force[d] =
            kind == Load::step_average
                ? step_force[f * dim + d]
                : mesh.boundary_traction[f * dim + d] * mesh.boundary_area[f];
        r[d] = mesh.boundary_face_centroid[f * dim + d] - origin[d];
      }
      // Axisymmetric: the ring's radial forces cancel about the axis and
      // so do their moments; only the axial force is a force of the body.
      if (parameters.axisymmetric)
        force[1] = 0;
      for (unsigned int d = 0; d < dim; ++d)
        load[d] += force[d];
      if constexpr (dim == 2)
        load[2] +=
            parameters.axisymmetric ? 0. : r[0] * force[1] - r[1] * force[0];
      else
      {
        const Tensor<1, 3> m = cross_product_3d (r, force);
        for (unsigned int d = 0; d < 3; ++d)
          load[3 + d] += m[d];
      }
    }
  std::vector<double> total (load.size ());
  Utilities::MPI::sum (ArrayView<const double> (load.data (), load.size ()),
                       comm,
                       ArrayView<double> (total.data (), total.size ()));
  return total;
}

template <int dim>
double
CompressibleFV<dim>::boundary_work (const int slot, const int hole) const
{
  double work = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if ((slot < 0 || boundary_slot[f] == slot) &&
        (hole < 0 || int (boundary_hole[f]) == hole))
      work += boundary_work_done[f];
  // All faces: with the walls of closed cells.
  if (slot < 0 && hole < 0)
    work += closed_wall_work;
  return Utilities::MPI::sum (work, comm);
}

template <int dim>
double
CompressibleFV<dim>::boundary_heat (const int slot, const int hole) const
{
  double heat = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if ((slot < 0 || boundary_slot[f] == slot) &&
        (hole < 0 || int (boundary_hole[f]) == hole))
      heat += boundary_heat_done[f];
  return Utilities::MPI::sum (heat, comm);
}

template <int dim>
double
CompressibleFV<dim>::hole_heat_rate (const unsigned int h) const
{
  const unsigned int slot = slot_index (BoundarySlot::hole);
  double             rate = 0;
  for (unsigned int f = 0; f < boundary_slot.size (); ++f)
    if (boundary_slot[f] == slot && boundary_hole[f] == h)
      rate += step_heat[f];
  return Utilities::MPI::sum (rate, comm);
}

template <int dim>
void
CompressibleFV<dim>::set_wall_temperature (const unsigned int f,
                                           const double       temperature)
{
  Assert (mesh.conditions[mesh.boundary_condition[f]].conjugate,
          ExcMessage ("a wall temperature for a face whose wall is not "
                      "conjugate"));
  mesh.boundary_wall_temperature[f] = temperature;
}

template <int dim>
std::array<double, dim + 2>
CompressibleFV<dim>::conserved_totals () const
{
  constexpr unsigned int nc = dim + 2;
  std::array<double, nc> totals{};
  for (unsigned int i = 0; i < mesh.n_owned; ++i)
    for (unsigned int c = 0; c < nc; ++c)
      totals[c] += mesh.volume[i] * U[std::size_t (i) * nc + c];
  std::array<double, nc> result;
  Utilities::MPI::sum (ArrayView<const double> (totals.data (), nc),
                       comm,
                       ArrayView<double> (result.data (), nc));
  // Axisymmetric: the rings' radial momenta cancel about the axis (the
  // body of gas has axial momentum only).
  if (parameters.axisymmetric)
    result[2] = 0;
  return result;
}
template class CompressibleFV<2>;
template class CompressibleFV<3>;
} // namespace ricochet
