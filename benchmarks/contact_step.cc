// Cost of element-to-element contact against the number of boundary faces:
// ricochet-contact-bench REFINEMENT STEPS. Two 3D Q1 spheres (R = 1 mm,
// uniform refinement) pressed together with a contact radius of 0.2 R, as
// at the peak of a 50 m/s collision; the time of the contact search and
// forces per step is printed beside the number of boundary faces. The
// contact zone holds a fixed fraction of the faces, so the per-face cost
// stays flat when the search grows like n log n.
#include <ricochet/contact/penalty_contact.h>
#include <ricochet/solid/explicit_solid.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace ricochet;

int
main (int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi (argc, argv, 1);
  if (argc != 3)
  {
    std::cerr << "usage: ricochet-contact-bench REFINEMENT STEPS\n";
    return 1;
  }
  const unsigned int refinement = std::stoi (argv[1]);
  const unsigned int steps      = std::stoi (argv[2]);
  const double       R          = 1e-3;
  // Overlap delta of the two spheres: contact radius a = sqrt(R delta) = 0.2 R.
  const double                        delta = 0.04 * R;
  std::vector<ParticleDescription<3>> particles (2);
  for (unsigned int p = 0; p < 2; ++p)
  {
    particles[p].radius            = R;
    particles[p].center[0]         = (p == 0 ? -1. : 1.) * (R - delta / 2);
    particles[p].global_refinement = refinement;
  }
  ExplicitSolid<3>::Parameters parameters;
  ExplicitSolid<3>             solid (
      MPI_COMM_WORLD, parameters, particles, std::vector<SolidMaterial> (2));
  const auto penalty =
      std::make_shared<PenaltyContact<3>> (MPI_COMM_WORLD,
                                           ContactParameters (),
                                           std::vector<RigidWall<3>> (),
                                           true,
                                           2,
                                           parameters.degree,
                                           false);
  solid.add_surface_load (penalty);
  solid.setup ();
  // A tiny step keeps the pressed spheres in their initial overlap (the
  // contact cost does not depend on the step size).
  const double dt = 1e-4 * solid.compute_time_step ().step ();
  solid.step (dt); // warm up
  const double before_contact = solid.contact_seconds ();
  const double before_kernel  = solid.kernel_seconds ();
  const auto   before_traffic = penalty->exchange_statistics ();
  for (unsigned int n = 0; n < steps; ++n)
    solid.step (dt);
  const double contact = Utilities::MPI::max (
      solid.contact_seconds () - before_contact, MPI_COMM_WORLD);
  // Rank-seconds: the cost a rank count pays (perfect scaling keeps the
  // sum of the ranks' contact time per face-step at its 1-rank value).
  const double contact_sum = Utilities::MPI::sum (
      solid.contact_seconds () - before_contact, MPI_COMM_WORLD);
  const double kernel = Utilities::MPI::max (
      solid.kernel_seconds () - before_kernel, MPI_COMM_WORLD);
  const unsigned int faces = solid.n_boundary_faces ();
  // Traffic of the face exchange per step: the largest over the ranks of
  // the bytes sent point to point (faces out, reactions back) and of the
  // boxes received in the all-gather; messages summed over the ranks.
  const auto   traffic = penalty->exchange_statistics ();
  const double bytes   = Utilities::MPI::max (
      (traffic.bytes - before_traffic.bytes) / steps, MPI_COMM_WORLD);
  const double box_bytes = Utilities::MPI::max (
      (traffic.box_bytes - before_traffic.box_bytes) / steps, MPI_COMM_WORLD);
  const double messages = Utilities::MPI::sum (
      double (traffic.messages - before_traffic.messages) / steps,
      MPI_COMM_WORLD);
  // Of the summed contact time, the share spent in the exchange's MPI calls
  // (arriving before the other rank included).
  const double mpi_sum = Utilities::MPI::sum (
      traffic.mpi_seconds - before_traffic.mpi_seconds, MPI_COMM_WORLD);
  const auto areas = penalty->particle_pair_areas ();
  if (Utilities::MPI::this_mpi_process (MPI_COMM_WORLD) == 0)
    std::cout << "  " << std::setw (7) << faces << " boundary faces  "
              << std::setw (8) << solid.n_cells () << " cells  "
              << Utilities::MPI::n_mpi_processes (MPI_COMM_WORLD)
              << " rank(s)  contact " << std::fixed << std::setprecision (1)
              << std::setw (9) << 1e6 * contact / steps
              << " us/step (slowest rank);  " << std::setw (6)
              << 1e9 * contact_sum / (steps * faces)
              << " ns/face-step summed over the ranks (" << std::setw (5)
              << 1e9 * mpi_sum / (steps * faces)
              << " in MPI calls);  solid kernel " << std::setw (9)
              << 1e6 * kernel / steps << " us/step;  contact area / pi a^2 "
              << std::setprecision (3)
              << areas[1] / (M_PI * std::pow (0.2 * R, 2))
              << ";  per step: " << std::setprecision (0) << bytes
              << " B sent by the busiest rank, " << box_bytes
              << " B of boxes received, " << std::setprecision (1) << messages
              << " messages" << std::endl;
  return 0;
}
