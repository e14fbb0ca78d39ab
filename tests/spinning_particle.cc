// A freely spinning and translating particle (2D plane-strain disk and 3D
// sphere, omega R = 100 m/s) over two radians of rotation:
//  - linear momentum conserved to 1e-12 (relative), angular momentum to 1e-10;
//  - energy (kinetic + work of internal forces) conserved to 1e-6;
//  - the only stress is the physical centrifugal one: in 2D the largest von
//    Mises stress over the run lies between 0.5 and 2.5 times the largest
//    static value of the rotating plane-strain cylinder (Timoshenko & Goodier,
//    sec. 32; a suddenly applied load overshoots each mode by at most 2x,
//    measured 2.16); in 3D it is
//    below 1.5 rho omega^2 R^2. A non-objective update would give stresses
//    of order G * 2 rad ~ 1e11 Pa, 1e4 times larger.
// Each case runs on a uniform mesh and on one locally refined toward the
// surface (hanging nodes on the curved boundary): there the reference
// geometry must lie in the constrained FE space, or a rotation strains the
// hanging nodes (measured before that fix: internal energy 1e4 x larger).
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;
using ricochet_test::check_below;
using ricochet_test::check_close;

// Largest static von Mises stress of a rotating plane-strain solid cylinder.
double
static_von_mises_plane_strain (const double rho,
                               const double omega,
                               const double b,
                               const double nu)
{
  double result = 0;
  for (unsigned int i = 0; i <= 1000; ++i)
  {
    const double r  = b * i / 1000.;
    const double w  = rho * omega * omega / (8 * (1 - nu));
    const double sr = w * (3 - 2 * nu) * (b * b - r * r);
    const double st = w * ((3 - 2 * nu) * b * b - (1 + 2 * nu) * r * r);
    const double sz = nu * (sr + st);
    result          = std::max (
        result,
        std::sqrt (0.5 * ((sr - st) * (sr - st) + (st - sz) * (st - sz) +
                          (sz - sr) * (sz - sr))));
  }
  return result;
}

template <int dim>
void
spin (const unsigned int refinement, const unsigned int local_levels)
{
  const double                          omega = 1e5, radius = 1e-3;
  std::vector<ParticleDescription<dim>> particles (1);
  particles[0].radius                        = radius;
  particles[0].global_refinement             = refinement;
  particles[0].local_refinement_levels       = local_levels; // hanging nodes
  particles[0].local_refinement_direction[0] = 1;
  particles[0].velocity[0]                   = 20;
  particles[0].velocity[1]                   = -10;
  particles[0].angular_velocity[2]           = omega;
  if (dim == 3)
    particles[0].angular_velocity[0] = 0.3 * omega; // tilted axis
  const SolidMaterial steel;
  ExplicitSolid<dim>  solid (MPI_COMM_WORLD,
                            typename ExplicitSolid<dim>::Parameters (),
                            particles,
                            {steel});
  solid.setup ();
  const double dt = solid.compute_time_step ().step ();
  const auto   s0 = solid.particle_states ()[0];

  const double w_norm  = s0.angular_velocity.norm ();
  const auto   n_steps = static_cast<unsigned int> (2.0 / w_norm / dt);
  double       max_vm  = 0;
  for (unsigned int n = 0; n < n_steps; ++n)
  {
    solid.step (dt);
    if (n % 10 == 0)
      max_vm = std::max (max_vm, solid.max_von_mises_stress ());
  }
  const auto        s   = solid.particle_states ()[0];
  const std::string tag = std::to_string (dim) + "D" +
                          (local_levels ? " (hanging nodes)" : "") + ": ";
  check_below (tag + "relative change of linear momentum",
               (s.mass * s.velocity - s0.mass * s0.velocity).norm () /
                   (s0.mass * s0.velocity.norm ()),
               1e-12);
  check_below (tag + "relative change of angular momentum",
               (s.angular_momentum - s0.angular_momentum).norm () /
                   s0.angular_momentum.norm (),
               1e-10);
  check_below (
      tag + "relative energy balance error",
      std::abs (s.kinetic_energy + s.internal_energy - s0.kinetic_energy) /
          s0.kinetic_energy,
      1e-6);
  check_close (tag + "angular velocity after 2 rad (relative)",
               s.angular_velocity.norm () / w_norm,
               1.,
               2e-3);
  const double rho_w2_r2 = steel.density * w_norm * w_norm * radius * radius;
  if (dim == 2)
  {
    const double reference = static_von_mises_plane_strain (
        steel.density, omega, radius, steel.poissons_ratio);
    check_close (tag + "max von Mises / static centrifugal max (in [0.5, 2.5])",
                 max_vm / reference,
                 1.5,
                 1.0);
  }
  else
    check_close (tag + "max von Mises / (rho omega^2 R^2) (in [0.1, 1.5])",
                 max_vm / rho_w2_r2,
                 0.8,
                 0.7);
}

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  spin<2> (3, 0);
  spin<2> (3, 1);
  spin<3> (2, 0);
  spin<3> (2, 1);
  return ricochet_test::result ();
}
