// The state transfer of mixed fidelity (ExplicitSolid::freeze and thaw,
// issue 33 item 4), on a spinning, translating particle that carries the
// centrifugal stress of 200 finite-element steps: a 2D disk with hanging
// nodes on its curved surface, and a 3D brick with unequal sides spinning
// about a tilted axis (its angular velocity precesses).
//  - freeze keeps the momentum to 1e-13 (relative) and the angular
//    momentum about the origin to 1e-12, and the kinetic energy it takes
//    away is the discarded energy it books (1e-12 of the kinetic energy);
//  - in rigid flight (about 1.5 rad of rotation) the momentum, the angular
//    momentum and the kinetic energy stay constant (1e-12, 1e-10, 1e-10:
//    the midpoint rule keeps both quadratic invariants);
//  - after thaw, every quadrature point's stress is R sigma R^T of its
//    stress at freeze, with R the rotation of the body found independently
//    from its nodes (the polar factor of sum r r0^T), to 1e-10 of the
//    largest stress component; the rotation must be larger than 0.5 rad;
//  - the energy balance (kinetic + work of the internal forces +
//    discarded) is unchanged from freeze to thaw (1e-12), and 100
//    finite-element steps after the thaw it holds to 1e-5 (the brick's
//    finite-element steps move it by about 1e-6 by themselves).
// Seen failing with the stress rotation left out of thaw.
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include <map>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;
using ricochet_test::check_below;

// Current and reference positions of the nodes (component 0 dof -> the
// node's dofs, serial).
template <int dim>
std::vector<std::pair<Point<dim>, Point<dim>>>
node_positions (const ExplicitSolid<dim> &solid)
{
  const auto                                   &dofs = solid.get_dof_handler ();
  const auto                                   &fe   = dofs.get_fe ();
  std::map<types::global_dof_index, Point<dim>> support;
  DoFTools::map_dofs_to_support_points (solid.get_mapping (), dofs, support);
  std::map<types::global_dof_index, std::array<types::global_dof_index, dim>>
                                       nodes;
  std::vector<types::global_dof_index> indices (fe.n_dofs_per_cell ());
  for (const auto &cell : dofs.active_cell_iterators ())
  {
    cell->get_dof_indices (indices);
    for (unsigned int i = 0; i < indices.size (); ++i)
    {
      const auto c = fe.system_to_component_index (i);
      for (unsigned int j = 0; j < indices.size (); ++j)
        if (fe.system_to_component_index (j).first == 0 &&
            fe.system_to_component_index (j).second == c.second)
          nodes[indices[j]][c.first] = indices[i];
    }
  }
  std::vector<std::pair<Point<dim>, Point<dim>>> result;
  for (const auto &[first, node] : nodes)
  {
    Point<dim> x = support[first];
    for (unsigned int d = 0; d < dim; ++d)
      x[d] += solid.displacement ()[node[d]];
    result.emplace_back (x, support[first]);
  }
  return result;
}

// The rotation that takes the shape `before` to `after` (the polar factor
// of H = sum r r0^T about the means): exact for a rigid motion.
template <int dim>
Tensor<2, dim>
rotation_between (const std::vector<std::pair<Point<dim>, Point<dim>>> &before,
                  const std::vector<std::pair<Point<dim>, Point<dim>>> &after)
{
  Point<dim> mean_before, mean_after;
  for (unsigned int i = 0; i < before.size (); ++i)
  {
    mean_before += before[i].first / double (before.size ());
    mean_after += after[i].first / double (after.size ());
  }
  Tensor<2, dim> H;
  for (unsigned int i = 0; i < before.size (); ++i)
    H += outer_product (after[i].first - mean_after,
                        before[i].first - mean_before);
  // R = H (H^T H)^{-1/2}.
  const SymmetricTensor<2, dim> HtH   = symmetrize (transpose (H) * H);
  const auto                    eigen = eigenvectors (HtH);
  SymmetricTensor<2, dim>       inverse_root;
  for (unsigned int k = 0; k < dim; ++k)
    inverse_root +=
        1. / std::sqrt (eigen[k].first) *
        symmetrize (outer_product (eigen[k].second, eigen[k].second));
  return H * Tensor<2, dim> (inverse_root);
}

