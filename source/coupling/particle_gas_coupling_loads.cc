#include <ricochet/base/choice.h>
#include <ricochet/base/exceptions.h>
#include <ricochet/base/parameters.h>
#include <ricochet/coupling/particle_gas_coupling.h>
#include <ricochet/fluid/gas_mesh.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/fe/fe.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace ricochet
{
using namespace dealii;

namespace
{
// The consistent nodal area vectors int N_k (x_s x x_t) ds dt of a gas
// face with vertices x (their sum is its area vector): a uniform pressure p on
// the face is the nodal forces p w_k, with the face's exact force and
// moment (int x x p n da = sum_k x_k x p w_k). 2D: half the area each; 3D:
// 2 x 2 Gauss points, exact for the bilinear quadrilateral. Axisymmetric
// (2D): the ring's 2 pi int N_k r n dl, exact for the straight edge, r0/3 +
// r1/6 and r0/6 + r1/3 of its length; their sum is the ring's area vector
// (the gas face's area, fv_geometry.cc).
template <int dim>
void
consistent_weights (const Tensor<1, dim> *x,
                    const bool            axisymmetric,
                    Tensor<1, dim>       *w)
{
  if constexpr (dim == 2)
  {
    // The segment turned by -90 degrees, half to each end.
    const Tensor<1, 2> an{{x[1][1] - x[0][1], x[0][0] - x[1][0]}};
    if (axisymmetric)
    {
      const double r0 = x[0][1], r1 = x[1][1];
      w[0] = 2 * numbers::PI * (r0 / 3 + r1 / 6) * an;
      w[1] = 2 * numbers::PI * (r0 / 6 + r1 / 3) * an;
    }
    else
      w[0] = w[1] = 0.5 * an;
  }
  else
  {
    for (unsigned int k = 0; k < 4; ++k)
      w[k] = Tensor<1, 3> ();
    const double g[2] = {0.5 - 0.5 / std::sqrt (3.),
                         0.5 + 0.5 / std::sqrt (3.)};
    for (const double s : g)
      for (const double t : g)
      {
        const Tensor<1, 3> xs = (1 - t) * (x[1] - x[0]) + t * (x[3] - x[2]);
        const Tensor<1, 3> xt = (1 - s) * (x[2] - x[0]) + s * (x[3] - x[1]);
        const Tensor<1, 3> n  = 0.25 * cross_product_3d (xs, xt);
        w[0] += (1 - s) * (1 - t) * n;
        w[1] += s * (1 - t) * n;
        w[2] += (1 - s) * t * n;
        w[3] += s * t * n;
      }
  }
}
} // namespace

template <int dim>
void
ParticleGasCoupling<dim>::vertex_forces (
    const std::vector<Tensor<1, dim>> *current)
{
  constexpr unsigned int nfv   = 1 << (dim - 1);
  const auto             faces = gas.boundary_faces ();
  Tensor<1, dim>         x[nfv], weight[nfv];
  for (std::size_t i = 0; i < hole_face.size (); ++i)
  {
    // The face where the solid has moved it (every subcycle) or where the
    // gas ended its step.
    for (unsigned int k = 0; k < nfv; ++k)
      if (current)
        x[k] = (*current)[i * nfv + k];
      else
        x[k] = faces.vertex_position (faces.vertex (hole_face[i], k));
    consistent_weights<dim> (x, gas.get_parameters ().axisymmetric, weight);
    // The held pressure on the face (consistent nodal forces int N_v n da)
    // and the held shear stress (equal shares), on that face's area.
    Tensor<1, dim> area;
    for (unsigned int k = 0; k < nfv; ++k)
      area += weight[k];
    const Tensor<1, dim> shear =
        face_shear[i] * (area.norm () / face_area[i].norm ()) / double (nfv);
    for (unsigned int k = 0; k < nfv; ++k)
      point_force[i * nfv + k] = face_pressure[i] * weight[k] + shear;
  }
}

template <int dim>
void
ParticleGasCoupling<dim>::surface_load (const double,
                                        const VectorType &u,
                                        VectorType       &force)
{
  const auto start = std::chrono::steady_clock::now ();
  if (parameters.load_exchange == Parameters::LoadExchange::every_gas_step)
  {
    if (!held_valid)
    {
      held_force = 0;
      vertex_forces (nullptr);
      integrate (point_force, held_force);
      held_valid = true;
    }
    // The owned and ghost entries as integrated (the solid compresses).
    force += held_force;
  }
  else
  {
    evaluate (load_map, load_table, u, load_values);
    constexpr unsigned int nfv   = 1 << (dim - 1);
    const auto             faces = gas.boundary_faces ();
    const auto            &X     = gas.reference_positions ();
    for (std::size_t i = 0; i < hole_face.size (); ++i)
      for (unsigned int k = 0; k < nfv; ++k)
      {
        const unsigned int v = faces.vertex (hole_face[i], k);
        for (unsigned int d = 0; d < dim; ++d)
          load_values[i * nfv + k][d] += X[v * dim + d];
      }
    vertex_forces (&load_values);
    integrate (point_force, force);
  }
  transfer_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template <int dim>
void
ParticleGasCoupling<dim>::check_body_added_mass (const double gas_density) const
{
  const double near[2] = {0., gas_density};
  // The body's added mass: a particle much lighter than the gas it
  // carries along (added-mass coefficient 1 for a cylinder, 1/2 for a
  // sphere) makes a staggered explicit exchange unstable at any step;
  // stopped above twice the particle's density (measured limits in
  // doc/validation.md).
  const double coefficient = dim == 2 ? 1. : 0.5;
  for (unsigned int p = 0; p < particles.size (); ++p)
    if (coefficient * near[1] > 2 * particle_density[p])
    {
      std::ostringstream message;
      message << "particle " << p << " (density " << particle_density[p]
              << " kg/m^3) is lighter than the gas it carries along: the "
                 "added-mass ratio C_a rho_f / rho_s = "
              << coefficient * near[1] / particle_density[p]
              << " exceeds 2 (gas density next to it " << near[1]
              << " kg/m^3, C_a = " << coefficient << " for a "
              << (dim == 2 ? "cylinder" : "sphere")
              << ") at t = " << gas.time ()
              << " s. The explicit (staggered) load exchange is unstable "
                 "for such light particles at any time step (measured on a "
                 "steel-stiff disk: stable at rho_s = rho_f with the gas "
                 "step limited by Coupling/Maximum added-mass ratio, "
                 "blown up at rho_s = 0.1 rho_f); they need an implicit "
                 "coupling, which Ricochet does not have.";
      AssertThrow (false, ExcInputError (message.str ()));
    }
}

template <int dim>
double
ParticleGasCoupling<dim>::hold_step (const double max_dt)
{
  Assert (mapped, ExcInternalError ());
  held = true;
  if (heat)
    set_wall_temperatures ();
  return gas.advance_at_rest (max_dt);
}

template <int dim>
void
ParticleGasCoupling<dim>::release ()
{
  held = false;
  gas.restart_clock ();
}

template <int dim>
double
ParticleGasCoupling<dim>::advance (
    const double                          max_dt,
    const double                          solid_step,
    const std::function<void (double h)> &after_solid_step)
{
  // The gas step is limited so that the added-mass ratio (below) stays
  // under its maximum: a light particle in dense gas makes the run take
  // smaller gas steps instead of going unstable.
  double step_limit = max_dt;
  {
    const auto near = gas.max_boundary_impedance_and_density (
        slot_index (BoundarySlot::hole));
    const double impedance = near[0];
    check_body_added_mass (near[1]);
    for (unsigned int p = 0; p < particles.size () && impedance > 0; ++p)
      step_limit =
          std::min (step_limit,
                    parameters.maximum_added_mass_ratio * particle_density[p] *
                        particle_cell_size[p] / impedance);
  }
  added_mass_limited = step_limit < max_dt && step_limit < gas.stable_step ();
  if (heat)
    set_wall_temperatures ();
  const double dt = gas.advance (step_limit);
  if (heat)
    give_heat (dt);

  // Added mass: the gas a surface node pushes in one step, rho_f c_f dt
  // per unit area, against the node's rho_s h_s. The explicit exchange
  // amplifies the node's motion above about 0.5 (light particles in dense
  // gas): stop before it blows up, saying so.
  {
    const double impedance = gas.max_boundary_impedance_and_density (
        slot_index (BoundarySlot::hole))[0];
    last_added_mass_ratio = 0;
    unsigned int worst    = 0;
    for (unsigned int p = 0; p < particles.size (); ++p)
    {
      const double ratio =
          impedance * dt / (particle_density[p] * particle_cell_size[p]);
      if (ratio > last_added_mass_ratio)
      {
        last_added_mass_ratio = ratio;
        worst                 = p;
      }
    }
    // The impedance of the step's end: a jump (a shock arriving) can
    // still take the ratio far over the limit within one step.
    if (last_added_mass_ratio > 1.5 * parameters.maximum_added_mass_ratio)
    {
      std::ostringstream message;
      message << "the added-mass ratio rho_f c_f dt / (rho_s h_s) of "
                 "particle "
              << worst << " reached " << last_added_mass_ratio
              << " at t = " << gas.time () << " s (gas impedance " << impedance
              << " kg/m^2/s, gas step " << dt << " s, particle density "
              << particle_density[worst] << " kg/m^3, smallest cell "
              << particle_cell_size[worst]
              << " m), above Coupling/Maximum added-mass ratio = "
              << parameters.maximum_added_mass_ratio
              << ": a particle this light in gas this dense makes the "
                 "explicit load exchange unstable, and the gas step "
                 "limited to keep the ratio below the maximum was not "
                 "enough (the gas next to the particle changed too "
                 "quickly within the step). Lower Gas/CFL number or "
                 "Coupling/Maximum added-mass ratio.";
      AssertThrow (false, ExcSolverFailure (message.str ()));
    }
  }

  // The gas's face loads of this step as a normal stress and a tangential
  // force (vertex_forces). Held over the step (every gas step), they must
  // add up to the gas's step force F exactly: the normal stress is F's part
  // along the face's area at the end of the step and the rest is
  // tangential. Re-evaluated on the moving surface (every subcycle), the
  // normal stress is the gas's own step average of t . n on each stage's
  // face and the tangential force only the viscous one: F's part across
  // the end-of-step normal also holds the face's turn within the step
  // (F is along the stages' mean normal), which applied along the surface
  // at every subcycle is a torque the gas does not exert (a disk spinning
  // in gas at rest gained angular momentum as p omega dt_gas).
  const bool subcycle_loads =
      parameters.load_exchange == Parameters::LoadExchange::every_subcycle;
  {
    constexpr unsigned int nfv   = 1 << (dim - 1);
    const auto             faces = gas.boundary_faces ();
    for (std::size_t i = 0; i < hole_face.size (); ++i)
    {
      const unsigned int f = hole_face[i];
      Tensor<1, dim>     x[nfv];
      for (unsigned int k = 0; k < nfv; ++k)
        x[k] = faces.vertex_position (faces.vertex (f, k));
      const Tensor<1, dim> F = faces.step_force (f);
      Tensor<1, dim>       w[nfv];
      consistent_weights<dim> (x, gas.get_parameters ().axisymmetric, w);
      face_area[i] = Tensor<1, dim> ();
      for (unsigned int k = 0; k < nfv; ++k)
        face_area[i] += w[k];
      if (subcycle_loads)
      {
        // The weights' area vector is the raw one of the face's vertex
        // order, along the gas's normal or against it.
        const Tensor<1, dim> n           = faces.normal (f);
        double               orientation = 0;
        for (unsigned int d = 0; d < dim; ++d)
          orientation += n[d] * face_area[i][d];
        face_pressure[i] = orientation > 0 ? faces.step_normal_stress (f)
                                           : -faces.step_normal_stress (f);
        face_shear[i]    = faces.step_tangential_force (f);
      }
      else
      {
        face_pressure[i] = F * face_area[i] / face_area[i].norm_square ();
        face_shear[i]    = F - face_pressure[i] * face_area[i];
      }
    }
  }
  held_valid = false;

  // Subcycles: equal steps, none larger than the solid's stable step.
  n_subcycles =
      std::max (1u, unsigned (std::ceil (dt / solid_step * (1 - 1e-12))));
  // The new load is the force at the start of the subcycles too (the
  // solid's f^n), so that a held load gives exactly the gas's impulse.
  solid.refresh_surface_load ();
  const double t_end          = gas.time ();
  const auto   solid_start    = std::chrono::steady_clock::now ();
  const double transfer_start = transfer_time;
  for (unsigned int k = 0; k < n_subcycles; ++k)
  {
    const double h =
        k + 1 < n_subcycles ? dt / n_subcycles : t_end - solid.time ();
    solid.step (h);
    if (after_solid_step)
      after_solid_step (h);
  }
  // The subcycles' time without the loads the transfer evaluates in them.
  solid_time += std::chrono::duration<double> (
                    std::chrono::steady_clock::now () - solid_start)
                    .count () -
                (transfer_time - transfer_start);
  return dt;
}

template <int dim>
void
ParticleGasCoupling<dim>::couple_heat (ParticleHeat<dim> &particle_heat)
{
  Assert (mapped, ExcMessage ("couple_heat () before setup ()"));
  heat = &particle_heat;
  point_heat.assign (point_force.size (), Tensor<1, dim> ());
}

template <int dim>
void
ParticleGasCoupling<dim>::set_wall_temperatures ()
{
  constexpr unsigned int nfv   = 1 << (dim - 1);
  const auto             start = std::chrono::steady_clock::now ();
  heat->update ();
  evaluate (
      load_map, load_table, heat->surface_temperature (), point_temperature);
  for (std::size_t i = 0; i < hole_face.size (); ++i)
  {
    double mean = 0;
    for (unsigned int k = 0; k < nfv; ++k)
      mean += point_temperature[i * nfv + k][0] / nfv;
    gas.set_wall_temperature (hole_face[i], mean);
  }
  transfer_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template <int dim>
void
ParticleGasCoupling<dim>::give_heat (const double dt)
{
  constexpr unsigned int nfv   = 1 << (dim - 1);
  const auto             start = std::chrono::steady_clock::now ();
  const auto             faces = gas.boundary_faces ();
  for (std::size_t i = 0; i < hole_face.size (); ++i)
  {
    const double q = dt * faces.step_heat (hole_face[i]);
    heat_given += q;
    for (unsigned int k = 0; k < nfv; ++k)
      point_heat[i * nfv + k][0] = q / nfv;
  }
  integrate (point_heat, heat->nodal_heat (ParticleHeat<dim>::Source::gas));
  transfer_time +=
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
}

template <int dim>
double
ParticleGasCoupling<dim>::heat_to_particles () const
{
  return Utilities::MPI::sum (heat_given, comm);
}

template <int dim>
std::vector<std::vector<double>>
ParticleGasCoupling<dim>::applied_loads () const
{
  return solid.load_resultants (solid.external_forces ());
}

template <int dim>
std::vector<double>
ParticleGasCoupling<dim>::gas_load (
    const unsigned int                     particle,
    const std::vector<ParticleState<dim>> &states) const
{
  // The gas's own account (CompressibleFV::hole_load, step-averaged: each
  // face's force at its centroid, the moment about the hole's centre at
  // t = 0), moved to the particle's centroid: M_c = M_0 - (c - c_0) x F.
  auto load = gas.hole_load (particle, CompressibleFV<dim>::Load::step_average);
  const Tensor<1, dim> shift =
      states[particle].centroid - particles[particle].center;
  Tensor<1, 3> r, F;
  for (unsigned int d = 0; d < dim; ++d)
  {
    r[d] = shift[d];
    F[d] = load[d];
  }
  const Tensor<1, 3> m = cross_product_3d (r, F);
  if (dim == 2)
    load[dim] -= m[2];
  else
    for (unsigned int d = 0; d < 3; ++d)
      load[dim + d] -= m[d];
  return load;
}

template <int dim>
double
ParticleGasCoupling<dim>::transfer_energy_error (
    const std::vector<ParticleState<dim>> &states) const
{
  double received = 0;
  for (const auto &s : states)
    received += s.external_work;
  // The work the gas gave: its energy through the holes less the heat it
  // conducted there (the particles' heat, not their work).
  const unsigned int hole  = slot_index (BoundarySlot::hole);
  double             given = 0;
  for (unsigned int p = 0; p < particles.size (); ++p)
    given += gas.boundary_work (hole, p) - gas.boundary_heat (hole, p);
  return received - given;
}
template class ParticleGasCoupling<2>;
template class ParticleGasCoupling<3>;
} // namespace ricochet
