// Cost of the explicit solid step: ricochet-bench DIM DEGREE REFINEMENT
// N_PARTICLES STEPS. Prints nanoseconds per element-step for the whole step
// and for the internal-force kernel alone (per rank: local elements).
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace ricochet;

template <int dim>
void
run (const unsigned int degree,
     const unsigned int refinement,
     const unsigned int n_particles,
     const unsigned int n_steps)
{
  std::vector<ParticleDescription<dim>> particles (n_particles);
  for (unsigned int p = 0; p < n_particles; ++p)
  {
    particles[p].center[0]           = 2.5e-3 * p;
    particles[p].global_refinement   = refinement;
    particles[p].velocity[0]         = (p % 2 ? -1. : 1.) * 50.;
    particles[p].angular_velocity[2] = 1e4;
  }
  typename ExplicitSolid<dim>::Parameters parameters;
  parameters.degree = degree;
  ExplicitSolid<dim> solid (MPI_COMM_WORLD,
                            parameters,
                            particles,
                            std::vector<SolidMaterial> (n_particles));
  solid.setup ();
  const double dt = solid.compute_time_step ().step ();
  solid.step (dt); // warm up
  const double kernel_before = solid.kernel_seconds ();
  MPI_Barrier (MPI_COMM_WORLD);
  const auto start = std::chrono::steady_clock::now ();
  for (unsigned int n = 0; n < n_steps; ++n)
    solid.step (dt);
  MPI_Barrier (MPI_COMM_WORLD);
  const double wall =
      std::chrono::duration<double> (std::chrono::steady_clock::now () - start)
          .count ();
  const double kernel = Utilities::MPI::max (
      solid.kernel_seconds () - kernel_before, MPI_COMM_WORLD);
  const unsigned int ranks = Utilities::MPI::n_mpi_processes (MPI_COMM_WORLD);
  const double       per_rank_cells = double (solid.n_cells ()) / ranks;
  if (Utilities::MPI::this_mpi_process (MPI_COMM_WORLD) == 0)
    std::cout << std::setw (3) << dim << "D  Q" << degree << "  "
              << std::setw (8) << solid.n_cells () << " elements  " << ranks
              << " rank(s)  " << std::fixed << std::setprecision (1)
              << std::setw (8) << 1e9 * wall / (n_steps * per_rank_cells)
              << " ns/element-step (step)  " << std::setw (8)
              << 1e9 * kernel / (n_steps * per_rank_cells)
              << " ns/element-step (kernel)" << std::endl;
}

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  if (argc != 6)
  {
    std::cerr
        << "usage: ricochet-bench DIM DEGREE REFINEMENT N_PARTICLES STEPS\n";
    return 2;
  }
  const unsigned int dim = std::stoi (argv[1]), degree = std::stoi (argv[2]),
                     refinement = std::stoi (argv[3]), n = std::stoi (argv[4]),
                     steps = std::stoi (argv[5]);
  if (dim == 2)
    run<2> (degree, refinement, n, steps);
  else
    run<3> (degree, refinement, n, steps);
  return 0;
}