template <int dim>
void
transfer (const std::string &tag)
{
  std::vector<ParticleDescription<dim>> particles (1);
  auto                                 &particle = particles[0];
  particle.velocity[0]                           = 20;
  particle.velocity[1]                           = -10;
  if (dim == 2)
  {
    particle.radius                        = 1e-3;
    particle.global_refinement             = 3;
    particle.local_refinement_levels       = 1; // hanging nodes
    particle.local_refinement_direction[0] = 1;
    particle.angular_velocity[2]           = 1e5;
  }
  else
  {
    particle.shape               = ParticleDescription<dim>::Shape::box;
    particle.half_widths[0]      = 1e-3;
    particle.half_widths[1]      = 0.6e-3;
    particle.half_widths[2]      = 0.4e-3;
    particle.box_subdivisions    = {5, 3, 2};
    particle.global_refinement   = 1;
    particle.angular_velocity[0] = 3e4;
    particle.angular_velocity[1] = 2e4;
    particle.angular_velocity[2] = 1e5;
  }
  typename ExplicitSolid<dim>::Parameters parameters;
  parameters.batches_by_particle = true;
  ExplicitSolid<dim> solid (
      MPI_COMM_WORLD, parameters, particles, {SolidMaterial ()});
  solid.setup ();
  const double dt = solid.compute_time_step ().step ();
  for (unsigned int n = 0; n < 200; ++n)
    solid.step (dt);

  const auto s0            = solid.particle_states ()[0];
  const auto stress_before = solid.quadrature_stress ();
  const auto nodes_before  = node_positions (solid);
  double     largest       = 0;
  for (const double s : stress_before)
    largest = std::max (largest, std::abs (s));

  solid.freeze (0, s0);
  const auto s1 = solid.particle_states ()[0];
  check_below (tag + "freeze: momentum change (relative)",
               (s1.mass * s1.velocity - s0.mass * s0.velocity).norm () /
                   (s0.mass * s0.velocity.norm ()),
               1e-13);
  check_below (tag + "freeze: angular momentum change (relative)",
               (s1.angular_momentum - s0.angular_momentum).norm () /
                   s0.angular_momentum.norm (),
               1e-12);
  check_below (
      tag + "freeze: kinetic energy taken - discarded energy booked",
      std::abs (s0.kinetic_energy - s1.kinetic_energy - s1.discarded_energy) /
          s0.kinetic_energy,
      1e-12);

  const double       turn    = 1.5;
  const unsigned int n_rigid = turn / s1.angular_velocity.norm () / dt;
  for (unsigned int n = 0; n < n_rigid; ++n)
    solid.step (dt);
  const auto s2 = solid.particle_states ()[0];
  check_below (tag + "rigid flight: momentum change (relative)",
               (s2.mass * s2.velocity - s1.mass * s1.velocity).norm () /
                   (s1.mass * s1.velocity.norm ()),
               1e-12);
  check_below (tag + "rigid flight: angular momentum change (relative)",
               (s2.angular_momentum - s1.angular_momentum).norm () /
                   s1.angular_momentum.norm (),
               1e-10);
  check_below (tag + "rigid flight: kinetic energy change (relative)",
               std::abs (s2.kinetic_energy - s1.kinetic_energy) /
                   s1.kinetic_energy,
               1e-10);

  check_below (tag + "energy (kinetic + internal + discarded) from freeze "
                     "to thaw (relative)",
               std::abs (s2.kinetic_energy + s2.internal_energy +
                         s2.discarded_energy - s0.kinetic_energy -
                         s0.internal_energy) /
                   s0.kinetic_energy,
               1e-12);

  solid.thaw (0);
  const auto R = rotation_between (nodes_before, node_positions (solid));
  // The angle of R: cos = (tr R - (dim - 2)) / 2 in 2D and (tr R - 1) / 2
  // in 3D.
  const double angle =
      std::acos (std::min (1., (trace (R) - (dim == 2 ? 0. : 1.)) / 2.));
  check_below (
      tag + "rotation in rigid flight > 0.5 rad (1 / angle)", 1. / angle, 2.);
  const auto        &stress_after = solid.quadrature_stress ();
  constexpr unsigned W            = kernel::simd_width;
  const auto        &elements     = solid.element_data ();
  const unsigned int nq = elements.n_q_points, ns = elements.n_stress;
  double             error = 0;
  for (unsigned int b = 0; b < elements.n_batches; ++b)
    for (unsigned int q = 0; q < nq; ++q)
      for (unsigned int l = 0; l < elements.n_lanes[b]; ++l)
      {
        const std::size_t base = (std::size_t (b) * nq + q) * ns * W + l;
        const auto        full = [&] (const std::vector<double> &s)
        {
          Tensor<2, dim> S;
          S[0][0] = s[base];
          S[1][1] = s[base + W];
          S[0][1] = S[1][0] = s[base + 3 * W];
          if constexpr (dim == 3)
          {
            S[2][2] = s[base + 2 * W];
            S[1][2] = S[2][1] = s[base + 4 * W];
            S[0][2] = S[2][0] = s[base + 5 * W];
          }
          return S;
        };
        const Tensor<2, dim> expected =
            R * full (stress_before) * transpose (R);
        error = std::max (error, (full (stress_after) - expected).norm ());
        if (dim == 2) // the out-of-plane stress is not turned
          error = std::max (error,
                            std::abs (stress_after[base + 2 * W] -
                                      stress_before[base + 2 * W]));
      }
  check_below (tag + "thaw: stress - R sigma_freeze R^T, / largest stress",
               error / largest,
               1e-10);

  for (unsigned int n = 0; n < 100; ++n)
    solid.step (dt);
  const auto s3 = solid.particle_states ()[0];
  check_below (tag + "energy balance 100 steps after thaw (relative)",
               std::abs (s3.kinetic_energy + s3.internal_energy +
                         s3.discarded_energy - s0.kinetic_energy -
                         s0.internal_energy) /
                   s0.kinetic_energy,
               1e-5);
}

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  transfer<2> ("2D disk: ");
  transfer<3> ("3D brick: ");
  return ricochet_test::result ();
}
