// A particle read from a Gmsh file (tests/inputs/square.msh, a 1 mm square
// in its own frame) next to a disk: the mesh lands at its center, its lumped
// mass equals rho * area (1e-12 relative; the square is exact in Q1/Q2), and
// its rigid motion (translation + spin) keeps momentum and spin exactly.
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include "test_tools.h"

using namespace dealii;
using namespace ricochet;

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  for (const unsigned int degree : {1u, 2u})
  {
    std::vector<ParticleDescription<2>> particles (2);
    particles[0].shape               = ParticleDescription<2>::Shape::mesh_file;
    particles[0].mesh_file           = RICOCHET_TEST_INPUTS "/square.msh";
    particles[0].center              = Point<2> (-2e-3, 0.5e-3);
    particles[0].global_refinement   = 3;
    particles[0].velocity[0]         = 30;
    particles[0].angular_velocity[2] = 2e4;
    particles[1].center              = Point<2> (2e-3, 0);
    SolidMaterial                         steel;
    typename ExplicitSolid<2>::Parameters parameters;
    parameters.degree = degree;
    ExplicitSolid<2> solid (
        MPI_COMM_WORLD, parameters, particles, {steel, steel});
    solid.setup ();
    const auto   s0 = solid.particle_states ();
    const double dt = solid.compute_time_step ().step ();
    for (unsigned int n = 0; n < 200; ++n)
      solid.step (dt);
    const auto        s   = solid.particle_states ();
    const std::string tag = "Q" + std::to_string (degree) + ": ";
    ricochet_test::check_close (tag +
                                    "mass of the Gmsh particle / (rho * area)",
                                s0[0].mass / (steel.density * 1e-6),
                                1.,
                                1e-12);
    ricochet_test::check_close (
        tag + "initial centroid x [mm]", 1e3 * s0[0].centroid[0], -2., 1e-12);
    ricochet_test::check_close (
        tag + "initial centroid y [mm]", 1e3 * s0[0].centroid[1], 0.5, 1e-12);
    ricochet_test::check_close (tag + "centroid x after 200 steps [mm]",
                                1e3 * s[0].centroid[0],
                                -2. + 1e3 * 30 * 200 * dt,
                                1e-9);
    ricochet_test::check_close (
        tag + "velocity x (relative)", s[0].velocity[0] / 30., 1., 1e-12);
    ricochet_test::check_close (tag + "angular momentum (relative)",
                                s[0].angular_momentum[2] /
                                    s0[0].angular_momentum[2],
                                1.,
                                1e-10);
  }
  return ricochet_test::result ();
}
